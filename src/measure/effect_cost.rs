//! `painterly bench effects`: what each effect costs, on against off, on the default scene.
//! Every row is the default frame with one effect switched (off where it is on by default, on
//! where it is off), and one with every effect off; frames
//! of all rows are interleaved round by round; times are medians of GPU timestamps per pass.

use std::fmt::Write as _;

use anyhow::Result;

use crate::measure::harness::{Csv, Harness, Outputs, pass_medians};
use crate::measure::report::{
    Col::{L, R},
    Table,
};
use crate::render::Readback;
use crate::scene::Scene;
use crate::settings::effects::{DirectionSource, Effect};
use crate::settings::scene_file::SceneSpec;

/// One measured combination of effects.
#[derive(Clone, Debug)]
pub struct Row {
    /// Which effect is off (or the all-on rows).
    pub label: String,
    /// Median frame milliseconds.
    pub frame_ms: f64,
    /// Median milliseconds per pass.
    pub passes: Vec<(&'static str, f64)>,
    /// Strokes drawn.
    pub strokes: u32,
    /// The paint floor's median milliseconds (`floor.paint`: the same strokes as flat quads),
    /// where the row timed it beside its frame.
    pub paint_floor_ms: Option<f64>,
}

/// The label of the row that times the paint floor beside the all-on frame.
const FLOOR_ROW: &str = "all on, paint's floor beside";

/// The rows: all on (the defaults: every effect on but impasto and canvas), each effect
/// switched, all on again (the noise floor), the image direction instead of the mesh's, all off.
fn cases(quick: bool) -> Result<Vec<(String, Scene, crate::settings::RenderSettings)>> {
    let mut out = Vec::new();
    let mut push =
        |label: String, f: &dyn Fn(&mut crate::settings::RenderSettings)| -> Result<()> {
            let mut spec = SceneSpec::builtin("knot")?;
            if quick {
                spec.settings.width = 320;
                spec.settings.height = 180;
            }
            f(&mut spec.settings);
            let scene = spec.build()?.0;
            out.push((label, scene, spec.settings));
            Ok(())
        };
    push("all on".into(), &|_| {})?;
    // Each effect against the default: off where it is on by default, on where it is off.
    let defaults = crate::settings::effects::Effects::default();
    for e in Effect::ALL {
        let on = defaults.get(e);
        let label = format!("{e:?} {}", if on { "off" } else { "on" });
        push(label, &|s| s.effects.set(e, !on))?;
    }
    // The price of curved strokes: the same strokes traced and drawn as ribbons.
    for segments in [4u32, 8, 16] {
        push(format!("curve, {segments} segments"), &|s| {
            s.shape = crate::settings::StrokeShape::Curve;
            s.max_segments = segments;
        })?;
    }
    // The ribbons through every point of their traces (curve_tolerance 0), against the
    // default's fewer: what the tolerance saves.
    push("curve, 8 segments, every point".into(), &|s| {
        s.shape = crate::settings::StrokeShape::Curve;
        s.max_segments = 8;
        s.curve_tolerance = 0.0;
    })?;
    // The baseline again, as its own row: its difference from the first is the noise floor.
    push("all on (again)".into(), &|_| {})?;
    // And once more with the benchmark's passes beside it (src/render/passes/bench.rs): its
    // paint floor is what the same strokes cost as flat quads.
    push(FLOOR_ROW.into(), &|_| {})?;
    push("direction image".into(), &|s| {
        s.effects.direction = DirectionSource::Image
    })?;
    push("all off".into(), &|s| {
        for e in Effect::ALL {
            s.effects.set(e, false);
        }
    })?;
    // Styles (docs/STYLES.md): a frame-wide density and opacity, the screen anchor's density
    // test beside its own baseline, and painted maps that scale nothing (ones everywhere):
    // the price of their code alone.
    push("style: density 0.5".into(), &|s| s.style.density = 0.5)?;
    push("style: opacity 0.8".into(), &|s| s.style.opacity = 0.8)?;
    let screen = crate::settings::effects::Anchor::Screen;
    push("screen anchor".into(), &|s| s.anchor = screen)?;
    push("screen anchor, style: density 0.5".into(), &|s| {
        s.anchor = screen;
        s.style.density = 0.5;
    })?;
    // Cryptomatte (read back, its pass run) at its samples per pixel side: what the mattes'
    // precision costs (their coverage comes in 1/N² steps).
    for side in CRYPTO_SIDES {
        push(crypto_label(side), &|_| {})?;
    }
    push("painted maps of ones".into(), &|_| {})?;
    // The screen anchor's maps: the G-buffer writes them (a vertex buffer, an attachment),
    // Generate reads them under each cell.
    push("screen anchor, painted maps of ones".into(), &|s| {
        s.anchor = screen
    })?;
    // Texture maps of ones too: on the surface a seed's maps are made once with its seeds
    // (no frame cost), on the screen anchor the G-buffer samples the maps at each fragment.
    push("painted texture maps of ones".into(), &|_| {})?;
    push("screen anchor, painted texture maps of ones".into(), &|s| {
        s.anchor = screen
    })?;
    // Brushes per style: a second, smaller knot in front of the first with the scene's
    // brush, then with its own (the paint pass's BRUSHES variant: a brush array and a
    // lookup per stroke).
    push("two knots".into(), &|_| {})?;
    push("two knots, two brushes".into(), &|_| {})?;
    let n = out.len();
    for (k, (_, scene, _)) in out.iter_mut().enumerate().take(n - 2).skip(n - 6) {
        let texture = (k >= n - 4).then(|| ones_texture(&scene.mesh));
        scene.mesh.maps = Some(crate::scene::mesh::painted::PreparedMaps {
            vertices: vec![[1.0; 4]; scene.mesh.vertices.len()],
            texture,
        });
    }
    for (i, brush) in [
        (n - 2, None),
        (n - 1, Some(crate::scene::brush::BrushKind::Flat)),
    ] {
        let (_, scene, s) = &mut out[i];
        let c = scene.mesh.bounds.center();
        scene.others.push(crate::scene::SceneObject {
            mesh: scene.mesh.clone(),
            transform: glam::Mat4::from_translation(c + glam::Vec3::new(0.4, -0.3, 0.9))
                * glam::Mat4::from_scale(glam::Vec3::splat(0.35))
                * glam::Mat4::from_translation(-c),
            color: None,
            style: Some(crate::settings::StrokeStyle {
                brush,
                ..s.style.clone()
            }),
            own: Default::default(),
        });
    }
    Ok(out)
}

/// A 512 x 512 texture map of ones (255), read at UVs projected from the mesh's bounds in
/// x and y (so that neighbouring fragments read neighbouring texels, as a painted map's do).
fn ones_texture(
    mesh: &crate::scene::mesh::PreparedMesh,
) -> (crate::scene::mesh::painted::MapImage, Vec<[f32; 2]>) {
    let (lo, hi) = (mesh.bounds.min, mesh.bounds.max);
    let size = (hi - lo).max(glam::Vec3::splat(1e-6));
    let uvs = (mesh.vertices.iter())
        .map(|v| {
            let p = (glam::Vec3::from(v.position) - lo) / size;
            [p.x, p.y]
        })
        .collect();
    let image = crate::scene::mesh::painted::MapImage {
        image: image::RgbaImage::from_pixel(512, 512, image::Rgba([255; 4])),
        wrap: [crate::scene::mesh::material::Wrap::Clamp; 2],
    };
    (image, uvs)
}

/// The Cryptomatte rows' samples per pixel side.
const CRYPTO_SIDES: [u32; 4] = [1, 2, 4, 6];

fn crypto_label(side: u32) -> String {
    format!("cryptomatte, {side}x{side} samples")
}

/// Measures each effect off against all on, interleaved; `progress` gets one line per row.
pub fn run(h: &mut Harness<'_>) -> Result<Vec<Row>> {
    let cases = cases(h.quick)?;
    let outputs: Vec<(usize, Readback)> = (cases.iter().enumerate())
        .filter_map(|(i, c)| {
            let side = CRYPTO_SIDES.into_iter().find(|&n| c.0 == crypto_label(n))?;
            let readback = Readback {
                cryptomatte: side,
                ..Readback::NONE
            };
            Some((i, readback))
        })
        .collect();
    let refs: Vec<(&Scene, &crate::settings::RenderSettings)> =
        cases.iter().map(|(_, c, s)| (c, s)).collect();
    let bench: Vec<usize> = (0..cases.len())
        .filter(|&i| cases[i].0 == FLOOR_ROW)
        .collect();
    let times = h.timed_rounds("effects", &refs, &bench, &outputs)?;
    let renderer = h.renderer;
    let extra = crate::render::passes::bench::TIMERS;
    cases
        .iter()
        .zip(&times)
        .map(|((label, scene, s), t)| {
            let (floors, passes): (Vec<_>, Vec<_>) = pass_medians(t)
                .into_iter()
                .partition(|(n, _)| extra.contains(n));
            Ok(Row {
                paint_floor_ms: floors
                    .iter()
                    .find(|(n, _)| *n == crate::render::passes::bench::FLOOR_PAINT)
                    .map(|(_, ms)| *ms),
                label: label.clone(),
                // The sum of the per-pass medians, so that the columns add up.
                frame_ms: passes.iter().map(|(_, ms)| ms).sum(),
                passes,
                strokes: renderer
                    .render(scene, s, Readback::NONE)?
                    .args
                    .instance_count,
            })
        })
        .collect()
}

/// The rows as a Markdown table: a column per pass any row ran, in frame order (a pass only
/// some rows run, as the shadow pass, shows "-" in the others).
pub fn table(rows: &[Row]) -> String {
    let ran = |name: &str| {
        rows.iter()
            .any(|r| r.passes.iter().any(|(n, _)| *n == name))
    };
    let names: Vec<&'static str> = crate::render::passes::all_timers()
        .into_iter()
        .filter(|n| ran(n))
        .collect();
    let headers: Vec<String> = names.iter().map(|n| format!("{n} ms")).collect();
    let mut columns = vec![L("frame"), R("strokes")];
    columns.extend(headers.iter().map(|n| R(n)));
    columns.extend([R("total ms"), R("saved vs all on")]);
    let mut t = Table::new(&columns);
    let base = &rows[0];
    let ms_of = |r: &Row, name: &str| r.passes.iter().find(|(n, _)| *n == name).map(|(_, ms)| *ms);
    for r in rows {
        let mut cells = vec![r.label.to_string(), r.strokes.to_string()];
        cells.extend(names.iter().map(|n| match (ms_of(r, n), ms_of(base, n)) {
            (None, _) => "-".to_string(),
            (Some(ms), _) if r.label == base.label => format!("{ms:.2}"),
            (Some(ms), Some(b)) => format!("{ms:.2} ({:+.2})", ms - b),
            (Some(ms), None) => format!("{ms:.2} (new)"),
        }));
        let saved = base.frame_ms - r.frame_ms;
        cells.push(format!("{:.2}", r.frame_ms));
        cells.push(if r.label == base.label {
            "-".to_string()
        } else {
            format!("{saved:+.2} ms ({:+.1} %)", 100.0 * saved / base.frame_ms)
        });
        t.row(cells);
    }
    let mut out =
        t.markdown() + "\nIn brackets: the pass's change against all on (negative is faster).\n";
    for r in rows {
        let paint = r
            .passes
            .iter()
            .find(|(n, _)| *n == crate::render::passes::paint::NAME);
        if let (Some(floor), Some((_, paint))) = (r.paint_floor_ms, paint) {
            let _ = write!(
                out,
                "\nPaint's floor, timed in the frames of \"{}\": the same strokes drawn as quads of \
                 one flat colour (no brush sample, edge fade or depth test), blended the same \
                 way, {floor:.2} ms against that frame's paint of {paint:.2} ms ({:.2}x).\n",
                r.label,
                paint / floor
            );
        }
    }
    out
}

/// Writes effects.csv and effects.md into `dir`; returns the paths.
pub fn write_outputs(out: &mut Outputs<'_>, rows: &[Row]) -> Result<()> {
    let (date, adapter) = (out.date, out.adapter);
    let mut csv = Csv::new(&["date", "adapter", "frame", "pass", "median_ms"]);
    for r in rows {
        let floor = r
            .paint_floor_ms
            .map(|ms| (crate::render::passes::bench::FLOOR_PAINT, ms));
        for (n, ms) in r
            .passes
            .iter()
            .chain(std::iter::once(&("total", r.frame_ms)))
            .chain(floor.as_ref())
        {
            csv.row(&[
                &date,
                &Csv::quote(adapter),
                &r.label,
                n,
                &format!("{ms:.4}"),
            ]);
        }
    }
    out.csv("effects.csv", &csv)?;
    out.markdown("effects.md", &table(rows))
}
