//! `render --ora`: the painting's layers as an OpenRaster file, read back by an independent
//! reader (Python's zipfile and xml.etree, Pillow's PNG decoder and its own alpha_composite):
//! the container is what the format asks for (the stored `mimetype` first, `stack.xml`, PNG
//! layers, the merged picture and a thumbnail), and the layers composited normally are the
//! PNG's picture within 2 levels on average, on scenes of one and of several objects and a
//! coarse-to-fine frame (a stroke layer per layer); asking
//! for the layers leaves the PNG byte for byte the same; what the file cannot hold is refused.

mod common;

use std::path::Path;
use std::process::Command;

fn painterly() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_painterly"));
    c.env("RUST_LOG", "warn");
    c
}

/// The Python this test reads its files with (see [`common::python_with`]).
fn python() -> Option<String> {
    common::python_with(&["PIL", "numpy"], "pillow numpy")
}

fn render(dir: &Path, name: &str, args: &[&str]) -> std::process::Output {
    painterly()
        .args(["render", "--width", "320", "--height", "200", "--out"])
        .arg(dir.join(format!("{name}.png")))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

#[test]
fn the_layers_composited_are_the_painting() {
    let Some(py) = python() else { return };
    let dir = tempfile::tempdir().unwrap();
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/tools/ora_check.py");
    for (name, args, layers) in [
        (
            "knot",
            vec![],
            vec!["strokes", "underpainting", "background"],
        ),
        (
            "still-life",
            vec!["--scene", "scenes/still-life.toml", "--bleed", "0.5"],
            vec!["strokes", "underpainting", "background"],
        ),
        (
            "sketch",
            vec!["--scene", "scenes/sketch.toml"],
            vec!["strokes 2", "strokes 1", "background"],
        ),
        // Coarse-to-fine: a layer per stroke layer, the coarsest lowest.
        (
            "layered",
            vec!["--anchor", "screen", "--layers", "3"],
            vec![
                "strokes 3",
                "strokes 2",
                "strokes 1",
                "underpainting",
                "background",
            ],
        ),
        // Strokes clipped to their objects: a group per object.
        (
            "still-life-clipped",
            vec!["--scene", "scenes/still-life.toml", "--bleed", "0"],
            [["strokes", "underpainting"]; 4]
                .concat()
                .into_iter()
                .chain(["background"])
                .collect(),
        ),
    ] {
        let ora = dir.path().join(format!("{name}.ora"));
        let mut with = args.clone();
        with.extend(["--ora", ora.to_str().unwrap()]);
        let out = render(dir.path(), name, &with);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let plain = render(dir.path(), &format!("{name}-plain"), &args);
        assert!(plain.status.success());
        let png = |n: &str| std::fs::read(dir.path().join(format!("{n}.png"))).unwrap();
        assert_eq!(
            png(name),
            png(&format!("{name}-plain")),
            "{name}: the layers changed the PNG"
        );
        let check = Command::new(&py)
            .arg(script)
            .arg(&ora)
            .arg(dir.path().join(format!("{name}.png")))
            .output()
            .unwrap();
        assert!(
            check.status.success(),
            "{}",
            String::from_utf8_lossy(&check.stderr)
        );
        let r: serde_json::Value = serde_json::from_slice(&check.stdout).unwrap();
        println!("{name}: {r}");
        assert_eq!(r["first"], "mimetype");
        assert_eq!(r["mimetype"], "image/openraster");
        assert_eq!(r["mimetype_stored"], true);
        assert_eq!(r["size"], serde_json::json!([320, 200]));
        assert_eq!(r["layers"], serde_json::json!(layers), "{name}");
        assert_eq!(r["ops"], serde_json::json!(["svg:src-over"]));
        assert!(r["modes"].as_array().unwrap().iter().all(|m| m == "RGBA"));
        assert_eq!(r["merged_is_frame"], true);
        let thumb = r["thumbnail"].as_array().unwrap();
        assert!(thumb.iter().all(|s| s.as_u64().unwrap() <= 256) && thumb[0] == 256);
        let mean = r["mean_diff"].as_f64().unwrap();
        assert!(
            mean <= 2.0,
            "{name}: the layers composite {mean} levels from the PNG"
        );
        if name == "still-life-clipped" {
            // Bottom first: the model's group, then each [[object]]'s.
            let groups = serde_json::json!(["knot", "sphere", "torus", "plane"]);
            assert_eq!(r["groups"], groups, "{name}");
        } else if let [_, _, ..] = r["stroke_layers_covered"].as_array().unwrap()[..] {
            // Coarse-to-fine (the sketch preset paints two layers): each layer has strokes;
            // the finer ones paint only where the coarser leave detail, so each covers less
            // than the one below.
            let covered: Vec<f64> = (r["stroke_layers_covered"].as_array().unwrap().iter())
                .map(|c| c.as_f64().unwrap())
                .collect();
            let strokes = layers.iter().filter(|l| l.starts_with("strokes")).count();
            assert_eq!(covered.len(), strokes, "{name}: {covered:?}");
            assert!(covered[strokes - 1] > 0.0 && covered.windows(2).all(|w| w[0] > w[1]));
        } else {
            assert_eq!(r["groups"], serde_json::json!([]), "{name}");
            let gaps = r["strokes_transparent"].as_f64().unwrap();
            assert!(
                gaps > 0.3 && gaps < 0.99,
                "{name}: {gaps} of the stroke layer transparent"
            );
        }
    }
}

#[test]
fn what_the_file_cannot_hold_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let ora = dir.path().join("x.ora");
    for (args, want) in [
        (vec!["--on", "impasto"], "cannot hold impasto"),
        (vec!["--pipeline", "vertex"], "drop --pipeline vertex"),
    ] {
        let mut with = args.clone();
        with.extend(["--ora", ora.to_str().unwrap()]);
        let out = render(dir.path(), "refused", &with);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success() && err.contains(want),
            "{args:?}: {err}"
        );
        assert!(!ora.exists(), "a refused file was written");
    }
}

#[test]
fn animate_writes_each_frames_layers_beside_its_png() {
    let dir = tempfile::tempdir().unwrap();
    let out = painterly()
        .args([
            "animate", "--frames", "0..2", "--width", "160", "--height", "100", "--ora",
        ])
        .arg("--out")
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for n in 0..2 {
        let bytes = std::fs::read(dir.path().join(format!("frame-{n:05}.ora"))).unwrap();
        // The format's magic, as file(1) reads it: a zip whose first entry is the stored
        // `mimetype`, its name at byte 30 and its text right after its header.
        assert_eq!(&bytes[..4], b"PK\x03\x04");
        assert_eq!(&bytes[30..38], b"mimetype");
        let head = String::from_utf8_lossy(&bytes[..128]);
        assert!(head.contains("image/openraster"), "{head}");
    }
}

/// Krita, the painting program the format is for, opens the file and flattens it (headless,
/// `krita FILE.ora --export --export-filename FLAT.png` under xvfb-run) to the PNG's picture
/// within 2 levels on average: a coarse-to-fine frame (three stroke layers) and the still life
/// at bleed 0 (a group per object). Needs Debian's krita and xvfb (.ci/run installs both).
#[test]
fn krita_flattens_the_file_to_the_painting() {
    let runs = |tool: &str, arg: &str| Command::new(tool).arg(arg).output().is_ok();
    if !runs("krita", "--version") || !runs("xvfb-run", "--help") {
        common::skip_or_fail("krita or xvfb-run is missing (Debian's krita and xvfb)");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for (run, (name, args)) in [
        ("layered", vec!["--anchor", "screen", "--layers", "3"]),
        (
            "clipped",
            vec!["--scene", "scenes/still-life.toml", "--bleed", "0"],
        ),
    ]
    .into_iter()
    .enumerate()
    {
        let (ora, flat) = (
            dir.path().join(format!("{name}.ora")),
            dir.path().join(format!("{name}-krita.png")),
        );
        let mut with = args.clone();
        with.extend(["--ora", ora.to_str().unwrap()]);
        let out = render(dir.path(), name, &with);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let t = std::time::Instant::now();
        // Each run on its own display, searched from a number of its own: the first's server
        // may not have let go of :99 when the next starts (seen once under the full suite).
        let display = format!("{}", 100 + (std::process::id() % 400) * 2 + run as u32);
        let krita = Command::new("xvfb-run")
            .args(["-a", "-n", &display, "krita"])
            .arg(&ora)
            .args(["--export", "--export-filename"])
            .arg(&flat)
            .output()
            .unwrap();
        assert!(
            krita.status.success() && flat.is_file(),
            "krita: {}",
            String::from_utf8_lossy(&krita.stderr)
        );
        let a = image::open(&flat).unwrap().to_rgba8();
        let b = image::open(dir.path().join(format!("{name}.png")))
            .unwrap()
            .to_rgba8();
        assert_eq!(a.dimensions(), b.dimensions(), "{name}");
        let diff: Vec<u8> = (a.pixels().zip(b.pixels()))
            .flat_map(|(p, q)| (0..3).map(move |c| p.0[c].abs_diff(q.0[c])))
            .collect();
        let mean = diff.iter().map(|&d| d as f64).sum::<f64>() / diff.len() as f64;
        println!(
            "{name}: Krita's flattening is the PNG within {mean:.3} levels on average, {} at most ({:.1} s)",
            diff.iter().max().unwrap(),
            t.elapsed().as_secs_f64()
        );
        assert!(mean <= 2.0, "{name}: {mean}");
    }
}
