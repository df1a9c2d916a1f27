//! Accuracy metrics of a painted frame, computed on the CPU from what the frame read back:
//! - orientation error of strokes against a known direction field (degrees, modulo 180);
//! - coverage: object pixels no stroke covers, and stroke area that falls on the background;
//! - colour error: mean CIEDE2000 between the painted image and the Gooch image, both blurred
//!   at the stroke scale (in linear RGB), over the object.
//!
//! Each metric has a test on a synthetic case with a known answer (below).

use palette::color_difference::Ciede2000;
use palette::{FromColor, Lab, LinSrgb, Srgb};

use crate::frame::types::Stroke;
use crate::scene::brush::BrushMask;

/// Difference of two line angles (radians) modulo pi, in degrees within [0, 90].
pub fn line_angle_error_deg(a: f32, b: f32) -> f64 {
    let d = (a as f64 - b as f64).rem_euclid(std::f64::consts::PI);
    d.min(std::f64::consts::PI - d).to_degrees()
}

/// Angle error statistics, degrees.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AngleError {
    /// Mean.
    pub mean_deg: f64,
    /// 95th percentile.
    pub p95_deg: f64,
    /// Angles compared.
    pub count: usize,
}

/// Mean and 95th percentile of the line-angle error of `measured` against `truth` (radians).
pub fn orientation_error(measured: &[f32], truth: &[f32]) -> AngleError {
    let mut e: Vec<f64> = measured
        .iter()
        .zip(truth)
        .map(|(&m, &t)| line_angle_error_deg(m, t))
        .collect();
    if e.is_empty() {
        return AngleError::default();
    }
    e.sort_by(f64::total_cmp);
    let p95 = e[((e.len() as f64 * 0.95).ceil() as usize).clamp(1, e.len()) - 1];
    AngleError {
        mean_deg: e.iter().sum::<f64>() / e.len() as f64,
        p95_deg: p95,
        count: e.len(),
    }
}

/// Coverage of the object by strokes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Coverage {
    /// % of object pixels whose centre no stroke covers.
    pub gaps_pct: f64,
    /// % of all stroke footprint pixels (counted once per stroke) on the background.
    pub spill_pct: f64,
}

/// Whether the brush mask covers the point at stroke-local `(u, v)` in [0, 1]² (nearest texel,
/// coverage at least one half), as the paint pass maps the mask onto the quad.
fn mask_covers(mask: &BrushMask, u: f32, v: f32) -> bool {
    let x = ((u * mask.width as f32) as u32).min(mask.width - 1);
    let y = ((v * mask.height as f32) as u32).min(mask.height - 1);
    mask.texels[(y * mask.width + x) as usize] >= 128
}

/// A stroke's footprint: the pixel centres inside its quad where the brush mask covers.
pub fn footprint(s: &Stroke, mask: &BrushMask, width: u32, height: u32) -> Vec<(u32, u32)> {
    let (c, a) = (s.center, s.angle);
    let (hx, hy) = (s.half_size[0].max(1e-6), s.half_size[1].max(1e-6));
    let reach = hx.hypot(hy);
    let (x0, x1) = (
        (c[0] - reach).floor().max(0.0) as u32,
        ((c[0] + reach).ceil().max(0.0) as u32).min(width),
    );
    let (y0, y1) = (
        (c[1] - reach).floor().max(0.0) as u32,
        ((c[1] + reach).ceil().max(0.0) as u32).min(height),
    );
    let (along, across) = ([a.cos(), a.sin()], [-a.sin(), a.cos()]);
    let mut out = Vec::new();
    for y in y0..y1 {
        for x in x0..x1 {
            // The offset in the stroke's y-up frame.
            let d = [x as f32 + 0.5 - c[0], c[1] - (y as f32 + 0.5)];
            let lx = (d[0] * along[0] + d[1] * along[1]) / hx;
            let ly = (d[0] * across[0] + d[1] * across[1]) / hy;
            if lx.abs() <= 1.0
                && ly.abs() <= 1.0
                && mask_covers(mask, lx * 0.5 + 0.5, ly * 0.5 + 0.5)
            {
                out.push((x, y));
            }
        }
    }
    out
}

/// Gaps and spill of `strokes` over the object mask (`object[y * width + x]`).
pub fn coverage(
    strokes: &[Stroke],
    mask: &BrushMask,
    object: &[bool],
    width: u32,
    height: u32,
) -> Coverage {
    let mut covered = vec![false; object.len()];
    let (mut area, mut spill) = (0u64, 0u64);
    for s in strokes {
        for (x, y) in footprint(s, mask, width, height) {
            let i = (y * width + x) as usize;
            covered[i] = true;
            area += 1;
            spill += u64::from(!object[i]);
        }
    }
    let objects = object.iter().filter(|&&o| o).count();
    let gaps = object
        .iter()
        .zip(&covered)
        .filter(|&(&o, &c)| o && !c)
        .count();
    Coverage {
        gaps_pct: if objects == 0 {
            0.0
        } else {
            100.0 * gaps as f64 / objects as f64
        },
        spill_pct: if area == 0 {
            0.0
        } else {
            100.0 * spill as f64 / area as f64
        },
    }
}

/// An RGB image as f32 channels, sRGB-encoded (as the textures and PNGs hold colour).
pub struct RgbImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major pixels.
    pub pixels: Vec<[f32; 3]>,
}

impl RgbImage {
    /// An 8-bit picture as 0..1 values (alpha dropped).
    pub fn from_rgba8(img: &image::RgbaImage) -> Self {
        Self {
            width: img.width(),
            height: img.height(),
            pixels: img
                .pixels()
                .map(|p| [0, 1, 2].map(|k| p.0[k] as f32 / 255.0))
                .collect(),
        }
    }

    /// Blurred in linear RGB with a Gaussian of `sigma` pixels (`image`'s box approximation).
    fn blurred_linear(&self, sigma: f32) -> Vec<[f32; 3]> {
        let linear: Vec<f32> = self
            .pixels
            .iter()
            .flat_map(|p| {
                let l: LinSrgb<f32> = Srgb::new(p[0], p[1], p[2]).into_linear();
                [l.red, l.green, l.blue]
            })
            .collect();
        let img = image::Rgb32FImage::from_raw(self.width, self.height, linear)
            .expect("pixel count matches the size");
        let out = if sigma > 0.0 {
            image::imageops::fast_blur(&img, sigma)
        } else {
            img
        };
        out.pixels().map(|p| p.0).collect()
    }
}

fn lab(linear: [f32; 3]) -> Lab {
    Lab::from_color(LinSrgb::new(linear[0], linear[1], linear[2]))
}

/// Mean CIEDE2000 (D65) over the pixels where `mask` holds, between `a` and `b` after both are
/// blurred at `sigma` pixels.
pub fn delta_e2000(a: &RgbImage, b: &RgbImage, mask: &[bool], sigma: f32) -> f64 {
    assert_eq!((a.width, a.height), (b.width, b.height), "image sizes");
    let (ba, bb) = (a.blurred_linear(sigma), b.blurred_linear(sigma));
    let (mut sum, mut n) = (0.0f64, 0usize);
    for i in (0..mask.len()).filter(|&i| mask[i]) {
        sum += lab(ba[i]).difference(lab(bb[i])) as f64;
        n += 1;
    }
    if n == 0 { 0.0 } else { sum / n as f64 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_field_rotated_by_ten_degrees_has_ten_degrees_of_error() {
        let truth: Vec<f32> = (0..360).map(|i| (i as f32).to_radians()).collect();
        let rotated: Vec<f32> = truth.iter().map(|t| t + 10f32.to_radians()).collect();
        let e = orientation_error(&rotated, &truth);
        assert!(
            (e.mean_deg - 10.0).abs() < 1e-3 && (e.p95_deg - 10.0).abs() < 1e-3,
            "{e:?}"
        );
        // A line is its opposite: 190 degrees off is 10 degrees off.
        let flipped: Vec<f32> = truth.iter().map(|t| t + 190f32.to_radians()).collect();
        let e = orientation_error(&flipped, &truth);
        assert!((e.mean_deg - 10.0).abs() < 1e-3, "{e:?}");
        // 19 of 20 strokes exact and one at 80 degrees: mean 4, p95 0 (the 95th is exact).
        let mut m = vec![0.0f32; 20];
        m[7] = 80f32.to_radians();
        let e = orientation_error(&m, &[0.0; 20]);
        assert!((e.mean_deg - 4.0).abs() < 1e-4 && e.p95_deg < 1e-6, "{e:?}");
    }

    fn full_mask() -> BrushMask {
        BrushMask {
            width: 8,
            height: 8,
            texels: vec![255; 64],
        }
    }

    #[test]
    fn a_stroke_half_on_the_object_spills_half_and_leaves_half_uncovered() {
        // 20 x 20 image, object = the left half (200 pixels); one stroke covering columns
        // 5..15 of every row: 100 of its 200 pixels on the object.
        let object: Vec<bool> = (0..400).map(|i| i % 20 < 10).collect();
        let s = Stroke {
            center: [10.0, 10.0],
            half_size: [5.0, 10.0],
            ..Default::default()
        };
        let fp = footprint(&s, &full_mask(), 20, 20);
        assert_eq!(fp.len(), 200);
        let c = coverage(&[s], &full_mask(), &object, 20, 20);
        assert!(
            (c.spill_pct - 50.0).abs() < 1e-9 && (c.gaps_pct - 50.0).abs() < 1e-9,
            "{c:?}"
        );
        // Turned by 90 degrees, the same stroke covers rows 5..15 of every column.
        let turned = Stroke {
            angle: std::f32::consts::FRAC_PI_2,
            ..s
        };
        let fp = footprint(&turned, &full_mask(), 20, 20);
        assert!(fp.iter().all(|&(_, y)| (5..15).contains(&y)) && fp.len() == 200);
        // An empty mask covers nothing.
        let empty = BrushMask {
            width: 8,
            height: 8,
            texels: vec![0; 64],
        };
        assert_eq!(coverage(&[s], &empty, &object, 20, 20).gaps_pct, 100.0);
    }

    /// sRGB encoding of a neutral grey of CIE lightness `l` (Y = ((L + 16) / 116)^3 for L > 8).
    fn grey(l: f64) -> [f32; 3] {
        let y = ((l + 16.0) / 116.0).powi(3);
        let v = if y <= 0.0031308 {
            12.92 * y
        } else {
            1.055 * y.powf(1.0 / 2.4) - 0.055
        };
        [v as f32; 3]
    }

    fn uniform(c: [f32; 3]) -> RgbImage {
        RgbImage {
            width: 16,
            height: 16,
            pixels: vec![c; 256],
        }
    }

    #[test]
    fn a_lightness_step_has_the_ciede2000_of_the_formula() {
        // Pure lightness difference: dE00 = dL / S_L, S_L = 1 + 0.015 (L - 50)^2 / sqrt(20 + (L - 50)^2)
        // at the mean lightness L (Sharma, Wu and Dalal 2005, eq. 10-17).
        let (l1, l2) = (50.0, 55.0);
        let lm: f64 = 0.5 * (l1 + l2);
        let sl = 1.0 + 0.015 * (lm - 50.0).powi(2) / (20.0 + (lm - 50.0).powi(2)).sqrt();
        let expected = (l2 - l1) / sl;
        let mask = vec![true; 256];
        let e = delta_e2000(&uniform(grey(l1)), &uniform(grey(l2)), &mask, 3.0);
        assert!((e - expected).abs() < 0.01, "{e} vs {expected}");
        assert!(delta_e2000(&uniform(grey(l1)), &uniform(grey(l1)), &mask, 3.0) < 1e-6);
    }

    #[test]
    fn blurring_at_the_stroke_scale_averages_fine_detail_in_linear_light() {
        // A checkerboard of black and white against the grey of their linear mean (0.5, sRGB
        // 0.7354): equal after a blur wider than the checks, far apart without one.
        let mut board = uniform([0.0; 3]);
        for (i, p) in board.pixels.iter_mut().enumerate() {
            if (i % 16 + i / 16) % 2 == 0 {
                *p = [1.0; 3];
            }
        }
        let mid = uniform([0.735_357; 3]);
        let mut mask = vec![false; 256];
        for y in 4..12 {
            for x in 4..12 {
                mask[y * 16 + x] = true;
            }
        }
        assert!(delta_e2000(&board, &mid, &mask, 3.0) < 0.5);
        assert!(delta_e2000(&board, &mid, &mask, 0.0) > 20.0);
    }
}
