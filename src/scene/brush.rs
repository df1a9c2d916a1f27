//! Brush masks: coverage in [0, 1] over the stroke's quad (u along the stroke, v across it).
//! Three are generated here; a user PNG can be used instead.

use std::path::{Path, PathBuf};

use crate::hash::{pcg, unit_float};

/// Side of the generated brush masks in texels.
pub const BRUSH_SIZE: u32 = 128;

/// A brush by name or file.
#[derive(Clone, Debug, PartialEq)]
pub enum BrushKind {
    /// Parallel bristle streaks with ragged, tapered ends.
    Bristle,
    /// A flat brush: a soft rounded rectangle.
    Flat,
    /// Droplets scattered in an ellipse.
    Splatter,
    /// A PNG: its alpha channel if it has transparency, else its luminance (white paints).
    File(PathBuf),
}

impl std::str::FromStr for BrushKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Ok(match s {
            "bristle" => BrushKind::Bristle,
            "flat" => BrushKind::Flat,
            "splatter" => BrushKind::Splatter,
            path if path.to_ascii_lowercase().ends_with(".png") => {
                BrushKind::File(PathBuf::from(path))
            }
            other => {
                return Err(format!(
                    "unknown brush '{other}': use bristle, flat, splatter or a .png file"
                ));
            }
        })
    }
}

/// A single-channel coverage mask.
#[derive(Clone, Debug, PartialEq)]
pub struct BrushMask {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Coverage, one byte per texel, row-major.
    pub texels: Vec<u8>,
}

/// Why a brush image cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum BrushError {
    #[error("brush {path}: cannot be read as an image: {reason}")]
    /// The file cannot be read as an image.
    Unreadable {
        /// The file.
        path: String,
        /// What went wrong.
        reason: String,
    },
    /// Nothing to draw or read.
    #[error("brush {path}: the image is empty ({width}x{height})")]
    Empty {
        /// The file.
        path: String,
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
    },
}

impl BrushMask {
    /// The mask and its mipmaps down to 1x1, each level a 2x2 box filter of the one above
    /// (an odd side folds its last texel into the previous one's average). Strokes are drawn
    /// 5 to 20 px wide from a 128-texel mask: sampled without mipmaps, the bristles alias, and
    /// the aliasing changes with every sub-pixel move of a stroke, so a still model's strokes
    /// shimmer as it turns.
    pub fn mip_chain(&self) -> Vec<BrushMask> {
        let mut levels = vec![self.clone()];
        while let Some(last) = levels.last() {
            if last.width == 1 && last.height == 1 {
                break;
            }
            let next = last.half();
            levels.push(next);
        }
        levels
    }

    /// This mask at `width` x `height` (itself where it has that size): bilinear, texel
    /// centres to texel centres, edges clamped.
    pub fn resized(&self, width: u32, height: u32) -> BrushMask {
        if (width, height) == (self.width, self.height) {
            return self.clone();
        }
        let at = |x: i64, y: i64| {
            let x = x.clamp(0, self.width as i64 - 1) as u32;
            let y = y.clamp(0, self.height as i64 - 1) as u32;
            self.texels[(y * self.width + x) as usize] as f32
        };
        let mut texels = Vec::with_capacity((width * height) as usize);
        for y in 0..height {
            let sy = (y as f32 + 0.5) * self.height as f32 / height as f32 - 0.5;
            for x in 0..width {
                let sx = (x as f32 + 0.5) * self.width as f32 / width as f32 - 0.5;
                let (x0, y0) = (sx.floor(), sy.floor());
                let (fx, fy) = (sx - x0, sy - y0);
                let (x0, y0) = (x0 as i64, y0 as i64);
                let top = at(x0, y0) * (1.0 - fx) + at(x0 + 1, y0) * fx;
                let bottom = at(x0, y0 + 1) * (1.0 - fx) + at(x0 + 1, y0 + 1) * fx;
                texels.push((top * (1.0 - fy) + bottom * fy).round().clamp(0.0, 255.0) as u8);
            }
        }
        BrushMask {
            width,
            height,
            texels,
        }
    }

    /// The next mip level: each texel the mean of the 2x2 (or, on an odd edge, 2x3, 3x2 or
    /// 3x3) block above it.
    fn half(&self) -> BrushMask {
        let (w, h) = ((self.width / 2).max(1), (self.height / 2).max(1));
        // Source texels [lo, hi) that map to destination texel i of n along a side of `side`.
        let span = |i: u32, n: u32, side: u32| {
            let lo = (i * side / n).min(side - 1);
            let hi = if i + 1 == n {
                side
            } else {
                ((i + 1) * side / n).max(lo + 1)
            };
            (lo, hi)
        };
        let mut texels = Vec::with_capacity((w * h) as usize);
        for y in 0..h {
            let (y0, y1) = span(y, h, self.height);
            for x in 0..w {
                let (x0, x1) = span(x, w, self.width);
                let mut sum = 0u32;
                for sy in y0..y1 {
                    for sx in x0..x1 {
                        sum += self.texels[(sy * self.width + sx) as usize] as u32;
                    }
                }
                let n = (y1 - y0) * (x1 - x0);
                texels.push(((sum + n / 2) / n) as u8);
            }
        }
        BrushMask {
            width: w,
            height: h,
            texels,
        }
    }
}

impl BrushKind {
    /// Its name as a style or the command line gives it: `bristle`, `flat`, `splatter` or
    /// the file's path.
    pub fn name(&self) -> String {
        match self {
            BrushKind::Bristle => "bristle".to_string(),
            BrushKind::Flat => "flat".to_string(),
            BrushKind::Splatter => "splatter".to_string(),
            BrushKind::File(p) => p.display().to_string(),
        }
    }

    /// The brush's mask (procedural, or read from its file).
    pub fn mask(&self) -> Result<BrushMask, BrushError> {
        match self {
            BrushKind::Bristle => Ok(generate(bristle)),
            BrushKind::Flat => Ok(generate(flat)),
            BrushKind::Splatter => Ok(generate(splatter)),
            BrushKind::File(path) => load(path),
        }
    }
}

fn generate(f: fn(f32, f32) -> f32) -> BrushMask {
    let n = BRUSH_SIZE;
    let texels = (0..n * n)
        .map(|i| {
            let (x, y) = (i % n, i / n);
            let (u, v) = (
                (x as f32 + 0.5) / n as f32 * 2.0 - 1.0,
                (y as f32 + 0.5) / n as f32 * 2.0 - 1.0,
            );
            (f(u, v).clamp(0.0, 1.0) * 255.0).round() as u8
        })
        .collect();
    BrushMask {
        width: n,
        height: n,
        texels,
    }
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Bristles: 24 streaks across v, each with its own density and ragged end along u.
fn bristle(u: f32, v: f32) -> f32 {
    let streaks = 24.0;
    let k = (((v + 1.0) * 0.5 * streaks).floor()).clamp(0.0, streaks - 1.0) as u32;
    let h = pcg(k + 17);
    let density = 0.55 + 0.45 * unit_float(h);
    let end = 0.75 + 0.25 * unit_float(pcg(h));
    let start = 0.75 + 0.25 * unit_float(pcg(pcg(h)));
    let along = smoothstep(-start, -start + 0.25, u) * (1.0 - smoothstep(end - 0.3, end, u));
    let across = 1.0 - smoothstep(0.8, 1.0, v.abs());
    density * along * across
}

/// A flat brush: a rounded rectangle with a soft edge.
fn flat(u: f32, v: f32) -> f32 {
    let (du, dv) = ((u.abs() - 0.7).max(0.0), (v.abs() - 0.6).max(0.0));
    let d = (du * du + dv * dv).sqrt();
    1.0 - smoothstep(0.15, 0.3, d)
}

/// Splatter: 40 droplets of random size placed in the unit ellipse.
fn splatter(u: f32, v: f32) -> f32 {
    let mut a: f32 = 0.0;
    for k in 0..40u32 {
        let h = pcg(k * 3 + 101);
        let r = unit_float(h).sqrt() * 0.8;
        let t = unit_float(pcg(h)) * std::f32::consts::TAU;
        let size = 0.06 + 0.16 * unit_float(pcg(pcg(h)));
        let (cu, cv) = (r * t.cos(), r * t.sin());
        let d = ((u - cu).powi(2) + (v - cv).powi(2)).sqrt();
        a = a.max(1.0 - smoothstep(size * 0.7, size, d));
    }
    a
}

fn load(path: &Path) -> Result<BrushMask, BrushError> {
    let shown = path.display().to_string();
    let img = image::open(path).map_err(|e| BrushError::Unreadable {
        path: shown.clone(),
        reason: e.to_string(),
    })?;
    let (width, height) = (img.width(), img.height());
    if width == 0 || height == 0 {
        return Err(BrushError::Empty {
            path: shown,
            width,
            height,
        });
    }
    let rgba = img.to_rgba8();
    let has_alpha = rgba.pixels().any(|p| p[3] < 255);
    let texels = rgba
        .pixels()
        .map(|p| {
            if has_alpha {
                p[3]
            } else {
                ((p[0] as u32 * 54 + p[1] as u32 * 183 + p[2] as u32 * 19) / 256) as u8
            }
        })
        .collect();
    Ok(BrushMask {
        width,
        height,
        texels,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The share of its quad a mask level paints: the bounds of its nonzero texels, half a
    /// texel wider each way (bilinear filtering reaches that far), clamped to the quad.
    fn footprint(m: &BrushMask) -> f64 {
        let (w, h) = (m.width as usize, m.height as usize);
        let (mut x0, mut x1, mut y0, mut y1) = (w, 0, h, 0);
        for (i, _) in m.texels.iter().enumerate().filter(|(_, t)| **t > 0) {
            (x0, x1, y0, y1) = (x0.min(i % w), x1.max(i % w), y0.min(i / w), y1.max(i / w));
        }
        let span = |lo: usize, hi: usize, n: usize| {
            ((hi + 1) as f64 + 0.5).min(n as f64) - (lo as f64 - 0.5).max(0.0)
        };
        span(x0, x1, w) * span(y0, y1, h) / (w * h) as f64
    }

    /// docs/PERFORMANCE.md's "Quads fitted to the brush": the built-in masks fill their quads
    /// at the mip levels the default frame's strokes sample (3 and 4), so a quad trimmed to
    /// the mask would paint every fragment it paints today.
    #[test]
    fn the_built_in_masks_fill_their_quads_where_strokes_sample_them() {
        for kind in [BrushKind::Bristle, BrushKind::Flat, BrushKind::Splatter] {
            let chain = kind.mask().unwrap().mip_chain();
            let shares: Vec<String> = chain[..6]
                .iter()
                .map(|m| format!("{:.1} %", 100.0 * footprint(m)))
                .collect();
            println!("{kind:?}: footprint at levels 0-5 {}", shares.join(", "));
            assert_eq!(footprint(&chain[4]), 1.0, "{kind:?} at level 4");
        }
        // Trimming at a threshold instead would cut paint: the bristle mask's level 4 has
        // faint but nonzero edge columns.
        let l4 = &BrushKind::Bristle.mask().unwrap().mip_chain()[4];
        let w = l4.width as usize;
        let edge: Vec<u8> = (0..l4.height as usize)
            .flat_map(|y| [l4.texels[y * w], l4.texels[y * w + w - 1]])
            .collect();
        println!(
            "bristle level 4 edge columns: {}..{} of 255",
            edge.iter().min().unwrap(),
            edge.iter().max().unwrap()
        );
        assert!(edge.iter().all(|&t| t > 0));
    }

    #[test]
    fn generated_brushes_have_paint_and_clear_edges() {
        for kind in [BrushKind::Bristle, BrushKind::Flat, BrushKind::Splatter] {
            let m = kind.mask().unwrap();
            assert_eq!(m.texels.len(), (m.width * m.height) as usize);
            let mean =
                m.texels.iter().map(|&t| t as f32).sum::<f32>() / m.texels.len() as f32 / 255.0;
            assert!(mean > 0.15 && mean < 0.9, "{kind:?} mean coverage {mean}");
            // The corner texel is outside every brush.
            assert!(m.texels[0] < 16, "{kind:?} corner {}", m.texels[0]);
        }
    }

    #[test]
    fn mip_chains_keep_the_mean_and_end_at_one_texel() {
        // Odd sides: a constant mask stays constant down to one texel.
        let odd = BrushMask {
            width: 5,
            height: 3,
            texels: vec![77; 15],
        };
        let chain = odd.mip_chain();
        assert_eq!(
            chain
                .iter()
                .map(|m| (m.width, m.height))
                .collect::<Vec<_>>(),
            [(5, 3), (2, 1), (1, 1)]
        );
        assert!(chain.iter().all(|m| m.texels.iter().all(|&t| t == 77)));
        // A power-of-two brush keeps its mean coverage at every level (up to rounding).
        let chain = BrushKind::Bristle.mask().unwrap().mip_chain();
        assert_eq!(chain.len(), 8);
        let mean =
            |m: &BrushMask| m.texels.iter().map(|&t| t as f64).sum::<f64>() / m.texels.len() as f64;
        for m in &chain {
            assert_eq!(m.texels.len(), (m.width * m.height) as usize);
            assert!(
                (mean(m) - mean(&chain[0])).abs() < 2.0,
                "{}: {}",
                m.width,
                mean(m)
            );
        }
        // The 2x2 blocks of a checkerboard average to grey.
        let checker = BrushMask {
            width: 4,
            height: 4,
            texels: (0..16)
                .map(|i| if (i % 4 + i / 4) % 2 == 0 { 255 } else { 0 })
                .collect(),
        };
        assert_eq!(checker.mip_chain()[1].texels, vec![128; 4]);
    }

    #[test]
    fn names_and_files_parse() {
        assert_eq!("flat".parse::<BrushKind>().unwrap(), BrushKind::Flat);
        assert!(matches!(
            "my.PNG".parse::<BrushKind>().unwrap(),
            BrushKind::File(_)
        ));
        assert!("oil".parse::<BrushKind>().unwrap_err().contains("bristle"));
    }
}
