//! What a frame builds, from its settings alone: the passes in order, the textures and buffers
//! each reads and writes with formats and sizes, the shader variants, and the bytes written per
//! frame. Each pass states its own rows (`PassNode::plan` in [`crate::render::passes::node`]) and the
//! plan lists the frame's passes in the order the renderer records them; the variants come
//! from the functions the renderer uses ([`GBufferVariant::of`], [`GenerateVariant::of`]), so
//! the plan is what runs. `painterly render --explain` prints it.

use std::fmt;

use crate::frame::layout::FrameLayout;
use crate::frame::types::{DrawArgs, FrameUniforms, ObjectStyle, Stroke, StrokeParams};
use crate::render::passes::gbuffer::{DEPTH_FORMAT, OBJECT_ID_FORMAT};
use crate::render::passes::node::{self, FrameShape};
use crate::render::passes::paint::CANVAS_FORMAT;
use crate::scene::mesh::PreparedMesh;
use crate::settings::Pipeline;
use crate::settings::RenderSettings;
use crate::settings::effects::{
    Clip, DirectionRead, GBufferVariant, GenerateVariant, PaintVariant,
};

/// A texture or buffer a pass touches.
#[derive(Clone, Debug, PartialEq)]
pub struct Resource {
    /// The resource's label.
    pub name: &'static str,
    /// Format (textures) or element layout (buffers).
    pub format: String,
    /// Size in bytes; for the stroke buffer's writes, the most a frame can write.
    pub bytes: u64,
}

/// One pass of the plan: what it is, reads and writes.
#[derive(Clone, Debug, PartialEq)]
pub struct PassPlan {
    /// The name the pass is timed under.
    pub name: &'static str,
    /// "raster" or "compute", with its draw or dispatch.
    pub kind: String,
    /// Resources the pass reads.
    pub reads: Vec<Resource>,
    /// Resources the pass writes.
    pub writes: Vec<Resource>,
}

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

pub(crate) fn texture(name: &'static str, format: wgpu::TextureFormat, w: u32, h: u32) -> Resource {
    let aspect = format
        .is_depth_stencil_format()
        .then_some(wgpu::TextureAspect::DepthOnly);
    let texel = format.block_copy_size(aspect).unwrap_or(4) as u64;
    Resource {
        name,
        format: format!("{format:?}"),
        bytes: texel * w as u64 * h as u64,
    }
}

pub(crate) fn buffer(name: &'static str, layout: impl Into<String>, bytes: u64) -> Resource {
    Resource {
        name,
        format: layout.into(),
        bytes,
    }
}

/// What every pass's rows are made from: the frame's settings, sizes, variants, its model,
/// and the resources more than one pass touches (each sized once, here).
pub(crate) struct PlanContext<'a> {
    pub s: &'a RenderSettings,
    pub layout: &'a FrameLayout,
    /// The model the plan is made for.
    pub mesh: &'a PreparedMesh,
    /// Objects in the frame.
    pub objects: usize,
    /// The frame's G-buffer variant.
    pub gv: GBufferVariant,
    /// The model's G-buffer variant (with its material code).
    pub mv: GBufferVariant,
    pub generate: Option<GenerateVariant>,
    pub paint: PaintVariant,
    pub color: Resource,
    pub direction: Option<Resource>,
    pub depth: Resource,
    pub object_ids: Option<Resource>,
    pub styles: Resource,
    pub frame_uniform: Resource,
    pub params: Resource,
    pub blocks: Resource,
    pub offsets: Resource,
    pub args: Resource,
    pub keep: Resource,
    pub strokes: Resource,
    pub canvas: Resource,
    /// The G-buffer pass writes the underpainting into the canvas: the frame has one, and the
    /// G-buffer's attachments leave room for the canvas within WebGPU's default limits
    /// (`gbuffer::underpaint_fits`; a frame decides by its device's own).
    pub underpaint_in_gbuffer: bool,
    /// The model is a static closed surface wound outwards: the G-buffer and shadow passes skip
    /// its back faces while it is seen from outside (checked once for the plan).
    pub closed: bool,
}

impl<'a> PlanContext<'a> {
    fn new(
        s: &'a RenderSettings,
        layout: &'a FrameLayout,
        mesh: &'a PreparedMesh,
        objects: usize,
    ) -> Self {
        let (w, h) = (s.width, s.height);
        let vertex = s.pipeline == Pipeline::Vertex;
        let gv = GBufferVariant::of(&s.effects, &s.accuracy).with_objects(if vertex {
            1
        } else {
            objects
        });
        let generate = (!vertex).then(|| layout.generate_variant(s).with_objects(objects));
        // The material code of the one mesh the plan is made for.
        let (colors, textured) = mesh
            .material
            .as_ref()
            .map_or((false, false), |m| (m.has_colors, !m.textures.is_empty()));
        let paint = if vertex {
            PaintVariant::FREE
        } else {
            PaintVariant::of_settings(s, gv.object_ids)
        };
        let blocks = |name| {
            buffer(
                name,
                format!("{} x u32", layout.num_blocks),
                layout.block_buffer_bytes(),
            )
        };
        let most = layout.candidates.min(layout.capacity) as u64;
        let strokes = buffer(
            "strokes",
            if layout.split_strokes() {
                format!(
                    "Stroke (32 B), at most {most} of capacity {}, written through two bindings \
                     (the first {} strokes, then the rest)",
                    layout.capacity, layout.split
                )
            } else {
                format!(
                    "Stroke (32 B), at most {most} of capacity {}",
                    layout.capacity
                )
            },
            most * size_of::<Stroke>() as u64,
        );
        Self {
            s,
            layout,
            mesh,
            objects,
            gv,
            mv: gv.for_mesh(colors, textured),
            generate,
            paint,
            color: texture("gbuffer.color", gv.precision.color_format(), w, h),
            direction: gv
                .direction
                .then(|| texture("gbuffer.direction", gv.precision.direction_format(), w, h)),
            depth: texture("gbuffer.depth", DEPTH_FORMAT, w, h),
            object_ids: gv
                .object_ids
                .then(|| texture("gbuffer.object_ids", OBJECT_ID_FORMAT, w, h)),
            styles: buffer(
                "styles",
                format!("ObjectStyle (32 B) x {objects}"),
                (objects * size_of::<ObjectStyle>()) as u64,
            ),
            frame_uniform: buffer("frame", "FrameUniforms", size_of::<FrameUniforms>() as u64),
            params: buffer(
                "stroke_params",
                "StrokeParams",
                size_of::<StrokeParams>() as u64,
            ),
            blocks: blocks("block_counts"),
            offsets: blocks("block_offsets"),
            args: buffer("draw_args", "DrawArgs", size_of::<DrawArgs>() as u64),
            keep: buffer(
                "keep_words",
                format!(
                    "{} x u32 (a bit per candidate)",
                    layout.keep_buffer_bytes() / 4
                ),
                layout.keep_buffer_bytes(),
            ),
            strokes,
            canvas: texture("canvas", CANVAS_FORMAT, w, h),
            closed: mesh.skin.is_none() && crate::render::passes::gbuffer::closed_mesh(mesh),
            underpaint_in_gbuffer: s.effects.underpainting
                && crate::render::passes::gbuffer::underpaint_fits(
                    &gv,
                    CANVAS_FORMAT,
                    &wgpu::Limits::default(),
                ),
        }
    }

    /// The frame's shape: which passes it records.
    fn shape(&self) -> FrameShape {
        FrameShape::of(self.s, self.layout, self.mesh.skin.is_some(), false)
    }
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
        let p = PlanContext::new(s, layout, mesh, objects);
        let passes = node::frame_passes(&p.shape())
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
            .filter(|p| p.name == "gbuffer")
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
