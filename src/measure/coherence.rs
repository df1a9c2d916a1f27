//! Temporal coherence between consecutive frames of a sequence, from what the frames read back:
//!
//! 1. **Motion-compensated difference**: for each object pixel of the later frame, the surface
//!    point under it (unprojected from its depth) is projected into the earlier frame; where it
//!    is visible there (on the object, at the same depth), the earlier picture is sampled there
//!    (bilinear) and compared. The mean absolute difference, in 8-bit levels averaged over RGB.
//!    A renderer whose strokes stick to the surface scores near 0; strokes that stay put on the
//!    screen while the surface moves under them (the "shower door") score high.
//! 2. **Stroke persistence**: for each stroke of the earlier frame whose surface point is still
//!    visible in the later one, whether the later frame has a stroke with the same id within
//!    `tolerance` pixels of where the surface carried that point. The share, in per cent. A
//!    stroke's surface point is its centre at its own view depth ([`Stroke::depth`]: a
//!    surface-anchored stroke's seed, exactly), not the depth buffer's surface under its centre,
//!    which at a fold or a silhouette can be another surface than the stroke's.
//!
//! The motion field is [`crate::motion`]'s: exact for a rigid scene and a moving camera (the
//! two cameras' projections of the depth buffer, no optical flow), and the surface's own
//! motion for a posed frame ([`FrameData::with_pose`]).

use crate::frame::types::Stroke;
pub use crate::motion::{DEPTH_TOLERANCE, FrameData};
use crate::scene::camera::unproject;
use glam::Vec3;
/// What the metrics carry besides the motion field: a stroke's own point, and the field as a
/// closure.
impl FrameData {
    /// Where stroke `s` of this frame's surface point is at the time of `other`: its centre at its
    /// own view depth in a rigid scene (the depth buffer's point where it has none: a screen
    /// stroke without the depth scale), the posed mesh's point under its centre otherwise.
    pub(crate) fn stroke_carried(&self, s: &Stroke, other: &FrameData) -> Option<Vec3> {
        let [x, y] = s.center;
        if self.pose.is_some() || !(s.depth > 0.0 && s.depth.is_finite()) || !self.inside([x, y]) {
            return self.carried(x, y, other);
        }
        let d = self.depth_range.buffer(s.depth);
        Some(unproject(&self.inv_view_proj, self.viewport(), x, y, d))
    }

    /// The motion field from this frame back to `earlier`: where the surface under each pixel
    /// of this frame was in `earlier`, if it was visible there.
    pub(crate) fn from(&self, earlier: &FrameData) -> impl Fn(u32, u32) -> Option<[f32; 2]> {
        move |x, y| earlier.visible_at(self.carried(x as f32 + 0.5, y as f32 + 0.5, earlier)?)
    }
}

/// Bilinear sample of an RGBA8 image at pixel position `(x, y)` (texel centres at +0.5), RGB.
fn bilinear(img: &image::RgbaImage, x: f32, y: f32) -> [f32; 3] {
    let (w, h) = (img.width() as i64, img.height() as i64);
    let (qx, qy) = (x - 0.5, y - 0.5);
    let (x0, y0) = (qx.floor() as i64, qy.floor() as i64);
    let (fx, fy) = (qx - qx.floor(), qy - qy.floor());
    let mut out = [0.0f32; 3];
    for (dx, dy, wgt) in [
        (0, 0, (1.0 - fx) * (1.0 - fy)),
        (1, 0, fx * (1.0 - fy)),
        (0, 1, (1.0 - fx) * fy),
        (1, 1, fx * fy),
    ] {
        let px = img.get_pixel(
            (x0 + dx).clamp(0, w - 1) as u32,
            (y0 + dy).clamp(0, h - 1) as u32,
        );
        for (o, &c) in out.iter_mut().zip(&px.0[..3]) {
            *o += wgt * c as f32;
        }
    }
    out
}

/// Mean absolute difference (8-bit levels, mean over RGB) between `later` at each masked pixel
/// and `earlier` sampled where `warp` sends that pixel (None: not visible there, skipped).
/// Returns the mean and the number of pixels compared.
pub fn warped_difference(
    earlier: &image::RgbaImage,
    later: &image::RgbaImage,
    mask: &[bool],
    warp: impl Fn(u32, u32) -> Option<[f32; 2]>,
) -> (f64, usize) {
    let (sum, n) = per_pixel(earlier, later, mask, warp)
        .filter_map(|(_, _, d)| d)
        .fold((0.0f64, 0usize), |(s, n), d| (s + d as f64, n + 1));
    (if n == 0 { 0.0 } else { sum / n as f64 }, n)
}

/// The warping error (Lai et al., ECCV 2018) with the exact motion: the mean over the masked
/// pixels of `later` visible in `earlier` of the squared distance between the two frames' RGB
/// (each channel 0..1), `earlier` sampled where `warp` sends the pixel; occluded and newly
/// visible pixels (`warp` None) are masked out. Returns the error and the pixels compared.
pub fn warping_error(
    earlier: &image::RgbaImage,
    later: &image::RgbaImage,
    mask: &[bool],
    warp: impl Fn(u32, u32) -> Option<[f32; 2]>,
) -> (f64, usize) {
    let (mut sum, mut n) = (0.0f64, 0usize);
    for (x, y, p) in later.enumerate_pixels() {
        if !mask[(y * later.width() + x) as usize] {
            continue;
        }
        let Some([ex, ey]) = warp(x, y) else {
            continue;
        };
        let e = bilinear(earlier, ex, ey);
        let d2: f32 = (0..3)
            .map(|k| ((p.0[k] as f32 - e[k]) / 255.0).powi(2))
            .sum();
        sum += d2 as f64;
        n += 1;
    }
    (if n == 0 { 0.0 } else { sum / n as f64 }, n)
}

/// The per-pixel difference of [`warped_difference`]: None off the mask or where not visible.
fn per_pixel<'a>(
    earlier: &'a image::RgbaImage,
    later: &'a image::RgbaImage,
    mask: &'a [bool],
    warp: impl Fn(u32, u32) -> Option<[f32; 2]> + 'a,
) -> impl Iterator<Item = (u32, u32, Option<f32>)> + 'a {
    later.enumerate_pixels().map(move |(x, y, p)| {
        if !mask[(y * later.width() + x) as usize] {
            return (x, y, None);
        }
        let d = warp(x, y).map(|[ex, ey]| {
            let e = bilinear(earlier, ex, ey);
            (0..3).map(|k| (p.0[k] as f32 - e[k]).abs()).sum::<f32>() / 3.0
        });
        (x, y, d)
    })
}

/// The motion-compensated difference between two frames as a picture: black where equal,
/// brighter with the difference (x16), blue where the later frame's surface was not visible in
/// the earlier one, the background white.
pub fn difference_map(a: &FrameData, b: &FrameData) -> image::RgbaImage {
    let mut out =
        image::RgbaImage::from_pixel(b.width, b.height, image::Rgba([255, 255, 255, 255]));
    for (x, y, d) in per_pixel(&a.image, &b.image, &b.object, b.from(a)) {
        let i = (y * b.width + x) as usize;
        if !b.object[i] {
            continue;
        }
        let c = match d {
            Some(d) => {
                let v = (d * 16.0).min(255.0) as u8;
                [v, v, v, 255]
            }
            None => [40, 80, 200, 255],
        };
        out.put_pixel(x, y, image::Rgba(c));
    }
    out
}

/// Share (%) of `earlier` strokes that `later` keeps: the same id within `tolerance` pixels of
/// where `carry` moves the stroke (None: the surface point left the view or was hidden,
/// the stroke is not counted). Returns the share and the number of strokes counted; with none
/// counted (no strokes read back, as for the vertex pipeline), the share is NaN.
pub fn persistence(
    earlier: &[Stroke],
    later: &[Stroke],
    carry: impl Fn(&Stroke) -> Option<[f32; 2]>,
    tolerance: f32,
) -> (f64, usize) {
    let by_id: std::collections::HashMap<u32, [f32; 2]> =
        later.iter().map(|s| (s.id, s.center)).collect();
    let (mut kept, mut n) = (0usize, 0usize);
    for s in earlier {
        let Some(to) = carry(s) else {
            continue;
        };
        n += 1;
        if let Some(c) = by_id.get(&s.id) {
            let d = (c[0] - to[0]).hypot(c[1] - to[1]);
            kept += usize::from(d <= tolerance);
        }
    }
    (
        if n == 0 {
            f64::NAN
        } else {
            100.0 * kept as f64 / n as f64
        },
        n,
    )
}

/// Births, deaths and sliding between two frames' strokes, by id: births are the later strokes
/// whose id the earlier frame had not (% of the later), deaths the earlier strokes whose surface
/// point stays in view but whose id the later frame has not (% of those), sliding the mean
/// distance in pixels between a stroke's centre in the later frame and where the surface
/// carried its earlier centre (over the ids in both; NaN with none).
pub fn lifecycle(
    earlier: &[Stroke],
    later: &[Stroke],
    carry: impl Fn(&Stroke) -> Option<[f32; 2]>,
) -> (f64, f64, f64) {
    let pct = |k: usize, n: usize| {
        if n == 0 {
            f64::NAN
        } else {
            100.0 * k as f64 / n as f64
        }
    };
    let before: std::collections::HashSet<u32> = earlier.iter().map(|s| s.id).collect();
    let after: std::collections::HashMap<u32, [f32; 2]> =
        later.iter().map(|s| (s.id, s.center)).collect();
    let births = later.iter().filter(|s| !before.contains(&s.id)).count();
    let (mut deaths, mut in_view, mut slide, mut both) = (0usize, 0usize, 0.0f64, 0usize);
    for s in earlier {
        let Some(to) = carry(s) else {
            continue;
        };
        in_view += 1;
        match after.get(&s.id) {
            Some(c) => {
                slide += (c[0] - to[0]).hypot(c[1] - to[1]) as f64;
                both += 1;
            }
            None => deaths += 1,
        }
    }
    (
        pct(births, later.len()),
        pct(deaths, in_view),
        if both == 0 {
            f64::NAN
        } else {
            slide / both as f64
        },
    )
}

/// How many of `earlier`'s strokes `carry` keeps in view.
fn persistence_in_view(earlier: &[Stroke], carry: impl Fn(&Stroke) -> Option<[f32; 2]>) -> usize {
    earlier.iter().filter(|s| carry(s).is_some()).count()
}

/// Both metrics between two frames of a rigid scene, with the exact motion field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coherence {
    /// Strokes whose id is new, % of the later frame's.
    pub births_pct: f64,
    /// Strokes whose surface stays in view but whose id is gone, % of those.
    pub deaths_pct: f64,
    /// Mean distance (px) between a persisting id's centre and where the surface carried it.
    pub sliding_px: f64,
    /// Mean motion-compensated difference, 8-bit levels.
    pub difference: f64,
    /// Pixels compared (visible in both frames).
    pub pixels: usize,
    /// Share of strokes (by id) in both frames, percent.
    pub persistence_pct: f64,
    /// Strokes in the later frame.
    pub strokes: usize,
    /// The warping error ([`warping_error`]): mean squared RGB distance (0..1 a channel)
    /// between the later frame and the earlier warped by the exact motion, occlusions masked.
    pub warping_error: f64,
    /// Pops: strokes born (a new id) and strokes gone while their surface stays in view, % of
    /// the later frame's strokes (NaN without strokes).
    pub pop_pct: f64,
}

/// The stroke-persistence tolerance in pixels: half a pixel of surface motion either way.
pub const PERSISTENCE_TOLERANCE: f32 = 0.5;

/// The coherence of frame `b` against the earlier frame `a`.
pub fn between(a: &FrameData, b: &FrameData) -> Coherence {
    let (difference, pixels) = warped_difference(&a.image, &b.image, &b.object, b.from(a));
    let carry = |s: &Stroke| b.visible_at(a.stroke_carried(s, b)?);
    let (persistence_pct, strokes) =
        persistence(&a.strokes, &b.strokes, carry, PERSISTENCE_TOLERANCE);
    let (births_pct, deaths_pct, sliding_px) = lifecycle(&a.strokes, &b.strokes, carry);
    let (warping_error, _) = warping_error(&a.image, &b.image, &b.object, b.from(a));
    // births_pct is of the later frame's strokes, deaths_pct of the earlier ones kept in view.
    let pop_pct = if b.strokes.is_empty() {
        f64::NAN
    } else {
        let in_view = persistence_in_view(&a.strokes, carry) as f64;
        let deaths = if in_view > 0.0 {
            deaths_pct / 100.0 * in_view
        } else {
            0.0
        };
        births_pct + 100.0 * deaths / b.strokes.len() as f64
    };
    Coherence {
        warping_error,
        pop_pct,
        births_pct,
        deaths_pct,
        sliding_px,
        difference,
        pixels,
        persistence_pct,
        strokes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::layout::DepthRange;
    use glam::Mat4;

    fn gradient(w: u32, h: u32, offset: u8) -> image::RgbaImage {
        image::RgbaImage::from_fn(w, h, |x, y| {
            image::Rgba([
                (x * 7 % 200) as u8 + offset,
                (y * 5 % 200) as u8 + offset,
                90 + offset,
                255,
            ])
        })
    }

    #[test]
    fn a_shifted_image_with_its_motion_field_has_no_difference() {
        let a = gradient(40, 30, 0);
        // b(x, y) = a(x - 3, y - 2): the content moved by (3, 2).
        let b = image::RgbaImage::from_fn(40, 30, |x, y| {
            *a.get_pixel(x.saturating_sub(3).min(39), y.saturating_sub(2).min(29))
        });
        let mask: Vec<bool> = (0..40 * 30).map(|i| i % 40 >= 3 && i / 40 >= 2).collect();
        let warp = |x: u32, y: u32| Some([x as f32 - 3.0 + 0.5, y as f32 - 2.0 + 0.5]);
        let (d, n) = warped_difference(&a, &b, &mask, warp);
        assert_eq!(n, 37 * 28);
        assert!(d < 1e-6, "{d}");
        // Without motion compensation the same pair differs.
        let (still, _) =
            warped_difference(&a, &b, &mask, |x, y| Some([x as f32 + 0.5, y as f32 + 0.5]));
        assert!(still > 5.0, "{still}");
        // A brightness step of 10 levels on top: exactly 10.
        let brighter = image::RgbaImage::from_fn(40, 30, |x, y| {
            let p = b.get_pixel(x, y).0;
            image::Rgba([p[0] + 10, p[1] + 10, p[2] + 10, 255])
        });
        let (d, _) = warped_difference(&a, &brighter, &mask, warp);
        assert!((d - 10.0).abs() < 1e-4, "{d}");
        // The warping error: 0 with the motion, three channels of (10/255)² brighter, and a
        // warp into nothing (occluded) leaves the pixel out.
        let (e, n) = warping_error(&a, &b, &mask, warp);
        assert!(e < 1e-10 && n == 37 * 28, "{e} {n}");
        let (e, _) = warping_error(&a, &brighter, &mask, warp);
        assert!((e - 3.0 * (10.0f64 / 255.0).powi(2)).abs() < 1e-7, "{e}");
        let (_, n) = warping_error(&a, &b, &mask, |x, y| {
            (x >= 20).then(|| warp(x, y)).flatten()
        });
        assert_eq!(n, 20 * 28);
    }

    fn stroke(id: u32, x: f32, y: f32) -> Stroke {
        Stroke {
            center: [x, y],
            id,
            ..Default::default()
        }
    }

    #[test]
    fn births_deaths_and_sliding_by_id() {
        let earlier = [
            stroke(0, 10.0, 10.0),
            stroke(1, 20.0, 10.0),
            stroke(2, 90.0, 10.0),
        ];
        // Surface moved 5 px right; 0 moved with it, 1 slid 3 px short, 2 left the view, 7 is new.
        let later = [
            stroke(0, 15.0, 10.0),
            stroke(1, 22.0, 10.0),
            stroke(7, 50.0, 10.0),
        ];
        let carry = |s: &Stroke| (s.center[0] < 80.0).then_some([s.center[0] + 5.0, s.center[1]]);
        let (births, deaths, slide) = lifecycle(&earlier, &later, carry);
        assert!((births - 100.0 / 3.0).abs() < 1e-9, "{births}");
        assert_eq!(deaths, 0.0);
        assert!((slide - 1.5).abs() < 1e-6, "{slide}");
        let (_, deaths, _) = lifecycle(&earlier, &later[..1], carry);
        assert_eq!(deaths, 50.0);
    }

    #[test]
    fn persistence_counts_strokes_carried_with_the_surface() {
        let earlier = [
            stroke(0, 10.0, 10.0),
            stroke(1, 20.0, 10.0),
            stroke(2, 30.0, 10.0),
            stroke(3, 40.0, 10.0),
            stroke(4, 90.0, 10.0), // its surface point leaves the view: not counted
        ];
        // The surface moved 5 px right. Strokes 0 and 1 moved with it (one within tolerance),
        // stroke 2 stayed on the screen (a shower door), stroke 3 is gone.
        let later = [
            stroke(0, 15.0, 10.0),
            stroke(1, 25.3, 10.2),
            stroke(2, 30.0, 10.0),
        ];
        let carry = |s: &Stroke| (s.center[0] < 80.0).then_some([s.center[0] + 5.0, s.center[1]]);
        let (share, n) = persistence(&earlier, &later, carry, 0.5);
        assert_eq!(n, 4);
        assert!((share - 50.0).abs() < 1e-9, "{share}");
        // A still camera: everything persists.
        let (share, _) = persistence(&earlier, &earlier, |s| Some(s.center), 0.5);
        assert_eq!(share, 100.0);
    }

    /// At a fold the depth buffer under a stroke's centre holds a nearer surface than the
    /// stroke's own: the stroke's point is its own depth, and it is hidden in a frame whose
    /// depth there is that nearer surface's.
    #[test]
    fn a_strokes_point_is_its_own_depth_not_the_nearer_surface_under_it() {
        let range = DepthRange {
            near: 1.0,
            far: 100.0,
            reference: 10.0,
        };
        for z in [1.0f32, 2.5, 10.0, 99.0] {
            assert!((range.linear(range.buffer(z)) - z).abs() < 1e-4 * z, "{z}");
        }
        let view_proj = Mat4::perspective_rh(1.0, 1.0, range.near, range.far)
            * Mat4::look_at_rh(Vec3::new(0.0, 0.0, 10.0), Vec3::ZERO, Vec3::Y);
        // The whole frame shows a surface at view depth 9.5; the stroke's own is at 10.
        let frame = |strokes| {
            FrameData::new(
                8,
                8,
                image::RgbaImage::new(8, 8),
                vec![range.buffer(9.5); 64],
                vec![true; 64],
                strokes,
                view_proj,
                range,
            )
        };
        let s = Stroke {
            center: [4.0, 4.0],
            depth: 10.0,
            ..Default::default()
        };
        let (a, b) = (frame(vec![s]), frame(vec![s]));
        let p = a.stroke_carried(&s, &b).unwrap();
        assert!(
            p.length() < 1e-3,
            "the stroke's own point is the origin: {p}"
        );
        assert_eq!(b.visible_at(p), None, "hidden behind the surface at 9.5");
        // The depth buffer's point under the centre is the nearer surface, visible in b.
        let q = a.carried(4.0, 4.0, &b).unwrap();
        assert!(b.visible_at(q).is_some());
        // Without a depth (a screen stroke without the depth scale) the buffer's point stands in.
        let flat = Stroke { depth: 0.0, ..s };
        assert_eq!(a.stroke_carried(&flat, &b), Some(q));
        assert_eq!(
            persistence(
                &a.strokes,
                &b.strokes,
                |s| b.visible_at(a.stroke_carried(s, &b)?),
                0.5
            )
            .1,
            0
        );
    }
}
