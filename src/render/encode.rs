//! Recording a frame: its layout and seeds, its resources (reused while they fit), and the
//! passes in frame order into the caller's encoder.

use super::*;
use crate::render::passes::node::FrameShape;
use crate::settings::effects::Underpaint;

impl Renderer {
    /// Records a frame into `encoder`, painting into the caller's `target` (cleared to the
    /// background; its size overrides the settings'). Nothing is submitted or read back: the
    /// caller submits, and may then read the target ([`crate::gpu::read_rgba8`]).
    ///
    /// The frame's uniforms are written through the queue, so submit each encoded frame before
    /// encoding the next one with this renderer.
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        target: &Target<'_>,
        frame: &Frame<'_>,
    ) -> Result<FrameInfo> {
        if !paint::TARGET_FORMATS.contains(&target.format) {
            bail!(
                "painterly paints into {:?} targets, not {:?}; use a view in the non-sRGB format \
                 (format.remove_srgb_suffix())",
                paint::TARGET_FORMATS,
                target.format
            );
        }
        let mut s = frame.settings.clone();
        (s.width, s.height) = (target.width, target.height);
        let frame = Frame {
            settings: &s,
            ..frame.clone()
        };
        let (layout, seeds) = self.frame_layout(&frame)?;
        let mut res = self.take_resources(&s, layout, frame.objects.len(), &Readback::NONE)?;
        let result = self.encode_into(&mut res, encoder, target, &frame, &seeds, None, false);
        self.put_back(res);
        result
    }

    /// The frame's sizes, and with the surface anchor each object's seeds (made and uploaded
    /// on first use).
    pub(super) fn frame_layout(
        &self,
        frame: &Frame<'_>,
    ) -> Result<(FrameLayout, Vec<Arc<GpuSeeds>>)> {
        let s = frame.settings;
        if s.anchor != crate::settings::effects::Anchor::Surface || s.pipeline == Pipeline::Vertex {
            return Ok((self.layout(s)?, Vec::new()));
        }

        let mut seeds = Vec::with_capacity(frame.objects.len());
        for o in frame.objects {
            let (vertices, indices) = o.mesh.buffer_sizes();
            FrameLayout::check_surface_bindings(s.seeds, vertices, indices, &self.gpu.limits)?;
            let (set, new) =
                o.mesh
                    .seeds(&self.gpu.device, s.seeds, s.seed, self.seed_cache.as_ref())?;
            if let Some(outcome) = new {
                self.uploads
                    .seed_bytes
                    .fetch_add(set.buffer.size(), Ordering::Relaxed);
                if outcome == crate::scene::mesh::seed_cache::CacheOutcome::Hit {
                    self.uploads.seed_cache_hits.fetch_add(1, Ordering::Relaxed);
                }
            }
            seeds.push(set);
        }
        let counts: Vec<u32> = seeds.iter().map(|g| g.set.seeds.len() as u32).collect();
        let layout = FrameLayout::of_settings(s, Some(&counts), &self.gpu.limits)?;
        Ok((layout, seeds))
    }

    /// The last frame's resources if they fit `s`, `layout` and the outputs `readback` asks
    /// for (the normal attachment, the stroke-id target), else new ones.
    pub(super) fn take_resources(
        &self,
        s: &RenderSettings,
        layout: FrameLayout,
        objects: usize,
        readback: &Readback,
    ) -> Result<FrameResources> {
        if objects > gbuffer::MAX_OBJECTS {
            bail!(
                "a frame draws at most {} objects (its object ids are 16-bit); this one has {objects}",
                gbuffer::MAX_OBJECTS
            );
        }
        let key = FrameKey {
            layout,
            gbuffer: GBufferVariant {
                normals: readback.normals,
                ..self.gbuffer_variant(s, objects)
            },
            brush: s.brush.clone(),
            brush_filter: s.accuracy.brush_filter,
            canvas: s.effects.canvas.then_some(s.canvas_size),
            stroke_ids: readback.stroke_ids && s.pipeline != Pipeline::Vertex,
            relief: s.effects.impasto && s.pipeline != Pipeline::Vertex,
        };
        let cached = self
            .frame_cache
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .take()
            .filter(|r| r.key == key);
        Ok(match cached {
            Some(r) => r,
            None => {
                let shadow = key.gbuffer.shadows.then(|| self.shadow_pass());
                let relief = key.relief.then(|| self.relief_pass());
                let brush = s.brush.mask()?;
                let gbuffer = self.gbuffer_pass(key.gbuffer.for_mesh(false, false));
                let mips = (key.layout.color_mips > 1)
                    .then(|| self.mips_pass(key.gbuffer.precision.color_format()));
                FrameResources::new(
                    &self.gpu.device,
                    &self.gpu.queue,
                    key,
                    &brush,
                    &resources::Passes {
                        gbuffer: &gbuffer,
                        compact: &self.compact,
                        paint: &self.paint,
                        mips: mips.as_deref(),
                        shadow,
                        relief,
                    },
                )
            }
        })
    }

    pub(super) fn put_back(&self, res: FrameResources) {
        *self.frame_cache.lock().unwrap_or_else(|e| e.into_inner()) = Some(res);
    }

    /// Records the frame's passes in the list's order ([`passes::node::frame_passes`]);
    /// `frame.settings` has the target's size; `seeds` are the objects' seeds with the surface
    /// anchor (else empty).
    #[allow(clippy::too_many_arguments)] // reason: two call sites; each is a distinct input
    pub(super) fn encode_into(
        &self,
        res: &mut FrameResources,
        encoder: &mut wgpu::CommandEncoder,
        target: &Target<'_>,
        frame: &Frame<'_>,
        seeds: &[Arc<GpuSeeds>],
        timer: Option<&PassTimer>,
        bench: bool,
    ) -> Result<FrameInfo> {
        let mut ctx = FrameContext::new(self, res, encoder, target, frame, seeds, timer, bench)?;
        let params = ctx.write_uniforms()?;
        for node in passes::node::frame_passes(&ctx.shape) {
            node.encode(&mut ctx)?;
        }
        Ok(FrameInfo {
            layout: ctx.res.key.layout,
            params,
            generate: ctx.generate.as_ref().map(|p| p.variant),
            surface: ctx.surface,
            surface_runs: ctx.surface_runs,
            styles: ctx.styles,
            layers: ctx.layers,
            draw_args: ctx.generate.is_some().then(|| ctx.res.draw_args.clone()),
        })
    }

    /// Adds `bytes` to the uniform bytes written through the queue.
    pub(crate) fn count_uniform_bytes(&self, bytes: u64) {
        self.uploads
            .uniform_bytes
            .fetch_add(bytes, Ordering::Relaxed);
    }
}

/// One frame being recorded: what every pass node reads, and what the Generate nodes leave
/// for the ones after them.
pub(crate) struct FrameContext<'a> {
    /// The renderer (its pipelines, caches and GPU).
    pub r: &'a Renderer,
    /// The frame's resources (kept for the next frame of the same key).
    pub res: &'a mut FrameResources,
    pub encoder: &'a mut wgpu::CommandEncoder,
    /// Where Paint paints.
    pub target: &'a Target<'a>,
    /// The frame (its settings have the target's size).
    pub frame: &'a Frame<'a>,
    /// Surface anchor: each object's seeds (else empty).
    pub seeds: &'a [Arc<GpuSeeds>],
    pub timer: Option<&'a PassTimer>,
    /// Which passes the frame records.
    pub shape: FrameShape,
    /// Generate's pipelines (None for the vertex pipeline).
    pub generate: Option<Arc<GeneratePass>>,
    /// Each object's G-buffer variant: the frame's, with material code only for the meshes
    /// that have vertex colours or a texture.
    pub object_passes: Vec<Arc<GBufferPass>>,
    /// The canvas the G-buffer pass writes the underpainting into (in place of the paint
    /// pass's full-screen draw); `None` where it does not.
    pub underpaint: Option<Underpaint>,
    /// Each object's texture bind group, where its variant samples one.
    pub material_bgs: Vec<Option<wgpu::BindGroup>>,
    /// Each object's style, by id - 1 (read by a Generate with object ids).
    pub styles: Vec<ObjectStyle>,
    /// Generate's dispatches (bind group, workgroups), bound by the count node.
    pub dispatches: Vec<(wgpu::BindGroup, [u32; 2])>,
    /// Surface anchor: each dispatch's uniform and run table.
    pub surface: Vec<SurfaceParams>,
    pub surface_runs: Vec<RunTable>,
    /// Layered frames: each layer's uniform.
    pub layers: Vec<LayerParams>,
    /// With shadows: the light's clip space of the world, as the shadow uniform has it
    /// (written with the uniforms).
    pub light_clip_from_world: Option<glam::Mat4>,
}

/// The format of the canvas a frame paints into ([`Canvas`]).
fn canvas_format(res: &FrameResources, target: &Target<'_>) -> wgpu::TextureFormat {
    match res.relief {
        Some(_) => paint::CANVAS_FORMAT,
        None => target.format,
    }
}

/// The canvas a frame paints into: the caller's target, or with impasto the relief pass's
/// canvas and the strokes' heights beside it (the relief pass then writes the target).
pub(crate) struct Canvas<'c> {
    pub view: &'c wgpu::TextureView,
    pub heights: Option<&'c wgpu::TextureView>,
    pub format: wgpu::TextureFormat,
}

impl<'c> Canvas<'c> {
    /// The canvas of a frame with `res` that paints into `target`.
    pub fn of(res: &'c FrameResources, target: &'c Target<'c>) -> Self {
        let format = canvas_format(res, target);
        match &res.relief {
            Some(relief) => Canvas {
                view: &relief.painted_view,
                heights: Some(&relief.view),
                format,
            },
            None => Canvas {
                view: target.view,
                heights: None,
                format,
            },
        }
    }
}

impl<'a> FrameContext<'a> {
    #[allow(clippy::too_many_arguments)] // reason: one call site; the frame's inputs as given
    fn new(
        r: &'a Renderer,
        res: &'a mut FrameResources,
        encoder: &'a mut wgpu::CommandEncoder,
        target: &'a Target<'a>,
        frame: &'a Frame<'a>,
        seeds: &'a [Arc<GpuSeeds>],
        timer: Option<&'a PassTimer>,
        bench: bool,
    ) -> Result<Self> {
        let (s, device) = (frame.settings, &r.gpu.device);
        let vertex = s.pipeline == Pipeline::Vertex;
        let layout = res.key.layout;
        // The vertex pipeline builds no Generate (a backend that cannot compile it can still
        // run the vertex pipeline).
        let generate = if vertex {
            None
        } else {
            Some(r.generate_pass(r.generate_variant(s, &layout, frame.objects.len()))?)
        };
        let variant = generate.as_ref().map(|p| p.variant);
        if bench && variant.is_none() {
            bail!("the benchmark's extra passes need the compute pipeline");
        }
        let canvas = Canvas::of(res, target);
        let underpaint = (s.effects.underpainting
            && gbuffer::underpaint_fits(&res.key.gbuffer, canvas.format, &device.limits()))
        .then_some(Underpaint {
            format: canvas.format,
            cover: canvas.heights.is_some(),
        });
        let object_passes: Vec<Arc<GBufferPass>> = frame
            .objects
            .iter()
            .map(|o| {
                let colors = o.mesh.has_colors();
                let variant = res.key.gbuffer.for_mesh(colors, o.mesh.texture().is_some());
                r.gbuffer_pass(
                    variant
                        .culled(o.back_faces_hidden(&frame.camera))
                        .underpainted(underpaint),
                )
            })
            .collect();
        let material_bgs = frame
            .objects
            .iter()
            .zip(&object_passes)
            .map(|(o, p)| {
                o.mesh
                    .texture()
                    .and_then(|t| p.material_bind_group(device, t, o.mesh.texture_nearest()))
            })
            .collect();
        let styles = frame
            .objects
            .iter()
            .map(|o| ObjectStyle::of(o.style.as_ref().unwrap_or(&s.style), s.cell))
            .collect();
        let skinned = frame.objects.iter().any(|o| o.mesh.is_skinned());
        let shape = FrameShape::of(s, &layout, skinned, bench).with_stroke_ids(res.key.stroke_ids);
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
            object_passes,
            underpaint,
            material_bgs,
            styles,
            dispatches: Vec::new(),
            surface: Vec::new(),
            surface_runs: Vec::new(),
            layers: Vec::new(),
            light_clip_from_world: None,
        })
    }

    /// Writes the frame's, the objects' and the strokes' uniforms (those that changed) and,
    /// with object ids, the styles; returns the stroke uniform.
    fn write_uniforms(&mut self) -> Result<StrokeParams> {
        let (r, s) = (self.r, self.frame.settings);
        let (device, queue) = (&r.gpu.device, &r.gpu.queue);
        let layout = self.res.key.layout;
        let depth = self.frame.camera.depth_range()?;
        let params = StrokeParams {
            curve_threshold: s.curve_threshold,
            curve_tolerance: s.curve_tolerance,
            curve_length: s.curve_length,
            ..layout.stroke_params(&s.style, &s.accuracy, s.seed, &depth)
        };
        let objects: Vec<ObjectUniforms> = self
            .frame
            .objects
            .iter()
            .zip(&self.object_passes)
            .enumerate()
            .map(|(i, (o, p))| o.uniforms(s, p.variant.material(), i as u32 + 1))
            .collect();
        let styles = if self.generate.as_ref().is_some_and(|g| g.variant.object_ids) {
            self.res.write_styles(device, queue, &self.styles)
        } else {
            0
        };
        // The frame's variant without material code (the object layout every variant shares).
        let gbuffer = r.gbuffer_pass(self.res.key.gbuffer.for_mesh(false, false));
        let frame_uniforms = Renderer::frame_uniforms(&self.frame.camera, s, &layout);
        if let Some(shadow) = &self.res.shadow {
            let u = self.shadow_uniforms(&frame_uniforms);
            self.light_clip_from_world = Some(glam::Mat4::from_cols_array_2d(&u.light_view_proj));
            queue.write_buffer(&shadow.uniform, 0, bytemuck::bytes_of(&u));
            r.count_uniform_bytes(size_of_val(&u) as u64);
        }
        let written =
            self.res
                .write_uniforms(device, queue, &gbuffer, frame_uniforms, params, &objects);
        r.count_uniform_bytes(written + styles);
        Ok(params)
    }

    /// The shadow uniform: the frame's light (view space) turned to the world, around the
    /// world bounds of the frame's objects.
    fn shadow_uniforms(&self, f: &FrameUniforms) -> crate::frame::types::ShadowUniforms {
        let (mut min, mut max) = (
            glam::Vec3::splat(f32::INFINITY),
            glam::Vec3::splat(f32::NEG_INFINITY),
        );
        for o in self.frame.objects {
            let b = o.mesh.bounds();
            for k in 0..8 {
                let corner = glam::Vec3::new(
                    if k & 1 == 0 { b.min.x } else { b.max.x },
                    if k & 2 == 0 { b.min.y } else { b.max.y },
                    if k & 4 == 0 { b.min.z } else { b.max.z },
                );
                let p = o.transform.transform_point3(corner);
                (min, max) = (min.min(p), max.max(p));
            }
        }
        let view = glam::Mat4::from_cols_array_2d(&f.view);
        let towards = view
            .inverse()
            .transform_vector3(glam::Vec4::from(f.light_dir).truncate());
        crate::frame::layout::shadow_uniforms(min, max, towards)
    }

    /// Generate's pipelines: a node of the compute pipeline only.
    pub fn generate_pass(&self) -> Result<Arc<GeneratePass>> {
        self.generate
            .clone()
            .context("a Generate node in a frame of the vertex pipeline")
    }
}
