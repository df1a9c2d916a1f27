//! Recording a frame: its layout and seeds, its resources (reused while they fit), and the
//! passes in frame order into the caller's encoder.

use super::*;
use crate::render::core::context::FrameContext;
use crate::render::core::formats::{MAX_OBJECTS, TARGET_FORMATS};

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
        if !TARGET_FORMATS.contains(&target.format) {
            bail!(
                "painterly paints into {:?} targets, not {:?}; use a view in the non-sRGB format \
                 (format.remove_srgb_suffix())",
                TARGET_FORMATS,
                target.format
            );
        }
        let mut s = frame.settings.clone();
        (s.width, s.height) = (target.width, target.height);
        s.layers = s.frame_layers(&frame.own_styles());
        let frame = Frame {
            settings: &s,
            ..frame.clone()
        };
        let (layout, seeds) = self.frame_layout(&frame)?;
        let mut res = self.take_resources(&frame, layout, &Readback::NONE)?;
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

    /// The last frame's resources if they fit `frame`, `layout` and the outputs `readback`
    /// asks for (the normal attachment, the stroke-id target), else new ones (the passes then
    /// make their own as the frame needs them).
    pub(super) fn take_resources(
        &self,
        frame: &Frame<'_>,
        layout: FrameLayout,
        readback: &Readback,
    ) -> Result<FrameResources> {
        let (s, objects) = (frame.settings, frame.objects.len());
        if objects > MAX_OBJECTS {
            bail!(
                "a frame draws at most {MAX_OBJECTS} objects (its object ids are 16-bit); this one \
                 has {objects}"
            );
        }
        let cryptomatte = crate::frame::layout::crypto_per_side(
            readback.cryptomatte,
            layout.width,
            layout.height,
            self.gpu.limits.max_texture_dimension_2d,
        );
        let key = FrameKey {
            layout,
            gbuffer: GBufferVariant {
                normals: readback.normals,
                ..self.gbuffer_variant(s, objects)
            }
            .with_painted(screen_maps(frame)),
            brushes: s.frame_brushes(&frame.own_styles()).0,
            brush_filter: s.accuracy.brush_filter,
            canvas: s.effects.canvas.then_some(s.canvas_size),
            stroke_ids: readback.stroke_ids && s.pipeline != Pipeline::Vertex,
            relief: s.effects.impasto && s.pipeline != Pipeline::Vertex,
            cryptomatte,
            stroke_layer: readback.stroke_layer
                && s.pipeline != Pipeline::Vertex
                && !s.effects.impasto,
        };
        let cached = self
            .frame_cache
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .take()
            .filter(|r| r.key == key);
        Ok(cached.unwrap_or_else(|| FrameResources::new(&self.gpu.device, key)))
    }

    pub(super) fn put_back(&self, res: FrameResources) {
        *self.frame_cache.lock().unwrap_or_else(|e| e.into_inner()) = Some(res);
    }

    /// Records the frame's passes in the list's order ([`passes::frame_passes`]), after every
    /// one of them has prepared (built its pipelines) and the uniforms are written;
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
        // Morphed meshes move to the frame's time first (written before this encoder runs).
        for o in frame.objects {
            o.mesh.morph_to(o.time);
        }
        let mut ctx = FrameContext::new(self, res, encoder, target, frame, seeds, timer, bench)?;
        let nodes = passes::frame_passes(&ctx.shape);
        for node in &nodes {
            node.prepare(&ctx)?;
        }
        let params = ctx.write_uniforms()?;
        for node in nodes {
            node.encode(&mut ctx)?;
        }
        Ok(FrameInfo {
            layout: ctx.res.key.layout,
            params,
            generate: ctx.generate,
            surface: ctx.surface,
            surface_runs: ctx.surface_runs,
            styles: ctx.styles,
            brushes: ctx.res.key.brushes.clone(),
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

/// Whether a frame writes the painted maps' attachment: the compute pipeline on the screen
/// anchor, with a mesh that has painted maps (the surface anchor reads them at its seeds).
fn screen_maps(frame: &Frame<'_>) -> bool {
    let s = frame.settings;
    s.pipeline != Pipeline::Vertex
        && s.anchor == crate::settings::effects::Anchor::Screen
        && frame.objects.iter().any(|o| o.mesh.maps().is_some())
}
