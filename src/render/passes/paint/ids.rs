//! The stroke-id pass: the frame's strokes drawn again, each writing its id + 1 where its
//! brush covers at least half of a pixel, into an R32Uint target (0 where no stroke does).
//! The last stroke drawn there keeps the pixel, as in the painting: the EXR's `stroke.id`,
//! for picking strokes in a compositor. Only a frame that reads the ids back records it
//! ([`crate::Readback::stroke_ids`]); the painting is the paint pass's, untouched.

use crate::render::core::context::FrameContext;
use crate::render::core::pass::{FrameShape, PassNode};
use crate::render::core::plan::{PassPlan, PlanContext};

/// The pass's name: its timer (`--explain` describes a frame without outputs).
pub const NAME: &str = "paint.ids";

/// The stroke-id pass as a node of the frame.
pub(crate) struct IdNode;

impl PassNode for IdNode {
    fn name(&self) -> &'static str {
        NAME
    }
    fn file(&self) -> &'static str {
        file!()
    }
    fn when(&self) -> &'static str {
        "stroke ids read back (the EXR's `stroke.id`), compute pipeline"
    }
    fn runs(&self, shape: &FrameShape) -> bool {
        shape.outputs.stroke_ids && !shape.vertex
    }
    fn timers(&self) -> &'static [&'static str] {
        &[NAME]
    }
    fn plan(&self, _: &PlanContext<'_>) -> Vec<PassPlan> {
        // `--explain` describes a frame without outputs.
        Vec::new()
    }
    fn encode(&self, ctx: &mut FrameContext<'_>) -> anyhow::Result<()> {
        let (depth_test, variant) = super::node::variant(ctx);
        let (pass, bind_group) = super::bind_group_of(ctx, &variant)?;
        let pipeline = pass.id_pipeline(&ctx.r.gpu.device, depth_test, variant);
        let (_, ids) = ctx
            .res
            .stroke_ids
            .as_ref()
            .ok_or_else(|| anyhow::anyhow!("the frame's resources have no stroke-id target"))?;
        let mut pass = ctx.encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("painterly.paint.stroke_ids"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: ids,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: depth_test.then_some(
                wgpu::RenderPassDepthStencilAttachment {
                    view: &ctx.res.depth_view,
                    depth_ops: None,
                    stencil_ops: None,
                },
            ),
            timestamp_writes: ctx.timer.map(|t| t.render(NAME)),
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &bind_group, &[]);
        pass.set_pipeline(&pipeline);
        pass.set_vertex_buffer(0, ctx.res.strokes.slice(..));
        pass.draw_indirect(&ctx.res.draw_args, 0);
        Ok(())
    }
}
