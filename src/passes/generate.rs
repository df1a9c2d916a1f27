//! Generate (compute), one invocation per grid cell, two entry points of `shaders/generate.wgsl`:
//! - `count` reads the G-buffer colour (coverage only) and writes kept cells per block;
//! - `emit`, after Compact, reads the G-buffer colour, direction and depth and the block
//!   offsets, and writes each surviving stroke at `offset + lane prefix`, never past capacity.
//!
//! One pair of pipelines per [`GenerateVariant`]: the direction binding exists only when the
//! variant reads the direction attachment, the depth binding only with the depth scale; binding
//! numbers stay fixed (a variant leaves gaps).
//!
//! Background rejection: a stroke exists iff the pixel under its centre is covered. A stroke
//! that straddles the silhouette keeps its full size; its brush mask fades its edge, and it
//! is coloured from its (covered) centre, never from the background, so no "shadow" forms.
//! CPU twin: `src/cpu/generate.rs`.

use wgpu::{ShaderStages, TextureSampleType};

use super::{compute_pipeline, storage_entry, texture_entry, uniform_entry};
use crate::effects::GenerateVariant;

pub struct GeneratePass {
    pub layout: wgpu::BindGroupLayout,
    pub variant: GenerateVariant,
    count: wgpu::ComputePipeline,
    emit: wgpu::ComputePipeline,
}

impl GeneratePass {
    pub fn new(device: &wgpu::Device, variant: GenerateVariant) -> Self {
        let float = TextureSampleType::Float { filterable: false };
        let mut entries = vec![
            uniform_entry(0, ShaderStages::COMPUTE),
            texture_entry(1, ShaderStages::COMPUTE, float),
        ];
        if variant.reads_direction_texture() {
            entries.push(texture_entry(2, ShaderStages::COMPUTE, float));
        }
        if variant.depth_scale {
            entries.push(texture_entry(
                3,
                ShaderStages::COMPUTE,
                TextureSampleType::Depth,
            ));
        }
        entries.extend([
            storage_entry(4, false),
            storage_entry(5, true),
            storage_entry(6, false),
        ]);
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("painterly.generate"),
            entries: &entries,
        });
        let module = super::shader(
            device,
            "painterly.generate",
            &crate::shaders::generate(&variant),
        );
        Self {
            count: compute_pipeline(
                device,
                "painterly.generate.count",
                &layout,
                &module,
                "count",
            ),
            emit: compute_pipeline(device, "painterly.generate.emit", &layout, &module, "emit"),
            layout,
            variant,
        }
    }

    fn dispatch(
        encoder: &mut wgpu::CommandEncoder,
        label: &str,
        pipeline: &wgpu::ComputePipeline,
        bind_group: &wgpu::BindGroup,
        groups: [u32; 2],
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some(label),
            timestamp_writes: timestamps,
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, bind_group, &[]);
        pass.dispatch_workgroups(groups[0], groups[1], 1);
    }

    pub fn encode_count(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        bind_group: &wgpu::BindGroup,
        groups: [u32; 2],
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        Self::dispatch(
            encoder,
            "painterly.generate.count",
            &self.count,
            bind_group,
            groups,
            timestamps,
        );
    }

    pub fn encode_emit(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        bind_group: &wgpu::BindGroup,
        groups: [u32; 2],
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        Self::dispatch(
            encoder,
            "painterly.generate.emit",
            &self.emit,
            bind_group,
            groups,
            timestamps,
        );
    }
}
