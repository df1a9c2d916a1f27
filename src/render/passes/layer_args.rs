//! Layer args (compute, one thread): each coarse-to-fine layer's run of the stroke buffer as
//! draw arguments of its own ([`crate::frame::types::DrawArgs`], one per layer), from the
//! block offsets Compact wrote. Only a layered frame that reads its stroke layers back (an
//! OpenRaster file's) records it, on a device that draws indirectly from a first instance
//! past 0 (`INDIRECT_FIRST_INSTANCE`); the stroke-layer pass then paints each layer alone.

use std::sync::Arc;

use anyhow::Result;

use crate::render::Renderer;
use crate::render::core::bindings::{Slot, bind_group, compute_pipeline, group_layout, shader};
use crate::render::core::context::FrameContext;
use crate::render::core::pass::{FrameShape, PassNode, ShaderCheck};
use crate::render::core::plan::{PassPlan, PlanContext};
use crate::render::core::state::Pipelines;

/// The pass's name: its `--explain` row and its timer.
pub const NAME: &str = "layer_args";

/// The pass's shader.
pub const SHADER: &str = crate::render::shaders::compose!("shared.wgsl", "layer_args.wgsl");

/// Its bindings: the layers' first blocks, block offsets, draw arguments, layer arguments.
pub const BINDINGS: &[Slot] = &[
    Slot::Storage { read_only: true },
    Slot::Storage { read_only: true },
    Slot::Storage { read_only: true },
    Slot::Storage { read_only: false },
];

/// The pipeline.
pub struct LayerArgsPass {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
}

impl Pipelines for LayerArgsPass {
    type Key = ();
    fn build(r: &Renderer, _: &()) -> Result<Self> {
        let device = &r.gpu.device;
        let layout = group_layout(device, "painterly.layer_args", BINDINGS);
        let module = shader(device, "painterly.layer_args", SHADER);
        let pipeline = compute_pipeline(device, "painterly.layer_args", &layout, &module, "main");
        Ok(Self { layout, pipeline })
    }
}

/// The pass's bind group over the frame's buffers (its per-frame resource).
struct LayerArgsBindings(wgpu::BindGroup);

/// The frame's node.
pub(crate) struct Node;

impl PassNode for Node {
    fn name(&self) -> &'static str {
        NAME
    }
    fn file(&self) -> &'static str {
        file!()
    }
    fn when(&self) -> &'static str {
        "a layered frame's stroke layers read back (an OpenRaster file's), compute pipeline"
    }
    fn runs(&self, shape: &FrameShape) -> bool {
        shape.outputs.stroke_layer && shape.layered && !shape.vertex
    }
    fn timers(&self) -> &'static [&'static str] {
        &[NAME]
    }
    fn plan(&self, _: &PlanContext<'_>) -> Vec<PassPlan> {
        // `--explain` describes a frame without outputs.
        Vec::new()
    }
    fn encode(&self, ctx: &mut FrameContext<'_>) -> Result<()> {
        let res = &mut *ctx.res;
        let Some((args, firsts)) = (res.stroke_layer.as_ref()).and_then(|l| l.args.as_ref()) else {
            return Ok(()); // a device without first instances: one canvas, the frame's arguments
        };
        let pass: Arc<LayerArgsPass> = ctx.r.pipelines(())?;
        let resources = [
            firsts.as_entire_binding(),
            res.block_offsets.as_entire_binding(),
            res.draw_args.as_entire_binding(),
            args.as_entire_binding(),
        ];
        let device = &ctx.r.gpu.device;
        let LayerArgsBindings(bg) = res.own.get_or_try_insert_with(|| {
            Ok(LayerArgsBindings(bind_group(
                device,
                "painterly.layer_args",
                &pass.layout,
                BINDINGS,
                &resources,
            )))
        })?;
        let mut cpass = ctx
            .encoder
            .begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("painterly.layer_args"),
                timestamp_writes: None,
            });
        cpass.set_pipeline(&pass.pipeline);
        cpass.set_bind_group(0, &*bg, &[]);
        cpass.dispatch_workgroups(1, 1, 1);
        Ok(())
    }
    fn shaders(&self) -> Vec<ShaderCheck> {
        vec![ShaderCheck::fixed(NAME, SHADER, &[(0, BINDINGS)])]
    }
}
