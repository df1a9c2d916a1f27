//! CPU twin of `shaders/mips.wgsl`: the next colour mip level, each texel the coverage-weighted
//! mean colour of the 2x2 block above it (texels past an odd edge left out) and its coverage.

use super::MipImage;

/// The level below `above` (`(w / 2).max(1)` x `(h / 2).max(1)`), before the texture's own
/// rounding (8-bit formats store each value to the nearest 1/255).
pub fn next_level(above: &MipImage) -> MipImage {
    let (w, h) = ((above.width / 2).max(1), (above.height / 2).max(1));
    let mut texels = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let (mut sum, mut coverage, mut n) = ([0.0f32; 3], 0.0f32, 0.0f32);
            for k in 0..4 {
                let (tx, ty) = (2 * x + (k & 1), 2 * y + (k >> 1));
                if tx < above.width && ty < above.height {
                    let t = above.texels[(ty * above.width + tx) as usize];
                    for c in 0..3 {
                        sum[c] += t[c] * t[3];
                    }
                    coverage += t[3];
                    n += 1.0;
                }
            }
            let rgb = if coverage > 0.0 {
                sum.map(|v| v / coverage)
            } else {
                [0.0; 3]
            };
            texels.push([rgb[0], rgb[1], rgb[2], coverage / n.max(1.0)]);
        }
    }
    MipImage {
        width: w,
        height: h,
        texels,
    }
}
