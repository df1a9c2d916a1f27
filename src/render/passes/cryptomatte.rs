//! Cryptomatte pass (raster; only in a frame that reads Cryptomatte back,
//! [`crate::Readback::cryptomatte`], and then not otherwise built): every object drawn again,
//! through the G-buffer's frame uniform and its own object slot, into an R32Uint target
//! `per_side` times the frame's size each way with a depth test of its own. Each material's
//! run of triangles is one draw whose first instance is the material + 1, so a sample holds
//! its object (slot + 1) in its low 16 bits and its material in the high 16. The CPU ranks
//! each pixel's samples ([`crate::cryptomatte::CryptoSamples::matte`]).
//!
//! Reads each object's mesh and uniform slot (the G-buffer's groups 0 and 1); writes the
//! samples and their depth. The painting is untouched.

use std::sync::Arc;

use anyhow::Result;

use crate::frame::types::Vertex;
use crate::render::Renderer;
use crate::render::core::bindings::shader;
use crate::render::core::context::FrameContext;
use crate::render::core::formats::{CRYPTO_FORMAT, DEPTH_FORMAT};
use crate::render::core::pass::{FrameShape, PassNode, ShaderCheck};
use crate::render::core::plan::{PassPlan, PlanContext};
use crate::render::core::state::Pipelines;

/// The pass's name: its timer (`--explain` describes a frame without outputs).
pub const NAME: &str = "cryptomatte";

/// The Cryptomatte shader.
pub const SHADER: &str = crate::render::shaders::compose!("shared.wgsl", "cryptomatte.wgsl");

/// The Cryptomatte pass's pipeline.
pub struct CryptoPass {
    pipeline: wgpu::RenderPipeline,
}

impl Pipelines for CryptoPass {
    type Key = ();
    fn build(r: &Renderer, _: &()) -> Result<Self> {
        Ok(Self::new(&r.gpu.device))
    }
}

impl CryptoPass {
    /// The pipeline: positions as the G-buffer transforms them, both faces (the depth test
    /// keeps the nearest, as the G-buffer's does), each sample's object and material out.
    pub fn new(device: &wgpu::Device) -> Self {
        let (frame, object) = super::gbuffer::GBufferPass::bind_group_layouts(device);
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("painterly.cryptomatte"),
            bind_group_layouts: &[Some(&frame), Some(&object)],
            immediate_size: 0,
        });
        let module = shader(device, "painterly.cryptomatte", SHADER);
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("painterly.cryptomatte"),
            layout: Some(&layout),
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
            primitive: Default::default(),
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(CRYPTO_FORMAT.into())],
            }),
            multiview_mask: None,
            cache: None,
        });
        Self { pipeline }
    }
}

/// The Cryptomatte pass as a node of the frame.
pub(crate) struct Node;

impl PassNode for Node {
    fn name(&self) -> &'static str {
        NAME
    }
    fn file(&self) -> &'static str {
        file!()
    }
    fn when(&self) -> &'static str {
        "Cryptomatte read back (the EXR's `cryptomatte` layers)"
    }
    fn runs(&self, shape: &FrameShape) -> bool {
        shape.outputs.cryptomatte > 0
    }
    fn timers(&self) -> &'static [&'static str] {
        &[NAME]
    }
    fn plan(&self, _: &PlanContext<'_>) -> Vec<PassPlan> {
        // `--explain` describes a frame without outputs.
        Vec::new()
    }
    fn prepare(&self, ctx: &FrameContext<'_>) -> Result<()> {
        let _: Arc<CryptoPass> = ctx.r.pipelines(())?;
        Ok(())
    }
    fn encode(&self, ctx: &mut FrameContext<'_>) -> Result<()> {
        let pass: Arc<CryptoPass> = ctx.r.pipelines(())?;
        let bindings = super::gbuffer::frame_bindings(ctx)?;
        let (frame_bg, objects) = (bindings.frame.clone(), bindings.object.clone());
        let targets = (ctx.res.cryptomatte.as_ref())
            .ok_or_else(|| anyhow::anyhow!("the frame's resources have no Cryptomatte target"))?;
        let mut rp = ctx.encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("painterly.cryptomatte"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &targets.samples_view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &targets.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: ctx.timer.map(|t| t.render(NAME)),
            occlusion_query_set: None,
            multiview_mask: None,
        });
        rp.set_pipeline(&pass.pipeline);
        rp.set_bind_group(0, &frame_bg, &[]);
        for (i, o) in ctx.frame.objects.iter().enumerate() {
            let offset = i as u64 * crate::frame::types::OBJECT_STRIDE;
            rp.set_bind_group(1, &objects, &[offset as u32]);
            rp.set_vertex_buffer(0, o.mesh.vertices().slice(..));
            rp.set_index_buffer(o.mesh.indices().slice(..), wgpu::IndexFormat::Uint32);
            for &[first, count, material] in &o.mesh.materials().runs {
                rp.draw_indexed(first..first + count, 0, material + 1..material + 2);
            }
        }
        Ok(())
    }
    fn shaders(&self) -> Vec<ShaderCheck> {
        vec![ShaderCheck::fixed(
            NAME,
            SHADER,
            &[
                (0, super::gbuffer::FRAME_BINDINGS),
                (1, super::gbuffer::OBJECT_BINDINGS),
            ],
        )]
    }
}
