//! Brush masks: coverage in [0, 1] over the stroke's quad (u along the stroke, v across it).
//! Three are generated here; a user PNG can be used instead.

use std::path::{Path, PathBuf};

use crate::cpu::hash::{pcg, unit_float};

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

impl BrushKind {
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
    fn names_and_files_parse() {
        assert_eq!("flat".parse::<BrushKind>().unwrap(), BrushKind::Flat);
        assert!(matches!(
            "my.PNG".parse::<BrushKind>().unwrap(),
            BrushKind::File(_)
        ));
        assert!("oil".parse::<BrushKind>().unwrap_err().contains("bristle"));
    }
}
