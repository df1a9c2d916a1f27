//! Compact (compute, one workgroup): reads the per-block counts of Generate `count`; writes
//! the exclusive prefix sum into the block offsets and the `DrawArgs` (instance count clamped
//! to capacity, plus the unclamped kept count). A prefix sum rather than an atomic append keeps
//! stroke order, hence blending order, hence the picture, identical from run to run.
//! CPU twin: `src/cpu/compact.rs`.

use wgpu::ShaderStages;

use super::{Slot, compute_pipeline};
use crate::render::encode::FrameContext;
use crate::render::plan::{PassPlan, PlanContext};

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

impl CompactPass {
    /// Builds the pipeline.
    pub fn new(device: &wgpu::Device) -> Self {
        let layout = super::group_layout(device, "painterly.compact", BINDINGS);
        let module = super::shader(device, "painterly.compact", crate::render::shaders::COMPACT);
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
        super::bind_group(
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

impl super::node::PassNode for Node {
    fn name(&self) -> &'static str {
        "compact"
    }
    fn file(&self) -> &'static str {
        "src/render/passes/compact.rs"
    }
    fn when(&self) -> &'static str {
        "the compute pipeline"
    }
    fn runs(&self, shape: &super::node::FrameShape) -> bool {
        !shape.vertex
    }
    fn timers(&self) -> &'static [&'static str] {
        &["compact"]
    }
    fn plan(&self, p: &PlanContext<'_>) -> Vec<PassPlan> {
        vec![PassPlan {
            name: "compact",
            kind: "compute, 1 workgroup of 256".into(),
            reads: vec![p.params.clone(), p.blocks.clone()],
            writes: vec![p.offsets.clone(), p.args.clone()],
        }]
    }
    fn encode(&self, ctx: &mut FrameContext<'_>) -> anyhow::Result<()> {
        ctx.r.compact.encode(
            ctx.encoder,
            &ctx.res.compact_bg,
            ctx.timer.map(|t| t.compute("compact")),
        );
        Ok(())
    }
}
