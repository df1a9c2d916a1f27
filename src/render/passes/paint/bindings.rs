//! Paint's per-frame resources: the brush mask and the canvas weave as textures, and the
//! pass's bind group for each variant that ran on the frame's resources (the stroke-id pass
//! and the benchmark's paint floor bind the same groups).

use std::collections::HashMap;
use std::sync::Arc;

use anyhow::Result;

use super::{PaintInputs, PaintPass};
use crate::render::core::context::FrameContext;
use crate::scene::brush::BrushMask;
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

impl PaintPass {
    /// The brush masks and their mipmaps ([`BrushMask::mip_chain`]) as an R8Unorm texture of
    /// a layer each, all of the first's size (the others resampled to it), and its view: a 2D
    /// view of one brush, an array view of several (BRUSHES).
    pub fn brush_texture(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        masks: &[BrushMask],
    ) -> (wgpu::Texture, wgpu::TextureView) {
        let first = &masks[0];
        let (width, height) = (first.width, first.height);
        let chains: Vec<Vec<BrushMask>> = masks
            .iter()
            .map(|m| m.resized(width, height).mip_chain())
            .collect();
        let layers = masks.len() as u32;
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some(if layers > 1 {
                "painterly.paint.brushes"
            } else {
                "painterly.paint.brush"
            }),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: layers,
            },
            mip_level_count: chains[0].len() as u32,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::R8Unorm,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        for (layer, chain) in chains.iter().enumerate() {
            for (level, m) in chain.iter().enumerate() {
                queue.write_texture(
                    wgpu::TexelCopyTextureInfo {
                        texture: &texture,
                        mip_level: level as u32,
                        origin: wgpu::Origin3d {
                            x: 0,
                            y: 0,
                            z: layer as u32,
                        },
                        aspect: wgpu::TextureAspect::All,
                    },
                    &m.texels,
                    wgpu::TexelCopyBufferLayout {
                        offset: 0,
                        bytes_per_row: Some(m.width),
                        rows_per_image: Some(m.height),
                    },
                    wgpu::Extent3d {
                        width: m.width,
                        height: m.height,
                        depth_or_array_layers: 1,
                    },
                );
            }
        }
        let view = texture.create_view(&wgpu::TextureViewDescriptor {
            label: Some("painterly.paint.brush"),
            dimension: Some(if layers > 1 {
                wgpu::TextureViewDimension::D2Array
            } else {
                wgpu::TextureViewDimension::D2
            }),
            ..Default::default()
        });
        (texture, view)
    }
}
