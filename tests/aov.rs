//! The compositor's layers (`painterly::aov`, `render --aov`): the EXR, read back by the
//! OpenEXR Python package (an independent reader), has the channels compositors expect; its
//! colour is the PNG's frame in linear light; its depth is the camera's known distance to a
//! plane it faces; its object ids and coverage are the G-buffer's.

mod common;

use std::path::Path;
use std::process::Command;

use painterly::aov::{AovLayer, write_exr};
use painterly::scene::mesh::material::{linear_to_srgb, srgb_to_linear};
use painterly::scene::mesh::shapes::Builtin;
use painterly::settings::effects::Anchor;
use painterly::{Readback, RenderSettings};

/// The Python that has OpenEXR: `PAINTERLY_PYTHON` (set by .ci/run), else `python3`.
fn python() -> Option<String> {
    let py = std::env::var("PAINTERLY_PYTHON").unwrap_or_else(|_| "python3".into());
    let ok = Command::new(&py)
        .args(["-c", "import OpenEXR, numpy"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        common::skip_or_fail(&format!(
            "{py} cannot import OpenEXR and numpy (pip install OpenEXR numpy; .ci/run sets PAINTERLY_PYTHON)"
        ));
    }
    ok.then_some(py)
}

/// Every channel of `exr` as read by the independent reader, and its JSON report.
fn read_back(py: &str, exr: &Path, dir: &Path) -> (serde_json::Value, impl Fn(&str) -> Vec<f32>) {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/tools/exr_channels.py");
    let out = Command::new(py)
        .arg(script)
        .arg(exr)
        .arg(dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report = serde_json::from_slice(&out.stdout).unwrap();
    let dir = dir.to_path_buf();
    let channel = move |name: &str| {
        let bytes = std::fs::read(dir.join(format!("{name}.f32"))).unwrap();
        bytes
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect()
    };
    (report, channel)
}

fn to_srgb_byte(linear: f32) -> u8 {
    (linear_to_srgb(linear) * 255.0).round() as u8
}

#[test]
fn the_exr_holds_the_frame_and_its_layers() {
    let Some(py) = python() else { return };
    // The plane seen head-on: every covered pixel is at the camera's distance along its axis.
    let s = RenderSettings {
        anchor: Anchor::Screen,
        ..common::settings(160, 90, 2)
    };
    let mut scene = common::builtin_scene_from(Builtin::Plane, &s, 0.0, 0.0);
    scene.camera.distance *= 1.5;
    let frame = common::renderer()
        .render(&scene, &s, Readback::ALL)
        .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let exr = dir.path().join("plane.exr");
    let names = write_exr(&frame, &AovLayer::ALL, &exr).unwrap();
    let (report, channel) = read_back(&py, &exr, dir.path());
    let mut read: Vec<&str> = report["channels"]
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    read.sort();
    let mut want: Vec<&str> = names.iter().map(String::as_str).collect();
    want.sort();
    assert_eq!(read, want);
    for c in [
        "R",
        "G",
        "B",
        "A",
        "base.R",
        "base.G",
        "base.B",
        "Z",
        "object.id",
        "coverage",
    ] {
        assert!(read.contains(&c), "no {c} in {read:?}");
    }
    assert_eq!(report["channels"]["R"]["type"], "float16");
    assert_eq!(report["channels"]["Z"]["type"], "float32");
    assert_eq!(
        report["channels"]["Z"]["shape"],
        serde_json::json!([90, 160])
    );
    // The colour, through the sRGB transfer, is the PNG's frame within one level.
    let png = frame.image.as_raw();
    for (c, name) in ["R", "G", "B"].into_iter().enumerate() {
        let v = channel(name);
        let worst = v
            .iter()
            .enumerate()
            .map(|(i, &l)| to_srgb_byte(l).abs_diff(png[4 * i + c]))
            .max()
            .unwrap();
        assert!(worst <= 1, "{name}: {worst} levels");
    }
    assert!(channel("A").iter().all(|&a| a == 1.0));
    // The depth: the camera's distance on the plane, +inf on the background.
    let (z, coverage, ids) = (channel("Z"), channel("coverage"), channel("object.id"));
    let d = scene.camera.distance;
    let on: Vec<f32> = z
        .iter()
        .zip(&coverage)
        .filter(|(_, c)| **c > 0.5)
        .map(|(z, _)| *z)
        .collect();
    assert!(on.len() > 1000, "{} plane pixels", on.len());
    let worst = on
        .iter()
        .map(|z| (z / d - 1.0).abs())
        .fold(0.0f32, f32::max);
    println!("Z on the plane against the camera's distance {d}: worst relative error {worst:.2e}");
    assert!(worst < 1e-3, "{worst}");
    assert!(
        z.iter()
            .zip(&coverage)
            .all(|(z, c)| *c > 0.5 || z.is_infinite())
    );
    // Object ids and coverage are the G-buffer's.
    // The base colour is the G-buffer's, linear, at half precision.
    let g = frame.gbuffer.as_ref().unwrap();
    let base = ["base.R", "base.G", "base.B"].map(&channel);
    for (i, t) in g.color.iter().enumerate() {
        assert_eq!(coverage[i], t[3]);
        assert_eq!(ids[i], if t[3] > 0.5 { 1.0 } else { 0.0 });
        for c in 0..3 {
            assert_eq!(base[c][i], half_round(srgb_to_linear(t[c])), "pixel {i}");
        }
    }
}

/// `v` rounded to half precision, as the file stores it.
fn half_round(v: f32) -> f32 {
    half::f16::from_f32(v).to_f32()
}

#[test]
fn several_objects_have_their_ids_and_only_the_layers_asked_for_are_written() {
    let Some(py) = python() else { return };
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/still-life.toml");
    let mut spec = painterly::settings::scene_file::SceneSpec::load(path).unwrap();
    (spec.settings.width, spec.settings.height) = (240, 135);
    let (scene, _) = spec.build().unwrap();
    let frame = common::renderer()
        .render(&scene, &spec.settings, Readback::ALL)
        .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let exr = dir.path().join("still.exr");
    let names = write_exr(&frame, &[AovLayer::Object, AovLayer::Depth], &exr).unwrap();
    assert_eq!(names, ["object.id", "Z"]);
    let (report, channel) = read_back(&py, &exr, dir.path());
    assert_eq!(report["channels"].as_object().unwrap().len(), 2);
    let ids = channel("object.id");
    let g = frame.gbuffer.as_ref().unwrap();
    assert!(ids.iter().zip(&g.object).all(|(a, b)| *a == *b as f32));
    for o in 0..=(1 + scene.others.len()) {
        assert!(ids.contains(&(o as f32)), "no pixel of object {o}");
    }
}
