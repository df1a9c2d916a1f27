//! The painting's support: a procedural, tileable canvas weave (the `canvas` effect). The paint
//! pass samples it one texel per pixel, tiled over the frame, and lets it thin each stroke's
//! paint and darken it in the weave's valleys.

use crate::hash::{pcg, unit_float};

/// Threads across the canvas texture (each way) at the default size.
const THREADS: u32 = 64;

/// A canvas height field in [0, 1] (1: the top of a thread), one byte per texel, row-major;
/// square, `size` texels a side.
#[derive(Clone, Debug, PartialEq)]
pub struct CanvasTexture {
    /// Side in texels (the frame repeats it every `size` pixels).
    pub size: u32,
    /// Heights, one byte per texel.
    pub texels: Vec<u8>,
}

impl CanvasTexture {
    /// A plain weave of `size` x `size` texels (at least 1): warp and weft threads of
    /// `size / 64` texels (at least 1) passing over and under each other in a checker, each
    /// thread a rounded profile, each crossing a little thicker or thinner (a hash of `seed`
    /// and the crossing). Tiles seamlessly where `size` is a multiple of twice the thread
    /// width; a 1x1 canvas is flat.
    pub fn weave(size: u32, seed: u32) -> Self {
        let size = size.max(1);
        if size == 1 {
            return Self {
                size,
                texels: vec![255],
            };
        }
        let t = (size / THREADS).max(1);
        let mut texels = Vec::with_capacity((size * size) as usize);
        for y in 0..size {
            for x in 0..size {
                let (tx, ty) = (x / t, y / t);
                // The thread on top at this crossing, and where across it the texel lies.
                let warp_on_top = (tx + ty) % 2 == 0;
                let across = if warp_on_top { x % t } else { y % t };
                let profile = (std::f32::consts::PI * (across as f32 + 0.5) / t as f32).sin();
                let h = pcg(seed ^ pcg(tx.wrapping_mul(7919) ^ pcg(ty)));
                let thickness = 0.8 + 0.2 * unit_float(h);
                let v = (0.15 + 0.85 * profile * thickness).clamp(0.0, 1.0);
                texels.push((v * 255.0).round() as u8);
            }
        }
        Self { size, texels }
    }

    /// The mean height (how much paint the canvas takes on average).
    pub fn mean(&self) -> f32 {
        self.texels.iter().map(|&v| v as f32).sum::<f32>() / (255.0 * self.texels.len() as f32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_weave_tiles_and_has_relief() {
        let c = CanvasTexture::weave(256, 1);
        assert_eq!(c.texels.len(), 256 * 256);
        let (lo, hi) = (
            *c.texels.iter().min().unwrap(),
            *c.texels.iter().max().unwrap(),
        );
        assert!(lo < 120 && hi > 220, "relief {lo}..{hi}");
        // Over and under: at a crossing of warp on top the profile runs along x, of weft
        // along y (texels 0..4 of the first crossing rise and fall across x).
        let row: Vec<u8> = (0..4).map(|x| c.texels[x]).collect();
        assert!(row[1] > row[0] && row[2] > row[3], "{row:?}");
        assert_eq!(CanvasTexture::weave(256, 1), c, "deterministic");
    }

    #[test]
    fn a_one_texel_canvas_is_flat() {
        let c = CanvasTexture::weave(1, 7);
        assert_eq!(c.texels, vec![255]);
        assert_eq!(c.mean(), 1.0);
        assert_eq!(CanvasTexture::weave(0, 7).size, 1);
    }
}
