//! The compositor's layers (`painterly::aov`, `render --aov`): the EXR, read back by the
//! OpenEXR Python package (an independent reader), has the channels compositors expect; its
//! colour is the PNG's frame in linear light; its depth is the camera's known distance to a
//! plane it faces; its normals are a sphere's own; its stroke ids are the strokes on top, as
//! a CPU rasterisation of the drawn strokes finds them; its object ids and coverage are the
//! G-buffer's. The two layers no pass needs (normals, stroke ids) cost nothing when not asked
//! for, and asking for them leaves the painting as it was.

mod common;

use std::path::Path;
use std::process::Command;

use painterly::aov::{AovLayer, write_exr};
use painterly::scene::mesh::material::{linear_to_srgb, srgb_to_linear};
use painterly::scene::mesh::shapes::Builtin;
use painterly::settings::effects::Anchor;
use painterly::{Readback, RenderSettings};

/// The Python this test reads its files with (see [`common::python_with`]).
fn python() -> Option<String> {
    common::python_with(&["OpenEXR", "numpy"], "OpenEXR numpy")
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
        .render(&scene, &s, AovLayer::readback(&AovLayer::ALL))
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
        "N.X",
        "N.Y",
        "N.Z",
        "direction.X",
        "direction.Y",
        "object.id",
        "stroke.id",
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
    // The plane faces the camera: N is +z on it (half precision), zero off it.
    let n = ["N.X", "N.Y", "N.Z"].map(&channel);
    for (i, c) in coverage.iter().enumerate() {
        let v = [n[0][i], n[1][i], n[2][i]];
        if *c > 0.5 {
            assert!(
                v[0].abs() < 2e-3 && v[1].abs() < 2e-3 && (v[2] - 1.0).abs() < 2e-3,
                "{v:?}"
            );
        } else {
            assert_eq!(v, [0.0; 3]);
        }
    }
    // Stroke ids are the frame's, as floats.
    let ids_read = channel("stroke.id");
    let ids_gpu = frame.stroke_ids.as_ref().unwrap();
    assert!(ids_read.iter().zip(ids_gpu).all(|(a, b)| *a == *b as f32));
    assert!(ids_gpu.iter().any(|&i| i > 0));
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

/// The `style` layer: on three planes painted with three brushes (bleed 0 keeps each stroke
/// on its own plane), every pixel a stroke covers names the plane under it as the style's
/// object and that plane's brush, numbered as the header's `painterly.brushes` lists them.
#[test]
fn each_pixels_style_and_brush_are_its_top_strokes() {
    use painterly::render::{Frame, Object};
    use painterly::scene::brush::BrushKind;
    let Some(py) = python() else { return };
    let r = common::renderer();
    let mesh = Builtin::Plane.mesh().prepare().unwrap();
    let handle = r.upload_mesh(&mesh).unwrap();
    let mut s = RenderSettings {
        width: 240,
        height: 80,
        ..RenderSettings::default()
    };
    s.style.bleed = 0.0;
    let kinds = [BrushKind::Bristle, BrushKind::Flat, BrushKind::Splatter];
    let objects: Vec<Object> = (0..3)
        .map(|k| {
            Object::new(&handle)
                .with_transform(glam::Mat4::from_translation(
                    glam::Vec3::X * (k as f32 - 1.0) * 2.3,
                ))
                .with_style(painterly::StrokeStyle {
                    brush: Some(kinds[k].clone()),
                    ..s.style.clone()
                })
        })
        .collect();
    let bounds = mesh
        .bounds
        .transformed(&glam::Mat4::from_scale(glam::Vec3::new(3.4, 1.0, 1.0)));
    let camera = painterly::scene::camera::OrbitCamera::fit(&bounds, 0.0, 0.0, 35.0, 3.0);
    let readback = Readback {
        strokes: true,
        ..AovLayer::readback(&[AovLayer::Style, AovLayer::Object])
    };
    let frame = r
        .render_frame(&Frame::orbit(&objects, &camera, &s), readback)
        .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let exr = dir.path().join("styles.exr");
    let names = write_exr(&frame, &[AovLayer::Object, AovLayer::Style], &exr).unwrap();
    assert_eq!(names, ["object.id", "style.object", "style.brush"]);
    let (report, channel) = read_back(&py, &exr, dir.path());
    assert_eq!(
        report["texts"]["painterly.brushes"],
        "1 bristle, 2 flat, 3 splatter"
    );
    let (ids, style, brush) = (
        channel("object.id"),
        channel("style.object"),
        channel("style.brush"),
    );
    let tops = frame.stroke_ids.as_ref().unwrap();
    let mut painted = [0; 3];
    for i in 0..ids.len() {
        if tops[i] == 0 {
            assert_eq!((style[i], brush[i]), (0.0, 0.0), "pixel {i}");
            continue;
        }
        assert_eq!(style[i], ids[i], "pixel {i}: the top stroke's object");
        assert_eq!(brush[i], ids[i], "pixel {i}: plane k paints with brush k");
        painted[ids[i] as usize - 1] += 1;
    }
    assert!(painted.iter().all(|&n| n > 1000), "{painted:?}");
}

#[test]
fn normals_are_the_spheres_own() {
    // Each covered pixel's view-space position from its depth, against the sphere's centre:
    // the direction between them is the normal the surface has there.
    let s = common::settings(160, 120, 3);
    let scene = common::builtin_scene(Builtin::Sphere, &s);
    let frame = common::renderer()
        .render(&scene, &s, AovLayer::readback(&[AovLayer::Normal]))
        .unwrap();
    let n = frame.normals.as_ref().unwrap();
    let g = frame.gbuffer.as_ref().unwrap();
    let m = &scene.mesh.vertices;
    let centre = m
        .iter()
        .map(|v| glam::Vec3::from(v.position))
        .sum::<glam::Vec3>()
        / m.len() as f32;
    let view = scene.camera.view();
    let inverse = scene.camera.projection(160.0 / 120.0).inverse();
    let c = view.transform_point3(centre);
    let mut angles = Vec::new();
    for (i, t) in g.color.iter().enumerate() {
        let got = glam::Vec3::from(n[i]);
        if t[3] < 0.5 {
            assert_eq!(got, glam::Vec3::ZERO, "pixel {i} is background");
            continue;
        }
        let (x, y) = ((i % 160) as f32 + 0.5, (i / 160) as f32 + 0.5);
        let ndc = glam::Vec3::new(x / 160.0 * 2.0 - 1.0, 1.0 - y / 120.0 * 2.0, g.depth[i]);
        let want = (inverse.project_point3(ndc) - c).normalize();
        angles.push(
            got.normalize()
                .dot(want)
                .clamp(-1.0, 1.0)
                .acos()
                .to_degrees(),
        );
    }
    angles.sort_by(f32::total_cmp);
    let mean = angles.iter().sum::<f32>() / angles.len() as f32;
    let p99 = angles[angles.len() * 99 / 100];
    println!(
        "N against the sphere's own normal over {} pixels: mean {mean:.3} deg, 99th percentile {p99:.3} deg",
        angles.len()
    );
    assert!(angles.len() > 3000);
    assert!(mean < 0.5 && p99 < 2.0, "mean {mean}, p99 {p99}");
}

/// The brush mask's bilinear sample at `uv` (level 0, clamped to its edge), as the GPU's
/// sampler reads it.
fn bilinear(mask: &painterly::scene::brush::BrushMask, uv: glam::Vec2) -> f32 {
    let (w, h) = (mask.width as i32, mask.height as i32);
    let x = uv.x * w as f32 - 0.5;
    let y = uv.y * h as f32 - 0.5;
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let t = |i: i32, j: i32| {
        mask.texels[(j.clamp(0, h - 1) * w + i.clamp(0, w - 1)) as usize] as f32 / 255.0
    };
    let (i, j) = (x0 as i32, y0 as i32);
    let top = t(i, j) * (1.0 - fx) + t(i + 1, j) * fx;
    let bottom = t(i, j + 1) * (1.0 - fx) + t(i + 1, j + 1) * fx;
    top * (1.0 - fy) + bottom * fy
}

/// The top stroke at each pixel as the stroke-id pass defines it, on the CPU: every drawn
/// stroke in paint order over the pixels its quad covers, keeping those where the brush
/// (times the quad's antialiased edge) covers at least half.
fn cpu_stroke_ids(
    strokes: &[painterly::frame::types::Stroke],
    mask: &painterly::scene::brush::BrushMask,
    (w, h): (u32, u32),
) -> Vec<u32> {
    let mut ids = vec![0u32; (w * h) as usize];
    for s in strokes {
        let along = glam::Vec2::new(s.angle.cos(), s.angle.sin());
        let across = glam::Vec2::new(-along.y, along.x);
        let [hx, hy] = s.half_size;
        // d(uv)/d(pixel), y down: the shader's fwidth.
        let width = glam::Vec2::new(
            (along.x.abs() + along.y.abs()) / (2.0 * hx),
            (across.x.abs() + across.y.abs()) / (2.0 * hy),
        );
        let r = hx.max(hy).ceil() as i32 + 1;
        let (cx, cy) = (s.center[0].floor() as i32, s.center[1].floor() as i32);
        for y in (cy - r).max(0)..(cy + r + 1).min(h as i32) {
            for x in (cx - r).max(0)..(cx + r + 1).min(w as i32) {
                let o =
                    glam::Vec2::new(x as f32 + 0.5 - s.center[0], s.center[1] - (y as f32 + 0.5));
                let corner = glam::Vec2::new(o.dot(along) / hx, o.dot(across) / hy);
                if corner.x.abs() >= 1.0 || corner.y.abs() >= 1.0 {
                    continue;
                }
                let uv = corner * 0.5 + 0.5;
                let to_edge = uv.min(glam::Vec2::ONE - uv) / width.max(glam::Vec2::splat(1e-6));
                let edge = to_edge.x.min(to_edge.y).clamp(0.0, 1.0);
                if bilinear(mask, uv) * edge >= 0.5 {
                    ids[(y as u32 * w + x as u32) as usize] = s.id + 1;
                }
            }
        }
    }
    ids
}

#[test]
fn stroke_ids_are_the_strokes_on_top_and_cost_the_painting_nothing() {
    use painterly::settings::effects::BrushFilter;
    // Bleed 1 and the full-size mask: the CPU's rasterisation needs no silhouette clip and no
    // mip chain to be the pass's twin.
    let mut s = common::settings(200, 150, 7);
    s.style.bleed = 1.0;
    s.accuracy.brush_filter = BrushFilter::Bilinear;
    let scene = common::builtin_scene(Builtin::Torus, &s);
    let r = common::renderer();
    let plain = r.render(&scene, &s, Readback::ALL).unwrap();
    assert!(plain.stroke_ids.is_none() && plain.normals.is_none());
    let frame = r
        .render(
            &scene,
            &s,
            Readback {
                stroke_ids: true,
                ..Readback::ALL
            },
        )
        .unwrap();
    assert_eq!(
        frame.image.as_raw(),
        plain.image.as_raw(),
        "asking for the ids changed the painting"
    );
    let strokes = frame.strokes.as_ref().unwrap();
    let gpu = frame.stroke_ids.as_ref().unwrap();
    let cpu = cpu_stroke_ids(strokes, &s.brush.mask().unwrap(), (200, 150));
    let ids: std::collections::HashSet<u32> = strokes.iter().map(|s| s.id + 1).collect();
    assert!(
        gpu.iter().all(|i| *i == 0 || ids.contains(i)),
        "an id no drawn stroke has"
    );
    let either = gpu
        .iter()
        .zip(&cpu)
        .filter(|(g, c)| **g > 0 || **c > 0)
        .count();
    let agree = gpu
        .iter()
        .zip(&cpu)
        .filter(|(g, c)| **g == **c && **g > 0)
        .count();
    let share = agree as f64 / either as f64;
    println!(
        "stroke.id against the CPU rasterisation of {} strokes: {agree} of {either} pixels agree ({:.2} %)",
        strokes.len(),
        100.0 * share
    );
    assert!(either > 2000);
    assert!(share > 0.98, "{share}");
}

#[test]
fn stroke_ids_stay_with_their_strokes_as_the_camera_turns() {
    // The surface anchor: a stroke is its seed's, so the same seed keeps its id from frame to
    // frame: the strokes on top after a 1-degree turn are nearly all the same strokes, and a
    // pixel's top stroke mostly the same one (the strokes move with the surface, so pixels at
    // their edges change hands).
    let mut s = common::settings(200, 150, 11);
    s.anchor = Anchor::Surface;
    let r = common::renderer();
    let at = |yaw: f32| {
        let scene = common::builtin_scene_from(Builtin::Sphere, &s, yaw, 20.0);
        r.render(&scene, &s, AovLayer::readback(&[AovLayer::Stroke]))
            .unwrap()
            .stroke_ids
            .unwrap()
    };
    let (a, b) = (at(30.0), at(31.0));
    let on = a.iter().zip(&b).filter(|(x, y)| **x > 0 && **y > 0).count();
    let same = a
        .iter()
        .zip(&b)
        .filter(|(x, y)| **x > 0 && **x == **y)
        .count();
    let share = same as f64 / on as f64;
    let set = |v: &[u32]| -> std::collections::HashSet<u32> {
        v.iter().copied().filter(|&i| i > 0).collect()
    };
    let (sa, sb) = (set(&a), set(&b));
    let kept = sa.intersection(&sb).count() as f64 / sa.len() as f64;
    println!(
        "stroke.id across a 1-degree turn: {} of {} strokes on top somewhere stay so ({:.1} %)",
        sa.intersection(&sb).count(),
        sa.len(),
        100.0 * kept
    );
    assert!(kept > 0.9, "{kept}");
    println!(
        "stroke.id across a 1-degree turn: {same} of {on} pixels keep their stroke ({:.1} %)",
        100.0 * share
    );
    assert!(on > 2000);
    assert!(share > 0.8, "{share}");
}

#[test]
fn a_scene_files_output_table_writes_the_exr_for_render_and_animate() {
    let Some(py) = python() else { return };
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("shot.toml");
    std::fs::write(
        &scene,
        "[model]\nbuiltin = \"sphere\"\n[image]\nwidth = 96\nheight = 64\n\
         [output]\naov = \"shot.exr\"\naov_layers = [\"depth\", \"stroke\", \"style\"]\n",
    )
    .unwrap();
    let run = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_painterly"))
            .args(args)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let png = dir.path().join("shot.png");
    let stdout = run(&[
        "render",
        "--scene",
        scene.to_str().unwrap(),
        "--out",
        png.to_str().unwrap(),
    ]);
    assert!(
        stdout.contains("channels Z stroke.id style.object style.brush"),
        "{stdout}"
    );
    let exr = dir.path().join("shot.exr");
    let (report, _) = read_back(&py, &exr, dir.path());
    let mut names: Vec<&String> = report["channels"].as_object().unwrap().keys().collect();
    names.sort();
    assert_eq!(names, ["Z", "stroke.id", "style.brush", "style.object"]);
    let seq = dir.path().join("seq");
    run(&[
        "animate",
        "--scene",
        scene.to_str().unwrap(),
        "--frames",
        "0..2",
        "--out",
        seq.to_str().unwrap(),
    ]);
    for n in 0..2 {
        let exr = seq.join(format!("frame-{n:05}.exr"));
        let (report, _) = read_back(&py, &exr, dir.path());
        assert_eq!(
            report["channels"].as_object().unwrap().len(),
            4,
            "{}",
            exr.display()
        );
    }
}

/// Motion vectors (`animate --aov-layers motion`) on a sphere the camera turns 3 degrees about:
/// against the analytic motion (each pixel's ray met with the true sphere, that point projected
/// by the earlier camera) within 0.1 px (median) and 0.5 px (99th percentile) where valid; the
/// sphere's far side and the background are not valid. Then the command line writes the layer
/// for each frame of a sequence (its first frame all invalid), read back by OpenEXR, and
/// `render` refuses it with the reason.
#[test]
fn motion_vectors_are_the_surfaces_own_motion() {
    use painterly::measure::coherence::FrameData;
    let s = RenderSettings {
        width: 320,
        height: 240,
        ..RenderSettings::default()
    };
    let mut scene = common::builtin_scene_from(Builtin::Sphere, &s, 20.0, 15.0);
    let first = common::render(&scene, &s);
    let before = scene.camera;
    scene.camera.yaw_deg += 3.0;
    let second = common::render(&scene, &s);
    let after = scene.camera;
    let a = FrameData::of_frame(first, &before, &s).unwrap();
    let b = FrameData::of_frame(second, &after, &s).unwrap();
    let (motion, valid) = b.motion(Some(&a));
    let aspect = s.width as f32 / s.height as f32;
    let (vp_a, vp_b) = (
        before.camera(aspect).view_projection(),
        after.camera(aspect).view_projection(),
    );
    let inv_b = vp_b.inverse();
    let viewport = (s.width as f32, s.height as f32);
    let centre = scene.mesh.bounds.center();
    let radius = (scene.mesh.bounds.max - scene.mesh.bounds.min).x / 2.0;
    // The ray through each pixel centre, met with the sphere.
    let errors = common::motion_errors(&motion, &valid, (s.width, s.height), &vp_a, |px, py| {
        Some(common::sphere_hit(&inv_b, viewport, (px, py), centre, radius)?.1)
    });
    let covered = valid.iter().filter(|&&v| v == 1.0).count();
    let pct = |q: f64| common::percentile(&errors, q);
    let mean_motion = motion
        .iter()
        .zip(&valid)
        .filter(|(_, v)| **v == 1.0)
        .map(|(m, _)| m[0].hypot(m[1]))
        .sum::<f32>()
        / covered as f32;
    eprintln!(
        "motion on a sphere turned 3 degrees: {} valid pixels, mean motion {mean_motion:.2} px; \
         error against the analytic motion {:.4} px (median), {:.4} px (99th percentile)",
        covered,
        pct(0.5),
        pct(0.99)
    );
    assert!(covered > 10_000 && errors.len() > covered * 9 / 10);
    assert!(mean_motion > 2.0, "{mean_motion}");
    assert!(pct(0.5) < 0.1 && pct(0.99) < 0.5);
    // The background is not valid.
    let g = b
        .object
        .iter()
        .zip(&valid)
        .filter(|(o, v)| !**o && **v != 0.0)
        .count();
    assert_eq!(g, 0);

    // The command line: each frame's EXR has the layer; the first frame's is all invalid.
    let Some(py) = python() else { return };
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_painterly"))
        .args([
            "animate", "--scene", "sphere", "--width", "96", "--height", "64",
        ])
        .args([
            "--frames",
            "0..2",
            "--step",
            "1",
            "--aov",
            "--aov-layers",
            "motion,depth",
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
    for (n, moving) in [(0, false), (1, true)] {
        let exr = dir.path().join(format!("frame-{n:05}.exr"));
        let (report, channel) = read_back(&py, &exr, dir.path());
        let mut names: Vec<&String> = report["channels"].as_object().unwrap().keys().collect();
        names.sort();
        assert_eq!(names, ["Z", "motion.X", "motion.Y", "motion.valid"]);
        let valid = channel("motion.valid")
            .iter()
            .filter(|&&v| v == 1.0)
            .count();
        assert_eq!(valid > 0, moving, "frame {n}: {valid} valid pixels");
    }
    let refused = Command::new(env!("CARGO_BIN_EXE_painterly"))
        .args(["render", "--aov"])
        .arg(dir.path().join("x.exr"))
        .args(["--aov-layers", "motion", "--out"])
        .arg(dir.path().join("x.png"))
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&refused.stderr);
    assert!(
        !refused.status.success() && e.contains("painterly animate"),
        "{e}"
    );
}
