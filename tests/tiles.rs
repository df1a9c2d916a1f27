//! The tile compositor (`--paint tiles`, issue 26's experiment) paints the indirect draw's
//! picture: the same strokes, brush, edges, depth test and underpainting, composited front to
//! back instead of blended in order. Compared pixel by pixel with the draw's read-back; a frame
//! it cannot paint is refused with the reason.

mod common;

use common::renderer;
use painterly::Readback;
use painterly::settings::PaintMethod;
use painterly::settings::scene_file::SceneSpec;

/// Mean and largest absolute RGB difference, in levels.
fn difference(a: &image::RgbaImage, b: &image::RgbaImage) -> (f64, u8) {
    let (mut sum, mut max, mut n) = (0u64, 0u8, 0u64);
    for (pa, pb) in a.pixels().zip(b.pixels()) {
        for c in 0..3 {
            let d = pa.0[c].abs_diff(pb.0[c]);
            sum += u64::from(d);
            max = max.max(d);
            n += 1;
        }
    }
    (sum as f64 / n as f64, max)
}

/// Both ways, on the knot: `tweak` sets the frame.
fn both(tweak: impl Fn(&mut painterly::RenderSettings)) -> (image::RgbaImage, image::RgbaImage) {
    let mut spec = SceneSpec::builtin("knot").unwrap();
    (spec.settings.width, spec.settings.height) = (320, 240);
    tweak(&mut spec.settings);
    let scene = spec.build().unwrap().0;
    let paint = |method| {
        let s = painterly::RenderSettings {
            paint: method,
            ..spec.settings.clone()
        };
        renderer()
            .render(&scene, &s, Readback::default())
            .unwrap()
            .image
    };
    (paint(PaintMethod::Draw), paint(PaintMethod::Tiles))
}

#[test]
fn tiles_paint_the_draws_picture() {
    for (label, cell, screen, underpainting) in [
        ("default", 5, false, true),
        ("cell 1, screen grid", 1, true, true),
        ("no underpainting", 3, false, false),
    ] {
        let (draw, tiles) = both(|s| {
            s.cell = cell;
            if screen {
                s.anchor = painterly::settings::effects::Anchor::Screen;
            }
            s.effects.underpainting = underpainting;
        });
        let (mean, max) = difference(&draw, &tiles);
        eprintln!("{label}: mean {mean:.3} levels, max {max}");
        // One blend's rounding against none: a fraction of a level on average, a few at most
        // (a fragment's mip level and its last bit differ between the sampler's derivatives
        // and the written-out ones). A wrong order, a missed tile or the overflow's magenta
        // is tens of levels over whole strokes.
        assert!(mean < 0.5, "{label}: mean difference {mean:.3} levels");
        assert!(max <= 8, "{label}: largest difference {max} levels");
        // Not trivially equal: the draw painted strokes here.
        let background = draw.get_pixel(0, 0);
        assert!(draw.pixels().filter(|p| *p != background).count() > 10_000);
    }
}

#[test]
fn tiles_refuse_what_they_cannot_paint() {
    let mut spec = SceneSpec::builtin("knot").unwrap();
    (spec.settings.width, spec.settings.height) = (160, 120);
    spec.settings.paint = PaintMethod::Tiles;
    spec.settings.shape = painterly::settings::StrokeShape::Curve;
    let scene = spec.build().unwrap().0;
    let Err(err) = renderer().render(&scene, &spec.settings, Readback::default()) else {
        panic!("a curve frame painted by tiles");
    };
    let msg = format!("{err:#}");
    assert!(
        msg.contains("--paint tiles cannot paint this frame") && msg.contains("CURVE"),
        "{msg}"
    );
}
