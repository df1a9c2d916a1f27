//! One frame being recorded ([`FrameContext`]): what every pass node reads (the renderer, the
//! frame's shared resources, the encoder, the target, the frame and its shape), what the core
//! decides for the whole frame before any pass runs (the Generate and G-buffer variants, the
//! styles, where the underpainting goes), and what passes leave for the ones after them.

use std::sync::Arc;

use anyhow::{Result, bail};

use super::pass::FrameShape;
use super::state::PassResources;
use crate::frame::types::{FrameUniforms, LayerParams, ObjectStyle, StrokeParams, SurfaceParams};
use crate::gpu::PassTimer;
use crate::render::resources::FrameResources;
use crate::render::{Frame, GpuSeeds, Renderer, RunTable, Target};
use crate::settings::Pipeline;
use crate::settings::effects::{GBufferVariant, GenerateVariant, Underpaint};

/// One frame being recorded.
pub(crate) struct FrameContext<'a> {
    /// The renderer (its pipelines by type, its GPU).
    pub r: &'a Renderer,
    /// The frame's shared resources and the passes' own (kept for the next frame of the same
    /// key).
    pub res: &'a mut FrameResources,
    /// The caller's encoder every pass records into.
    pub encoder: &'a mut wgpu::CommandEncoder,
    /// Where the frame ends up.
    pub target: &'a Target<'a>,
    /// The frame (its settings have the target's size).
    pub frame: &'a Frame<'a>,
    /// Surface anchor: each object's seeds (else empty).
    pub seeds: &'a [Arc<GpuSeeds>],
    /// The per-pass timer, where the device has timestamps and the caller asked.
    pub timer: Option<&'a PassTimer>,
    /// Which passes the frame records.
    pub shape: FrameShape,
    /// The Generate variant (None for the vertex pipeline, which builds no Generate).
    pub generate: Option<GenerateVariant>,
    /// Each object's G-buffer variant: the frame's, with material code only for the meshes
    /// that have vertex colours or a texture, culled where its back faces are hidden.
    pub object_variants: Vec<GBufferVariant>,
    /// The canvas the G-buffer pass writes the underpainting into (in place of the paint
    /// pass's full-screen draw); `None` where it does not.
    pub underpaint: Option<Underpaint>,
    /// Each object's style, by id - 1 (read by a Generate with object ids).
    pub styles: Vec<ObjectStyle>,
    /// What a pass leaves for the later passes of this frame, by type (Generate's
    /// dispatches); dropped with the frame.
    pub scratch: PassResources,
    /// Surface anchor: each dispatch's uniform and run table (reported to the caller).
    pub surface: Vec<SurfaceParams>,
    /// Surface anchor: each dispatch's run table, beside its uniform.
    pub surface_runs: Vec<RunTable>,
    /// Layered frames: each layer's uniform (reported to the caller).
    pub layers: Vec<LayerParams>,
}

/// The canvas a frame paints into: the caller's target, or with impasto the painting the
/// relief pass lights and the strokes' heights beside it (the relief pass then writes the
/// target).
pub(crate) struct Canvas<'c> {
    /// The view the strokes paint into.
    pub view: &'c wgpu::TextureView,
    /// The impasto heights, with impasto.
    pub heights: Option<&'c wgpu::TextureView>,
    /// The view's format.
    pub format: wgpu::TextureFormat,
}

impl<'c> Canvas<'c> {
    /// The canvas of a frame with `res` that paints into `target`.
    pub fn of(res: &'c FrameResources, target: &'c Target<'c>) -> Self {
        match &res.impasto {
            Some(impasto) => Canvas {
                view: &impasto.painted_view,
                heights: Some(&impasto.heights_view),
                format: super::formats::CANVAS_FORMAT,
            },
            None => Canvas {
                view: target.view,
                heights: None,
                format: target.format,
            },
        }
    }
}

impl<'a> FrameContext<'a> {
    /// The context of a frame: its variants, styles and shape decided from its settings,
    /// resources and objects.
    #[allow(clippy::too_many_arguments)] // reason: one call site; the frame's inputs as given
    pub fn new(
        r: &'a Renderer,
        res: &'a mut FrameResources,
        encoder: &'a mut wgpu::CommandEncoder,
        target: &'a Target<'a>,
        frame: &'a Frame<'a>,
        seeds: &'a [Arc<GpuSeeds>],
        timer: Option<&'a PassTimer>,
        bench: bool,
    ) -> Result<Self> {
        let s = frame.settings;
        let layout = res.key.layout;
        let generate = (s.pipeline != Pipeline::Vertex)
            .then(|| r.generate_variant(s, &layout, frame.objects.len()));
        if bench && generate.is_none() {
            bail!("the benchmark's extra passes need the compute pipeline");
        }
        let canvas = Canvas::of(res, target);
        let underpaint = (s.effects.underpainting
            && super::targets::underpaint_fits(
                &res.key.gbuffer,
                canvas.format,
                &r.gpu.device.limits(),
            ))
        .then_some(Underpaint {
            format: canvas.format,
            cover: canvas.heights.is_some(),
        });
        let object_variants = frame
            .objects
            .iter()
            .map(|o| {
                let colors = o.mesh.has_colors();
                res.key
                    .gbuffer
                    .for_mesh(colors, o.mesh.texture().is_some())
                    .with_maps(o.mesh.maps().is_some(), o.mesh.map_texture().is_some())
                    .with_flow_texture(o.mesh.flow_texture().is_some())
                    .culled(o.back_faces_hidden(&frame.camera))
                    .underpainted(underpaint)
            })
            .collect();
        let own_styles = frame.own_styles();
        let (own, styles) = ObjectStyle::of_frame(s, &own_styles);
        let painted = frame.objects.iter().any(|o| o.mesh.maps().is_some());
        let generate = generate.map(|g| g.with_frame_styles(&own, &styles, painted));
        let skinned = frame.objects.iter().any(|o| o.mesh.is_skinned());
        let shape = FrameShape::of(s, &layout, skinned, bench).with_outputs(res.key.outputs());
        Ok(Self {
            r,
            res,
            encoder,
            target,
            frame,
            seeds,
            timer,
            shape,
            generate,
            object_variants,
            underpaint,
            styles,
            scratch: PassResources::default(),
            surface: Vec::new(),
            surface_runs: Vec::new(),
            layers: Vec::new(),
        })
    }

    /// Writes the frame's, the objects' and the strokes' uniforms (those that changed) and,
    /// with object ids, the styles; returns the stroke uniform.
    pub fn write_uniforms(&mut self) -> Result<StrokeParams> {
        let (r, s) = (self.r, self.frame.settings);
        let (device, queue) = (&r.gpu.device, &r.gpu.queue);
        let layout = self.res.key.layout;
        let depth = self.frame.camera.depth_range()?;
        let params = StrokeParams {
            curve_threshold: s.curve_threshold,
            curve_tolerance: s.curve_tolerance,
            curve_length: s.curve_length,
            ..layout.stroke_params(self.frame.own_style(), &s.accuracy, s.seed, &depth)
        };
        let objects: Vec<_> = self
            .frame
            .objects
            .iter()
            .zip(&self.object_variants)
            .enumerate()
            .map(|(i, (o, v))| o.uniforms(s, v.material(), i as u32 + 1))
            .collect();
        let styles = if self.generate.is_some_and(|g| g.object_ids) {
            self.res.write_styles(device, queue, &self.styles)
        } else {
            0
        };
        let written =
            self.res
                .write_uniforms(device, queue, self.frame_uniforms(), params, &objects);
        r.count_uniform_bytes(written + styles);
        Ok(params)
    }

    /// The frame uniform of the G-buffer and paint passes: its bleed the one the objects
    /// share (a lone object's own; where they differ, paint reads each object's).
    pub fn frame_uniforms(&self) -> FrameUniforms {
        let mut u = Renderer::frame_uniforms(
            &self.frame.camera,
            self.frame.settings,
            &self.res.key.layout,
        );
        let own = self.frame.own_styles();
        u.paint[0] = self.frame.settings.frame_bleed(&own).unwrap_or(1.0);
        // Objects whose reliefs differ scale their own heights (OBJECT_RELIEF): lit at 1.
        u.paint[1] = self.frame.settings.frame_relief(&own).unwrap_or(1.0);
        u
    }

    /// The Generate variant: a node of the compute pipeline only.
    pub fn generate_variant(&self) -> Result<GenerateVariant> {
        match self.generate {
            Some(v) => Ok(v),
            None => bail!("a Generate node in a frame of the vertex pipeline"),
        }
    }
}
