//! The long-lived half of the renderer: the passes' pipelines (by type and key, made on first
//! use), mesh uploads, the frame's layout and uniforms.

use super::*;

impl Renderer {
    /// A renderer on a caller's device and queue. Its limits (those it was created with) size
    /// the stroke buffer; with `TIMESTAMP_QUERY` enabled, [`Renderer::render_frame`] times
    /// each pass.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Self {
        Self::from_gpu(Gpu::from_device(device, queue))
    }

    /// A renderer on `gpu` (for example painterly's own choice of adapter, [`Gpu::new`]).
    pub fn from_gpu(gpu: Gpu) -> Self {
        Self {
            pipelines: PipelineStore::default(),
            frame_cache: Default::default(),
            uploads: Default::default(),
            seed_cache: None,
            gpu,
        }
    }

    /// The same renderer, keeping the surface seeds it makes in `cache` and reading them back
    /// from it (the seeds are the same either way; `None`: make them every time, the
    /// default). The `painterly` program, the Python package and the Blender add-on use
    /// [`SeedCache::user`](crate::scene::mesh::seed_cache::SeedCache::user).
    pub fn with_seed_cache(
        mut self,
        cache: Option<crate::scene::mesh::seed_cache::SeedCache>,
    ) -> Self {
        self.seed_cache = cache;
        self
    }

    /// The device and queue the renderer draws with.
    pub fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    /// Whether Generate reads depth through the G-buffer's R32Uint copy on this device:
    /// wgpu's GL backend cannot load a depth texture in a compute shader (naga's GLSL output
    /// lacks it); every other backend reads the depth texture itself.
    pub fn needs_depth_copy(&self) -> bool {
        self.gpu.info.backend == wgpu::Backend::Gl
    }

    /// The G-buffer variant of a frame of `s` with `objects` objects on this device (object
    /// ids only for the compute pipeline, whose Generate reads them).
    pub fn gbuffer_variant(&self, s: &RenderSettings, objects: usize) -> GBufferVariant {
        let compute = s.pipeline != Pipeline::Vertex;
        GBufferVariant {
            depth_copy: self.needs_depth_copy()
                && compute
                && GenerateVariant::of_settings(s).reads_depth(),
            ..GBufferVariant::of(&s.effects, &s.accuracy).with_objects(if compute {
                objects
            } else {
                1
            })
        }
    }

    /// The Generate variant of a frame of `s` with `layout` and `objects` objects on this
    /// device.
    pub fn generate_variant(
        &self,
        s: &RenderSettings,
        layout: &FrameLayout,
        objects: usize,
    ) -> GenerateVariant {
        let v = layout.generate_variant(s).with_objects(objects);
        GenerateVariant {
            depth_copy: self.needs_depth_copy() && v.reads_depth(),
            ..v
        }
    }

    /// Uploads a prepared mesh once; frames refer to the handle.
    pub fn upload_mesh(
        &self,
        mesh: &crate::scene::mesh::PreparedMesh,
    ) -> Result<MeshHandle, UploadError> {
        let handle = MeshHandle::new(
            &self.gpu.device,
            &self.gpu.queue,
            mesh,
            self.gpu.limits.max_buffer_size,
        )?;
        self.uploads.meshes.fetch_add(1, Ordering::Relaxed);
        self.uploads
            .mesh_bytes
            .fetch_add(handle.bytes(), Ordering::Relaxed);
        Ok(handle)
    }

    /// What the renderer has uploaded so far.
    pub fn upload_stats(&self) -> UploadStats {
        UploadStats {
            meshes: self.uploads.meshes.load(Ordering::Relaxed),
            mesh_bytes: self.uploads.mesh_bytes.load(Ordering::Relaxed),
            uniform_bytes: self.uploads.uniform_bytes.load(Ordering::Relaxed),
            seed_bytes: self.uploads.seed_bytes.load(Ordering::Relaxed),
            seed_cache_hits: self.uploads.seed_cache_hits.load(Ordering::Relaxed),
        }
    }

    /// A pass's pipelines for `key`, built the first time a frame asks for them (an error
    /// where this device cannot build them).
    pub(crate) fn pipelines<P: Pipelines>(&self, key: P::Key) -> Result<Arc<P>> {
        self.pipelines.get(self, key)
    }

    /// The frame uniform of the G-buffer and paint passes of `s` seen by `camera`, in the
    /// frame's `layout`.
    pub fn frame_uniforms(
        camera: &Camera,
        s: &RenderSettings,
        layout: &FrameLayout,
    ) -> FrameUniforms {
        let light = s.light_dir.try_normalize().unwrap_or(glam::Vec3::Z);
        // The clip planes, for the paint pass's stroke depth (0 where the camera has none).
        let (near, far) = camera.depth_range().map_or((0.0, 0.0), |d| (d.near, d.far));
        FrameUniforms {
            view_proj: camera.view_projection().to_cols_array_2d(),
            view: camera.view.to_cols_array_2d(),
            light_dir: light.extend(0.0).to_array(),
            highlight: [s.gooch.highlight, s.gooch.shininess, 0.0, 0.0],
            viewport: [s.width as f32, s.height as f32, near, far],
            background: s
                .background
                .extend(crate::frame::types::REJECT_TOLERANCE)
                .to_array(),
            paint: [
                s.style.bleed,
                s.style.relief,
                s.canvas_strength,
                s.canvas_size as f32,
            ],
            curve: layout.curve_uniform(),
        }
    }

    /// The frame's sizes for `s` on this device.
    pub fn layout(&self, s: &RenderSettings) -> Result<FrameLayout> {
        Ok(FrameLayout::of_settings(s, None, &self.gpu.limits)?)
    }

    /// The sizes of a one-mesh frame of `s`, the surface anchor's seeds included (for the plan;
    /// a mesh gets exactly `s.seeds` of them).
    pub fn plan_layout(&self, s: &RenderSettings) -> Result<FrameLayout> {
        let surface = s.anchor == crate::settings::effects::Anchor::Surface
            && s.pipeline == Pipeline::Compute;
        let seeds = [s.seeds];
        Ok(FrameLayout::of_settings(
            s,
            surface.then_some(&seeds[..]),
            &self.gpu.limits,
        )?)
    }
}
