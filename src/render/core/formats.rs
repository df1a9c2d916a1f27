//! The formats and limits several passes share: the G-buffer's attachments that more than one
//! pass reads, the canvas, the impasto heights and the stroke ids. A format only one pass uses
//! stays with that pass.

/// The depth attachment's format.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// The format of the depth's colour copy (`GBufferVariant::depth_copy`): the depth's f32 bits,
/// since wgpu's GL backend cannot render to R32Float.
pub const DEPTH_COPY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;
/// The object-id attachment's format (`GBufferVariant::object_ids`): 0 is the background, an
/// object's id its slot + 1, so a frame holds up to [`MAX_OBJECTS`] objects.
pub const OBJECT_ID_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R16Uint;
/// The normal attachment's format (`GBufferVariant::normals`): half floats, as the EXR holds
/// them.
pub const NORMAL_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// The painted maps' attachment's format (`GBufferVariant::painted`): the four scales, each in
/// [0, 1] as the maps are, in 1/255 steps (the CPU twin reads the same bytes back).
pub const PAINTED_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// The most objects one frame draws (the object ids' range).
pub const MAX_OBJECTS: usize = u16::MAX as usize;

/// The format of painterly's own canvas ([`crate::render::Renderer::render`]), and of the
/// canvas the strokes paint into before the relief pass lights them (impasto).
pub const CANVAS_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// The colour target formats a frame can paint into. Both hold the painting's display
/// values as they are (no sRGB encoding): a caller with an sRGB surface paints into a view of
/// it in the matching non-sRGB format (`format.remove_srgb_suffix()`, listed in the surface's
/// `view_formats`).
pub const TARGET_FORMATS: &[wgpu::TextureFormat] = &[
    wgpu::TextureFormat::Rgba8Unorm,
    wgpu::TextureFormat::Bgra8Unorm,
];

/// The impasto height target's format: one blendable float channel (the stroke heights are a
/// few pixels' worth of slope, and 8 bits would band their gradient). Paint writes it, the
/// relief pass reads it.
pub const HEIGHT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R16Float;

/// The stroke-id target's format: each pixel's top stroke id + 1, 0 where no stroke covers it.
pub const STROKE_ID_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;

/// The Cryptomatte pass's sample format: each sample's object + 1 (low 16 bits) and material
/// + 1 (high 16 bits), 0 on the background.
pub const CRYPTO_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;

/// A canvas a frame paints into and reads back.
pub fn canvas_texture(
    device: &wgpu::Device,
    label: &str,
    width: u32,
    height: u32,
) -> wgpu::Texture {
    super::bindings::texture_2d(
        device,
        label,
        (width, height),
        CANVAS_FORMAT,
        wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::COPY_SRC
            | wgpu::TextureUsages::TEXTURE_BINDING,
    )
}
