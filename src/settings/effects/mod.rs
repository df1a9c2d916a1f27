//! The effects a scene switches on, the accuracy knobs, and the shader variants they select.
//!
//! An effect that is off costs nothing: its code is not in the shader, its attachment or binding
//! does not exist, and its pass is not recorded. WGSL has no conditional compilation and a
//! pipeline-overridable constant can only change a value (it cannot remove a binding, a vertex
//! attribute or a fragment output), so each pass's shader is cut into a variant by the `#if`
//! lines of [`crate::render::shaders::preprocess`] and built as its own pipeline, cached by variant.
//! Numbers that do not change what is bound (the tensor radius, the footprint sample count) are
//! uniforms.

use serde::{Deserialize, Serialize};

mod gbuffer_variant;
mod variants;
pub use gbuffer_variant::{GBufferVariant, Underpaint};
pub use variants::{Clip, DirectionRead, GenerateVariant, PaintVariant, SurfaceVariant};

/// Where the strokes' direction field comes from when `tangent_align` is on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "app", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum DirectionSource {
    /// UV tangents (MikkTSpace) where the mesh has UVs, the surface direction elsewhere.
    #[default]
    Auto,
    /// UV tangents only; vertices without one get no direction (the fallback angle).
    Uv,
    /// The largest principal curvature direction, even where the mesh has UVs.
    Surface,
    /// The isophotes of the Gooch image: strokes run across its luminance gradient.
    Image,
    /// No field: every stroke at the fallback angle (the same plan as `tangent_align = false`).
    Fixed,
}

/// Where stroke candidates come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "app", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum Anchor {
    /// A jittered screen grid, dealt anew each frame (the design's first generator).
    Screen,
    /// Seeds on the mesh's surface, carried by it from frame to frame (the default).
    #[default]
    Surface,
}

/// The effects of a frame; each one off removes its code and resources.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Effects {
    /// Align strokes to the direction field (else: the fallback angle plus its variance).
    pub tangent_align: bool,
    /// Scale strokes by their depth (else: every stroke at the reference size; depth is not read).
    pub depth_scale: bool,
    /// Jitter each stroke's colour per channel.
    pub color_variance: bool,
    /// The Blinn-Phong highlight in the Gooch shading.
    pub highlight: bool,
    /// Paint the strokes over the Gooch image (else over the flat background).
    pub underpainting: bool,
    /// Surface anchor: fade strokes in and out over a band of rank as the view's density
    /// changes (else they pop at the rank threshold).
    pub lod_fade: bool,
    /// Surface anchor: strokes are depth-tested against the G-buffer in the paint pass, so a
    /// farther surface's strokes never paint over a nearer one (else seed order alone decides).
    pub stroke_occlusion: bool,
    /// Multiply the albedo by the mesh's vertex colours (a glTF material's base colour factor
    /// times `COLOR_0`, an OBJ material's `Kd`). Only meshes that have them read them.
    pub vertex_color: bool,
    /// Multiply the albedo by the mesh's base-colour textures. Only textured meshes sample.
    pub texture: bool,
    /// Paint has body: each brush texel's mask value is a height, lit by the scene's light
    /// (`brush.relief` strong). Off by default.
    pub impasto: bool,
    /// Strokes lie on a canvas weave fixed to the screen, which thins their paint and darkens
    /// it in its valleys (`canvas.size`, `canvas.strength`). Off by default.
    pub canvas: bool,
    /// Objects cast shadows from the light (a shadow map from the light over the frame's
    /// objects): a surface facing the light but hidden from it takes the terminator's tone, so
    /// the strokes paint the shadow. Off by default: then no shadow pass, map or code.
    pub shadows: bool,
    /// The direction field `tangent_align` follows.
    pub direction: DirectionSource,
}

impl Default for Effects {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl Effects {
    /// The defaults, as a constant.
    pub const DEFAULT: Effects = Effects {
        tangent_align: true,
        depth_scale: true,
        color_variance: true,
        highlight: true,
        underpainting: true,
        lod_fade: true,
        stroke_occlusion: true,
        vertex_color: true,
        texture: true,
        impasto: false,
        canvas: false,
        shadows: false,
        direction: DirectionSource::Auto,
    };
}

/// The on/off effects by name, as the command line and the scene file spell them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "app", derive(clap::ValueEnum))]
#[cfg_attr(feature = "app", clap(rename_all = "snake_case"))]
pub enum Effect {
    /// Align strokes to the direction field.
    TangentAlign,
    /// Scale strokes by depth.
    DepthScale,
    /// Jitter stroke colours.
    ColorVariance,
    /// The Gooch highlight.
    Highlight,
    /// Paint over the Gooch image.
    Underpainting,
    /// Fade surface-anchored strokes over a band of rank.
    LodFade,
    /// Depth-test surface-anchored strokes against the G-buffer.
    StrokeOcclusion,
    /// Multiply the albedo by vertex colours.
    VertexColor,
    /// Multiply the albedo by base-colour textures.
    Texture,
    /// Light each stroke's relief (brush mask as height).
    Impasto,
    /// Paint on a canvas weave.
    Canvas,
    /// Cast shadows from the light.
    Shadows,
}

impl Effect {
    /// Every effect, in the order the command line lists them.
    pub const ALL: [Effect; 12] = [
        Effect::TangentAlign,
        Effect::DepthScale,
        Effect::ColorVariance,
        Effect::Highlight,
        Effect::Underpainting,
        Effect::LodFade,
        Effect::StrokeOcclusion,
        Effect::VertexColor,
        Effect::Texture,
        Effect::Impasto,
        Effect::Canvas,
        Effect::Shadows,
    ];

    /// The effect's name, as the scene file's `[effects]` table, `--effects` and the Python
    /// package spell it.
    pub fn name(self) -> &'static str {
        match self {
            Effect::TangentAlign => "tangent_align",
            Effect::DepthScale => "depth_scale",
            Effect::ColorVariance => "color_variance",
            Effect::Highlight => "highlight",
            Effect::Underpainting => "underpainting",
            Effect::LodFade => "lod_fade",
            Effect::StrokeOcclusion => "stroke_occlusion",
            Effect::VertexColor => "vertex_color",
            Effect::Texture => "texture",
            Effect::Impasto => "impasto",
            Effect::Canvas => "canvas",
            Effect::Shadows => "shadows",
        }
    }

    /// The effect called `name` ([`Effect::name`]).
    pub fn from_name(name: &str) -> Option<Effect> {
        Self::ALL.into_iter().find(|e| e.name() == name)
    }
}

impl Effects {
    /// Whether `effect` is on.
    pub fn get(&self, effect: Effect) -> bool {
        match effect {
            Effect::TangentAlign => self.tangent_align,
            Effect::DepthScale => self.depth_scale,
            Effect::ColorVariance => self.color_variance,
            Effect::Highlight => self.highlight,
            Effect::Underpainting => self.underpainting,
            Effect::LodFade => self.lod_fade,
            Effect::StrokeOcclusion => self.stroke_occlusion,
            Effect::VertexColor => self.vertex_color,
            Effect::Texture => self.texture,
            Effect::Impasto => self.impasto,
            Effect::Canvas => self.canvas,
            Effect::Shadows => self.shadows,
        }
    }

    /// Switches `effect` on or off.
    pub fn set(&mut self, effect: Effect, on: bool) {
        match effect {
            Effect::TangentAlign => self.tangent_align = on,
            Effect::DepthScale => self.depth_scale = on,
            Effect::ColorVariance => self.color_variance = on,
            Effect::Highlight => self.highlight = on,
            Effect::Underpainting => self.underpainting = on,
            Effect::LodFade => self.lod_fade = on,
            Effect::StrokeOcclusion => self.stroke_occlusion = on,
            Effect::VertexColor => self.vertex_color = on,
            Effect::Texture => self.texture = on,
            Effect::Impasto => self.impasto = on,
            Effect::Canvas => self.canvas = on,
            Effect::Shadows => self.shadows = on,
        }
    }

    /// The direction the frame actually reads: `Fixed` when alignment is off.
    pub fn direction_read(&self) -> DirectionSource {
        if self.tangent_align {
            self.direction
        } else {
            DirectionSource::Fixed
        }
    }

    /// Whether the G-buffer pass writes the direction attachment (the mesh's field is used).
    pub fn direction_attachment(&self) -> bool {
        matches!(
            self.direction_read(),
            DirectionSource::Auto | DirectionSource::Uv | DirectionSource::Surface
        )
    }

    /// Which per-vertex directions the mesh needs (`None`: skip computing them).
    pub fn mesh_directions(&self) -> Option<crate::scene::mesh::DirectionSource> {
        use crate::scene::mesh::DirectionSource as M;
        match self.direction_read() {
            DirectionSource::Auto => Some(M::Auto),
            DirectionSource::Uv => Some(M::Uv),
            DirectionSource::Surface => Some(M::Surface),
            DirectionSource::Image | DirectionSource::Fixed => None,
        }
    }
}

/// How Generate reads the direction field at a stroke's centre.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "app", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum DirectionSampling {
    /// The texel under the centre.
    #[default]
    Nearest,
    /// The four texels around the centre, weighted bilinearly (covered texels only).
    Bilinear,
    /// The mean doubled-angle vector over a disc of `tensor_radius` texels: the dominant
    /// orientation of the structure tensor of the field (covered texels only).
    Tensor,
}

/// How Generate picks a stroke's colour.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "app", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum ColorSampling {
    /// The texel under the centre.
    #[default]
    Center,
    /// The mean of `color_samples` covered texels over the stroke's rectangle.
    Footprint,
}

/// How the paint pass samples the brush mask (a 128-texel mask drawn a few pixels wide).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "app", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum BrushFilter {
    /// The full-size mask, bilinear: its bristles alias, and shimmer as strokes move.
    Bilinear,
    /// Mipmaps, trilinear: no aliasing; the mip is chosen by the stroke's longer side, so
    /// the bristles blur along it. The default: as coherent as anisotropic on the default
    /// scene at about half its paint cost on llvmpipe (docs/ACCURACY.md).
    #[default]
    Trilinear,
    /// Mipmaps, anisotropic (up to 16 taps): no aliasing, and detail kept along the stroke.
    Anisotropic,
}

impl BrushFilter {
    /// Every filter, in the order of their samplers.
    pub const ALL: [BrushFilter; 3] = [
        BrushFilter::Bilinear,
        BrushFilter::Trilinear,
        BrushFilter::Anisotropic,
    ];
}

/// Formats of the G-buffer colour and direction attachments.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "app", derive(clap::ValueEnum))]
pub enum Precision {
    /// Rgba8Unorm colour, Rg16Float direction.
    #[default]
    #[serde(rename = "u8")]
    #[cfg_attr(feature = "app", value(name = "u8"))]
    U8,
    /// Rgba16Float colour, Rg16Float direction.
    #[serde(rename = "f16")]
    #[cfg_attr(feature = "app", value(name = "f16"))]
    F16,
    /// Rgba32Float colour, Rg32Float direction.
    #[serde(rename = "f32")]
    #[cfg_attr(feature = "app", value(name = "f32"))]
    F32,
}

impl Precision {
    /// The G-buffer colour attachment's format.
    pub fn color_format(self) -> wgpu::TextureFormat {
        match self {
            Precision::U8 => wgpu::TextureFormat::Rgba8Unorm,
            Precision::F16 => wgpu::TextureFormat::Rgba16Float,
            Precision::F32 => wgpu::TextureFormat::Rgba32Float,
        }
    }
    /// The G-buffer direction attachment's format.
    pub fn direction_format(self) -> wgpu::TextureFormat {
        match self {
            Precision::U8 | Precision::F16 => wgpu::TextureFormat::Rg16Float,
            Precision::F32 => wgpu::TextureFormat::Rg32Float,
        }
    }
}

/// The accuracy knobs (each has a measured price: `painterly bench accuracy`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Accuracy {
    /// How the direction is read.
    pub direction_sampling: DirectionSampling,
    /// Disc radius in texels of `tensor` sampling, and of the image source's gradient tensor.
    pub tensor_radius: u32,
    /// How a stroke's colour is picked.
    pub color_sampling: ColorSampling,
    /// Samples of `footprint` colour sampling, the centre included.
    pub color_samples: u32,
    /// G-buffer formats.
    pub precision: Precision,
    /// How the brush mask is sampled.
    pub brush_filter: BrushFilter,
}

impl Default for Accuracy {
    fn default() -> Self {
        Self {
            direction_sampling: DirectionSampling::Nearest,
            tensor_radius: 2,
            color_sampling: ColorSampling::Center,
            color_samples: 8,
            precision: Precision::U8,
            brush_filter: BrushFilter::Trilinear,
        }
    }
}

/// Largest accepted `tensor_radius` (a disc of 317 texels).
pub const MAX_TENSOR_RADIUS: u32 = 10;
/// Largest accepted `color_samples`.
pub const MAX_COLOR_SAMPLES: u32 = 64;

#[cfg(all(test, feature = "app"))]
mod tests {
    use super::*;

    #[test]
    fn effect_names_are_the_command_lines_and_round_trip() {
        for e in Effect::ALL {
            let clap_name = clap::ValueEnum::to_possible_value(&e).expect("every effect is listed");
            assert_eq!(clap_name.get_name(), e.name());
            assert_eq!(Effect::from_name(e.name()), Some(e));
        }
        assert_eq!(Effect::from_name("shadow"), None);
    }
}
