//! Compact (compute, one workgroup): reads the per-block counts of Generate `count`; writes
//! the exclusive prefix sum into the block offsets and the `DrawArgs` (instance count clamped
//! to capacity, plus the unclamped kept count). A prefix sum rather than an atomic append keeps
//! stroke order, hence blending order, hence the picture, identical from run to run.
//! CPU twin: `src/cpu/compact.rs`.

use std::sync::Arc;

use anyhow::Result;
use wgpu::ShaderStages;

use crate::render::Renderer;
use crate::render::core::bindings::{Slot, bind_group, compute_pipeline, group_layout, shader};
use crate::render::core::context::FrameContext;
use crate::render::core::pass::{FrameShape, PassNode, ShaderCheck};
use crate::render::core::plan::{PassPlan, PlanContext};
use crate::render::core::state::Pipelines;

/// The pass's name: its `--explain` row and its timer.
pub const NAME: &str = "compact";

/// Compact's shader (the workgroup scan it shares with nothing else, then the pass).
pub const SHADER: &str =
    crate::render::shaders::compose!("shared.wgsl", "scan.wgsl", "compact.wgsl");

/// Compact's bindings: stroke params, block counts, block offsets, draw arguments.
pub const BINDINGS: &[Slot] = &[
    Slot::Uniform(ShaderStages::COMPUTE),
    Slot::Storage { read_only: true },
    Slot::Storage { read_only: false },
    Slot::Storage { read_only: false },
];

/// The Compact pipeline.
pub struct CompactPass {
    /// Its bind group layout.
    pub layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
}

impl Pipelines for CompactPass {
    type Key = ();
    fn build(r: &Renderer, _: &()) -> Result<Self> {
        Ok(Self::new(&r.gpu.device))
    }
}

/// Compact's bind group over the frame's buffers (its per-frame resource).
struct CompactBindings(wgpu::BindGroup);

impl CompactPass {
    /// Builds the pipeline.
    pub fn new(device: &wgpu::Device) -> Self {
        let layout = group_layout(device, "painterly.compact", BINDINGS);
        let module = shader(device, "painterly.compact", SHADER);
        let pipeline = compute_pipeline(device, "painterly.compact", &layout, &module, "main");
        Self { layout, pipeline }
    }

    /// The pass's bind group: stroke params, block counts, block offsets, draw arguments.
    pub fn bind_group(
        &self,
        device: &wgpu::Device,
        params: &wgpu::Buffer,
        block_counts: &wgpu::Buffer,
        block_offsets: &wgpu::Buffer,
        draw_args: &wgpu::Buffer,
    ) -> wgpu::BindGroup {
        let resources = [
            params.as_entire_binding(),
            block_counts.as_entire_binding(),
            block_offsets.as_entire_binding(),
            draw_args.as_entire_binding(),
        ];
        bind_group(
            device,
            "painterly.compact",
            &self.layout,
            BINDINGS,
            &resources,
        )
    }

    /// Records the pass (one workgroup).
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        bind_group: &wgpu::BindGroup,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("painterly.compact"),
            timestamp_writes: timestamps,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, bind_group, &[]);
        pass.dispatch_workgroups(1, 1, 1);
    }
}

/// The frame's node: one Compact over every dispatch's blocks.
pub(crate) struct Node;

impl PassNode for Node {
    fn name(&self) -> &'static str {
        NAME
    }
    fn file(&self) -> &'static str {
        file!()
    }
    fn when(&self) -> &'static str {
        "the compute pipeline"
    }
    fn runs(&self, shape: &FrameShape) -> bool {
        !shape.vertex
    }
    fn timers(&self) -> &'static [&'static str] {
        &[NAME]
    }
    fn plan(&self, p: &PlanContext<'_>) -> Vec<PassPlan> {
        vec![PassPlan {
            name: NAME,
            kind: "compute, 1 workgroup of 256".into(),
            reads: vec![p.params.clone(), p.blocks.clone()],
            writes: vec![p.offsets.clone(), p.args.clone()],
        }]
    }
    fn encode(&self, ctx: &mut FrameContext<'_>) -> Result<()> {
        let pass: Arc<CompactPass> = ctx.r.pipelines(())?;
        let res = &mut *ctx.res;
        let CompactBindings(bg) = res.own.get_or_try_insert_with(|| {
            Ok(CompactBindings(pass.bind_group(
                &ctx.r.gpu.device,
                &res.stroke_params,
                &res.block_counts,
                &res.block_offsets,
                &res.draw_args,
            )))
        })?;
        pass.encode(ctx.encoder, bg, ctx.timer.map(|t| t.compute(NAME)));
        Ok(())
    }
    fn shaders(&self) -> Vec<ShaderCheck> {
        vec![ShaderCheck::fixed(NAME, SHADER, &[(0, BINDINGS)])]
    }
}
