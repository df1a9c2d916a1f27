//! The rows of a frame's plan (`render --explain`): what each pass reads and writes
//! ([`PassPlan`], [`Resource`]) and what every pass's rows are made from ([`PlanContext`]:
//! the settings, sizes, variants and the resources more than one pass touches, each sized
//! once, here).

use crate::frame::layout::FrameLayout;
use crate::frame::types::{DrawArgs, FrameUniforms, ObjectStyle, Stroke, StrokeParams};
use crate::scene::mesh::PreparedMesh;
use crate::settings::Pipeline;
use crate::settings::RenderSettings;
use crate::settings::effects::{GBufferVariant, GenerateVariant, PaintVariant};

use super::formats::{
    CANVAS_FORMAT, DEPTH_FORMAT, HEIGHT_FORMAT, OBJECT_ID_FORMAT, PAINTED_FORMAT,
};
use super::pass::FrameShape;

/// The depth attachment's name in the plan: the pass that writes it is the G-buffer's.
pub(crate) const DEPTH_RESOURCE: &str = "gbuffer.depth";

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
    /// Brushes the frame paints with ([`RenderSettings::frame_brushes`]).
    pub brushes: usize,
    pub color: Resource,
    pub direction: Option<Resource>,
    pub depth: Resource,
    pub object_ids: Option<Resource>,
    /// The painted maps' attachment, where the G-buffer writes it.
    pub painted: Option<Resource>,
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
    pub(crate) fn new(
        s: &'a RenderSettings,
        layout: &'a FrameLayout,
        mesh: &'a PreparedMesh,
        styles: &[Option<&crate::settings::StrokeStyle>],
        painted: bool,
    ) -> Self {
        let objects = styles.len();
        let (w, h) = (s.width, s.height);
        let vertex = s.pipeline == Pipeline::Vertex;
        let screen = s.anchor == crate::settings::effects::Anchor::Screen;
        let gv = GBufferVariant::of(&s.effects, &s.accuracy)
            .with_objects(if vertex { 1 } else { objects })
            .with_painted(painted && screen && !vertex);
        let (own, each) = ObjectStyle::of_frame(s, styles);
        let generate = (!vertex).then(|| {
            layout
                .generate_variant(s)
                .with_objects(objects)
                .with_frame_styles(&own, &each, painted)
        });
        // The material code of the one mesh the plan is made for.
        let (colors, textured) = mesh
            .material
            .as_ref()
            .map_or((false, false), |m| (m.has_colors, !m.textures.is_empty()));
        let brushes = s.frame_brushes(styles).0.len();
        let paint = if vertex {
            PaintVariant::FREE
        } else {
            PaintVariant::of_settings(s, gv.object_ids, s.frame_bleed(styles))
                .with_brushes(brushes)
                .with_object_relief(s.frame_relief(styles).is_none())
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
            mv: gv
                .for_mesh(colors, textured)
                .with_maps(
                    mesh.maps.is_some(),
                    mesh.maps.as_ref().is_some_and(|m| m.texture.is_some()),
                )
                .with_flow_texture(mesh.flow_texture.is_some()),
            generate,
            paint,
            brushes,
            color: texture("gbuffer.color", gv.precision.color_format(), w, h),
            direction: gv
                .direction
                .then(|| texture("gbuffer.direction", gv.precision.direction_format(), w, h)),
            depth: texture(DEPTH_RESOURCE, DEPTH_FORMAT, w, h),
            object_ids: gv
                .object_ids
                .then(|| texture("gbuffer.object_ids", OBJECT_ID_FORMAT, w, h)),
            painted: gv
                .painted
                .then(|| texture("gbuffer.painted", PAINTED_FORMAT, w, h)),
            styles: buffer(
                "styles",
                format!("ObjectStyle ({} B) x {objects}", size_of::<ObjectStyle>()),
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
            closed: mesh.skin.is_none() && crate::scene::mesh::closed::prepared_mesh(mesh),
            underpaint_in_gbuffer: s.effects.underpainting
                && super::targets::underpaint_fits(&gv, CANVAS_FORMAT, &wgpu::Limits::default()),
        }
    }

    /// The frame's shape: which passes it records.
    pub(crate) fn shape(&self) -> FrameShape {
        FrameShape::of(self.s, self.layout, self.mesh.skin.is_some(), false)
    }
}

impl PlanContext<'_> {
    /// The canvas the strokes paint into, as the plan lists it: with impasto the painting the
    /// relief pass lights, else the frame's canvas.
    pub fn paint_canvas(&self) -> Resource {
        if self.paint.impasto {
            texture("relief.painted", CANVAS_FORMAT, self.s.width, self.s.height)
        } else {
            self.canvas.clone()
        }
    }

    /// The impasto height target, as the plan lists it.
    pub fn heights(&self) -> Resource {
        texture("relief.height", HEIGHT_FORMAT, self.s.width, self.s.height)
    }
}
