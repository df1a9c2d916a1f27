//! The G-buffer's targets, which every pass after the G-buffer reads: their textures
//! ([`GBufferTargets`]) and the attachment locations a variant writes them at
//! ([`attachment_formats`]), the canvas among them where the underpainting goes there.

use super::formats::{
    DEPTH_COPY_FORMAT, DEPTH_FORMAT, NORMAL_FORMAT, OBJECT_ID_FORMAT, PAINTED_FORMAT,
};
use crate::settings::effects::{GBufferVariant, Underpaint};

/// The colour attachments of `variant` at their fixed locations (colour 0, direction 1, depth
/// copy 2, object id 3, normal 4, painted maps 5; `None` where the variant has none), trailing gaps dropped, and
/// then the canvas where the variant writes the underpainting ([`underpaint_location`]): the
/// pipeline's targets and the pass's attachments both follow it.
pub fn attachment_formats(variant: &GBufferVariant) -> Vec<Option<wgpu::TextureFormat>> {
    let mut f = vec![
        Some(variant.precision.color_format()),
        variant
            .direction
            .then(|| variant.precision.direction_format()),
        variant.depth_copy.then_some(DEPTH_COPY_FORMAT),
        variant.object_ids.then_some(OBJECT_ID_FORMAT),
        variant.normals.then_some(NORMAL_FORMAT),
        variant.painted.then_some(PAINTED_FORMAT),
    ];
    while f.last() == Some(&None) {
        f.pop();
    }
    if let Some(canvas) = variant.underpaint {
        f.push(Some(canvas.format));
    }
    f
}

/// Where `variant` writes the underpainting: the location after its other attachments (so it
/// adds no gap); `None` where it does not.
pub fn underpaint_location(variant: &GBufferVariant) -> Option<u32> {
    variant
        .underpaint
        .map(|_| attachment_formats(variant).len() as u32 - 1)
}

/// Whether `variant`'s attachments and a canvas of `canvas` format beside them fit `limits`:
/// as many colour attachments as the device allows, and their bytes per sample counted as wgpu
/// validates a pipeline's targets (each aligned to its component size, then its byte cost). Where
/// they do not (WebGL2's four attachments in a frame of several objects, or 32-bit colour with the
/// EXR's normals), the paint pass draws the underpainting itself.
pub fn underpaint_fits(
    variant: &GBufferVariant,
    canvas: wgpu::TextureFormat,
    limits: &wgpu::Limits,
) -> bool {
    let formats = attachment_formats(&variant.underpainted(Some(Underpaint::opaque(canvas))));
    let bytes = formats.iter().flatten().fold(0u32, |total, f| {
        let align = f.target_component_alignment().unwrap_or(1);
        total.next_multiple_of(align) + f.target_pixel_byte_cost().unwrap_or(0)
    });
    formats.len() as u32 <= limits.max_color_attachments
        && bytes <= limits.max_color_attachment_bytes_per_sample
}

/// The G-buffer textures of one frame.
pub struct GBufferTargets {
    /// Gooch colour, coverage in alpha.
    pub color: wgpu::Texture,
    /// Absent when the variant writes no direction.
    pub direction: Option<wgpu::Texture>,
    /// Depth (Depth32Float).
    pub depth: wgpu::Texture,
    /// The depth's bits again as R32Uint, where the variant writes them (`depth_copy`).
    pub depth_copy: Option<wgpu::Texture>,
    /// Each pixel's object id (R16Uint, 0 the background), where the variant writes them.
    pub object_ids: Option<wgpu::Texture>,
    /// The view-space normal (Rgba16Float), where the variant writes it.
    pub normals: Option<wgpu::Texture>,
    /// The painted maps under each pixel (Rgba8Unorm), where the variant writes them.
    pub painted: Option<wgpu::Texture>,
}

/// A `w` x `h` render target of one mip level that passes read and the frame reads back.
pub fn target(
    device: &wgpu::Device,
    label: &str,
    format: wgpu::TextureFormat,
    w: u32,
    h: u32,
) -> wgpu::Texture {
    target_mips(device, label, format, w, h, 1)
}

fn target_mips(
    device: &wgpu::Device,
    label: &str,
    format: wgpu::TextureFormat,
    w: u32,
    h: u32,
    mips: u32,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        mip_level_count: mips.max(1),
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    })
}

impl GBufferTargets {
    /// The targets of variant `v` at `width` x `height`, the colour with `color_mips` mip
    /// levels (1 but in a layered frame).
    pub fn new(
        device: &wgpu::Device,
        v: &GBufferVariant,
        width: u32,
        height: u32,
        color_mips: u32,
    ) -> Self {
        Self {
            color: target_mips(
                device,
                "painterly.gbuffer.color",
                v.precision.color_format(),
                width,
                height,
                color_mips,
            ),
            direction: v.direction.then(|| {
                target(
                    device,
                    "painterly.gbuffer.direction",
                    v.precision.direction_format(),
                    width,
                    height,
                )
            }),
            depth: target(
                device,
                "painterly.gbuffer.depth",
                DEPTH_FORMAT,
                width,
                height,
            ),
            depth_copy: v.depth_copy.then(|| {
                target(
                    device,
                    "painterly.gbuffer.depth_copy",
                    DEPTH_COPY_FORMAT,
                    width,
                    height,
                )
            }),
            object_ids: v.object_ids.then(|| {
                target(
                    device,
                    "painterly.gbuffer.object_ids",
                    OBJECT_ID_FORMAT,
                    width,
                    height,
                )
            }),
            normals: v.normals.then(|| {
                target(
                    device,
                    "painterly.gbuffer.normals",
                    NORMAL_FORMAT,
                    width,
                    height,
                )
            }),
            painted: v.painted.then(|| {
                target(
                    device,
                    "painterly.gbuffer.painted",
                    PAINTED_FORMAT,
                    width,
                    height,
                )
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::effects::{Accuracy, Effects, Precision};

    const CANVAS: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

    #[test]
    fn the_underpainting_fits_where_the_attachments_leave_room() {
        let web = wgpu::Limits::default();
        let webgl2 = wgpu::Limits::downlevel_webgl2_defaults();
        let default = GBufferVariant::of(&Effects::default(), &Accuracy::default());
        // Colour 8 + direction 4 + canvas 8 bytes (wgpu's table: 8-bit RGBA costs 8), 3 of 8.
        assert!(default.direction && default.precision == Precision::U8);
        assert!(underpaint_fits(&default, CANVAS, &web));
        assert!(underpaint_fits(&default, CANVAS, &webgl2));
        // WebGL2 allows four attachments: its depth copy and a frame's object ids fill them.
        let gl = GBufferVariant {
            depth_copy: true,
            ..default
        };
        assert!(underpaint_fits(&gl, CANVAS, &webgl2));
        assert!(!underpaint_fits(&gl.with_objects(2), CANVAS, &webgl2));
        // 32-bit colour with the EXR's normals: 16 + 8 + 8 + 8 bytes, over WebGPU's 32.
        let wide = GBufferVariant {
            precision: Precision::F32,
            normals: true,
            ..default
        };
        assert!(!underpaint_fits(&wide, CANVAS, &web));
        assert!(underpaint_fits(
            &wide,
            CANVAS,
            &wgpu::Limits {
                max_color_attachment_bytes_per_sample: 64,
                ..web
            }
        ));
        // The canvas goes after the others, gaps and all.
        let v = wide.underpainted(Some(Underpaint::opaque(CANVAS)));
        assert_eq!(underpaint_location(&v), Some(5));
        assert_eq!(attachment_formats(&v)[5], Some(CANVAS));
        assert_eq!(
            underpaint_location(&default.underpainted(Some(Underpaint::opaque(CANVAS)))),
            Some(2)
        );
        assert_eq!(underpaint_location(&default), None);
    }
}
