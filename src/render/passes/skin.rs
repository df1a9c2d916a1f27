//! Skin (compute, one thread a vertex): reads a skinned mesh's rest vertices, their joints and
//! weights, and this frame's joint palette; writes the posed vertices into the mesh's skinned
//! vertex buffer, which the G-buffer pass draws and the surface anchor's Generate reads (so the
//! seeds ride on the animated surface). Built only when a frame draws a skinned or animated
//! mesh. CPU twin: `skin_vertices` in `src/scene/mesh/rig.rs`.

use wgpu::ShaderStages;

use super::{compute_pipeline, storage_entry, uniform_entry};
use crate::frame::types::WORKGROUP_SIZE;

/// The skinning pipeline.
pub struct SkinPass {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
}

/// The buffers of one skinned mesh's pass.
pub struct SkinBuffers<'a> {
    /// `SkinParams`.
    pub params: &'a wgpu::Buffer,
    /// Rest vertices (`Vertex` records).
    pub rest: &'a wgpu::Buffer,
    /// `SkinVertex` records.
    pub skin: &'a wgpu::Buffer,
    /// The joint palette (column-major 4x4 matrices).
    pub palette: &'a wgpu::Buffer,
    /// Where the posed vertices go (`Vertex` records).
    pub skinned: &'a wgpu::Buffer,
}

impl SkinPass {
    /// Builds the pipeline.
    pub fn new(device: &wgpu::Device) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("painterly.skin"),
            entries: &[
                uniform_entry(0, ShaderStages::COMPUTE),
                storage_entry(1, true),
                storage_entry(2, true),
                storage_entry(3, true),
                storage_entry(4, false),
            ],
        });
        let module = super::shader(device, "painterly.skin", crate::render::shaders::SKIN);
        let pipeline = compute_pipeline(device, "painterly.skin", &layout, &module, "main");
        Self { layout, pipeline }
    }

    /// Records the pass over `vertex_count` vertices.
    pub fn encode(
        &self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        b: &SkinBuffers<'_>,
        vertex_count: u32,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let resources = [
            b.params.as_entire_binding(),
            b.rest.as_entire_binding(),
            b.skin.as_entire_binding(),
            b.palette.as_entire_binding(),
            b.skinned.as_entire_binding(),
        ];
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("painterly.skin"),
            layout: &self.layout,
            entries: &super::entries(&resources),
        });
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("painterly.skin"),
            timestamp_writes: timestamps,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.dispatch_workgroups(skin_groups(vertex_count), 1, 1);
    }
}

/// Workgroups of the skinning dispatch for `vertex_count` vertices.
pub fn skin_groups(vertex_count: u32) -> u32 {
    vertex_count.div_ceil(WORKGROUP_SIZE).max(1)
}
