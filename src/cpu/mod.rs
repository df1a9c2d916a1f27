//! CPU twins of the compute passes, written loop for loop like their shaders and taking their
//! inputs in binding order. They are the independent check of the GPU (tests compare the two),
//! not a second renderer.

pub mod compact;
pub mod generate;
/// The PCG hash, at the crate's ground floor (`crate::hash`): the CPU twins and the scene's
/// seeds, brushes and canvas share it.
pub use crate::hash;
pub mod mips;
pub mod surface;

use crate::frame::types::{DrawArgs, ObjectStyle, Stroke, StrokeParams};
use crate::settings::effects::GenerateVariant;

/// The G-buffer as Generate reads it, read back from the GPU.
#[derive(Clone, Debug, PartialEq)]
pub struct GBufferImages {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Gooch colour with coverage in alpha, as the texture holds it (8-bit texels as k / 255).
    pub color: Vec<[f32; 4]>,
    /// Doubled-angle direction times confidence (half floats widened); empty when the frame
    /// writes no direction.
    pub direction: Vec<[f32; 2]>,
    /// Depth-buffer values in [0, 1].
    pub depth: Vec<f32>,
    /// Each texel's object id (0 the background); empty when the frame writes none (a frame
    /// of one object).
    pub object: Vec<u32>,
    /// The colour's mip levels past the first (a layered frame; else empty), as stored.
    pub mips: Vec<MipImage>,
    /// Each texel's painted maps (density, size, opacity and colour-variance scales, 8-bit
    /// texels as k / 255); empty when the frame writes none (all but a screen-anchor frame
    /// with painted maps).
    pub painted: Vec<[f32; 4]>,
}

/// One mip level of the G-buffer colour.
#[derive(Clone, Debug, PartialEq)]
pub struct MipImage {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Coverage-weighted colour and coverage, row-major.
    pub texels: Vec<[f32; 4]>,
}

impl GBufferImages {
    /// Texel `(x, y)` of mip `level` (0: the full size).
    pub fn texel_at_level(&self, (x, y): (u32, u32), level: u32) -> [f32; 4] {
        if level == 0 {
            return self.color[self.index(x, y)];
        }
        let m = &self.mips[level as usize - 1];
        m.texels[(y * m.width + x) as usize]
    }

    /// Width and height in texels of mip `level` (0: the full size).
    pub fn level_size(&self, level: u32) -> (u32, u32) {
        match level {
            0 => (self.width, self.height),
            k => {
                let m = &self.mips[k as usize - 1];
                (m.width, m.height)
            }
        }
    }
}

impl GBufferImages {
    /// Row-major index of texel `(x, y)`.
    pub fn index(&self, x: u32, y: u32) -> usize {
        (y * self.width + x) as usize
    }
}

/// Generate count, Compact, Generate emit: the instance buffer's contents and the draw arguments.
/// `styles` is the styles buffer (each object's, by id - 1), read by variants with object ids.
pub fn strokes(
    params: &StrokeParams,
    variant: &GenerateVariant,
    gbuffer: &GBufferImages,
    styles: &[ObjectStyle],
) -> (Vec<Stroke>, DrawArgs) {
    let counts = generate::count(params, variant, gbuffer, styles);
    let (offsets, args) = compact::scan(params, &counts);
    let strokes = generate::emit(
        params,
        variant,
        gbuffer,
        styles,
        &offsets,
        args.instance_count,
    );
    (strokes, args)
}
