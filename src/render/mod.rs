//! The renderer: long-lived pipelines (one per shader variant and target format) in
//! [`Renderer`], created from a caller's device or painterly's own; meshes uploaded once into
//! [`MeshHandle`]s; a frame ([`Frame`]: camera, objects, settings) encoded into a caller's
//! command encoder and colour target ([`Renderer::encode`]), or rendered and read back in one
//! call ([`Renderer::render_frame`], [`Renderer::render`]).
//!
//! A frame records G-buffer, Generate count, Compact, Generate emit and Paint. Its textures,
//! buffers, uniforms and bind groups (`resources.rs`) are kept for the next frame of the same
//! size, variant and brush; uniforms are written only when they change.

mod draw;
mod mesh;
pub mod passes;
mod resources;
pub mod shaders;

pub use draw::{Frame, Object, Target, scene_objects};
pub use mesh::{GpuSeeds, MeshHandle, UploadError};

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use anyhow::{Context, Result, bail};
use wgpu::util::DeviceExt;

use crate::cpu::GBufferImages;
use crate::frame::layout::FrameLayout;
use crate::frame::types::{
    DrawArgs, FrameUniforms, LayerParams, ObjectStyle, ObjectUniforms, Stroke, StrokeParams,
    SurfaceParams,
};
use crate::gpu::{Gpu, PassTimer, Timings, read_buffer, read_texture};
use crate::render::passes::{
    baseline, baseline::BaselinePass, bench::BenchPasses, compact::CompactPass, gbuffer,
    gbuffer::GBufferPass, generate::GeneratePass, mips::MipsPass, paint, paint::PaintPass,
    paint::StrokeSource, skin::SkinPass,
};
use crate::scene::camera::Camera;
use crate::settings::effects::{GBufferVariant, GenerateVariant, PaintVariant, Precision};
use crate::{Pipeline, RenderSettings, Scene};
use resources::{FrameKey, FrameResources};

/// The passes of the vertex pipeline (`--pipeline vertex`), as timed.
pub const VERTEX_PASSES: &[&str] = &["gbuffer", "paint"];

/// The passes of a layered frame (`strokes.layers` above 1) in frame order, as timed.
pub const LAYERED_PASSES: &[&str] = &[
    "gbuffer",
    "mips",
    "generate.count",
    "compact",
    "generate.emit",
    "paint",
];

/// The passes of the compute pipeline in frame order, as timed.
pub const PASSES: &[&str] = &[
    "gbuffer",
    "generate.count",
    "compact",
    "generate.emit",
    "paint",
];

/// The compute pipeline's passes followed by the benchmark's floors and atomic-append variant.
pub const BENCH_PASSES: &[&str] = &[
    "gbuffer",
    "generate.count",
    "compact",
    "generate.emit",
    "paint",
    "floor.load",
    "atomic.emit",
    "floor.paint",
];

/// What to read back to the CPU.
#[derive(Clone, Copy, Debug)]
pub struct Readback {
    /// The painted picture ([`FrameOutput::image`]; else an empty image, and only the GPU
    /// texture [`FrameOutput::canvas`] holds it).
    pub image: bool,
    /// The G-buffer textures, as Generate reads them.
    pub gbuffer: bool,
    /// The stroke instances that were drawn.
    pub strokes: bool,
}

impl Default for Readback {
    /// The picture only.
    fn default() -> Self {
        Self {
            image: true,
            gbuffer: false,
            strokes: false,
        }
    }
}

impl Readback {
    /// The picture, the G-buffer and the strokes.
    pub const ALL: Readback = Readback {
        image: true,
        gbuffer: true,
        strokes: true,
    };
    /// Nothing: the picture stays on the GPU (the viewer draws it from there).
    pub const NONE: Readback = Readback {
        image: false,
        gbuffer: false,
        strokes: false,
    };
}

/// A surface dispatch's run table ([`crate::frame::cull::Runs::table`]).
pub type RunTable = Vec<[u32; 2]>;

/// What an encoded frame is: its sizes, the Generate uniform and variant.
#[derive(Clone, Debug)]
pub struct FrameInfo {
    /// The frame's sizes and dispatch counts.
    pub layout: FrameLayout,
    /// The uniform Generate and Compact read.
    pub params: StrokeParams,
    /// The Generate variant that ran (None for the vertex pipeline).
    pub generate: Option<GenerateVariant>,
    /// Surface anchor: each dispatch's uniform (empty for the screen anchor).
    pub surface: Vec<SurfaceParams>,
    /// Surface anchor: each dispatch's run table ([`crate::frame::cull::Runs::table`]),
    /// beside its uniform.
    pub surface_runs: Vec<RunTable>,
    /// Each object's style as the styles buffer holds it (read where the frame has object
    /// ids, that is more than one object).
    pub styles: Vec<ObjectStyle>,
    /// Layered frames: each layer's uniform (empty for one layer).
    pub layers: Vec<LayerParams>,
    /// The compute pipeline's indirect draw arguments ([`DrawArgs`], with `instance_count` the
    /// strokes drawn), for a caller that wants the count without blocking: copy it into its
    /// own buffer in the same encoder and map that after submitting. `None` for the vertex
    /// pipeline, which draws every quad.
    pub draw_args: Option<wgpu::Buffer>,
}

/// The result of one frame rendered by [`Renderer::render_frame`].
pub struct FrameOutput {
    /// The picture, if [`Readback::image`]; else 0x0.
    pub image: image::RgbaImage,
    /// The canvas texture the picture was painted into (Rgba8Unorm, COPY_SRC and TEXTURE_BINDING).
    /// The renderer paints its next frame of the same size into it again: read it before that.
    pub canvas: wgpu::Texture,
    /// The frame's sizes and dispatch counts.
    pub layout: FrameLayout,
    /// The uniform Generate and Compact read.
    pub params: StrokeParams,
    /// The Generate variant that ran (None for the vertex pipeline).
    pub generate: Option<GenerateVariant>,
    /// The draw arguments Compact wrote (strokes drawn, strokes kept).
    pub args: DrawArgs,
    /// Per-pass GPU time, or the frame's wall time.
    pub timings: Timings,
    /// The G-buffer, if [`Readback::gbuffer`].
    pub gbuffer: Option<GBufferImages>,
    /// The drawn strokes in draw order, if [`Readback::strokes`] (compute pipeline only).
    pub strokes: Option<Vec<Stroke>>,
    /// Surface anchor: each dispatch's Generate uniform (empty for the screen anchor).
    pub surface: Vec<SurfaceParams>,
    /// Surface anchor: each dispatch's run table, beside its uniform (the CPU twin's input).
    pub surface_runs: Vec<RunTable>,
    /// Each object's style, as Generate read it with object ids.
    pub styles: Vec<ObjectStyle>,
    /// Curve strokes: each drawn stroke's `curve_points` control points in draw order, if
    /// [`Readback::strokes`].
    pub curves: Option<Vec<[f32; 2]>>,
    /// Layered frames: each layer's Generate uniform (empty for one layer).
    pub layers: Vec<LayerParams>,
}

/// Bytes the renderer has written to the GPU through its queue, by kind, since it was made.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct UploadStats {
    /// Meshes uploaded ([`Renderer::upload_mesh`]).
    pub meshes: u64,
    /// Vertex and index bytes uploaded.
    pub mesh_bytes: u64,
    /// Uniform bytes written (only those that changed since the last frame).
    pub uniform_bytes: u64,
    /// Surface-seed bytes uploaded (once per mesh and seed count).
    pub seed_bytes: u64,
}

#[derive(Default)]
struct UploadCounters {
    meshes: AtomicU64,
    mesh_bytes: AtomicU64,
    uniform_bytes: AtomicU64,
    seed_bytes: AtomicU64,
}

/// Pipelines built on first use, one per shader variant.
type Cache<K, V> = Mutex<HashMap<K, Arc<V>>>;

fn cached<K: std::hash::Hash + Eq + Copy, V>(
    cache: &Cache<K, V>,
    k: K,
    make: impl FnOnce() -> V,
) -> Arc<V> {
    let mut cache = cache.lock().unwrap_or_else(|e| e.into_inner());
    cache.entry(k).or_insert_with(|| Arc::new(make())).clone()
}

/// The long-lived half of painterly: pipelines and layouts, and the last frame's resources.
pub struct Renderer {
    /// The device and queue.
    pub gpu: Gpu,
    gbuffer: Cache<GBufferVariant, GBufferPass>,
    generate: Cache<GenerateVariant, GeneratePass>,
    baseline: Cache<wgpu::TextureFormat, BaselinePass>,
    mips: Cache<wgpu::TextureFormat, MipsPass>,
    compact: CompactPass,
    paint: PaintPass,
    /// Built on first use by [`Renderer::render_bench`].
    bench: std::sync::OnceLock<BenchPasses>,
    /// Built on first use by a frame with an animated mesh.
    skin: std::sync::OnceLock<SkinPass>,
    /// The last frame's resources. A frame takes them out and puts its own back, so renders
    /// on several threads never share a texture (a concurrent one builds its own).
    frame_cache: Mutex<Option<FrameResources>>,
    uploads: UploadCounters,
}

impl Renderer {
    /// A renderer on a caller's device and queue. Its limits (those it was created with) size
    /// the stroke buffer; with `TIMESTAMP_QUERY` enabled, [`Renderer::render_frame`] times
    /// each pass.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Self {
        Self::from_gpu(Gpu::from_device(device, queue))
    }

    /// A renderer on `gpu` (for example painterly's own choice of adapter, [`Gpu::new`]).
    pub fn from_gpu(gpu: Gpu) -> Self {
        let d = &gpu.device;
        Self {
            gbuffer: Default::default(),
            generate: Default::default(),
            baseline: Default::default(),
            mips: Default::default(),
            compact: CompactPass::new(d),
            paint: PaintPass::new(d),
            bench: Default::default(),
            skin: Default::default(),
            frame_cache: Default::default(),
            uploads: Default::default(),
            gpu,
        }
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
        let v = GenerateVariant::of_frame(s, layout).with_objects(objects);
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
        }
    }

    /// The colour mips pipeline of a colour format, built on first use.
    pub fn mips_pass(&self, format: wgpu::TextureFormat) -> Arc<MipsPass> {
        cached(&self.mips, format, || {
            MipsPass::new(&self.gpu.device, format)
        })
    }

    /// The G-buffer pipeline of a variant, built on first use.
    pub fn gbuffer_pass(&self, v: GBufferVariant) -> Arc<GBufferPass> {
        cached(&self.gbuffer, v, || GBufferPass::new(&self.gpu.device, v))
    }

    /// The Generate pipelines of a variant, built on first use; an error where this backend
    /// cannot build them (wgpu's GL backend: naga's GLSL output has no `textureLoad` of a
    /// depth texture), naming the backend and what to use instead.
    pub fn generate_pass(&self, v: GenerateVariant) -> Result<Arc<GeneratePass>> {
        let mut cache = self.generate.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(p) = cache.get(&v) {
            return Ok(p.clone());
        }
        let pass = Arc::new(self.gpu.checked("the Generate compute pipelines", || {
            GeneratePass::new(&self.gpu.device, v)
        })?);
        cache.insert(v, pass.clone());
        Ok(pass)
    }

    /// The frame uniform of the G-buffer and paint passes.
    pub fn frame_uniforms(camera: &Camera, s: &RenderSettings) -> FrameUniforms {
        let light = s.light_dir.try_normalize().unwrap_or(glam::Vec3::Z);
        // The clip planes, for the paint pass's stroke depth (0 where the camera has none).
        let (near, far) = camera.depth_range().map_or((0.0, 0.0), |d| (d.near, d.far));
        FrameUniforms {
            view_proj: camera.view_projection().to_cols_array_2d(),
            view: camera.view.to_cols_array_2d(),
            light_dir: light.extend(0.0).to_array(),
            highlight: [s.gooch.highlight, s.gooch.shininess, 0.0, 0.0],
            viewport: [s.width as f32, s.height as f32, near, far],
            background: s.background.extend(baseline::REJECT_TOLERANCE).to_array(),
            paint: [s.bleed, s.relief, s.canvas_strength, s.canvas_size as f32],
            // The layout's curve points (FrameLayout::with_curves), for the ribbon shader.
            curve: [
                match Self::curve_segments(s) {
                    0 => 0,
                    n => n + 1,
                },
                0,
                0,
                0,
            ],
        }
    }

    /// The frame's sizes for `s` on this device.
    pub fn layout(&self, s: &RenderSettings) -> Result<FrameLayout> {
        if s.pipeline == Pipeline::Vertex {
            return Ok(FrameLayout::new(
                s.width,
                s.height,
                s.cell,
                s.max_strokes,
                &self.gpu.limits,
            )?);
        }
        let segments = Self::curve_segments(s);
        Ok(FrameLayout::layered(
            s.width,
            s.height,
            s.cell,
            s.layers,
            s.layer_scale,
            s.style.length,
            s.max_strokes,
            &self.gpu.limits,
        )?
        .with_curves(segments, &self.gpu.limits))
    }

    /// Segments of a curve stroke of `s` (0: dabs, and the vertex pipeline, which draws its
    /// own quads).
    fn curve_segments(s: &RenderSettings) -> u32 {
        if s.shape == crate::settings::StrokeShape::Curve && s.pipeline != Pipeline::Vertex {
            s.max_segments
        } else {
            0
        }
    }

    /// The sizes of a one-mesh frame of `s`, the surface anchor's seeds included (for the plan;
    /// a mesh gets exactly `s.seeds` of them).
    pub fn plan_layout(&self, s: &RenderSettings) -> Result<FrameLayout> {
        if s.anchor == crate::settings::effects::Anchor::Surface && s.pipeline == Pipeline::Compute
        {
            return Ok(FrameLayout::surface_layered(
                s.width,
                s.height,
                s.cell,
                &[s.seeds],
                s.layers,
                s.layer_scale,
                s.style.length,
                s.max_strokes,
                &self.gpu.limits,
            )?
            .with_curves(Self::curve_segments(s), &self.gpu.limits));
        }
        self.layout(s)
    }

    /// One frame of a scene (its model and its other objects), read back as `readback` says.
    /// Uploads the meshes each call: a program that draws a mesh more than once keeps a handle
    /// ([`Renderer::upload_mesh`]) and calls [`Renderer::render_frame`].
    pub fn render(
        &self,
        scene: &Scene,
        s: &RenderSettings,
        readback: Readback,
    ) -> Result<FrameOutput> {
        let mesh = self.upload_mesh(&scene.mesh)?;
        let others = scene
            .others
            .iter()
            .map(|o| self.upload_mesh(&o.mesh))
            .collect::<Result<Vec<_>, _>>()?;
        let objects = draw::scene_objects(scene, &mesh, &others);
        self.render_frame(&Frame::orbit(&objects, &scene.camera, s), readback)
    }

    /// GPU milliseconds of the skinning pass of `mesh` posed at `time`, one value per
    /// repetition (empty where the device has no timestamp queries or the mesh is static). The
    /// frame's own skinning is not timed per pass: this is its measured price.
    pub fn time_skinning(&self, mesh: &MeshHandle, time: f32, reps: usize) -> Result<Vec<f64>> {
        static NAMES: &[&str] = &["skin"];
        if !mesh.is_skinned() || !self.gpu.timestamps {
            return Ok(Vec::new());
        }
        let Some(timer) = PassTimer::new(&self.gpu, NAMES) else {
            return Ok(Vec::new());
        };
        let device = &self.gpu.device;
        let skin = self.skin.get_or_init(|| SkinPass::new(device));
        let mut out = Vec::with_capacity(reps);
        for _ in 0..reps {
            let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("painterly.skin.timed"),
            });
            mesh.encode_skin(
                device,
                &self.gpu.queue,
                &mut encoder,
                skin,
                time,
                Some(timer.compute("skin")),
            );
            timer.resolve(&mut encoder);
            self.gpu.queue.submit([encoder.finish()]);
            out.push(timer.read(&self.gpu)?.pass_ms("skin").unwrap_or(0.0));
        }
        Ok(out)
    }

    /// A frame with the benchmark's extra passes (compute pipeline only; see [`BENCH_PASSES`]);
    /// the picture is the normal frame's.
    pub fn render_bench(&self, frame: &Frame<'_>) -> Result<FrameOutput> {
        self.render_with(frame, Readback::default(), true)
    }

    /// One frame into painterly's own canvas (Rgba8Unorm, the settings' size), submitted and
    /// waited for, timed per pass where the device can, and read back as `readback` says.
    pub fn render_frame(&self, frame: &Frame<'_>, readback: Readback) -> Result<FrameOutput> {
        self.render_with(frame, readback, false)
    }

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
        let mut res = self.take_resources(&s, layout, frame.objects.len())?;
        let result = self.encode_into(&mut res, encoder, target, &frame, &seeds, None, false);
        self.put_back(res);
        result
    }

    /// The frame's sizes, and with the surface anchor each object's seeds (made and uploaded
    /// on first use).
    fn frame_layout(&self, frame: &Frame<'_>) -> Result<(FrameLayout, Vec<Arc<GpuSeeds>>)> {
        let s = frame.settings;
        if s.anchor != crate::settings::effects::Anchor::Surface || s.pipeline == Pipeline::Vertex {
            return Ok((self.layout(s)?, Vec::new()));
        }

        let mut seeds = Vec::with_capacity(frame.objects.len());
        for o in frame.objects {
            let (vertices, indices) = o.mesh.buffer_sizes();
            FrameLayout::check_surface_bindings(s.seeds, vertices, indices, &self.gpu.limits)?;
            let (set, new) = o.mesh.seeds(&self.gpu.device, s.seeds, s.seed)?;
            if new {
                self.uploads
                    .seed_bytes
                    .fetch_add(set.buffer.size(), Ordering::Relaxed);
            }
            seeds.push(set);
        }
        let counts: Vec<u32> = seeds.iter().map(|g| g.set.seeds.len() as u32).collect();
        let layout = FrameLayout::surface_layered(
            s.width,
            s.height,
            s.cell,
            &counts,
            s.layers,
            s.layer_scale,
            s.style.length,
            s.max_strokes,
            &self.gpu.limits,
        )?
        .with_curves(Self::curve_segments(s), &self.gpu.limits);
        Ok((layout, seeds))
    }

    /// The last frame's resources if they fit `s` and `layout`, else new ones.
    fn take_resources(
        &self,
        s: &RenderSettings,
        layout: FrameLayout,
        objects: usize,
    ) -> Result<FrameResources> {
        if objects > gbuffer::MAX_OBJECTS {
            bail!(
                "a frame draws at most {} objects (its object ids are 16-bit); this one has {objects}",
                gbuffer::MAX_OBJECTS
            );
        }
        let key = FrameKey {
            layout,
            gbuffer: self.gbuffer_variant(s, objects),
            brush: s.brush.clone(),
            brush_filter: s.accuracy.brush_filter,
            canvas: s.effects.canvas.then_some(s.canvas_size),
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
                    },
                )
            }
        })
    }

    fn put_back(&self, res: FrameResources) {
        *self.frame_cache.lock().unwrap_or_else(|e| e.into_inner()) = Some(res);
    }

    /// Records the frame's passes; `frame.settings` has the target's size; `seeds` are the
    /// objects' seeds with the surface anchor (else empty).
    #[allow(clippy::too_many_arguments)] // reason: two call sites; each is a distinct input
    fn encode_into(
        &self,
        res: &mut FrameResources,
        encoder: &mut wgpu::CommandEncoder,
        target: &Target<'_>,
        frame: &Frame<'_>,
        seeds: &[Arc<GpuSeeds>],
        timer: Option<&PassTimer>,
        bench: bool,
    ) -> Result<FrameInfo> {
        let s = frame.settings;
        let device = &self.gpu.device;
        let layout = res.key.layout;
        let depth = frame.camera.depth_range()?;
        // The frame's variant without material code; an object whose mesh has colours or a
        // texture draws with its own (the key keeps which material effects are on).
        let gbuffer_pass = self.gbuffer_pass(res.key.gbuffer.for_mesh(false, false));
        let vertex = s.pipeline == Pipeline::Vertex;
        // The vertex pipeline builds no Generate (a backend that cannot compile it can still
        // run the vertex pipeline).
        let generate_pass = if vertex {
            None
        } else {
            Some(self.generate_pass(self.generate_variant(s, &layout, frame.objects.len()))?)
        };
        let variant = generate_pass.as_ref().map(|p| p.variant);
        let surface_anchor = variant.is_some_and(|v| v.surface.is_some());
        if bench && variant != Some(GenerateVariant::full()) {
            bail!("the benchmark's extra passes need the compute pipeline with every effect on");
        }
        let params = StrokeParams {
            curve_threshold: s.curve_threshold,
            curve_length: s.curve_length,
            ..layout.stroke_params(&s.style, &s.accuracy, s.seed, &depth)
        };
        // Each object's G-buffer variant: the frame's, with material code only for the
        // meshes that have vertex colours or a texture.
        let object_passes: Vec<Arc<GBufferPass>> = frame
            .objects
            .iter()
            .map(|o| {
                self.gbuffer_pass(
                    res.key
                        .gbuffer
                        .for_mesh(o.mesh.has_colors(), o.mesh.texture().is_some()),
                )
            })
            .collect();
        let material_bgs: Vec<Option<wgpu::BindGroup>> = frame
            .objects
            .iter()
            .zip(&object_passes)
            .map(|(o, p)| {
                o.mesh
                    .texture()
                    .and_then(|t| p.material_bind_group(device, t, o.mesh.texture_nearest()))
            })
            .collect();
        let objects: Vec<ObjectUniforms> = frame
            .objects
            .iter()
            .zip(&object_passes)
            .enumerate()
            .map(|(i, (o, p))| o.uniforms(s, p.variant.material(), i as u32 + 1))
            .collect();
        // Each object's style, by id - 1 (read by a Generate with object ids).
        let styles: Vec<ObjectStyle> = frame
            .objects
            .iter()
            .map(|o| ObjectStyle::of(o.style.as_ref().unwrap_or(&s.style), s.cell))
            .collect();
        let written_styles = if variant.is_some_and(|v| v.object_ids) {
            res.write_styles(device, &self.gpu.queue, &styles)
        } else {
            0
        };
        let written = res.write_uniforms(
            device,
            &self.gpu.queue,
            &gbuffer_pass,
            Self::frame_uniforms(&frame.camera, s),
            params,
            &objects,
        );
        self.uploads
            .uniform_bytes
            .fetch_add(written + written_styles, Ordering::Relaxed);

        let ts_c = |name| timer.map(|t| t.compute(name));
        let ts_r = |name| timer.map(|t| t.render(name));
        let draws: Vec<gbuffer::ObjectDraw> = frame
            .objects
            .iter()
            .enumerate()
            .map(|(i, o)| gbuffer::ObjectDraw {
                pipeline: object_passes[i].pipeline(),
                material: o
                    .mesh
                    .material_vertices()
                    .filter(|_| object_passes[i].variant.material()),
                material_bg: material_bgs[i].as_ref(),
                vertices: o.mesh.vertices(),
                indices: o.mesh.indices(),
                index_count: o.mesh.index_count(),
                slot: i as u32,
            })
            .collect();
        // Animated meshes first: their posed vertices are what the G-buffer draws.
        for o in frame.objects.iter().filter(|o| o.mesh.is_skinned()) {
            let skin = self.skin.get_or_init(|| SkinPass::new(device));
            o.mesh
                .encode_skin(device, &self.gpu.queue, encoder, skin, o.time, None);
        }
        GBufferPass::encode(
            encoder,
            &res.targets,
            &res.gbuffer_bg,
            &res.object_bg,
            &draws,
            s.background,
            ts_r("gbuffer"),
        );
        if let Some(levels) = &res.mip_levels {
            self.mips_pass(res.key.gbuffer.precision.color_format())
                .encode(encoder, levels, ts_r("mips"));
        }
        let (mut surface, mut surface_runs) = (Vec::new(), Vec::new());
        let mut layers = Vec::new();
        if let Some(generate_pass) = generate_pass.as_deref().filter(|_| surface_anchor) {
            (surface, surface_runs) =
                self.encode_surface(encoder, res, generate_pass, frame, seeds, timer)?;
            if layout.layered_frame() {
                layers = (0..layout.layer_count as usize)
                    .map(|k| layout.layer_params(k, s.layer_threshold))
                    .collect();
            }
        } else if let Some(generate_pass) = generate_pass.as_deref().filter(|p| p.variant.layers) {
            if bench {
                bail!("the benchmark's extra passes need a single layer (--layers 1)");
            }
            // One count per layer, one Compact over every layer's blocks, one emit per layer:
            // stroke order is layer order (coarse first), then cell order.
            let mut groups = Vec::with_capacity(layout.layer_count as usize);
            for k in 0..layout.layer_count as usize {
                let params = layout.layer_params(k, s.layer_threshold);
                let (bg, written) = res
                    .layer_bind_group(device, &self.gpu.queue, generate_pass, k, params)
                    .map_err(anyhow::Error::msg)?;
                self.uploads
                    .uniform_bytes
                    .fetch_add(written, Ordering::Relaxed);
                groups.push((bg, layout.layer_groups(k, &self.gpu.limits)));
                layers.push(params);
            }
            let ts = |name, k: usize| timer.filter(|_| k == 0).map(|t| t.compute(name));
            for (k, (bg, g)) in groups.iter().enumerate() {
                generate_pass.encode_count(encoder, bg, *g, ts("generate.count", k));
            }
            self.compact
                .encode(encoder, &res.compact_bg, ts_c("compact"));
            for (k, (bg, g)) in groups.iter().enumerate() {
                generate_pass.encode_emit(encoder, bg, *g, ts("generate.emit", k));
            }
        } else if let Some(generate_pass) = generate_pass.as_deref() {
            let generate_bg = res
                .generate_bind_group(device, generate_pass)
                .map_err(anyhow::Error::msg)?
                .clone();
            generate_pass.encode_count(
                encoder,
                &generate_bg,
                layout.generate_groups,
                ts_c("generate.count"),
            );
            self.compact
                .encode(encoder, &res.compact_bg, ts_c("compact"));
            generate_pass.encode_emit(
                encoder,
                &generate_bg,
                layout.generate_groups,
                ts_c("generate.emit"),
            );
            // The benchmark's compute passes go straight after Generate: on llvmpipe, compute
            // passes recorded after a render pass reported near-zero times (0.03 ms for 921,600
            // cells).
            if bench {
                self.encode_bench(encoder, res, &generate_bg, s, timer)?;
            }
        }
        let grid = vertex.then(|| {
            let (corners, quad_indices) = baseline::build_grid(&layout, &s.style, s.seed);
            let init = |label: &str, contents: &[u8], usage| {
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents,
                    usage,
                })
            };
            let c = init(
                "painterly.baseline.corners",
                bytemuck::cast_slice(&corners),
                wgpu::BufferUsages::VERTEX,
            );
            let i = init(
                "painterly.baseline.indices",
                bytemuck::cast_slice(&quad_indices),
                wgpu::BufferUsages::INDEX,
            );
            (c, i, quad_indices.len() as u32)
        });
        let baseline_pass = vertex.then(|| {
            cached(&self.baseline, target.format, || {
                BaselinePass::new(device, &self.paint, target.format)
            })
        });
        // Surface anchor: a farther surface's strokes never paint over a nearer one.
        let depth_test = surface_anchor && s.effects.stroke_occlusion;
        // Bleed below 1 keeps each stroke to its own object (the vertex baseline paints freely).
        let paint_variant = if vertex {
            PaintVariant::FREE
        } else {
            PaintVariant::of_settings(s, res.key.gbuffer.object_ids)
        };
        let paint_bg = res
            .paint_bind_group(device, &self.paint, &paint_variant)
            .map_err(anyhow::Error::msg)?
            .clone();
        let source = match (&grid, &baseline_pass) {
            (Some((corners, quad_indices, index_count)), Some(b)) => StrokeSource::Baseline {
                pipeline: &b.pipeline,
                vertices: corners,
                indices: quad_indices,
                index_count: *index_count,
            },
            _ => StrokeSource::Indirect {
                strokes: &res.strokes,
                draw_args: &res.draw_args,
                pipeline: None,
            },
        };
        PaintPass::encode(
            &self
                .paint
                .pipelines(device, target.format, depth_test, paint_variant),
            encoder,
            target.view,
            &res.depth_view,
            &paint_bg,
            s.background,
            s.effects.underpainting,
            ts_r("paint"),
            source,
        );
        Ok(FrameInfo {
            layout,
            params,
            generate: variant,
            surface,
            surface_runs,
            styles,
            layers,
            draw_args: (!vertex).then(|| res.draw_args.clone()),
        })
    }

    /// The surface anchor's Generate: count per object, one Compact over every object's
    /// blocks, emit per object; stroke order is object order, then seed order (rank band,
    /// cluster, rank). Each dispatch runs the seed runs its view can keep
    /// ([`crate::frame::cull`]); returns each dispatch's uniform and runs.
    fn encode_surface(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        res: &mut FrameResources,
        pass: &GeneratePass,
        frame: &Frame<'_>,
        seeds: &[Arc<GpuSeeds>],
        timer: Option<&PassTimer>,
    ) -> Result<(Vec<SurfaceParams>, Vec<RunTable>)> {
        let s = frame.settings;
        let device = &self.gpu.device;
        let layout = res.key.layout;
        let counts: Vec<u32> = seeds.iter().map(|g| g.set.seeds.len() as u32).collect();
        let view_proj = frame.camera.view_projection();
        let near = frame.camera.depth_range()?.near;
        let mut groups = Vec::with_capacity(seeds.len());
        let mut all = Vec::with_capacity(seeds.len());
        let mut all_runs = Vec::with_capacity(seeds.len());
        let layered = layout.layered_frame();
        // One dispatch per (layer, object), layer-major: dispatch `d` is layer d / objects's.
        let dispatches = (0..layout.layer_count as usize)
            .flat_map(|layer| (0..seeds.len()).map(move |k| (layer, k)));
        for (d, (layer, k)) in dispatches.enumerate() {
            let (o, g) = (&frame.objects[k], &seeds[k]);
            let cell = layout.layer_cell(layer);
            let rank = |margin| {
                crate::frame::layout::surface_rank_bound(
                    frame.camera.view,
                    frame.camera.projection,
                    o.transform,
                    &o.mesh.bounds(),
                    near,
                    (s.width, s.height),
                    cell,
                    g.set.density(),
                    margin,
                )
            };
            let needed = rank(0.0);
            if needed > 1.0 && !g.warned.swap(true, Ordering::Relaxed) {
                log::warn!(
                    "this view asks for about {needed:.1} times the {} seeds of a mesh near its \
                     centre: its strokes thin out there; raise strokes.seeds (--seeds)",
                    g.set.seeds.len()
                );
            }
            let runs = crate::frame::cull::runs(
                &g.set.seeds,
                &g.set.clusters,
                &crate::frame::cull::ClusterView {
                    view_model: frame.camera.view * o.transform,
                    projection: frame.camera.projection,
                    near,
                    size: (s.width, s.height),
                    cell,
                    density: g.set.density(),
                    deforming: o.mesh.is_skinned().then(|| rank(1.0)),
                },
            );
            let params = layout.surface_params(
                &counts,
                layer,
                k,
                view_proj * o.transform,
                &runs,
                g.set.density(),
                s.fade_band,
                s.depth_tolerance,
            );
            let layer_params = layered.then(|| layout.layer_params(layer, s.layer_threshold));
            let table = runs.table();
            let (bg, written) = res
                .surface_bind_group(
                    device,
                    &self.gpu.queue,
                    pass,
                    d,
                    &g.buffer,
                    o.mesh,
                    params,
                    &table,
                    (g.set.clusters.len(), g.set.seeds.len() as u32),
                    layer_params.map(|p| (layer, p)),
                )
                .map_err(anyhow::Error::msg)?;
            self.uploads
                .uniform_bytes
                .fetch_add(written, Ordering::Relaxed);
            groups.push((bg, FrameLayout::object_groups(&params, &self.gpu.limits)));
            all.push(params);
            all_runs.push(table);
        }
        // The blocks past each object's dispatched prefix hold no strokes this frame.
        encoder.clear_buffer(&res.block_counts, 0, None);
        // One timestamp pair per pass name: the first object's dispatch carries it.
        let ts = |name, k: usize| timer.filter(|_| k == 0).map(|t| t.compute(name));
        for (k, (bg, g)) in groups.iter().enumerate() {
            pass.encode_count(encoder, bg, *g, ts("generate.count", k));
        }
        self.compact.encode(
            encoder,
            &res.compact_bg,
            timer.map(|t| t.compute("compact")),
        );
        for (k, (bg, g)) in groups.iter().enumerate() {
            pass.encode_emit(encoder, bg, *g, ts("generate.emit", k));
        }
        Ok((all, all_runs))
    }

    fn render_with(
        &self,
        frame: &Frame<'_>,
        readback: Readback,
        bench: bool,
    ) -> Result<FrameOutput> {
        let s = frame.settings;
        let device = &self.gpu.device;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let (layout, seeds) = self.frame_layout(frame)?;
        let mut res = self.take_resources(s, layout, frame.objects.len())?;
        let canvas = res
            .canvas
            .get_or_insert_with(|| {
                paint::canvas_texture(device, "painterly.canvas", s.width, s.height)
            })
            .clone();
        let canvas_view = canvas.create_view(&Default::default());
        let vertex = s.pipeline == Pipeline::Vertex;
        let names = match (vertex, bench) {
            (true, _) => VERTEX_PASSES,
            (false, true) => BENCH_PASSES,
            (false, false) if layout.layered_frame() => LAYERED_PASSES,
            (false, false) => PASSES,
        };
        let timer = PassTimer::new(&self.gpu, names);
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("painterly.frame"),
        });
        let info = self.encode_into(
            &mut res,
            &mut encoder,
            &Target::new(&canvas, &canvas_view),
            frame,
            &seeds,
            timer.as_ref(),
            bench,
        );
        let info = match info {
            Ok(info) => info,
            Err(e) => {
                self.put_back(res);
                return Err(e);
            }
        };
        if let Some(t) = &timer {
            t.resolve(&mut encoder);
        }
        let start = std::time::Instant::now();
        self.gpu.queue.submit([encoder.finish()]);
        self.gpu.wait()?;
        let wall_ms = start.elapsed().as_secs_f64() * 1e3;
        if let Some(e) = pollster::block_on(oom.pop()) {
            bail!(
                "the GPU ran out of memory for a {}x{} frame: {e}",
                s.width,
                s.height
            );
        }
        if let Some(e) = pollster::block_on(scope.pop()) {
            bail!("GPU validation error: {}", self.gpu.describe_error(&e));
        }
        if let Some(e) = self.gpu.take_error() {
            bail!("{e}");
        }
        let timings = match &timer {
            Some(t) => t.read(&self.gpu)?,
            None => Timings::Wall(wall_ms),
        };
        let layout = info.layout;
        let args: DrawArgs = if vertex {
            // Every quad of the grid is drawn; its fragments decide what shows.
            DrawArgs {
                vertex_count: 6,
                instance_count: layout.candidates,
                kept: layout.candidates,
                ..Default::default()
            }
        } else {
            bytemuck::pod_read_unaligned(&read_buffer(
                &self.gpu,
                &res.draw_args,
                size_of::<DrawArgs>() as u64,
            )?)
        };
        if args.kept > layout.capacity {
            log::warn!(
                "{} strokes survived but the instance buffer holds {}: the last {} were dropped",
                args.kept,
                layout.capacity,
                args.kept - layout.capacity
            );
        }
        let image = if readback.image {
            let pixels = read_texture(&self.gpu, &canvas, wgpu::TextureAspect::All, 4)?;
            image::RgbaImage::from_raw(s.width, s.height, pixels)
                .context("canvas readback has the wrong size")?
        } else {
            image::RgbaImage::new(0, 0)
        };
        let gbuffer = if readback.gbuffer {
            Some(self.read_gbuffer(&res.targets, &res.key.gbuffer, s)?)
        } else {
            None
        };
        let strokes = if readback.strokes && !vertex {
            let bytes = read_buffer(
                &self.gpu,
                &res.strokes,
                args.instance_count as u64 * size_of::<Stroke>() as u64,
            )?;
            Some(bytemuck::pod_collect_to_vec(&bytes))
        } else {
            None
        };
        let curves = match (&res.curves, readback.strokes && !vertex) {
            (Some(buffer), true) => {
                let bytes = read_buffer(
                    &self.gpu,
                    buffer,
                    args.instance_count as u64 * layout.curve_points as u64 * 8,
                )?;
                Some(bytemuck::pod_collect_to_vec(&bytes))
            }
            _ => None,
        };
        self.put_back(res);
        Ok(FrameOutput {
            curves,
            image,
            canvas,
            layout,
            params: info.params,
            generate: info.generate,
            args,
            timings,
            gbuffer,
            strokes,
            surface: info.surface,
            surface_runs: info.surface_runs,
            styles: info.styles,
            layers: info.layers,
        })
    }

    fn encode_bench(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        res: &FrameResources,
        generate_bg: &wgpu::BindGroup,
        s: &RenderSettings,
        timer: Option<&PassTimer>,
    ) -> Result<()> {
        let device = &self.gpu.device;
        let layout = &res.key.layout;
        let generate = self.generate_pass(GenerateVariant::full())?;
        let passes = self
            .bench
            .get_or_init(|| BenchPasses::new(device, &generate, &self.paint));
        let storage = |label, size, extra| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | extra,
                mapped_at_creation: false,
            })
        };
        let sink = storage("painterly.bench.sink", 4, wgpu::BufferUsages::empty());
        let counter = storage(
            "painterly.bench.append_count",
            4,
            wgpu::BufferUsages::COPY_DST,
        );
        let appended = storage(
            "painterly.bench.appended",
            layout.stroke_buffer_bytes(),
            wgpu::BufferUsages::empty(),
        );
        let bench_bg = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("painterly.bench"),
            layout: &passes.layout,
            entries: &passes::entries(&[
                sink.as_entire_binding(),
                counter.as_entire_binding(),
                appended.as_entire_binding(),
            ]),
        });
        encoder.clear_buffer(&counter, 0, None);
        for (name, pipeline) in [
            ("floor.load", &passes.floor_load),
            ("atomic.emit", &passes.atomic_emit),
        ] {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some(name),
                timestamp_writes: timer.map(|t| t.compute(name)),
            });
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, generate_bg, &[]);
            pass.set_bind_group(1, &bench_bg, &[]);
            pass.dispatch_workgroups(layout.generate_groups[0], layout.generate_groups[1], 1);
        }
        let scratch = paint::canvas_texture(device, "painterly.bench.canvas", s.width, s.height);
        PaintPass::encode(
            &self
                .paint
                .pipelines(device, paint::CANVAS_FORMAT, false, PaintVariant::FREE),
            encoder,
            &scratch.create_view(&Default::default()),
            &res.depth_view,
            &res.paint_bg,
            s.background,
            false,
            timer.map(|t| t.render("floor.paint")),
            StrokeSource::Indirect {
                strokes: &res.strokes,
                draw_args: &res.draw_args,
                pipeline: Some(&passes.floor_paint),
            },
        );
        Ok(())
    }

    fn read_gbuffer(
        &self,
        t: &gbuffer::GBufferTargets,
        v: &GBufferVariant,
        s: &RenderSettings,
    ) -> Result<GBufferImages> {
        // Mip `level` of the colour, in its format, as RGBA floats.
        let color_level = |level: u32| -> Result<Vec<[f32; 4]>> {
            let texel = match v.precision {
                Precision::U8 => 4,
                Precision::F16 => 8,
                Precision::F32 => 16,
            };
            let bytes = crate::gpu::read_texture_level(
                &self.gpu,
                &t.color,
                wgpu::TextureAspect::All,
                texel,
                level,
            )?;
            let values: Vec<f32> = match v.precision {
                Precision::U8 => bytes.iter().map(|&b| b as f32 / 255.0).collect(),
                Precision::F16 => halves(&bytes),
                Precision::F32 => bytemuck::pod_collect_to_vec(&bytes),
            };
            Ok(values
                .chunks_exact(4)
                .map(|c| [c[0], c[1], c[2], c[3]])
                .collect())
        };
        let direction = match &t.direction {
            None => Vec::new(),
            Some(d) if v.precision == Precision::F32 => bytemuck::pod_collect_to_vec(
                &read_texture(&self.gpu, d, wgpu::TextureAspect::All, 8)?,
            ),
            Some(d) => halves(&read_texture(&self.gpu, d, wgpu::TextureAspect::All, 4)?),
        };
        let depth = read_texture(&self.gpu, &t.depth, wgpu::TextureAspect::DepthOnly, 4)?;
        // The colour's mips past the first (a layered frame).
        let mips = (1..t.color.mip_level_count())
            .map(|level| {
                Ok(crate::cpu::MipImage {
                    width: (s.width >> level).max(1),
                    height: (s.height >> level).max(1),
                    texels: color_level(level)?,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let object = match &t.object_ids {
            None => Vec::new(),
            Some(o) => read_texture(&self.gpu, o, wgpu::TextureAspect::All, 2)?
                .chunks_exact(2)
                .map(|b| u16::from_le_bytes([b[0], b[1]]) as u32)
                .collect(),
        };
        let direction: Vec<f32> = direction;
        Ok(GBufferImages {
            width: s.width,
            height: s.height,
            color: color_level(0)?,
            direction: direction.chunks_exact(2).map(|c| [c[0], c[1]]).collect(),
            depth: bytemuck::pod_collect_to_vec(&depth),
            object,
            mips,
        })
    }
}

/// Half floats (little-endian texel bytes) widened to f32.
fn halves(bytes: &[u8]) -> Vec<f32> {
    bytes
        .chunks_exact(2)
        .map(|h| half::f16::from_le_bytes([h[0], h[1]]).to_f32())
        .collect()
}
