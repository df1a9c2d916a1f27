//! What a frame builds, from its settings alone: the passes in order, the textures and buffers
//! each reads and writes with formats and sizes, the shader variants, and the bytes written per
//! frame. Each pass states its own rows (`PassNode::plan`, from the core's `PlanContext`) and
//! the plan lists the frame's passes in the order the renderer records them; the variants come
//! from the functions the renderer uses ([`GBufferVariant::of`], [`GenerateVariant::of`]), so
//! the plan is what runs. `painterly render --explain` prints it.

use std::fmt;

use crate::frame::layout::FrameLayout;
use crate::render::core::plan::DEPTH_RESOURCE;
pub(crate) use crate::render::core::plan::PlanContext;
pub use crate::render::core::plan::{PassPlan, Resource};
use crate::scene::mesh::PreparedMesh;
use crate::settings::Pipeline;
use crate::settings::RenderSettings;
use crate::settings::effects::{
    Clip, DirectionRead, GBufferVariant, GenerateVariant, PaintVariant,
};

/// What a frame builds and runs, as `render --explain` prints it.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Compute or vertex pipeline.
    pub pipeline: Pipeline,
    /// Frame width in pixels.
    pub width: u32,
    /// Frame height in pixels.
    pub height: u32,
    /// Candidate strokes (grid cells).
    pub candidates: u32,
    /// Strokes the instance buffer holds.
    pub capacity: u32,
    /// The G-buffer variant.
    pub gbuffer: GBufferVariant,
    /// None for the vertex pipeline.
    pub generate: Option<GenerateVariant>,
    /// The paint shader variant (silhouette clip, impasto, canvas, ribbons).
    pub paint: PaintVariant,
    /// The passes in frame order.
    pub passes: Vec<PassPlan>,
    /// What the effects that are off removed, one line each.
    pub removed: Vec<String>,
}

impl Plan {
    /// The plan of a frame of `s` with `mesh` as its model, among `objects` objects in all
    /// (the model's passes are listed; each further object adds a draw and, with the surface
    /// anchor, a dispatch).
    pub fn new(
        s: &RenderSettings,
        layout: &FrameLayout,
        mesh: &PreparedMesh,
        objects: usize,
    ) -> Self {
        Self::styled(s, layout, mesh, &vec![None; objects.max(1)], false)
    }

    /// [`Plan::new`] for objects with their own styles, one entry per object (`None`: the
    /// settings' style), `painted` where a mesh of the frame has painted maps: the Generate
    /// variant has the code their styles and maps ask for.
    pub fn styled(
        s: &RenderSettings,
        layout: &FrameLayout,
        mesh: &PreparedMesh,
        styles: &[Option<&crate::settings::StrokeStyle>],
        painted: bool,
    ) -> Self {
        let p = PlanContext::new(s, layout, mesh, styles, painted);
        let passes = crate::render::passes::frame_passes(&p.shape())
            .iter()
            .flat_map(|n| n.plan(&p))
            .collect();
        Plan {
            pipeline: s.pipeline,
            width: s.width,
            height: s.height,
            candidates: layout.candidates,
            capacity: layout.capacity,
            gbuffer: p.mv,
            generate: p.generate,
            paint: p.paint,
            passes,
            removed: removed(&p),
        }
    }

    /// Bytes the frame's passes write, at most (every candidate a stroke), blended stroke
    /// fragments aside.
    pub fn bytes_written(&self) -> u64 {
        self.passes
            .iter()
            .flat_map(|p| &p.writes)
            .map(|r| r.bytes)
            .sum()
    }

    /// Every texture the G-buffer pass writes, by name.
    pub fn attachments(&self) -> Vec<&'static str> {
        self.passes
            .iter()
            .filter(|p| p.writes.iter().any(|r| r.name == DEPTH_RESOURCE))
            .flat_map(|p| &p.writes)
            .map(|r| r.name)
            .collect()
    }

    /// The passes' names in order.
    pub fn pass_names(&self) -> Vec<&'static str> {
        self.passes.iter().map(|p| p.name).collect()
    }
}

/// What the effects that are off removed, one line each.
fn removed(p: &PlanContext<'_>) -> Vec<String> {
    let (s, gv, mv, generate, paint_variant, layout, mesh) =
        (p.s, p.gv, p.mv, p.generate, p.paint, p.layout, p.mesh);
    let mut removed = Vec::new();
    let e = &s.effects;
    if !gv.direction {
        removed.push(format!(
            "direction {:?}{}: no direction attachment, no direction vertex attribute or projection in gbuffer, no mesh direction fit",
            e.direction_read(),
            if e.tangent_align { "" } else { " (tangent_align off)" }
        ));
    }
    match generate.map(|g| g.direction) {
        Some(DirectionRead::Fixed) => removed
            .push("generate: no direction read or code; strokes at the fallback angle".into()),
        Some(DirectionRead::Image { .. }) => removed.push(
            "generate: direction from the colour's luminance gradient (no direction binding)"
                .into(),
        ),
        _ => {}
    }
    if !e.depth_scale {
        removed.push(
            "depth_scale off: generate has no depth binding or depth code (depth stays for the depth test)"
                .into(),
        );
    }
    if !e.color_variance {
        removed.push("color_variance off: no colour jitter code in generate".into());
    }
    if !e.highlight {
        removed.push("highlight off: no highlight code in gbuffer".into());
    }
    if !e.underpainting {
        removed.push(
            "underpainting off: no canvas attachment in gbuffer, no underpainting draw in paint"
                .into(),
        );
    }
    if !mv.vertex_color {
        removed.push(format!(
            "vertex_color {}: no colour attribute or code in gbuffer",
            if e.vertex_color {
                "unused (the mesh has no vertex colours)"
            } else {
                "off"
            }
        ));
    }
    if !mv.texture {
        removed.push(format!(
            "texture {}: no texture, sampler, uv or sampling code in gbuffer",
            if e.texture {
                "unused (the mesh has no texture)"
            } else {
                "off"
            }
        ));
    }
    if !mv.material() {
        removed.push("no material vertex buffer".into());
    }
    if paint_variant.clip == Clip::None {
        removed.push(
            "bleed 1: strokes paint past their silhouette freely; no clip code in paint".into(),
        );
    }
    if layout.curve_points == 0 {
        removed.push(
            "shape dab: no curve trace in generate, no curve buffer, no ribbon in paint".into(),
        );
    }
    if !layout.layered_frame() {
        removed.push("one layer: no colour mips, no layer dispatches or detail test".into());
    }
    if !paint_variant.impasto {
        removed.push("impasto off: no height target, no height in paint, no relief pass".into());
    }
    if !paint_variant.canvas {
        removed.push("canvas off: no canvas texture, sampler or code in paint".into());
    }
    if !s.effects.shadows {
        removed.push("shadows off: no shadow pass, shadow map or shadow code in gbuffer".into());
    }
    if !gv.object_ids {
        removed.push(
            "one object: no object-id attachment, no styles buffer, no object test in generate"
                .into(),
        );
    }
    if mesh.skin.is_none() {
        removed.push("a static mesh: no skinning pass, no posed vertex buffer".into());
    }
    match generate.and_then(|g| g.surface) {
        None => removed
            .push("anchor screen: no seeds, no mesh reads or surface code in generate".into()),
        Some(sv) => {
            if !sv.fade {
                removed.push("lod_fade off: no fade code in generate (strokes pop)".into());
            }
            if !e.stroke_occlusion {
                removed.push("stroke_occlusion off: no depth attachment or test in paint".into());
            }
        }
    }
    removed
}

fn size(bytes: u64) -> String {
    match bytes {
        b if b >= 1 << 20 => format!("{:.2} MiB", b as f64 / (1u64 << 20) as f64),
        b if b >= 1 << 10 => format!("{:.1} KiB", b as f64 / 1024.0),
        b => format!("{b} B"),
    }
}

impl fmt::Display for Plan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "plan: {:?} pipeline, {}x{}, {} candidate strokes, capacity {}",
            self.pipeline, self.width, self.height, self.candidates, self.capacity
        )?;
        writeln!(f, "shader variants:")?;
        writeln!(f, "  gbuffer  {:?}", self.gbuffer.defines())?;
        if let Some(g) = &self.generate {
            writeln!(f, "  generate {:?}", g.defines())?;
        }
        writeln!(f, "  paint    {:?}", self.paint.defines())?;
        writeln!(f, "passes:")?;
        for (i, p) in self.passes.iter().enumerate() {
            writeln!(f, "  {}. {} ({})", i + 1, p.name, p.kind)?;
            for (verb, list) in [("reads ", &p.reads), ("writes", &p.writes)] {
                for r in list {
                    writeln!(
                        f,
                        "       {verb} {:<18} {:<44} {:>11}",
                        r.name,
                        r.format,
                        size(r.bytes)
                    )?;
                }
            }
        }
        writeln!(
            f,
            "bytes written per frame: at most {} (blended stroke fragments aside)",
            size(self.bytes_written())
        )?;
        if self.removed.is_empty() {
            writeln!(f, "not built: nothing (every effect is on)")?;
        } else {
            writeln!(f, "not built:")?;
            for r in &self.removed {
                writeln!(f, "  - {r}")?;
            }
        }
        Ok(())
    }
}
