//! Benchmark-only passes (`painterly bench`), never part of a rendered frame:
//! - `floor.load` (compute): loads the texels Generate loads and does nothing else;
//! - `atomic.emit` (compute): Generate with an atomic append, to price order-preserving compaction;
//! - `floor.paint` (raster): the same stroke quads with a constant colour and no texture.
//!
//! The compute variants bind the default Generate's group 0 plus a group 1 of their own (a sink,
//! an append counter, the appended strokes), so they run in the frames of that Generate in one
//! dispatch (the sweep's); the paint variant binds the paint pass's group and runs in every
//! benchmark frame (`bench effects` times it beside the default scene's).

use std::sync::Arc;

use anyhow::Result;

use super::generate::{Dispatches, GeneratePass};
use super::paint::{PaintPass, StrokeSource, Underpainting};
use crate::render::Renderer;
use crate::render::core::bindings::{
    Slot, bind_group, blended, blended_pipeline, compute_pipeline_with, group_layout, shader,
};
use crate::render::core::context::FrameContext;
use crate::render::core::formats::{CANVAS_FORMAT, canvas_texture};
use crate::render::core::pass::{FrameShape, PassNode, ShaderCheck};
use crate::render::core::plan::{PassPlan, PlanContext};
use crate::render::core::state::Pipelines;
use crate::render::shaders::preprocess;
use crate::settings::effects::{GenerateVariant, PaintVariant};

/// The node's name in the pass list.
pub const NAME: &str = "bench";
/// The load floor's timer.
pub const FLOOR_LOAD: &str = "floor.load";
/// The atomic append's timer.
pub const ATOMIC_EMIT: &str = "atomic.emit";
/// The paint floor's timer.
pub const FLOOR_PAINT: &str = "floor.paint";
/// The passes' timer names: the load floor, the atomic append, the paint floor.
pub const TIMERS: [&str; 3] = [FLOOR_LOAD, ATOMIC_EMIT, FLOOR_PAINT];

/// The benchmark's extra compute entry points, appended to the full Generate variant.
const COMPUTE_SHADER: &str = crate::render::shaders::compose!("bench.wgsl");
/// The paint floor before [`preprocess`]: use [`paint_source`].
const PAINT_SHADER: &str =
    crate::render::shaders::compose!("shared.wgsl", "paint.wgsl", "bench_paint.wgsl");

/// The benchmark's compute variants, built on the full Generate variant.
pub fn compute_source() -> String {
    let full = GenerateVariant::full();
    preprocess(
        &format!("{}{COMPUTE_SHADER}", super::generate::unprocessed(&full)),
        &full.defines(),
    )
}

/// The benchmark's paint floor (on the unclipped paint shader).
pub fn paint_source() -> String {
    preprocess(PAINT_SHADER, &PaintVariant::FREE.defines())
}

/// Group 1 of the benchmark's compute variants (group 0 is Generate's): a sink, the append
/// counter, the appended strokes.
pub const BINDINGS: &[Slot] = &[Slot::Storage { read_only: false }; 3];

/// The benchmark's pipelines.
pub struct BenchPasses {
    /// Group 1 of the compute variants: sink, counter, appended strokes.
    pub layout: wgpu::BindGroupLayout,
    /// Loads what Generate loads, writes nothing: the load floor.
    pub floor_load: wgpu::ComputePipeline,
    /// Generate emit by atomic append instead of the prefix sum.
    pub atomic_emit: wgpu::ComputePipeline,
    /// The stroke quads in a constant colour: the paint floor.
    pub floor_paint: wgpu::RenderPipeline,
}

impl Pipelines for BenchPasses {
    type Key = ();
    fn build(r: &Renderer, _: &()) -> Result<Self> {
        let generate: Arc<GeneratePass> = r.pipelines(GenerateVariant::full())?;
        let paint: Arc<PaintPass> = r.pipelines(())?;
        Ok(Self::new(&r.gpu.device, &generate, &paint))
    }
}

impl BenchPasses {
    /// Builds them against Generate's layout and the paint pass's.
    pub fn new(device: &wgpu::Device, generate: &GeneratePass, paint: &PaintPass) -> Self {
        let layout = group_layout(device, "painterly.bench", BINDINGS);
        let module = shader(device, "painterly.bench", &compute_source());
        let layouts = [&generate.layout, &layout];
        let floor_load = compute_pipeline_with(
            device,
            "painterly.bench.floor_load",
            &layouts,
            &module,
            "floor_load",
        );
        let atomic_emit = compute_pipeline_with(
            device,
            "painterly.bench.atomic_emit",
            &layouts,
            &module,
            "atomic_emit",
        );
        let paint_module = shader(device, "painterly.bench.paint", &paint_source());
        let floor_paint = blended_pipeline(
            device,
            "painterly.bench.floor_paint",
            &paint.pipeline_layout,
            &paint_module,
            ("stroke_vs", "flat_fs"),
            &[Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<crate::frame::types::Stroke>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &super::paint::STROKE_ATTRIBUTES,
            })],
            wgpu::PrimitiveTopology::TriangleStrip,
            &[blended(CANVAS_FORMAT)],
            None,
        );
        Self {
            layout,
            floor_load,
            atomic_emit,
            floor_paint,
        }
    }
}

/// The benchmark's node, straight after Generate: on llvmpipe, compute passes recorded after
/// a render pass reported near-zero times (0.03 ms for 921,600 cells).
pub(crate) struct Node;

impl PassNode for Node {
    fn name(&self) -> &'static str {
        NAME
    }
    fn file(&self) -> &'static str {
        file!()
    }
    fn when(&self) -> &'static str {
        "the benchmark (`painterly bench`) only"
    }
    fn runs(&self, shape: &FrameShape) -> bool {
        shape.bench && !shape.vertex
    }
    fn timers(&self) -> &'static [&'static str] {
        &TIMERS
    }
    fn plan(&self, _: &PlanContext<'_>) -> Vec<PassPlan> {
        // Never part of a rendered frame's plan.
        Vec::new()
    }
    fn encode(&self, ctx: &mut FrameContext<'_>) -> Result<()> {
        let passes: Arc<BenchPasses> = ctx.r.pipelines(())?;
        // The compute floors bind the default Generate's group (the sweep's frames); a frame of
        // another variant (the surface anchor of `bench effects`) times the paint floor only.
        let default_generate = ctx.generate == Some(GenerateVariant::full());
        let one_dispatch = match ctx.scratch.get::<Dispatches>() {
            Some(Dispatches(d)) if d.len() == 1 => Some(d[0].0.clone()),
            _ => None,
        };
        if let (Some(generate_bg), true) = (one_dispatch, default_generate) {
            encode_compute_floors(ctx, &passes, &generate_bg)?;
        }
        let bench = bench_resources(ctx, &passes)?;
        let (paint, bind_group) = super::paint::bind_group_of(ctx, &PaintVariant::FREE)?;
        PaintPass::encode(
            &paint.pipelines(&ctx.r.gpu.device, CANVAS_FORMAT, false, PaintVariant::FREE),
            ctx.encoder,
            &bench.canvas,
            None,
            &ctx.res.depth_view,
            &bind_group,
            ctx.frame.settings.background,
            Underpainting::None,
            ctx.timer.map(|t| t.render(FLOOR_PAINT)),
            StrokeSource::Indirect {
                strokes: &ctx.res.strokes,
                draw_args: &ctx.res.draw_args,
                offset: 0,
                pipeline: Some(&passes.floor_paint),
            },
        );
        Ok(())
    }
    fn shaders(&self) -> Vec<ShaderCheck> {
        let full = GenerateVariant::full();
        let compute = ShaderCheck {
            name: "bench".into(),
            source: compute_source(),
            groups: vec![
                (0, super::generate::layout_entries(&full)),
                (1, crate::render::core::bindings::layout_entries(BINDINGS)),
            ],
        };
        let paint = ShaderCheck {
            name: "bench_paint".into(),
            source: paint_source(),
            groups: vec![(0, super::paint::plain_layout_entries())],
        };
        vec![compute, paint]
    }
}

/// The benchmark's own targets, kept in the frame's resources: the paint floor's canvas, and
/// the compute floors' sink, append counter and appended strokes with their bind group.
#[derive(Clone)]
pub(crate) struct BenchResources {
    canvas: wgpu::TextureView,
    counter: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    _kept: (wgpu::Texture, [wgpu::Buffer; 2]),
}

/// The frame's benchmark resources, made on its first benchmark frame.
fn bench_resources(ctx: &mut FrameContext<'_>, passes: &BenchPasses) -> Result<BenchResources> {
    let device = &ctx.r.gpu.device;
    let layout = &ctx.res.key.layout;
    ctx.res
        .own
        .get_or_try_insert_with(|| -> Result<_> {
            let storage = crate::render::resources::storage;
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
            let bind_group = bind_group(
                device,
                "painterly.bench",
                &passes.layout,
                BINDINGS,
                &[
                    sink.as_entire_binding(),
                    counter.as_entire_binding(),
                    appended.as_entire_binding(),
                ],
            );
            let canvas = canvas_texture(
                device,
                "painterly.bench.canvas",
                layout.width,
                layout.height,
            );
            Ok(BenchResources {
                canvas: canvas.create_view(&Default::default()),
                counter,
                bind_group,
                _kept: (canvas, [sink, appended]),
            })
        })
        .map(|b| b.clone())
}

/// The load floor and the atomic append, over the frame's one Generate dispatch.
fn encode_compute_floors(
    ctx: &mut FrameContext<'_>,
    passes: &BenchPasses,
    generate_bg: &wgpu::BindGroup,
) -> Result<()> {
    let bench = bench_resources(ctx, passes)?;
    let layout = &ctx.res.key.layout;
    ctx.encoder.clear_buffer(&bench.counter, 0, None);
    for (name, pipeline) in [
        (FLOOR_LOAD, &passes.floor_load),
        (ATOMIC_EMIT, &passes.atomic_emit),
    ] {
        let mut pass = ctx
            .encoder
            .begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some(name),
                timestamp_writes: ctx.timer.map(|t| t.compute(name)),
            });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, generate_bg, &[]);
        pass.set_bind_group(1, &bench.bind_group, &[]);
        pass.dispatch_workgroups(layout.generate_groups[0], layout.generate_groups[1], 1);
    }
    Ok(())
}
