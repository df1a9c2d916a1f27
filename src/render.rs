//! One frame, headless: G-buffer, Generate count, Compact, Generate emit, Paint; then readback.
//! Long-lived pipelines live in [`Renderer`], one per shader variant; the last frame's textures
//! and buffers are kept and reused by the next frame of the same size, variant, layout, brush and
//! mesh size (the mesh and the uniforms are written again each frame).

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use anyhow::{Context, Result};
use wgpu::util::DeviceExt;

use crate::cpu::GBufferImages;
use crate::effects::{GBufferVariant, GenerateVariant, Precision};
use crate::gpu::{Gpu, PassTimer, Timings, read_buffer, read_texture};
use crate::layout::FrameLayout;
use crate::passes::{
    baseline, baseline::BaselinePass, bench::BenchPasses, compact::CompactPass, gbuffer,
    gbuffer::GBufferPass, generate::GeneratePass, paint, paint::PaintPass, paint::StrokeSource,
};
use crate::scene::{Pipeline, RenderSettings, Scene};
use crate::types::{DrawArgs, FrameUniforms, Stroke, StrokeParams};

/// The passes of the vertex pipeline (`--pipeline vertex`), as timed.
pub const VERTEX_PASSES: &[&str] = &["gbuffer", "paint"];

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

/// The result of one frame.
pub struct FrameOutput {
    /// The picture, if [`Readback::image`]; else 0x0.
    pub image: image::RgbaImage,
    /// The canvas texture the picture was painted into (Rgba8Unorm, COPY_SRC and TEXTURE_BINDING).
    /// The renderer paints its next frame of the same size into it again: read it before that.
    pub canvas: wgpu::Texture,
    pub layout: FrameLayout,
    pub params: StrokeParams,
    /// The Generate variant that ran (None for the vertex pipeline).
    pub generate: Option<GenerateVariant>,
    pub args: DrawArgs,
    pub timings: Timings,
    pub gbuffer: Option<GBufferImages>,
    pub strokes: Option<Vec<Stroke>>,
}

/// Pipelines built on first use, one per shader variant.
type Cache<K, V> = Mutex<HashMap<K, Arc<V>>>;

/// What the frame's textures and buffers depend on: a frame with the same key reuses them.
#[derive(Clone, Debug, PartialEq)]
struct FrameKey {
    /// Size, grid, blocks and capacity.
    layout: FrameLayout,
    gbuffer: GBufferVariant,
    brush: crate::brush::BrushKind,
    vertex_bytes: usize,
    index_bytes: usize,
}

/// The frame's textures and buffers, kept for the next frame of the same key (the viewer's
/// and the benchmarks' steady state). Every one is cleared or fully rewritten by each frame.
struct FrameResources {
    key: FrameKey,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    targets: gbuffer::GBufferTargets,
    block_counts: wgpu::Buffer,
    block_offsets: wgpu::Buffer,
    strokes: wgpu::Buffer,
    draw_args: wgpu::Buffer,
    canvas: wgpu::Texture,
    brush: wgpu::Texture,
}

pub struct Renderer {
    pub gpu: Gpu,
    gbuffer: Cache<GBufferVariant, GBufferPass>,
    generate: Cache<GenerateVariant, GeneratePass>,
    compact: CompactPass,
    paint: PaintPass,
    baseline: BaselinePass,
    /// Built on first use by [`Renderer::render_bench`].
    bench: std::sync::OnceLock<BenchPasses>,
    /// The last frame's resources. A render takes them out and puts its own back, so renders
    /// on several threads never share a texture (a concurrent one builds its own).
    frame_cache: Mutex<Option<FrameResources>>,
}

fn storage(
    device: &wgpu::Device,
    label: &str,
    size: u64,
    extra: wgpu::BufferUsages,
) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | extra,
        mapped_at_creation: false,
    })
}

fn entries<'a>(resources: &[wgpu::BindingResource<'a>]) -> Vec<wgpu::BindGroupEntry<'a>> {
    resources
        .iter()
        .enumerate()
        .map(|(i, r)| wgpu::BindGroupEntry {
            binding: i as u32,
            resource: r.clone(),
        })
        .collect()
}

impl Renderer {
    pub fn new(gpu: Gpu) -> Self {
        let d = &gpu.device;
        let paint_pass = PaintPass::new(d);
        Self {
            gbuffer: Default::default(),
            generate: Default::default(),
            compact: CompactPass::new(d),
            baseline: BaselinePass::new(d, &paint_pass),
            paint: paint_pass,
            bench: Default::default(),
            frame_cache: Default::default(),
            gpu,
        }
    }

    /// The G-buffer pipeline of a variant, built on first use.
    pub fn gbuffer_pass(&self, v: GBufferVariant) -> Arc<GBufferPass> {
        let mut cache = self.gbuffer.lock().unwrap_or_else(|e| e.into_inner());
        cache
            .entry(v)
            .or_insert_with(|| Arc::new(GBufferPass::new(&self.gpu.device, v)))
            .clone()
    }

    /// The Generate pipelines of a variant, built on first use.
    pub fn generate_pass(&self, v: GenerateVariant) -> Arc<GeneratePass> {
        let mut cache = self.generate.lock().unwrap_or_else(|e| e.into_inner());
        cache
            .entry(v)
            .or_insert_with(|| Arc::new(GeneratePass::new(&self.gpu.device, v)))
            .clone()
    }

    /// The frame uniform of the G-buffer and paint passes.
    pub fn frame_uniforms(cam: &crate::camera::OrbitCamera, s: &RenderSettings) -> FrameUniforms {
        let view = cam.view();
        let proj = cam.projection(s.width as f32 / s.height as f32);
        let light = s.light_dir.try_normalize().unwrap_or(glam::Vec3::Z);
        FrameUniforms {
            view_proj: (proj * view).to_cols_array_2d(),
            view: view.to_cols_array_2d(),
            light_dir: light.extend(0.0).to_array(),
            k_cool: s.gooch.cool().extend(0.0).to_array(),
            k_warm: s.gooch.warm().extend(0.0).to_array(),
            highlight: [s.gooch.highlight, s.gooch.shininess, 0.0, 0.0],
            viewport: [s.width as f32, s.height as f32, 0.0, 0.0],
            background: s.background.extend(baseline::REJECT_TOLERANCE).to_array(),
        }
    }

    pub fn layout(&self, s: &RenderSettings) -> Result<FrameLayout> {
        Ok(FrameLayout::new(
            s.width,
            s.height,
            s.cell,
            s.max_strokes,
            &self.gpu.limits,
        )?)
    }

    pub fn render(
        &self,
        scene: &Scene,
        s: &RenderSettings,
        readback: Readback,
    ) -> Result<FrameOutput> {
        self.render_with(scene, s, readback, false)
    }

    /// A frame with the benchmark's extra passes (compute pipeline only; see [`BENCH_PASSES`]);
    /// the picture is the normal frame's.
    pub fn render_bench(&self, scene: &Scene, s: &RenderSettings) -> Result<FrameOutput> {
        self.render_with(scene, s, Readback::default(), true)
    }

    fn render_with(
        &self,
        scene: &Scene,
        s: &RenderSettings,
        readback: Readback,
        bench: bool,
    ) -> Result<FrameOutput> {
        let layout = self.layout(s)?;
        let device = &self.gpu.device;
        let gbuffer_pass = self.gbuffer_pass(GBufferVariant::of(&s.effects, &s.accuracy));
        let generate_pass = self.generate_pass(GenerateVariant::of(&s.effects, &s.accuracy));
        let vertex = s.pipeline == Pipeline::Vertex;
        if bench && (vertex || generate_pass.variant != GenerateVariant::full()) {
            anyhow::bail!(
                "the benchmark's extra passes need the compute pipeline with every effect on"
            );
        }
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);

        let init = |label: &str, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        let key = FrameKey {
            layout,
            gbuffer: gbuffer_pass.variant,
            brush: s.brush.clone(),
            vertex_bytes: std::mem::size_of_val(scene.mesh.vertices.as_slice()),
            index_bytes: std::mem::size_of_val(scene.mesh.indices.as_slice()),
        };
        let cached = self
            .frame_cache
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .take()
            .filter(|r| r.key == key);
        let res = match cached {
            Some(r) => {
                let q = &self.gpu.queue;
                q.write_buffer(&r.vertices, 0, bytemuck::cast_slice(&scene.mesh.vertices));
                q.write_buffer(&r.indices, 0, bytemuck::cast_slice(&scene.mesh.indices));
                r
            }
            None => self.frame_resources(key, scene, s)?,
        };
        let (vertices, indices, targets, canvas) =
            (&res.vertices, &res.indices, &res.targets, &res.canvas);
        let (block_counts, block_offsets, strokes, draw_args) = (
            &res.block_counts,
            &res.block_offsets,
            &res.strokes,
            &res.draw_args,
        );
        let brush_tex = &res.brush;
        let frame = init(
            "painterly.frame",
            bytemuck::bytes_of(&Self::frame_uniforms(&scene.camera, s)),
            wgpu::BufferUsages::UNIFORM,
        );
        let params =
            layout.stroke_params(&s.style, &s.accuracy, s.seed, &scene.camera.depth_range());
        let params_buf = init(
            "painterly.stroke_params",
            bytemuck::bytes_of(&params),
            wgpu::BufferUsages::UNIFORM,
        );

        let view = |t: &wgpu::Texture| t.create_view(&Default::default());
        let (color_v, dir_v, depth_v, brush_v) = (
            view(&targets.color),
            targets.direction.as_ref().map(view),
            view(&targets.depth),
            view(brush_tex),
        );
        let bind =
            |label: &str, layout: &wgpu::BindGroupLayout, resources: &[wgpu::BindingResource]| {
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some(label),
                    layout,
                    entries: &entries(resources),
                })
            };
        use wgpu::BindingResource as R;
        let gbuffer_bg = bind(
            "painterly.gbuffer",
            &gbuffer_pass.layout,
            &[frame.as_entire_binding()],
        );
        // Binding numbers as in generate.wgsl; the variant decides which exist.
        let mut generate_entries = vec![
            (0, params_buf.as_entire_binding()),
            (1, R::TextureView(&color_v)),
        ];
        if generate_pass.variant.reads_direction_texture() {
            let dir_v = dir_v
                .as_ref()
                .context("the Generate variant reads a direction the G-buffer does not write")?;
            generate_entries.push((2, R::TextureView(dir_v)));
        }
        if generate_pass.variant.depth_scale {
            generate_entries.push((3, R::TextureView(&depth_v)));
        }
        generate_entries.extend([
            (4, block_counts.as_entire_binding()),
            (5, block_offsets.as_entire_binding()),
            (6, strokes.as_entire_binding()),
        ]);
        let generate_bg = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("painterly.generate"),
            layout: &generate_pass.layout,
            entries: &generate_entries
                .into_iter()
                .map(|(binding, resource)| wgpu::BindGroupEntry { binding, resource })
                .collect::<Vec<_>>(),
        });
        let compact_bg = bind(
            "painterly.compact",
            &self.compact.layout,
            &[
                params_buf.as_entire_binding(),
                block_counts.as_entire_binding(),
                block_offsets.as_entire_binding(),
                draw_args.as_entire_binding(),
            ],
        );
        let paint_bg = bind(
            "painterly.paint",
            &self.paint.layout,
            &[
                frame.as_entire_binding(),
                R::TextureView(&color_v),
                R::TextureView(&brush_v),
                R::Sampler(&self.paint.sampler),
            ],
        );

        let grid = vertex.then(|| {
            let (corners, quad_indices) = baseline::build_grid(&layout, &s.style, s.seed);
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
        let names = match (vertex, bench) {
            (true, _) => VERTEX_PASSES,
            (false, true) => BENCH_PASSES,
            (false, false) => PASSES,
        };
        let timer = PassTimer::new(&self.gpu, names);
        let ts_c = |name| timer.as_ref().map(|t| t.compute(name));
        let ts_r = |name| timer.as_ref().map(|t| t.render(name));
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("painterly.frame"),
        });
        gbuffer_pass.encode(
            &mut encoder,
            targets,
            &gbuffer_bg,
            vertices,
            indices,
            scene.mesh.indices.len() as u32,
            s.background,
            ts_r("gbuffer"),
        );
        if !vertex {
            generate_pass.encode_count(
                &mut encoder,
                &generate_bg,
                layout.generate_groups,
                ts_c("generate.count"),
            );
            self.compact
                .encode(&mut encoder, &compact_bg, ts_c("compact"));
            generate_pass.encode_emit(
                &mut encoder,
                &generate_bg,
                layout.generate_groups,
                ts_c("generate.emit"),
            );
        }
        // The benchmark's compute passes go straight after Generate: on llvmpipe, compute passes
        // recorded after a render pass reported near-zero times (0.03 ms for 921,600 cells).
        if bench {
            self.encode_bench(
                &mut encoder,
                &layout,
                &generate_bg,
                &paint_bg,
                strokes,
                draw_args,
                s,
                timer.as_ref(),
            );
        }
        let source = match &grid {
            Some((corners, quad_indices, index_count)) => StrokeSource::Baseline {
                pipeline: &self.baseline.pipeline,
                vertices: corners,
                indices: quad_indices,
                index_count: *index_count,
            },
            None => StrokeSource::Indirect {
                strokes,
                draw_args,
                pipeline: None,
            },
        };
        self.paint.encode(
            &mut encoder,
            &view(canvas),
            &paint_bg,
            s.background,
            s.effects.underpainting,
            ts_r("paint"),
            source,
        );
        if let Some(t) = &timer {
            t.resolve(&mut encoder);
        }
        let start = std::time::Instant::now();
        self.gpu.queue.submit([encoder.finish()]);
        self.gpu.wait()?;
        let wall_ms = start.elapsed().as_secs_f64() * 1e3;
        if let Some(e) = pollster::block_on(oom.pop()) {
            anyhow::bail!(
                "the GPU ran out of memory for a {}x{} frame: {e}",
                s.width,
                s.height
            );
        }
        if let Some(e) = pollster::block_on(scope.pop()) {
            anyhow::bail!("GPU validation error: {e}");
        }
        let timings = match &timer {
            Some(t) => t.read(&self.gpu)?,
            None => Timings::Wall(wall_ms),
        };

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
                draw_args,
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
            let pixels = read_texture(&self.gpu, canvas, wgpu::TextureAspect::All, 4)?;
            image::RgbaImage::from_raw(s.width, s.height, pixels)
                .context("canvas readback has the wrong size")?
        } else {
            image::RgbaImage::new(0, 0)
        };
        let gbuffer = if readback.gbuffer {
            Some(self.read_gbuffer(targets, &gbuffer_pass.variant, s)?)
        } else {
            None
        };
        let strokes = if readback.strokes && !vertex {
            let bytes = read_buffer(
                &self.gpu,
                strokes,
                args.instance_count as u64 * size_of::<Stroke>() as u64,
            )?;
            Some(bytemuck::pod_collect_to_vec(&bytes))
        } else {
            None
        };
        let canvas = res.canvas.clone();
        *self.frame_cache.lock().unwrap_or_else(|e| e.into_inner()) = Some(res);
        Ok(FrameOutput {
            image,
            canvas,
            layout,
            params,
            generate: (!vertex).then_some(generate_pass.variant),
            args,
            timings,
            gbuffer,
            strokes,
        })
    }

    /// New textures and buffers for a frame of `key`.
    fn frame_resources(
        &self,
        key: FrameKey,
        scene: &Scene,
        s: &RenderSettings,
    ) -> Result<FrameResources> {
        let device = &self.gpu.device;
        let layout = &key.layout;
        let mesh = |label: &str, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage: usage | wgpu::BufferUsages::COPY_DST,
            })
        };
        let brush = s.brush.mask()?;
        Ok(FrameResources {
            vertices: mesh(
                "painterly.mesh.vertices",
                bytemuck::cast_slice(&scene.mesh.vertices),
                wgpu::BufferUsages::VERTEX,
            ),
            indices: mesh(
                "painterly.mesh.indices",
                bytemuck::cast_slice(&scene.mesh.indices),
                wgpu::BufferUsages::INDEX,
            ),
            targets: gbuffer::GBufferTargets::new(device, &key.gbuffer, s.width, s.height),
            block_counts: storage(
                device,
                "painterly.block_counts",
                layout.block_buffer_bytes(),
                wgpu::BufferUsages::empty(),
            ),
            block_offsets: storage(
                device,
                "painterly.block_offsets",
                layout.block_buffer_bytes(),
                wgpu::BufferUsages::empty(),
            ),
            strokes: storage(
                device,
                "painterly.strokes",
                layout.stroke_buffer_bytes(),
                wgpu::BufferUsages::VERTEX,
            ),
            draw_args: storage(
                device,
                "painterly.draw_args",
                size_of::<DrawArgs>() as u64,
                wgpu::BufferUsages::INDIRECT,
            ),
            canvas: paint::canvas_texture(device, "painterly.canvas", s.width, s.height),
            brush: PaintPass::brush_texture(device, &self.gpu.queue, &brush),
            key,
        })
    }

    #[allow(clippy::too_many_arguments)] // reason: one call site; the frame's own resources
    fn encode_bench(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        layout: &FrameLayout,
        generate_bg: &wgpu::BindGroup,
        paint_bg: &wgpu::BindGroup,
        strokes: &wgpu::Buffer,
        draw_args: &wgpu::Buffer,
        s: &RenderSettings,
        timer: Option<&PassTimer>,
    ) {
        let device = &self.gpu.device;
        let passes = self.bench.get_or_init(|| {
            BenchPasses::new(
                device,
                &self.generate_pass(GenerateVariant::full()),
                &self.paint,
            )
        });
        let sink = storage(
            device,
            "painterly.bench.sink",
            4,
            wgpu::BufferUsages::empty(),
        );
        let counter = storage(
            device,
            "painterly.bench.append_count",
            4,
            wgpu::BufferUsages::COPY_DST,
        );
        let appended = storage(
            device,
            "painterly.bench.appended",
            layout.stroke_buffer_bytes(),
            wgpu::BufferUsages::empty(),
        );
        let bench_bg = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("painterly.bench"),
            layout: &passes.layout,
            entries: &entries(&[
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
        self.paint.encode(
            encoder,
            &scratch.create_view(&Default::default()),
            paint_bg,
            s.background,
            false,
            timer.map(|t| t.render("floor.paint")),
            StrokeSource::Indirect {
                strokes,
                draw_args,
                pipeline: Some(&passes.floor_paint),
            },
        );
    }

    fn read_gbuffer(
        &self,
        t: &gbuffer::GBufferTargets,
        v: &GBufferVariant,
        s: &RenderSettings,
    ) -> Result<GBufferImages> {
        let color = match v.precision {
            Precision::U8 => read_texture(&self.gpu, &t.color, wgpu::TextureAspect::All, 4)?
                .iter()
                .map(|&b| b as f32 / 255.0)
                .collect(),
            Precision::F16 => halves(&read_texture(
                &self.gpu,
                &t.color,
                wgpu::TextureAspect::All,
                8,
            )?),
            Precision::F32 => bytemuck::pod_collect_to_vec(&read_texture(
                &self.gpu,
                &t.color,
                wgpu::TextureAspect::All,
                16,
            )?),
        };
        let direction = match &t.direction {
            None => Vec::new(),
            Some(d) if v.precision == Precision::F32 => bytemuck::pod_collect_to_vec(
                &read_texture(&self.gpu, d, wgpu::TextureAspect::All, 8)?,
            ),
            Some(d) => halves(&read_texture(&self.gpu, d, wgpu::TextureAspect::All, 4)?),
        };
        let depth = read_texture(&self.gpu, &t.depth, wgpu::TextureAspect::DepthOnly, 4)?;
        let color: Vec<f32> = color;
        let direction: Vec<f32> = direction;
        Ok(GBufferImages {
            width: s.width,
            height: s.height,
            color: color
                .chunks_exact(4)
                .map(|c| [c[0], c[1], c[2], c[3]])
                .collect(),
            direction: direction.chunks_exact(2).map(|c| [c[0], c[1]]).collect(),
            depth: bytemuck::pod_collect_to_vec(&depth),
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
