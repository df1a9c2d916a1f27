//! Shadow pass (raster, depth only; the `shadows` effect, off by default and then not built):
//! every object's depth as the light sees it, through an orthographic view along the light
//! that holds the frame's objects ([`crate::frame::layout::shadow_uniforms`]), into a
//! [`SHADOW_MAP_SIZE`]² Depth32Float map. The G-buffer's `SHADOW` variant compares each
//! fragment with it (group 3): a surface that faces the light but is hidden from it takes the
//! terminator's tone.
//!
//! Reads each object's mesh and uniform slot (the G-buffer's group 1) and the shadow uniform;
//! writes the shadow map.

use std::sync::Arc;

use anyhow::Result;

use crate::frame::layout::SHADOW_MAP_SIZE;
use crate::frame::types::{FrameUniforms, ShadowUniforms, Vertex};
use crate::render::Renderer;
use crate::render::core::bindings::{Slot, bind_group, group_layout, shader};
use crate::render::core::context::FrameContext;
use crate::render::core::pass::{FrameShape, PassNode, ShaderCheck};
use crate::render::core::plan::{PassPlan, PlanContext, Resource, buffer};
use crate::render::core::state::Pipelines;

/// The pass's name: its `--explain` row and its timer.
pub const NAME: &str = "shadow";

/// The shadow shader.
pub const SHADER: &str = crate::render::shaders::compose!("shared.wgsl", "shadow.wgsl");

/// The shadow map's format.
pub const SHADOW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// Group 0 of the shadow pass: the shadow uniform.
pub const BINDINGS: &[Slot] = &[Slot::Uniform(wgpu::ShaderStages::VERTEX)];

/// Group 3 of the G-buffer's `SHADOW` variant: the shadow uniform, the map and its comparison
/// sampler.
pub const GBUFFER_BINDINGS: &[Slot] = &[
    Slot::Uniform(wgpu::ShaderStages::VERTEX_FRAGMENT),
    Slot::Texture(
        wgpu::ShaderStages::FRAGMENT,
        wgpu::TextureSampleType::Depth,
        wgpu::TextureViewDimension::D2,
    ),
    Slot::Sampler(
        wgpu::ShaderStages::FRAGMENT,
        wgpu::SamplerBindingType::Comparison,
    ),
];

/// The shadow pass's pipelines: every face, and front faces only.
pub struct ShadowPass {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
    /// For the objects whose back faces the light never sees first
    /// ([`crate::render::Object::back_faces_hidden_through`]): the same map without them.
    culled: wgpu::RenderPipeline,
}

impl Pipelines for ShadowPass {
    type Key = ();
    fn build(r: &Renderer, _: &()) -> Result<Self> {
        Ok(Self::new(&r.gpu.device))
    }
}

impl ShadowPass {
    /// The depth-only pipelines: positions through the shadow uniform and each object's model
    /// matrix; a slope-scaled depth bias keeps a lit surface off its own texels.
    pub fn new(device: &wgpu::Device) -> Self {
        let layout = group_layout(device, "painterly.shadow", BINDINGS);
        let (_, object_layout) = super::gbuffer::GBufferPass::bind_group_layouts(device);
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("painterly.shadow"),
            bind_group_layouts: &[Some(&layout), Some(&object_layout)],
            immediate_size: 0,
        });
        let module = shader(device, "painterly.shadow", SHADER);
        let pipeline = |label, cull_mode| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: size_of::<Vertex>() as u64,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &wgpu::vertex_attr_array![0 => Float32x3],
                    })],
                },
                // Both faces cast (open meshes and planes have no back to rely on) but for the
                // closed meshes seen from outside.
                primitive: wgpu::PrimitiveState {
                    cull_mode,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: SHADOW_FORMAT,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: Default::default(),
                    bias: wgpu::DepthBiasState {
                        constant: 2,
                        slope_scale: 2.0,
                        clamp: 0.0,
                    },
                }),
                multisample: Default::default(),
                fragment: None,
                multiview_mask: None,
                cache: None,
            })
        };
        Self {
            layout,
            pipeline: pipeline("painterly.shadow", None),
            culled: pipeline("painterly.shadow.culled", Some(wgpu::Face::Back)),
        }
    }
}

/// A frame's shadow map, its uniform and the bind groups that read them (the pass's per-frame
/// resource; the G-buffer binds its group 3).
pub(crate) struct ShadowResources {
    pub uniform: wgpu::Buffer,
    map_view: wgpu::TextureView,
    pass_bg: wgpu::BindGroup,
    /// The G-buffer's group 3.
    pub gbuffer_bg: wgpu::BindGroup,
    _map: wgpu::Texture,
}

impl ShadowResources {
    /// The map, the uniform and their bind groups, for `pass`.
    pub fn new(device: &wgpu::Device, pass: &ShadowPass) -> Self {
        let map = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("painterly.shadow.map"),
            size: wgpu::Extent3d {
                width: SHADOW_MAP_SIZE,
                height: SHADOW_MAP_SIZE,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: SHADOW_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let map_view = map.create_view(&Default::default());
        let uniform = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("painterly.shadow.uniform"),
            size: size_of::<ShadowUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("painterly.shadow.sampler"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        let pass_bg = bind_group(
            device,
            "painterly.shadow",
            &pass.layout,
            BINDINGS,
            &[uniform.as_entire_binding()],
        );
        let gbuffer_layout = group_layout(device, "painterly.gbuffer.shadow", GBUFFER_BINDINGS);
        let gbuffer_bg = bind_group(
            device,
            "painterly.gbuffer.shadow",
            &gbuffer_layout,
            GBUFFER_BINDINGS,
            &[
                uniform.as_entire_binding(),
                wgpu::BindingResource::TextureView(&map_view),
                wgpu::BindingResource::Sampler(&sampler),
            ],
        );
        Self {
            uniform,
            map_view,
            pass_bg,
            gbuffer_bg,
            _map: map,
        }
    }
}

/// The shadow pass as a node of the frame.
pub(crate) struct Node;

impl PassNode for Node {
    fn name(&self) -> &'static str {
        NAME
    }
    fn file(&self) -> &'static str {
        file!()
    }
    fn when(&self) -> &'static str {
        "the `shadows` effect"
    }
    fn runs(&self, shape: &FrameShape) -> bool {
        shape.effects.shadows
    }
    fn timers(&self) -> &'static [&'static str] {
        &[NAME]
    }
    fn plan(&self, p: &PlanContext<'_>) -> Vec<PassPlan> {
        let n = SHADOW_MAP_SIZE as u64;
        vec![PassPlan {
            name: NAME,
            kind: format!(
                "raster, depth only, {} triangles from the light, {}",
                p.mesh.indices.len() / 3,
                if p.closed {
                    "back faces skipped (a closed mesh)"
                } else {
                    "back faces drawn (the mesh is open or animated)"
                }
            ),
            reads: vec![buffer(
                "shadow.uniform",
                "ShadowUniforms",
                size_of::<ShadowUniforms>() as u64,
            )],
            writes: vec![Resource {
                name: "shadow.map",
                format: format!("Depth32Float {n}x{n}"),
                bytes: n * n * 4,
            }],
        }]
    }
    fn encode(&self, ctx: &mut FrameContext<'_>) -> Result<()> {
        let pass: Arc<ShadowPass> = ctx.r.pipelines(())?;
        let (device, queue) = (&ctx.r.gpu.device, &ctx.r.gpu.queue);
        let u = shadow_uniforms(ctx, &ctx.frame_uniforms());
        let light = glam::Mat4::from_cols_array_2d(&u.light_view_proj);
        let objects = super::gbuffer::frame_bindings(ctx)?.object.clone();
        let shadow = ctx
            .res
            .own
            .get_or_try_insert_with(|| Ok(ShadowResources::new(device, &pass)))?;
        queue.write_buffer(&shadow.uniform, 0, bytemuck::bytes_of(&u));
        ctx.r.count_uniform_bytes(size_of_val(&u) as u64);
        let mut rp = ctx.encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("painterly.shadow"),
            color_attachments: &[],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &shadow.map_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: ctx.timer.map(|t| t.render(NAME)),
            occlusion_query_set: None,
            multiview_mask: None,
        });
        rp.set_bind_group(0, &shadow.pass_bg, &[]);
        for (i, o) in ctx.frame.objects.iter().enumerate() {
            rp.set_pipeline(if o.back_faces_hidden_through(light) {
                &pass.culled
            } else {
                &pass.pipeline
            });
            let offset = i as u64 * crate::frame::types::OBJECT_STRIDE;
            rp.set_bind_group(1, &objects, &[offset as u32]);
            rp.set_vertex_buffer(0, o.mesh.vertices().slice(..));
            rp.set_index_buffer(o.mesh.indices().slice(..), wgpu::IndexFormat::Uint32);
            rp.draw_indexed(0..o.mesh.index_count(), 0, 0..1);
        }
        Ok(())
    }
    fn shaders(&self) -> Vec<ShaderCheck> {
        let objects = super::gbuffer::OBJECT_BINDINGS;
        vec![ShaderCheck::fixed(
            NAME,
            SHADER,
            &[(0, BINDINGS), (1, objects)],
        )]
    }
}

/// The shadow uniform: the frame's light (view space) turned to the world, around the world
/// bounds of the frame's objects.
fn shadow_uniforms(ctx: &FrameContext<'_>, f: &FrameUniforms) -> ShadowUniforms {
    let (mut min, mut max) = (
        glam::Vec3::splat(f32::INFINITY),
        glam::Vec3::splat(f32::NEG_INFINITY),
    );
    for o in ctx.frame.objects {
        let b = o.mesh.bounds();
        for k in 0..8 {
            let corner = glam::Vec3::new(
                if k & 1 == 0 { b.min.x } else { b.max.x },
                if k & 2 == 0 { b.min.y } else { b.max.y },
                if k & 4 == 0 { b.min.z } else { b.max.z },
            );
            let p = o.transform.transform_point3(corner);
            (min, max) = (min.min(p), max.max(p));
        }
    }
    let view = glam::Mat4::from_cols_array_2d(&f.view);
    let towards = view
        .inverse()
        .transform_vector3(glam::Vec4::from(f.light_dir).truncate());
    crate::frame::layout::shadow_uniforms(min, max, towards)
}
