//! Paint's per-frame resources: the brush mask and the canvas weave as textures, and the
//! pass's bind group for each variant that ran on the frame's resources (the stroke-id pass
//! and the benchmark's paint floor bind the same groups).

use std::collections::HashMap;
use std::sync::Arc;

use anyhow::Result;

use super::{PaintInputs, PaintPass};
use crate::render::core::context::FrameContext;
use crate::settings::effects::PaintVariant;

/// The brush, the canvas weave and the bind groups made over them.
struct PaintBindings {
    _brush: wgpu::Texture,
    brush_view: wgpu::TextureView,
    /// The canvas weave and its view, with the canvas effect on.
    canvas: Option<(wgpu::Texture, wgpu::TextureView)>,
    /// The bind group of each layout slot ([`PaintPass::slot`]) a variant used.
    by_slot: HashMap<usize, wgpu::BindGroup>,
}

impl PaintBindings {
    /// The frame's brushes (their masks, files among them that may fail to read) and the
    /// weave of the frame's canvas size.
    fn new(ctx: &FrameContext<'_>) -> Result<Self> {
        let (device, queue) = (&ctx.r.gpu.device, &ctx.r.gpu.queue);
        let masks = (ctx.res.key.brushes.iter())
            .map(|b| b.mask())
            .collect::<Result<Vec<_>, _>>()?;
        let (brush, brush_view) = PaintPass::brush_texture(device, queue, &masks);
        // The support is the same whatever the strokes' seed.
        let canvas = ctx.res.key.canvas.map(|size| {
            let t = PaintPass::canvas_texture(
                device,
                queue,
                &crate::scene::canvas::CanvasTexture::weave(size, 1),
            );
            let v = t.create_view(&Default::default());
            (t, v)
        });
        Ok(Self {
            brush_view,
            _brush: brush,
            canvas,
            by_slot: HashMap::new(),
        })
    }
}

/// The paint pass's pipelines, and its bind group for `variant` over the frame's resources
/// (made the first time the variant's layout is used there).
pub(crate) fn bind_group_of(
    ctx: &mut FrameContext<'_>,
    variant: &PaintVariant,
) -> Result<(Arc<PaintPass>, wgpu::BindGroup)> {
    let pass: Arc<PaintPass> = ctx.r.pipelines(())?;
    let mut bindings = match ctx.res.own.take::<PaintBindings>() {
        Some(b) => b,
        None => PaintBindings::new(ctx)?,
    };
    let slot = PaintPass::slot(variant);
    let made = match bindings.by_slot.get(&slot) {
        Some(bg) => Ok(bg.clone()),
        None => {
            let res = &*ctx.res;
            pass.bind_group(
                &ctx.r.gpu.device,
                variant,
                &PaintInputs {
                    frame: &res.frame_uniforms,
                    gbuffer_color: &res.color_view,
                    brush: &bindings.brush_view,
                    filter: res.key.brush_filter,
                    object_ids: res.object_ids_view.as_ref(),
                    canvas: bindings.canvas.as_ref().map(|(_, v)| v),
                    curves: res.curves.as_ref(),
                    styles: Some(&res.styles),
                },
            )
            .map_err(anyhow::Error::msg)
        }
    };
    if let Ok(bg) = &made {
        bindings.by_slot.insert(slot, bg.clone());
    }
    ctx.res.own.put(bindings);
    Ok((pass, made?))
}
