//! The stroke-layer pass: the frame's strokes painted again, with the paint pass's own
//! pipeline and bindings, over a transparent canvas instead of the underpainting. The paint
//! pass blends each stroke as `src · a + dst · (1 - a)` in colour and `a + dst · (1 - a)` in
//! alpha, so over transparent black it leaves the strokes premultiplied by their cover, and
//! that over the underpainting is the painting itself: an OpenRaster file's stroke layer
//! (`render --ora`). Only a frame that reads it back records it
//! ([`crate::Readback::stroke_layer`]); compute pipeline, without impasto (whose relief lights
//! the whole painting). A layered frame on a device that draws from a first instance past 0
//! paints each coarse-to-fine layer on a canvas of its own, from the arguments the layer-args
//! pass wrote ([`crate::render::passes::layer_args`]): over-blending is associative, so the
//! layers composited in order are the one canvas.

use crate::render::core::context::FrameContext;
use crate::render::core::pass::{FrameShape, PassNode};
use crate::render::core::plan::{PassPlan, PlanContext};

use super::{PaintPass, StrokeSource, Underpainting};
use crate::frame::types::DrawArgs;

/// The pass's name: its timer (`--explain` describes a frame without outputs).
pub const NAME: &str = "paint.layer";

/// The stroke-layer pass as a node of the frame.
pub(crate) struct LayerNode;

impl PassNode for LayerNode {
    fn name(&self) -> &'static str {
        NAME
    }
    fn file(&self) -> &'static str {
        file!()
    }
    fn when(&self) -> &'static str {
        "the strokes alone read back (an OpenRaster file's stroke layer), compute pipeline"
    }
    fn runs(&self, shape: &FrameShape) -> bool {
        shape.outputs.stroke_layer && !shape.vertex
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
        if variant.impasto {
            anyhow::bail!(
                "the stroke layer is not painted with impasto (its relief lights the whole painting)"
            );
        }
        let (pass, bind_group) = super::bind_group_of(ctx, &variant)?;
        let device = &ctx.r.gpu.device;
        let layers = (ctx.res.stroke_layer.as_ref())
            .ok_or_else(|| anyhow::anyhow!("the frame's resources have no stroke-layer canvas"))?;
        let format = crate::render::core::formats::CANVAS_FORMAT;
        let pipelines = pass.pipelines(device, format, depth_test, variant);
        let last = layers.canvases.len() - 1;
        for (k, canvas) in layers.canvases.iter().enumerate() {
            let view = canvas.create_view(&Default::default());
            // One canvas per layer, each drawn by its own arguments; timed from the first
            // pass's beginning to the last one's end.
            let (draw_args, offset) = match &layers.args {
                Some((args, _)) => (args, (k * size_of::<DrawArgs>()) as u64),
                None => (&ctx.res.draw_args, 0),
            };
            let timed = k == 0 || k == last;
            let timestamps = ctx.timer.filter(|_| timed).map(|t| {
                let w = t.render(NAME);
                wgpu::RenderPassTimestampWrites {
                    beginning_of_pass_write_index: w
                        .beginning_of_pass_write_index
                        .filter(|_| k == 0),
                    end_of_pass_write_index: w.end_of_pass_write_index.filter(|_| k == last),
                    ..w
                }
            });
            PaintPass::encode(
                &pipelines,
                ctx.encoder,
                &view,
                None,
                &ctx.res.depth_view,
                &bind_group,
                glam::Vec3::ZERO,
                Underpainting::Transparent,
                timestamps,
                StrokeSource::Indirect {
                    strokes: &ctx.res.strokes,
                    draw_args,
                    offset,
                    pipeline: None,
                },
            );
        }
        Ok(())
    }
}
