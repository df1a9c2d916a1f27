//! Any unit: the same mesh scaled by every power of ten from 10^-15 to 10^15 paints the picture
//! of the unscaled mesh (its object mask and its stroke count), with both anchors; a model past
//! what f32 can carry is a clear error naming its size.

mod common;

use painterly::scene::mesh::shapes::Builtin;
use painterly::settings::effects::Anchor;
use painterly::{Readback, RenderSettings, Scene};

/// The knot scaled by `scale` (in f64, then stored as f32 as a file's coordinates would be),
/// fitted and rendered: its object mask and its stroke count.
fn frame(scale: f64, anchor: Anchor) -> anyhow::Result<(Vec<bool>, u32)> {
    let s = RenderSettings {
        anchor,
        ..common::settings(240, 160, 1)
    };
    let mut mesh = Builtin::Knot.mesh();
    for p in &mut mesh.positions {
        *p = (p.as_dvec3() * scale).as_vec3();
    }
    let (yaw, pitch) = Builtin::Knot.view();
    let scene = Scene::fitted(
        mesh.prepare_with(s.effects.mesh_directions())?,
        yaw,
        pitch,
        s.width as f32 / s.height as f32,
    );
    let f = common::renderer().render(&scene, &s, Readback::ALL)?;
    let g = f.gbuffer.unwrap();
    let mask = g.color.iter().map(|t| t[3] > 0.5).collect();
    Ok((mask, f.args.instance_count))
}

#[test]
fn every_power_of_ten_paints_the_unscaled_picture() {
    for anchor in [Anchor::Screen, Anchor::Surface] {
        let (mask, count) = frame(1.0, anchor).unwrap();
        let covered = mask.iter().filter(|m| **m).count();
        let mut worst = (0.0f64, 0i32);
        for e in -15..=15 {
            let (m, n) = frame(10f64.powi(e), anchor)
                .unwrap_or_else(|err| panic!("{anchor:?} at 1e{e}: {err:#}"));
            let differ = m.iter().zip(&mask).filter(|(a, b)| a != b).count();
            let share = differ as f64 / covered as f64;
            if share >= worst.0 {
                worst = (share, e);
            }
            assert!(
                share < 0.005,
                "{anchor:?} at 1e{e}: the mask differs on {share:.4}"
            );
            let strokes = (n as f64 - count as f64).abs() / count as f64;
            assert!(
                strokes < 0.01,
                "{anchor:?} at 1e{e}: {n} strokes against {count} unscaled"
            );
        }
        println!(
            "{anchor:?}: {count} strokes; the mask differs most at 1e{}: {:.3} % of the object",
            worst.1,
            100.0 * worst.0
        );
    }
}

#[test]
fn a_model_past_f32_is_a_clear_error_naming_its_size() {
    for scale in [1e-18, 1e19] {
        let err = frame(scale, Anchor::Surface).unwrap_err().to_string();
        assert!(
            err.contains("units across") && err.contains("export it in other units"),
            "{scale:e}: {err}"
        );
        println!("{scale:e}: {err}");
    }
}
