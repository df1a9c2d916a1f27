//! The command line as a user runs it.

use std::process::Command;

fn painterly(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_painterly"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

#[test]
fn the_default_run_writes_a_1280x720_png() {
    let dir = tempfile::tempdir().unwrap();
    let out = painterly(dir.path(), &[]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for expected in ["adapter:", "candidates", "drawn", "time:"] {
        assert!(
            stdout.contains(expected),
            "missing '{expected}' in:\n{stdout}"
        );
    }
    let img = image::open(dir.path().join("painterly.png")).unwrap();
    assert_eq!((img.width(), img.height()), (1280, 720));
    // Only the PNG is left behind.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

/// A pipe (as `/dev/null` or `/dev/stdout` is a device) is written into, not replaced: a file
/// renamed over it would take its place (as root, `-o /dev/null` replaced the null device).
#[test]
fn an_output_that_is_a_pipe_is_written_into_and_stays_a_pipe() {
    use std::os::unix::fs::FileTypeExt;
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("out.png");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success(), "mkfifo");
    // The reader: what comes through the pipe.
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    let out = painterly(
        dir.path(),
        &["render", "--width", "64", "--height", "48", "-o", "out.png"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // (Checked before joining the reader: with the pipe replaced, it would wait for a writer.)
    let kind = std::fs::symlink_metadata(&fifo).unwrap().file_type();
    assert!(kind.is_fifo(), "the pipe was replaced by {kind:?}");
    let bytes = reader.join().unwrap();
    let img = image::load_from_memory(&bytes).expect("a PNG through the pipe");
    assert_eq!((img.width(), img.height()), (64, 48));
    // Nothing else was left beside it.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn render_options_work_without_the_render_command_and_a_good_run_prints_no_error() {
    let dir = tempfile::tempdir().unwrap();
    // Where XDG_RUNTIME_DIR is unset (CI, containers), a successful run prints no error line.
    let out = Command::new(env!("CARGO_BIN_EXE_painterly"))
        .args([
            "--builtin",
            "sphere",
            "--width",
            "96",
            "--height",
            "64",
            "--out",
            "s.png",
        ])
        .env_remove("XDG_RUNTIME_DIR")
        .current_dir(dir.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        !stderr.to_lowercase().contains("error") && !stderr.to_lowercase().contains("warn"),
        "a successful run printed:\n{stderr}"
    );
    let img = image::open(dir.path().join("s.png")).unwrap();
    assert_eq!((img.width(), img.height()), (96, 64));
    // The same options after `render` write the same picture.
    let again = painterly(
        dir.path(),
        &[
            "render",
            "--builtin",
            "sphere",
            "--width",
            "96",
            "--height",
            "64",
            "--out",
            "r.png",
        ],
    );
    assert!(again.status.success());
    assert_eq!(
        image::open(dir.path().join("r.png")).unwrap().to_rgba8(),
        img.to_rgba8()
    );
}

#[test]
fn strokes_export_beside_the_picture_and_per_frame() {
    let dir = tempfile::tempdir().unwrap();
    let small = ["--width", "160", "--height", "90"];
    let out = painterly(
        dir.path(),
        &[
            &[
                "render",
                "--strokes",
                "s.svg",
                "--aov",
                "s.exr",
                "--out",
                "s.png",
            ][..],
            &small,
        ]
        .concat(),
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let svg = std::fs::read_to_string(dir.path().join("s.svg")).unwrap();
    let n = svg.matches("<ellipse ").count();
    assert!(
        stdout.contains(&format!("wrote s.svg ({n} strokes)")),
        "{stdout}"
    );
    assert!(stdout.contains(&format!("{n} drawn")), "{stdout}");
    let channels = "R G B A base.R base.G base.B Z N.X N.Y N.Z direction.X direction.Y object.id stroke.id style.object style.brush coverage";
    assert!(
        stdout.contains(&format!("wrote s.exr (channels {channels})")),
        "{stdout}"
    );
    assert!(std::fs::metadata(dir.path().join("s.exr")).unwrap().len() > 1000);
    let out = painterly(
        dir.path(),
        &[
            &[
                "animate",
                "--frames",
                "0..2",
                "--out",
                "seq",
                "--strokes",
                "json",
            ][..],
            &small,
        ]
        .concat(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in ["frame-00000", "frame-00001"] {
        let json: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.path().join(format!("seq/{f}.json"))).unwrap(),
        )
        .unwrap();
        assert!(json["count"].as_u64().unwrap() > 50, "{f}");
        assert!(dir.path().join(format!("seq/{f}.png")).is_file());
    }
    // No partial files are left behind.
    let hidden = std::fs::read_dir(dir.path().join("seq"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .starts_with('.')
        })
        .count();
    assert_eq!(hidden, 0);
}

#[test]
fn bad_arguments_fail_with_a_clear_message_and_no_output() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.toml"), "[strokes]\ncel = 4\n").unwrap();
    std::fs::write(
        dir.path().join("range.toml"),
        "[strokes]\nsize_variance = 3\n",
    )
    .unwrap();
    for (args, expected) in [
        (&["render", "--width", "0"][..], "--width"),
        (&["render", "--brush", "oil"], "unknown brush 'oil'"),
        (&["render", "--light", "1,2"], "three finite numbers"),
        (&["render", "--light", "-1,x,0"], "three finite numbers"),
        (&["render", "--size-variance", "NaN"], "--size-variance"),
        (
            &["render", "--model", "missing.obj"],
            "missing.obj: no such file",
        ),
        (
            &["render", "--out", "no/such/folder/x.png"],
            "does not exist",
        ),
        (&["render", "--width", "60000"], "maximum texture size"),
        (
            &["render", "--width", "100000"],
            "image.width (--width) must be a whole number within 1..=65536",
        ),
        (
            &["render", "--cell", "0"],
            "(--cell) must be a whole number within 1..=256",
        ),
        (
            &["render", "--cell", "2.5"],
            "(--cell) must be a whole number",
        ),
        (&["render", "--frobnicate"], "--frobnicate"),
        (
            &["render", "--strokes", "strokes.txt"],
            "give a .json (data) or .svg (vectors) file",
        ),
        (
            &["render", "--aov", "a.exr", "--aov-layers", "color,normals"],
            "no AOV layer 'normals'",
        ),
        (&["render", "--aov-layers", "color"], "--aov"),
        (
            &["render", "--aov", "no/such/folder/a.exr"],
            "does not exist",
        ),
        (
            &["render", "--strokes", "no/such/folder/s.svg"],
            "does not exist",
        ),
        (
            &["render", "--strokes", "s.json", "--pipeline", "vertex"],
            "drop --pipeline vertex",
        ),
        (
            &[
                "animate",
                "--frames",
                "0..1",
                "--out",
                "seq",
                "--strokes",
                "pdf",
            ],
            "invalid value 'pdf'",
        ),
        (
            &["render", "--brush-size", "-1"],
            "(--brush-size) must be a number within",
        ),
        (
            &["render", "--alpha", "NaN"],
            "(--alpha) must be a number within",
        ),
        (
            &["render", "--color-variance", "-0.1"],
            "(--color-variance) must be a number within",
        ),
        (
            &["render", "--out", "/proc/painterly-test.png"],
            "cannot write",
        ),
        (&["render", "--out", "."], "it is a folder"),
        (
            &["render", "--scene", "missing.toml"],
            "cannot read the scene file missing.toml",
        ),
        (&["render", "--scene", "bad.toml"], "unknown field `cel`"),
        (
            &["render", "--scene", "range.toml"],
            "strokes.size_variance (--size-variance) must be a number within",
        ),
        (
            &["render", "--off", "depth_scale", "--on", "depth_scale"],
            "contradict",
        ),
        (&["render", "--off", "fog"], "invalid value 'fog'"),
        (
            &["render", "--tensor-radius", "99"],
            "accuracy.tensor_radius (--tensor-radius)",
        ),
        (
            &["render", "--color-samples", "0"],
            "accuracy.color_samples (--color-samples)",
        ),
        (&["render", "--precision", "f64"], "invalid value 'f64'"),
    ] {
        let out = painterly(dir.path(), args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert!(
            stderr.contains(expected),
            "{args:?}: expected '{expected}' in:\n{stderr}"
        );
        assert!(!stderr.contains("panicked"), "{args:?} panicked:\n{stderr}");
    }
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        2,
        "a failed run left a file behind (only the two scene files belong there)"
    );
}

#[test]
fn a_png_brush_is_used_and_a_broken_one_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    // An opaque gradient: its luminance is the mask.
    let brush = image::GrayImage::from_fn(32, 16, |x, _| image::Luma([(x * 8) as u8]));
    brush.save(dir.path().join("brush.png")).unwrap();
    let args = [
        "render",
        "--width",
        "160",
        "--height",
        "120",
        "--brush",
        "brush.png",
        "--out",
        "a.png",
    ];
    let out = painterly(dir.path(), &args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let flat = painterly(
        dir.path(),
        &[
            "render", "--width", "160", "--height", "120", "--brush", "flat", "--out", "b.png",
        ],
    );
    assert!(flat.status.success());
    let (a, b) = (
        image::open(dir.path().join("a.png")).unwrap(),
        image::open(dir.path().join("b.png")).unwrap(),
    );
    assert_ne!(a.as_bytes(), b.as_bytes(), "the PNG brush changed nothing");

    std::fs::write(dir.path().join("broken.png"), b"not a png").unwrap();
    let out = painterly(
        dir.path(),
        &["render", "--brush", "broken.png", "--out", "c.png"],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && stderr.contains("broken.png: cannot be read as an image"),
        "{stderr}"
    );
    assert!(!dir.path().join("c.png").exists());
}

#[test]
fn no_adapter_says_how_to_get_one() {
    let dir = tempfile::tempdir().unwrap();
    // dx12 is not compiled in on Linux: wgpu finds no adapter at all.
    let out = Command::new(env!("CARGO_BIN_EXE_painterly"))
        .args(["render", "--out", "x.png"])
        .env("WGPU_BACKEND", "dx12")
        .current_dir(dir.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("no GPU adapter found") && stderr.contains("mesa-vulkan-drivers"),
        "{stderr}"
    );
    assert!(!dir.path().join("x.png").exists());
}

#[test]
fn overflowing_the_stroke_buffer_warns_and_still_renders() {
    let dir = tempfile::tempdir().unwrap();
    let out = painterly(
        dir.path(),
        &[
            "render",
            "--width",
            "200",
            "--height",
            "100",
            "--max-strokes",
            "10",
        ],
    );
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("the last") && stderr.contains("were dropped"),
        "{stderr}"
    );
    assert!(stdout.contains("10 drawn"), "{stdout}");
}

#[test]
fn a_zero_sized_brush_image_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    // A valid 1x1 PNG with its IHDR width patched to 0 (the decoder refuses it before we do).
    let mut png = Vec::new();
    image::GrayImage::new(1, 1)
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .unwrap();
    png[16..20].copy_from_slice(&0u32.to_be_bytes());
    std::fs::write(dir.path().join("empty.png"), &png).unwrap();
    let out = painterly(
        dir.path(),
        &["render", "--brush", "empty.png", "--out", "x.png"],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && stderr.contains("brush empty.png"),
        "{stderr}"
    );
    assert!(
        !stderr.contains("panicked") && !dir.path().join("x.png").exists(),
        "{stderr}"
    );
}

#[test]
fn a_closed_output_pipe_is_no_panic() {
    use std::io::Read;
    let dir = tempfile::tempdir().unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_painterly"))
        .args(["--explain", "--builtin", "sphere"])
        .current_dir(dir.path())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // The reader goes away before the program prints its first line (it loads the model and
    // opens the GPU first), as `| head -0` would.
    drop(child.stdout.take());
    let mut stderr = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut stderr)
        .unwrap();
    let status = child.wait().unwrap();
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_ne!(status.code(), Some(101), "exit code of a panic");
}

#[test]
fn too_few_surface_seeds_for_the_view_is_a_warning_and_the_first_seeds_are_kept() {
    let dir = tempfile::tempdir().unwrap();
    let out = painterly(
        dir.path(),
        &[
            "--anchor",
            "surface",
            "--seeds",
            "300",
            "--builtin",
            "sphere",
            "--width",
            "160",
            "--height",
            "100",
            "--cell",
            "2",
            "--out",
            "s.png",
        ],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("raise strokes.seeds (--seeds)"), "{stderr}");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("300 candidates"), "{stdout}");
}

/// wgpu's GL backend (llvmpipe through EGL here): both pipelines render, never a panic. Its
/// compute shaders cannot load a depth texture, so Generate reads the G-buffer's depth copy
/// there; the frame keeps the Vulkan frame's strokes.
#[test]
fn the_gl_backend_renders_both_pipelines() {
    let dir = tempfile::tempdir().unwrap();
    let run = |backend: &str, args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_painterly"))
            .args(["--width", "160", "--height", "90"])
            .args(args)
            .env("WGPU_BACKEND", backend)
            .current_dir(dir.path())
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout).to_string();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.success(),
            "{backend} {args:?}: {stdout}\n{stderr}"
        );
        stdout
    };
    let strokes = |stdout: &str| {
        stdout
            .lines()
            .find(|l| l.starts_with("strokes:"))
            .unwrap_or_else(|| panic!("no strokes line in {stdout}"))
            .to_string()
    };
    for anchor in ["screen", "surface"] {
        let gl = run("gl", &["--anchor", anchor, "--out", "gl.png"]);
        assert!(gl.contains("(Gl,"), "not the GL adapter:\n{gl}");
        let vulkan = run("vulkan", &["--anchor", anchor, "--out", "vulkan.png"]);
        assert_eq!(strokes(&gl), strokes(&vulkan), "{anchor}");
        let (a, b) = (
            image::open(dir.path().join("gl.png")).unwrap().to_rgba8(),
            image::open(dir.path().join("vulkan.png"))
                .unwrap()
                .to_rgba8(),
        );
        // The two rasterisers may differ on a few edge pixels, not on the strokes.
        let differ = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
        assert!(differ < 160 * 90 / 100, "{anchor}: {differ} pixels differ");
    }
    run("gl", &["--pipeline", "vertex", "--out", "vertex.png"]);
    let img = image::open(dir.path().join("vertex.png")).unwrap();
    assert_eq!((img.width(), img.height()), (160, 90));
}
