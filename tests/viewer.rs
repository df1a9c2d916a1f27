//! `painterly view` in a real window, under Xvfb (`xvfb-run`, Debian package `xvfb`, which
//! `.ci/run` installs): it starts, renders frames, survives resizes down to 0x0, writes a
//! screenshot and exits with 0; the screenshot equals the headless render of the same view.

use std::path::Path;
use std::process::{Command, Output};

fn painterly() -> Command {
    Command::new(env!("CARGO_BIN_EXE_painterly"))
}

/// `painterly ARGS` inside a fresh virtual X server, or None (with the reason printed) where
/// xvfb-run is not installed; under CI (`CI` set) that is a failure instead.
fn under_xvfb(dir: &Path, args: &[&str]) -> Option<Output> {
    if Command::new("xvfb-run").arg("--help").output().is_err() {
        let reason = "xvfb-run is not installed (apt-get install xvfb; .ci/run does)";
        if std::env::var_os("CI").is_some() {
            panic!("{reason} (CI is set: the viewer test must run)");
        }
        eprintln!("SKIPPED: {reason}");
        return None;
    }
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x1024x24"])
        .arg(env!("CARGO_BIN_EXE_painterly"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    Some(out)
}

fn log(out: &Output) -> String {
    format!(
        "status {:?}\nstdout:\n{}\nstderr:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// Tolerance, stated: the viewer paints with the headless renderer, so the same view gives the
/// same bytes; at most 0.1 % of pixels may differ, by at most 2/255 (none did when written).
#[test]
fn the_viewer_renders_and_its_screenshot_is_the_headless_render() {
    let dir = tempfile::tempdir().unwrap();
    let scene = ["--scene", "torus", "--width", "320", "--height", "240"];
    let mut args = vec!["view", "--frames", "4", "--screenshot", "shot.png"];
    args.extend(scene);
    let Some(out) = under_xvfb(dir.path(), &args) else {
        return;
    };
    assert!(out.status.success(), "{}", log(&out));
    assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
    let shot = image::open(dir.path().join("shot.png")).unwrap().to_rgba8();
    assert_eq!(shot.dimensions(), (320, 240), "{}", log(&out));

    let mut render = painterly();
    render
        .args(["render", "--out", "headless.png"])
        .args(scene)
        .current_dir(dir.path());
    let r = render.output().unwrap();
    assert!(r.status.success(), "{}", log(&r));
    let headless = image::open(dir.path().join("headless.png"))
        .unwrap()
        .to_rgba8();
    let (mut differ, mut worst) = (0usize, 0u8);
    for (a, b) in shot.pixels().zip(headless.pixels()) {
        let d = (0..4).map(|k| a.0[k].abs_diff(b.0[k])).max().unwrap();
        differ += usize::from(d > 0);
        worst = worst.max(d);
    }
    eprintln!("viewer screenshot vs headless: {differ} pixels differ, by at most {worst}");
    assert!(
        differ * 1000 <= shot.len() / 4 && worst <= 2,
        "{differ} pixels, worst {worst}"
    );
}

#[test]
fn the_viewer_survives_resizes_down_to_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let args = [
        "view",
        "--builtin",
        "sphere",
        "--width",
        "200",
        "--height",
        "150",
        // The resizes are requested at the first five redraws; the window reports each one a
        // redraw or two later, so the last frames are drawn at the final size.
        "--frames",
        "12",
        "--test-resizes",
        "0x0,1x1,0x0,333x111,240x180",
        "--screenshot",
        "after.png",
        "--window-screenshot",
        "window.png",
    ];
    let Some(out) = under_xvfb(dir.path(), &args) else {
        return;
    };
    assert!(out.status.success(), "{}", log(&out));
    let shot = image::open(dir.path().join("after.png")).unwrap();
    assert_eq!((shot.width(), shot.height()), (240, 180), "{}", log(&out));
    // The window capture has the panel and overlay drawn over the picture.
    let window = image::open(dir.path().join("window.png"))
        .unwrap()
        .to_rgba8();
    assert_eq!(window.dimensions(), (240, 180));
    assert_ne!(window.as_raw(), shot.to_rgba8().as_raw());
}

#[test]
fn an_impossible_window_size_is_an_error_not_a_panic() {
    // Outside the parameter's range, and inside it but past what a window can be (winit
    // panicked in X11 window creation past 16 bits).
    for (size, expected) in [
        ("0", "(--width) must be a whole number within"),
        ("100000", "(--width) must be a whole number within"),
        ("20000", "window is impossible"),
    ] {
        let out = painterly()
            .args(["view", "--frames", "1", "--width", size])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{size}");
        assert!(stderr.contains(expected), "{size}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

#[test]
fn without_a_display_the_viewer_says_what_to_do() {
    let out = painterly()
        .args(["view", "--frames", "1"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("no display") && stderr.contains("xvfb-run"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}
