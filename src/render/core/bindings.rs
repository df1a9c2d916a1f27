//! Binding tables and the small builders every pass makes its GPU objects with: group layouts
//! and bind groups from a table of [`Slot`]s, shader modules, compute and raster pipelines,
//! full-screen passes and plain 2D textures. Nothing here knows a pass.

/// One binding of a pass's group, by kind. A group's table lists its bindings in number
/// order (0, 1, 2, ...) and is read by the group's layout ([`layout_entries`]), its bind group
/// (`bind_group`, which refuses a resource list of another length) and the naga-reflection
/// test in `tests/shader_validation.rs`. A pass whose bindings vary by variant states its own
/// table of them, turned into layout entries the same way.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slot {
    /// A uniform buffer.
    Uniform(wgpu::ShaderStages),
    /// A uniform buffer seen one slot of this many bytes at a time (a dynamic offset picks it).
    UniformSlot(wgpu::ShaderStages, u64),
    /// A storage buffer of a compute pass, read-only or not.
    Storage {
        /// Whether the shader only reads it.
        read_only: bool,
    },
    /// A texture: its sample type and dimension.
    Texture(
        wgpu::ShaderStages,
        wgpu::TextureSampleType,
        wgpu::TextureViewDimension,
    ),
    /// A sampler.
    Sampler(wgpu::ShaderStages, wgpu::SamplerBindingType),
}

impl Slot {
    /// A fragment shader's 2D texture read with `textureLoad`.
    pub const FRAGMENT_LOAD: Slot = Slot::Texture(
        wgpu::ShaderStages::FRAGMENT,
        wgpu::TextureSampleType::Float { filterable: false },
        wgpu::TextureViewDimension::D2,
    );

    /// The layout entry of binding `binding`.
    pub fn layout_entry(self, binding: u32) -> wgpu::BindGroupLayoutEntry {
        let (visibility, ty) = match self {
            Slot::Uniform(stages) => return uniform_entry(binding, stages),
            Slot::Storage { read_only } => return storage_entry(binding, read_only),
            Slot::UniformSlot(stages, size) => (
                stages,
                wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: true,
                    min_binding_size: wgpu::BufferSize::new(size),
                },
            ),
            Slot::Texture(stages, sample_type, view_dimension) => (
                stages,
                wgpu::BindingType::Texture {
                    sample_type,
                    view_dimension,
                    multisampled: false,
                },
            ),
            Slot::Sampler(stages, kind) => (stages, wgpu::BindingType::Sampler(kind)),
        };
        wgpu::BindGroupLayoutEntry {
            binding,
            visibility,
            ty,
            count: None,
        }
    }
}

/// A group's layout entries, numbered in table order.
pub fn layout_entries(table: &[Slot]) -> Vec<wgpu::BindGroupLayoutEntry> {
    (0..)
        .zip(table)
        .map(|(i, slot)| slot.layout_entry(i))
        .collect()
}

/// The bind group layout of `table`.
pub(crate) fn group_layout(
    device: &wgpu::Device,
    label: &str,
    table: &[Slot],
) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &layout_entries(table),
    })
}

/// A bind group of `table`'s layout: `resources` in table order, one per slot.
pub(crate) fn bind_group(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::BindGroupLayout,
    table: &[Slot],
    resources: &[wgpu::BindingResource<'_>],
) -> wgpu::BindGroup {
    assert_eq!(
        resources.len(),
        table.len(),
        "{label}: one resource per binding of its table"
    );
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout,
        entries: &entries(resources),
    })
}

/// Bind group entries numbered 0, 1, 2, ... in order.
pub(crate) fn entries<'a>(
    resources: &[wgpu::BindingResource<'a>],
) -> Vec<wgpu::BindGroupEntry<'a>> {
    resources
        .iter()
        .enumerate()
        .map(|(i, r)| wgpu::BindGroupEntry {
            binding: i as u32,
            resource: r.clone(),
        })
        .collect()
}

/// A uniform buffer binding entry visible to `stages`.
pub(crate) fn uniform_entry(
    binding: u32,
    stages: wgpu::ShaderStages,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: stages,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// A storage buffer binding entry for compute.
pub(crate) fn storage_entry(binding: u32, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// A texture binding entry read with `textureLoad` (or sampled, if `filterable`).
pub(crate) fn texture_entry(
    binding: u32,
    stages: wgpu::ShaderStages,
    sample_type: wgpu::TextureSampleType,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: stages,
        ty: wgpu::BindingType::Texture {
            sample_type,
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

pub(crate) fn shader(device: &wgpu::Device, label: &str, source: &str) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    })
}

pub(crate) fn compute_pipeline(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::BindGroupLayout,
    module: &wgpu::ShaderModule,
    entry_point: &str,
) -> wgpu::ComputePipeline {
    compute_pipeline_with(device, label, &[layout], module, entry_point)
}

pub(crate) fn compute_pipeline_with(
    device: &wgpu::Device,
    label: &str,
    layouts: &[&wgpu::BindGroupLayout],
    module: &wgpu::ShaderModule,
    entry_point: &str,
) -> wgpu::ComputePipeline {
    let groups: Vec<Option<&wgpu::BindGroupLayout>> = layouts.iter().map(|l| Some(*l)).collect();
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &groups,
        immediate_size: 0,
    });
    device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(label),
        layout: Some(&pipeline_layout),
        module,
        entry_point: Some(entry_point),
        compilation_options: Default::default(),
        cache: None,
    })
}

/// A full-screen pass's pipeline: `entries.0` draws one triangle over the target (no vertex
/// buffers, no depth), `entries.1` writes one colour target of `format`, unblended.
pub(crate) fn fullscreen_pipeline(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    entries: (&str, &str),
    format: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    blended_pipeline(
        device,
        label,
        layout,
        module,
        entries,
        &[],
        wgpu::PrimitiveTopology::TriangleList,
        &[Some(format.into())],
        None,
    )
}

/// A full-screen pass into `view`, cleared to transparent first.
pub(crate) fn fullscreen_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    label: &str,
    view: &wgpu::TextureView,
    timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: timestamps,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

/// A two-dimensional texture of one level and one sample.
pub(crate) fn texture_2d(
    device: &wgpu::Device,
    label: &str,
    (width, height): (u32, u32),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

/// A raster pipeline of `module`'s `entry` (vertex, fragment) into `targets` (their blend
/// states decide the blending), tested against the G-buffer's depth with `depth` if given:
/// paint's, the stroke-id pass's, the baseline's, the benchmark floor's and, through
/// [`fullscreen_pipeline`], the full-screen passes'.
#[allow(clippy::too_many_arguments)] // reason: each argument is a distinct part of the pipeline
pub(crate) fn blended_pipeline(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    entry: (&str, &str),
    buffers: &[Option<wgpu::VertexBufferLayout<'_>>],
    topology: wgpu::PrimitiveTopology,
    targets: &[Option<wgpu::ColorTargetState>],
    depth: Option<wgpu::CompareFunction>,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(entry.0),
            compilation_options: Default::default(),
            buffers,
        },
        primitive: wgpu::PrimitiveState {
            topology,
            ..Default::default()
        },
        // Tested against the G-buffer's depth, never written.
        depth_stencil: depth.map(|compare| wgpu::DepthStencilState {
            format: super::formats::DEPTH_FORMAT,
            depth_write_enabled: Some(false),
            depth_compare: Some(compare),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(entry.1),
            compilation_options: Default::default(),
            targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// An alpha-blended target of `format`.
pub(crate) fn blended(format: wgpu::TextureFormat) -> Option<wgpu::ColorTargetState> {
    Some(wgpu::ColorTargetState {
        format,
        blend: Some(wgpu::BlendState::ALPHA_BLENDING),
        write_mask: wgpu::ColorWrites::ALL,
    })
}
