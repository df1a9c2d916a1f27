//! `painterly animate`: a sequence is written frame by frame, a frame's bytes do not depend on
//! which range a process renders, and the coherence metrics give their known answers on a still
//! camera (100 % persistence, no difference) and a moving one (less).

use std::path::Path;
use std::process::{Command, Output};

fn painterly(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_painterly"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

fn ok(out: &Output) -> String {
    let text = format!(
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{text}");
    text
}

const SMALL: [&str; 6] = ["--scene", "torus", "--width", "200", "--height", "150"];

#[test]
fn a_frame_rendered_alone_is_the_same_bytes_as_in_the_sequence() {
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec!["animate", "--frames", "0..3", "--step", "2", "--out", "seq"];
    args.extend(SMALL);
    ok(&painterly(dir.path(), &args));
    let names: Vec<String> = (0..3).map(|n| format!("seq/frame-{n:05}.png")).collect();
    for n in &names {
        let img = image::open(dir.path().join(n)).unwrap();
        assert_eq!((img.width(), img.height()), (200, 150), "{n}");
    }
    let mut alone = vec![
        "animate", "--frames", "1..2", "--step", "2", "--out", "alone",
    ];
    alone.extend(SMALL);
    ok(&painterly(dir.path(), &alone));
    let a = std::fs::read(dir.path().join("seq/frame-00001.png")).unwrap();
    let b = std::fs::read(dir.path().join("alone/frame-00001.png")).unwrap();
    assert_eq!(a, b, "frame 1 alone differs from frame 1 of the sequence");
    assert!(!dir.path().join("alone/frame-00000.png").exists());
    // And the frames differ from each other: the camera turned.
    let c = std::fs::read(dir.path().join("seq/frame-00002.png")).unwrap();
    assert_ne!(a, c);
}

fn coherence_rows(dir: &Path) -> Vec<(f64, f64)> {
    let csv = std::fs::read_to_string(dir.join("coherence.csv")).unwrap();
    csv.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[3].parse().unwrap(), f[5].parse().unwrap())
        })
        .collect()
}

#[test]
fn a_still_camera_is_perfectly_coherent_and_a_turntable_is_not() {
    let dir = tempfile::tempdir().unwrap();
    let mut still = vec![
        "animate",
        "--frames",
        "0..3",
        "--step",
        "0",
        "--coherence",
        "--out",
        "still",
    ];
    still.extend(SMALL);
    let text = ok(&painterly(dir.path(), &still));
    assert!(text.contains("stroke persistence"), "{text}");
    let rows = coherence_rows(&dir.path().join("still"));
    assert_eq!(rows.len(), 2);
    for (difference, persistence) in rows {
        assert_eq!(difference, 0.0);
        assert_eq!(persistence, 100.0);
    }
    // The screen-space grid on a 3-degree turntable (at 200x150 a surface point moves a few
    // pixels): strokes stay on the screen while the surface moves under them (the shower
    // door), so few persist and the picture changes.
    let mut turn = vec![
        "animate",
        "--anchor",
        "screen",
        "--frames",
        "0..3",
        "--step",
        "3",
        "--coherence",
        "--out",
        "turn",
    ];
    turn.extend(SMALL);
    ok(&painterly(dir.path(), &turn));
    for (difference, persistence) in coherence_rows(&dir.path().join("turn")) {
        assert!(difference > 0.5, "{difference}");
        assert!(persistence < 50.0, "{persistence}");
    }
}

/// The targets on the default scene (the knot, surface anchor): at least 99 % of
/// strokes persist at 1 degree a frame and 97 % at 3, over 10 pairs at 640x360 (measured 99.1 %
/// and 97.6 %, docs/COHERENCE.md).
#[test]
fn the_default_knot_keeps_its_strokes_at_one_and_three_degrees_a_frame() {
    let dir = tempfile::tempdir().unwrap();
    for (step, target) in [("1", 99.0), ("3", 97.0)] {
        let out = format!("step{step}");
        ok(&painterly(
            dir.path(),
            &[
                "animate",
                "--width",
                "640",
                "--height",
                "360",
                "--frames",
                "0..11",
                "--step",
                step,
                "--coherence",
                "--out",
                &out,
            ],
        ));
        let rows = coherence_rows(&dir.path().join(&out));
        assert_eq!(rows.len(), 10);
        let mean = rows.iter().map(|r| r.1).sum::<f64>() / rows.len() as f64;
        assert!(
            mean >= target,
            "{step} degrees a frame: {mean:.2} % persist, {rows:?}"
        );
    }
}

/// The floor's rows: (shift x, shift y, difference, persistence, sliding).
fn floor_rows(dir: &Path) -> Vec<[f64; 5]> {
    let csv = std::fs::read_to_string(dir.join("coherence-floor.csv")).unwrap();
    csv.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|v| v.parse().unwrap()).collect();
            [f[1], f[2], f[3], f[5], f[7]]
        })
        .collect()
}

#[test]
fn the_floor_carries_surface_strokes_exactly_and_lies_below_a_turn() {
    // Surface-anchored strokes under a sub-pixel shift of the view: the strokes are carried
    // with their surface (same id, no sliding; at 200x150 a per cent or so are born or die on
    // the silhouette, where a seed's pixel becomes background), yet the metric reads a
    // difference: its own resampling of the picture, which a turn of 3 degrees exceeds.
    let dir = tempfile::tempdir().unwrap();
    let mut args = vec![
        "animate",
        "--anchor",
        "surface",
        "--frames",
        "0..2",
        "--step",
        "3",
        "--coherence",
        "--out",
        "seq",
    ];
    args.extend(SMALL);
    let text = ok(&painterly(dir.path(), &args));
    assert!(text.contains("| floor: frame 0"), "{text}");
    assert!(text.contains("difference above the floor"), "{text}");
    let floor = floor_rows(&dir.path().join("seq"));
    assert_eq!(floor.len(), 4);
    assert_eq!(
        floor.iter().map(|r| [r[0], r[1]]).collect::<Vec<_>>(),
        [
            [0.125, 0.375],
            [0.375, 0.875],
            [0.625, 0.125],
            [0.875, 0.625]
        ]
    );
    for [_, _, difference, persistence, sliding] in &floor {
        assert!(*difference > 0.0, "{floor:?}");
        assert!(*persistence >= 98.0, "{floor:?}");
        assert!(*sliding <= 0.01, "{floor:?}");
    }
    let mean = floor.iter().map(|r| r[2]).sum::<f64>() / 4.0;
    let turn = coherence_rows(&dir.path().join("seq"))[0].0;
    assert!(mean < turn, "floor {mean} against the turn's {turn}");
}

#[test]
fn bad_ranges_and_outputs_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("file"), b"x").unwrap();
    for (args, expected) in [
        (
            &["animate", "--frames", "5..2", "--out", "o"][..],
            "is empty",
        ),
        (
            &["animate", "--frames", "a..b", "--out", "o"],
            "not a frame range",
        ),
        (
            &["animate", "--frames", "0..2", "--out", "file"],
            "cannot create the output folder",
        ),
        (
            &[
                "animate", "--frames", "0..2", "--step", "1000", "--out", "o",
            ],
            "animation.degrees_per_frame (--step)",
        ),
    ] {
        let out = painterly(dir.path(), args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?}");
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

/// Whether `tool` runs here; under CI (where `CI` is set) it must.
fn tool_runs(tool: &str) -> bool {
    let runs = Command::new(tool)
        .arg("-version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !runs {
        assert!(
            std::env::var_os("CI").is_none(),
            "{tool} is not installed (CI is set: the test must run; .ci/run installs ffmpeg)"
        );
        eprintln!("SKIPPED: {tool} (Debian ffmpeg) is not installed");
    }
    runs
}

#[test]
fn the_video_holds_every_frame_at_its_rate() {
    if !(tool_runs("ffmpeg") && tool_runs("ffprobe")) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    // An odd size: the encoder pads it to even.
    let args = [
        &["animate", "--frames", "0..7", "--out", "seq", "--fps", "12"][..],
        &[
            "--video",
            "seq/torus.mp4",
            "--width",
            "201",
            "--height",
            "151",
        ],
        &SMALL[..2],
    ]
    .concat();
    let text = ok(&painterly(dir.path(), &args));
    assert!(text.contains("wrote seq/torus.mp4 (7 frames)"), "{text}");
    let probe = Command::new("ffprobe")
        .args(["-v", "error", "-count_frames", "-select_streams", "v:0"])
        .args([
            "-show_entries",
            "stream=nb_read_frames,r_frame_rate,codec_name",
        ])
        .args(["-of", "csv=p=0"])
        .arg(dir.path().join("seq/torus.mp4"))
        .output()
        .unwrap();
    let fields = String::from_utf8_lossy(&probe.stdout).trim().to_string();
    assert_eq!(fields, "h264,12/1,7", "ffprobe: {fields}");
    // The first decoded frame is frame 0's picture, within the encoder's loss.
    let decoded = dir.path().join("decoded.png");
    let status = Command::new("ffmpeg")
        .args(["-v", "error", "-i"])
        .arg(dir.path().join("seq/torus.mp4"))
        .args(["-frames:v", "1", "-vf", "format=rgb24,crop=201:151:0:0"])
        .arg(&decoded)
        .status()
        .unwrap();
    assert!(status.success());
    let a = image::open(&decoded).unwrap().to_rgb8();
    let b = image::open(dir.path().join("seq/frame-00000.png"))
        .unwrap()
        .to_rgb8();
    assert_eq!(a.dimensions(), b.dimensions());
    let diff: u64 = a
        .as_raw()
        .iter()
        .zip(b.as_raw())
        .map(|(x, y)| x.abs_diff(*y) as u64)
        .sum();
    let mean = diff as f64 / a.as_raw().len() as f64;
    println!("decoded frame 0 against its PNG: mean difference {mean:.2} levels");
    assert!(mean < 6.0, "mean difference {mean}");
}

#[test]
fn a_video_without_ffmpeg_fails_before_any_frame() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_painterly"))
        .args([
            "animate", "--frames", "0..2", "--out", "seq", "--video", "x.mp4",
        ])
        .env("PAINTERLY_FFMPEG", "/no/such/ffmpeg")
        .current_dir(dir.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(err.contains("--video needs ffmpeg"), "{err}");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn aov_writes_each_frames_layers_beside_its_png() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        &["animate", "--frames", "0..2", "--out", "seq", "--aov"][..],
        &["--aov-layers", "color,depth"],
        &SMALL[..],
    ]
    .concat();
    ok(&painterly(dir.path(), &args));
    for n in 0..2 {
        let exr = std::fs::read(dir.path().join(format!("seq/frame-{n:05}.exr"))).unwrap();
        // The OpenEXR magic number, and the two layers' channels in its header.
        assert_eq!(exr[..4], [0x76, 0x2f, 0x31, 0x01], "frame {n}");
        let header = String::from_utf8_lossy(&exr[..exr.len().min(2048)]).to_string();
        for c in ["R\0", "G\0", "B\0", "A\0", "Z\0"] {
            assert!(header.contains(c), "frame {n}: no channel {c:?}");
        }
        assert!(
            !header.contains("coverage"),
            "frame {n}: a layer not asked for"
        );
    }
}
