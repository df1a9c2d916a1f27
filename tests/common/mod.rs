//! Shared by the GPU tests: one renderer per test binary, scenes, and comparisons.
#![allow(dead_code)] // reason: each test binary uses a different subset of these helpers

use std::sync::OnceLock;

use painterly::frame::types::Stroke;
use painterly::scene::mesh::shapes::Builtin;
use painterly::{FrameOutput, Readback, RenderSettings, Renderer, Scene};

/// The renderer on the adapter wgpu picks (llvmpipe here). A test fails, not skips, without one:
/// `.ci/run` installs mesa-vulkan-drivers.
pub fn renderer() -> &'static Renderer {
    static R: OnceLock<Renderer> = OnceLock::new();
    R.get_or_init(|| {
        let gpu = painterly::gpu::Gpu::new().expect("a GPU adapter (install mesa-vulkan-drivers)");
        eprintln!("adapter: {}", gpu.describe());
        Renderer::from_gpu(gpu)
    })
}

/// Where a test's input is missing here: prints why the test skips, or fails under CI (where
/// `CI` is set), so CI never passes by skipping.
pub fn skip_or_fail(reason: &str) {
    if std::env::var_os("CI").is_some() {
        panic!("{reason} (CI is set: the test must run)");
    }
    eprintln!("SKIPPED: {reason}");
}

/// The Python that imports every one of `modules` (`PAINTERLY_PYTHON`, which .ci/run sets,
/// else `python3`), or `None` after [`skip_or_fail`] where it does not; `pip` names what to
/// install.
pub fn python_with(modules: &[&str], pip: &str) -> Option<String> {
    let py = std::env::var("PAINTERLY_PYTHON").unwrap_or_else(|_| "python3".into());
    let ok = std::process::Command::new(&py)
        .args(["-c", &format!("import {}", modules.join(", "))])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        skip_or_fail(&format!(
            "{py} cannot import {} (pip install {pip}; .ci/run sets PAINTERLY_PYTHON)",
            modules.join(", ")
        ));
    }
    ok.then_some(py)
}

/// `../shared/models`, the real models, if present (else see [`skip_or_fail`]).
pub fn shared_models() -> Option<std::path::PathBuf> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/models");
    if dir.is_dir() {
        Some(dir)
    } else {
        skip_or_fail(&format!(
            "{} is absent; the real-model test needs it",
            dir.display()
        ));
        None
    }
}

/// The files of `dir` ending in `.ext`, sorted.
pub fn files_with_extension(dir: &std::path::Path, ext: &str) -> Vec<std::path::PathBuf> {
    let mut paths: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    paths.sort();
    paths
}

/// Every file under `dir` (its folders too) ending in `.ext`, sorted.
pub fn files_under(dir: &std::path::Path, ext: &str) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    let mut dirs = vec![dir.to_path_buf()];
    while let Some(d) = dirs.pop() {
        for entry in std::fs::read_dir(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display())) {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == ext) {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// Small frames on the screen grid, whose every cell the CPU twin (`cpu::generate`) follows.
pub fn settings(width: u32, height: u32, seed: u32) -> RenderSettings {
    RenderSettings {
        width,
        height,
        seed,
        cell: 3,
        anchor: painterly::settings::effects::Anchor::Screen,
        ..RenderSettings::default()
    }
}

/// A built-in mesh with the directions `s.effects` asks for, seen from its own view.
pub fn builtin_scene(b: Builtin, s: &RenderSettings) -> Scene {
    let (yaw, pitch) = b.view();
    builtin_scene_from(b, s, yaw, pitch)
}

/// [`builtin_scene`] seen from `yaw` and `pitch` degrees.
pub fn builtin_scene_from(b: Builtin, s: &RenderSettings, yaw: f32, pitch: f32) -> Scene {
    Scene::fitted(
        b.mesh().prepare_with(s.effects.mesh_directions()).unwrap(),
        yaw,
        pitch,
        s.width as f32 / s.height as f32,
    )
}

/// Gooch constants that make the shaded colour the albedo itself (no blue or yellow shift, the
/// whole albedo in both tones) and no highlight: a painted colour is then the surface's own.
pub fn paint_the_albedo(s: &mut RenderSettings) {
    s.gooch.k_blue = 0.0;
    s.gooch.k_yellow = 0.0;
    s.gooch.alpha = 1.0;
    s.gooch.beta = 1.0;
    s.effects.highlight = false;
}

pub fn render(scene: &Scene, s: &RenderSettings) -> FrameOutput {
    renderer()
        .render(scene, s, Readback::ALL)
        .expect("frame renders")
}

/// Difference of two line angles modulo pi, in radians, in [0, pi/2].
pub fn line_angle_diff(a: f32, b: f32) -> f32 {
    let d = (a - b).rem_euclid(std::f32::consts::PI);
    d.min(std::f32::consts::PI - d)
}

/// Tolerances of GPU against CPU, stated once: centre and id exact; sizes and depth to 1e-4
/// relative (pow, division and fused multiply-add differ in the last bits); angle to 1e-3 rad
/// modulo pi (atan2 differs in the last bits; a line and its opposite are the same stroke);
/// colour to one 8-bit step per channel (rounding of the packed value).
pub fn assert_strokes_match(gpu: &[Stroke], cpu: &[Stroke]) {
    assert_strokes_match_within(gpu, cpu, 0.0);
}

/// As [`assert_strokes_match`], but a share `outliers` of strokes may differ in angle or colour
/// beyond the tolerances. For the variants that sum several texels (bilinear, tensor, image
/// gradient) or place footprint samples with cos/sin: a last-bit difference in a sum or a
/// sample position can cross the confidence threshold or land on the next texel.
pub fn assert_strokes_match_within(gpu: &[Stroke], cpu: &[Stroke], outliers: f64) {
    assert_eq!(gpu.len(), cpu.len(), "stroke count");
    let mut off = 0usize;
    for (i, (g, c)) in gpu.iter().zip(cpu).enumerate() {
        assert_eq!(g.id, c.id, "stroke {i}: order (id)");
        assert_eq!(g.center, c.center, "stroke {i} (id {}): centre", g.id);
        let rel = |a: f32, b: f32| (a - b).abs() <= 1e-4 * b.abs().max(1.0);
        assert!(
            rel(g.half_size[0], c.half_size[0]) && rel(g.half_size[1], c.half_size[1]),
            "stroke {i}: size {g:?} vs {c:?}"
        );
        assert!(
            rel(g.depth, c.depth),
            "stroke {i}: depth {} vs {}",
            g.depth,
            c.depth
        );
        let (gc, cc) = (g.color.to_le_bytes(), c.color.to_le_bytes());
        let angle_ok = line_angle_diff(g.angle, c.angle) <= 1e-3;
        let color_ok = (0..4).all(|k| gc[k].abs_diff(cc[k]) <= 1);
        if !(angle_ok && color_ok) {
            off += 1;
            assert!(
                outliers > 0.0,
                "stroke {i}: angle {} vs {}, colour {gc:?} vs {cc:?}",
                g.angle,
                c.angle
            );
        }
    }
    assert!(
        off as f64 <= outliers * gpu.len() as f64,
        "{off} of {} strokes differ in angle or colour (allowed share {outliers})",
        gpu.len()
    );
}

/// Every attribute of every stroke is finite, sizes and depth positive.
pub fn assert_finite(label: &str, strokes: &[Stroke]) {
    for st in strokes {
        let v = [
            st.center[0],
            st.center[1],
            st.half_size[0],
            st.half_size[1],
            st.angle,
            st.depth,
        ];
        assert!(v.iter().all(|x| x.is_finite()), "{label}: {st:?}");
        // Depth is 0 when the depth scale is off (not read).
        assert!(
            st.half_size[0] > 0.0 && st.half_size[1] > 0.0 && st.depth >= 0.0,
            "{label}: {st:?}"
        );
    }
}

/// Every stroke finite, and the GPU's strokes and draw arguments equal to the CPU twin's on the
/// GPU's own G-buffer.
pub fn check_against_cpu(label: &str, frame: &FrameOutput) {
    check_against_cpu_within(label, frame, 0.0);
}

/// As [`check_against_cpu`], with [`assert_strokes_match_within`]'s allowance.
pub fn check_against_cpu_within(label: &str, frame: &FrameOutput, outliers: f64) {
    let strokes = frame.strokes.as_ref().unwrap();
    assert_finite(label, strokes);
    let (cpu, args) = painterly::cpu::strokes(
        &frame.params,
        frame.generate.as_ref().expect("a compute frame"),
        frame.gbuffer.as_ref().unwrap(),
        &frame.styles,
    );
    assert_eq!(frame.args, args, "{label}");
    assert_strokes_match_within(strokes, &cpu, outliers);
    eprintln!("{label}: {} strokes", strokes.len());
}

/// A `.glb` of `json` and the binary chunk `bin` (each padded to four bytes).
pub fn glb(json: &str, bin: &[u8]) -> Vec<u8> {
    let mut j = json.as_bytes().to_vec();
    while j.len() % 4 != 0 {
        j.push(b' ');
    }
    let mut b = bin.to_vec();
    while b.len() % 4 != 0 {
        b.push(0);
    }
    let total = 12 + 8 + j.len() + 8 + b.len();
    let mut out = Vec::new();
    out.extend(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend((total as u32).to_le_bytes());
    out.extend((j.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(j);
    out.extend((b.len() as u32).to_le_bytes());
    out.extend(b"BIN\0");
    out.extend(b);
    out
}

/// Where the ray through pixel position `(px, py)` (pixels, y down) of the view whose inverse
/// view-projection is `inv_view_proj` first meets the sphere at `centre` of `radius`: its
/// distance along the ray from the near plane and the point (the nearer root); `None` if the
/// ray misses it. The analytic surface the motion tests compare with.
pub fn sphere_hit(
    inv_view_proj: &glam::Mat4,
    viewport: (f32, f32),
    (px, py): (f32, f32),
    centre: glam::Vec3,
    radius: f32,
) -> Option<(f32, glam::Vec3)> {
    use painterly::scene::camera::unproject;
    let near = unproject(inv_view_proj, viewport, px, py, 0.0);
    let d = (unproject(inv_view_proj, viewport, px, py, 1.0) - near).normalize();
    let oc = near - centre;
    let (b, c) = (oc.dot(d), oc.length_squared() - radius * radius);
    let disc = b * b - c;
    (disc >= 0.0).then(|| {
        let t = -b - disc.sqrt();
        (t, near + d * t)
    })
}

/// The error (px) of each valid pixel's motion vector (`motion`, `valid` as
/// `FrameData::motion` gives them, rows of `size.0` pixels from the top) against the analytic
/// motion: the pixel centre minus where `earlier` (the pixel centre to the same surface
/// point's world position in the earlier frame, `None` where the analytic surface misses)
/// lands through the earlier view-projection `vp_a`; sorted, with [`percentile`] to read it.
pub fn motion_errors(
    motion: &[[f32; 2]],
    valid: &[f32],
    size: (u32, u32),
    vp_a: &glam::Mat4,
    earlier: impl Fn(f32, f32) -> Option<glam::Vec3>,
) -> Vec<f32> {
    let viewport = (size.0 as f32, size.1 as f32);
    let mut errors = Vec::new();
    for (i, (m, _)) in motion
        .iter()
        .zip(valid)
        .enumerate()
        .filter(|(_, (_, v))| **v == 1.0)
    {
        let (px, py) = (
            (i as u32 % size.0) as f32 + 0.5,
            (i as u32 / size.0) as f32 + 0.5,
        );
        let Some(p) = earlier(px, py) else { continue };
        let (at, _) = painterly::scene::camera::project(vp_a, viewport, p).unwrap();
        errors.push((m[0] - (px - at[0])).hypot(m[1] - (py - at[1])));
    }
    errors.sort_by(f32::total_cmp);
    errors
}

/// The `q` quantile (0..1) of `sorted`.
pub fn percentile(sorted: &[f32], q: f64) -> f32 {
    sorted[((sorted.len() - 1) as f64 * q) as usize]
}
