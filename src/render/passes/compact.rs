//! Compact (compute, one workgroup): reads the per-block counts of Generate `count`; writes
//! the exclusive prefix sum into the block offsets and the `DrawArgs` (instance count clamped
//! to capacity, plus the unclamped kept count). A prefix sum rather than an atomic append keeps
//! stroke order, hence blending order, hence the picture, identical from run to run.
//! CPU twin: `src/cpu/compact.rs`.

use wgpu::ShaderStages;

use super::{compute_pipeline, storage_entry, uniform_entry};

/// The Compact pipeline.
pub struct CompactPass {
    /// Its bind group layout.
    pub layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
}

impl CompactPass {
    /// Builds the pipeline.
    pub fn new(device: &wgpu::Device) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("painterly.compact"),
            entries: &[
                uniform_entry(0, ShaderStages::COMPUTE),
                storage_entry(1, true),
                storage_entry(2, false),
                storage_entry(3, false),
            ],
        });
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
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("painterly.compact"),
            layout: &self.layout,
            entries: &super::entries(&resources),
        })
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
