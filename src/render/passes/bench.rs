//! Benchmark-only passes (`painterly bench`), never part of a rendered frame:
//! - `floor.load` (compute): loads the texels Generate loads and does nothing else;
//! - `atomic.emit` (compute): Generate with an atomic append, to price order-preserving compaction;
//! - `floor.paint` (raster): the same stroke quads with a constant colour and no texture.
//!
//! The compute variants bind the default Generate's group 0 plus a group 1 of their own (a sink,
//! an append counter, the appended strokes), so they run in the frames of that Generate in one
//! dispatch (the sweep's); the paint variant binds the paint pass's group and runs in every
//! benchmark frame (`bench effects` times it beside the default scene's).

use super::paint::{CANVAS_FORMAT, PaintPass, StrokeSource, Underpainting, canvas_texture};
use super::{Slot, compute_pipeline_with};
use crate::render::encode::FrameContext;
use crate::render::plan::{PassPlan, PlanContext};
use crate::settings::effects::{GenerateVariant, PaintVariant};

/// The passes' timer names: the load floor, the atomic append, the paint floor.
pub const TIMERS: [&str; 3] = ["floor.load", "atomic.emit", "floor.paint"];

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

impl BenchPasses {
    /// Builds them against Generate's layout and the paint pass's.
    pub fn new(
        device: &wgpu::Device,
        generate: &super::generate::GeneratePass,
        paint: &super::paint::PaintPass,
    ) -> Self {
        let layout = super::group_layout(device, "painterly.bench", BINDINGS);
        let module = super::shader(device, "painterly.bench", &crate::render::shaders::bench());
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
        let paint_module = super::shader(
            device,
            "painterly.bench.paint",
            &crate::render::shaders::bench_paint(),
        );
        let floor_paint = super::paint::blended_pipeline(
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
            &[super::paint::blended(super::paint::CANVAS_FORMAT)],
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

impl super::node::PassNode for Node {
    fn name(&self) -> &'static str {
        "bench"
    }
    fn file(&self) -> &'static str {
        "src/render/passes/bench.rs"
    }
    fn when(&self) -> &'static str {
        "the benchmark (`painterly bench`) only"
    }
    fn runs(&self, shape: &super::node::FrameShape) -> bool {
        shape.bench && !shape.vertex
    }
    fn timers(&self) -> &'static [&'static str] {
        &TIMERS
    }
    fn plan(&self, _: &PlanContext<'_>) -> Vec<PassPlan> {
        // Never part of a rendered frame's plan.
        Vec::new()
    }
    fn encode(&self, ctx: &mut FrameContext<'_>) -> anyhow::Result<()> {
        let device = &ctx.r.gpu.device;
        let generate = ctx.r.generate_pass(GenerateVariant::full())?;
        let passes = ctx
            .r
            .bench
            .get_or_init(|| BenchPasses::new(device, &generate, &ctx.r.paint));
        // The compute floors bind the default Generate's group (the sweep's frames); a frame of
        // another variant (the surface anchor of `bench effects`) times the paint floor only.
        let default_generate = ctx
            .generate
            .as_ref()
            .is_some_and(|g| g.variant == GenerateVariant::full());
        if let ([(generate_bg, _)], true) = (ctx.dispatches.as_slice(), default_generate) {
            let generate_bg = generate_bg.clone();
            encode_compute_floors(ctx, passes, &generate_bg);
        }
        let bench = bench_resources(ctx, passes);
        PaintPass::encode(
            &ctx.r
                .paint
                .pipelines(device, CANVAS_FORMAT, false, PaintVariant::FREE),
            ctx.encoder,
            &bench.canvas,
            None,
            &ctx.res.depth_view,
            &ctx.res.paint_bg,
            ctx.frame.settings.background,
            Underpainting::None,
            ctx.timer.map(|t| t.render("floor.paint")),
            StrokeSource::Indirect {
                strokes: &ctx.res.strokes,
                draw_args: &ctx.res.draw_args,
                pipeline: Some(&passes.floor_paint),
            },
        );
        Ok(())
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
fn bench_resources(ctx: &mut FrameContext<'_>, passes: &BenchPasses) -> BenchResources {
    let device = &ctx.r.gpu.device;
    let layout = &ctx.res.key.layout;
    ctx.res
        .bench
        .get_or_insert_with(|| {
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
            let bind_group = super::bind_group(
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
            BenchResources {
                canvas: canvas.create_view(&Default::default()),
                counter,
                bind_group,
                _kept: (canvas, [sink, appended]),
            }
        })
        .clone()
}

/// The load floor and the atomic append, over the frame's one Generate dispatch.
fn encode_compute_floors(
    ctx: &mut FrameContext<'_>,
    passes: &BenchPasses,
    generate_bg: &wgpu::BindGroup,
) {
    let bench = bench_resources(ctx, passes);
    let layout = &ctx.res.key.layout;
    ctx.encoder.clear_buffer(&bench.counter, 0, None);
    for (name, pipeline) in [
        ("floor.load", &passes.floor_load),
        ("atomic.emit", &passes.atomic_emit),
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
}
