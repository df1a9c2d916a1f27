//! USD scenes read as Pixar's library reads them: `tests/tools/usd_scenes.py` writes scenes with
//! `pxr` (PyPI usd-core) and what `pxr` composes of them; painterly's reader must agree on every
//! mesh's world-space triangles, normals and colours (within 1e-5), the cameras, the lights, the
//! time samples, and a frame's object ids (against a rasterisation of pxr's triangles).
#![cfg(feature = "usd")]

mod common;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::{DMat4, DVec3, DVec4, Vec3};
use painterly::scene::mesh::gltf::{FileLightKind, FileProjection};
use painterly::scene::mesh::material::srgb_to_linear;
use painterly::scene::mesh::{LoadedModel, load_model};
use serde_json::Value;

/// The scenes and their references, written once for every test here (`None`: skipped).
fn scenes() -> Option<&'static Path> {
    static DIR: std::sync::OnceLock<Option<PathBuf>> = std::sync::OnceLock::new();
    DIR.get_or_init(|| {
        let py = common::python_with(&["pxr"], "usd-core")?;
        let dir = tempfile::tempdir().unwrap().keep();
        let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/tools/usd_scenes.py");
        let out = std::process::Command::new(py)
            .arg(script)
            .arg(&dir)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "usd_scenes.py: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        Some(dir)
    })
    .as_deref()
}

fn reference(dir: &Path, name: &str) -> Value {
    serde_json::from_slice(&std::fs::read(dir.join(format!("{name}.json"))).unwrap()).unwrap()
}

/// pxr's file space to painterly's world: metres, y up.
fn to_world(r: &Value) -> DMat4 {
    let up = if r["up_axis"] == "Z" {
        DMat4::from_rotation_x(-std::f64::consts::FRAC_PI_2)
    } else {
        DMat4::IDENTITY
    };
    DMat4::from_scale(DVec3::splat(r["meters_per_unit"].as_f64().unwrap())) * up
}

fn vec3(v: &Value) -> DVec3 {
    DVec3::new(
        v[0].as_f64().unwrap(),
        v[1].as_f64().unwrap(),
        v[2].as_f64().unwrap(),
    )
}

/// A Gf matrix (rows, row vectors) as glam's (columns, column vectors).
fn matrix(v: &Value) -> DMat4 {
    let flat: Vec<f64> = (0..4)
        .flat_map(|r| (0..4).map(move |c| v[r][c].as_f64().unwrap()))
        .collect();
    DMat4::from_cols_slice(&flat)
}

/// The model's part called `name` (its index), or a failure listing them.
fn part(model: &LoadedModel, name: &str) -> usize {
    let names: Vec<&str> = model.styles.parts.iter().map(|p| p.name.as_str()).collect();
    names
        .iter()
        .position(|n| *n == name)
        .unwrap_or_else(|| panic!("no part {name}; painterly read {names:?}"))
}

fn close(a: DVec3, b: DVec3, tol: f64) -> bool {
    (a - b).abs().max_element() <= tol
}

/// Every mesh's triangles in world space, its authored normals and its colours (displayColor,
/// or the bound material's diffuse colour) are pxr's, within 1e-5, in the three formats (the
/// package's texture read from inside it).
#[test]
fn meshes_are_what_pxr_composes() {
    let Some(dir) = scenes() else { return };
    let r = reference(dir, "still");
    let c = to_world(&r);
    let rot = DMat4::from_rotation_x(if r["up_axis"] == "Z" {
        -std::f64::consts::FRAC_PI_2
    } else {
        0.0
    });
    for file in ["still.usda", "still.usdc", "still.usdz"] {
        let model = load_model(&dir.join(file)).unwrap();
        let m = &model.mesh;
        let meshes = r["meshes"].as_array().unwrap();
        assert_eq!(model.parts.len(), meshes.len(), "{file}: the parts");
        let mut worst = [0.0f64; 3];
        for e in meshes {
            let name = e["name"].as_str().unwrap();
            let k = part(&model, name);
            let t = &e["times"][0];
            let corners = t["corners"].as_array().unwrap();
            let indices = &m.indices[model.parts[k].clone()];
            assert_eq!(indices.len(), corners.len(), "{file} {name}: its corners");
            let material = &e["material"];
            for (j, (&i, p)) in indices.iter().zip(corners).enumerate() {
                let i = i as usize;
                let ours = m.positions[i].as_dvec3();
                let theirs = c.transform_point3(vec3(p));
                worst[0] = worst[0].max((ours - theirs).abs().max_element());
                assert!(
                    close(ours, theirs, 1e-5),
                    "{file} {name} corner {j}: {ours} against pxr's {theirs}"
                );
                if let Some(n) = t["normals"].as_array().filter(|n| !n.is_empty()) {
                    let theirs = rot.transform_vector3(vec3(&n[j])).normalize();
                    let ours = m.normals[i].as_dvec3();
                    worst[1] = worst[1].max((ours - theirs).abs().max_element());
                    assert!(
                        close(ours, theirs, 1e-5),
                        "{file} {name} normal {j}: {ours} against {theirs}"
                    );
                }
                let want = match (&material["diffuse"], t["colors"].as_array()) {
                    (Value::Array(_), _) => Some(vec3(&material["diffuse"])),
                    (_, Some(cs)) if !cs.is_empty() && material.is_null() => Some(vec3(&cs[j])),
                    _ => None,
                };
                if let Some(want) = want {
                    let ours = m.colors[i].truncate().to_array().map(srgb_to_linear);
                    let ours = Vec3::from(ours).as_dvec3();
                    worst[2] = worst[2].max((ours - want).abs().max_element());
                    assert!(
                        close(ours, want, 1e-5),
                        "{file} {name} colour {j}: {ours} against {want}"
                    );
                }
            }
            if material["texture"].is_string() {
                let v = indices[0] as usize;
                assert_ne!(
                    m.texture_of[v],
                    painterly::pod::NO_TEXTURE,
                    "{file} {name}: its texture"
                );
            }
        }
        eprintln!(
            "{file}: {} meshes; largest differences from pxr: points {:.1e} m, normals {:.1e}, colours {:.1e}",
            meshes.len(),
            worst[0],
            worst[1],
            worst[2]
        );
    }
}

/// The cameras' views and lenses, and the light's direction, are pxr's.
#[test]
fn cameras_and_lights_are_what_pxr_composes() {
    let Some(dir) = scenes() else { return };
    let r = reference(dir, "still");
    let c = to_world(&r);
    let model = load_model(&dir.join("still.usda")).unwrap();
    let cams = r["cameras"].as_array().unwrap();
    assert_eq!(model.cameras.len(), cams.len());
    for (ours, theirs) in model.cameras.iter().zip(cams) {
        assert_eq!(ours.name, theirs["name"].as_str().unwrap());
        let t = &theirs["times"][0];
        let view = (c * matrix(&t["to_world"])).inverse();
        let ours_view = ours.view.as_dmat4();
        for (a, b) in ours_view.to_cols_array().iter().zip(view.to_cols_array()) {
            assert!(
                (a - b).abs() <= 1e-5 * b.abs().max(1.0),
                "{}: view {ours_view} against {view}",
                ours.name
            );
        }
        let p = matrix(&t["projection"]);
        let FileProjection::Perspective { yfov, aspect, .. } = ours.projection else {
            panic!("{}: not a perspective camera", ours.name)
        };
        let sy = 1.0 / (0.5 * yfov as f64).tan();
        let sx = sy / aspect.unwrap() as f64;
        assert!(
            (sy - p.y_axis.y).abs() < 1e-5,
            "{}: y scale {sy} against {}",
            ours.name,
            p.y_axis.y
        );
        assert!(
            (sx - p.x_axis.x).abs() < 1e-5,
            "{}: x scale {sx} against {}",
            ours.name,
            p.x_axis.x
        );
    }
    let lights = r["lights"].as_array().unwrap();
    assert_eq!(model.lights.len(), lights.len());
    for (ours, theirs) in model.lights.iter().zip(lights) {
        assert_eq!(ours.kind, FileLightKind::Directional);
        let want = c.transform_vector3(vec3(&theirs["direction"])).normalize();
        assert!(
            close(ours.direction.as_dvec3(), want, 1e-5),
            "{}: {} against {want}",
            ours.name,
            ours.direction
        );
    }
}

/// Time samples: at every sampled time and between them, every mesh's posed points (its
/// transform's samples and its points') are pxr's.
#[test]
fn time_samples_move_the_meshes_as_pxr_does() {
    let Some(dir) = scenes() else { return };
    let r = reference(dir, "anim");
    let c = to_world(&r);
    let model = load_model(&dir.join("anim.usda")).unwrap();
    let m = &model.mesh;
    let rig = m.rig.as_ref().expect("a rig for the moving transform");
    let (start, tcps) = (r["start"].as_f64().unwrap(), r["tcps"].as_f64().unwrap());
    assert!(
        !m.morph.is_empty(),
        "the wave's points move by morph targets"
    );
    for (ti, tc) in r["times"].as_array().unwrap().iter().enumerate() {
        let t = ((tc.as_f64().unwrap() - start) / tcps) as f32;
        let palette = rig.palette(t);
        let weights: Vec<Vec<f32>> = m.morph_sets.iter().map(|s| s.weights_at(t)).collect();
        let posed = |i: usize| {
            let mut p = m.positions[i];
            let mv = &m.morph[i];
            let none = Vec::new();
            for (k, w) in weights
                .get(mv.set as usize)
                .unwrap_or(&none)
                .iter()
                .enumerate()
            {
                p += *w * Vec3::from_slice(&mv.deltas[k][..3]);
            }
            palette[m.joints[i][0] as usize]
                .transform_point3(p)
                .as_dvec3()
        };
        for e in r["meshes"].as_array().unwrap() {
            let name = e["name"].as_str().unwrap();
            let k = part(&model, name);
            let corners = e["times"][ti]["corners"].as_array().unwrap();
            let mut worst = 0.0f64;
            for (&i, p) in m.indices[model.parts[k].clone()].iter().zip(corners) {
                let (ours, theirs) = (posed(i as usize), c.transform_point3(vec3(p)));
                worst = worst.max((ours - theirs).abs().max_element());
            }
            eprintln!("time code {tc}: {name} within {worst:.1e} of pxr");
            assert!(
                worst <= 1e-5,
                "time code {tc}: {name} is {worst} from pxr's"
            );
        }
    }
}

/// Meshes that move by their time samples (the spinning pyramid's transform, the waving sheet's
/// points) keep their surface strokes: of the frame's strokes one frame apart (at 24 frames a
/// second), at least 90 % are drawn again by id.
#[test]
fn moving_points_keep_their_strokes() {
    use painterly::render::Readback;
    use painterly::settings::scene_file::{ModelSource, SceneSpec};
    let Some(dir) = scenes() else { return };
    let mut spec = SceneSpec::builtin("knot").unwrap();
    spec.model = ModelSource::File(dir.join("anim.usda"));
    spec.settings.width = 480;
    spec.settings.height = 270;
    spec.settings.anchor = painterly::settings::effects::Anchor::Surface;
    let (mut scene, _) = spec.build().unwrap();
    let ids = |scene: &painterly::scene::Scene| -> std::collections::HashSet<u32> {
        let f = common::renderer()
            .render(scene, &spec.settings, Readback::ALL)
            .unwrap();
        f.strokes.unwrap().iter().map(|s| s.id).collect()
    };
    let mut kept = Vec::new();
    for frame in [3.0f32, 10.0, 18.0] {
        scene.time = frame / 24.0;
        let a = ids(&scene);
        scene.time = (frame + 1.0) / 24.0;
        let b = ids(&scene);
        let share = a.intersection(&b).count() as f64 / a.len() as f64;
        eprintln!(
            "frame {frame} to {}: {:.1} % of {} strokes kept",
            frame + 1.0,
            100.0 * share,
            a.len()
        );
        kept.push(share);
    }
    assert!(kept.iter().all(|&k| k >= 0.9), "{kept:?}");
}

/// A moving camera's time samples move the scene's camera: at each time, looking through it
/// puts the eye where pxr's camera is, looking its way.
#[test]
fn a_moving_camera_is_where_pxr_puts_it() {
    use painterly::settings::scene_file::{CameraSpec, ModelSource, SceneSpec};
    let Some(dir) = scenes() else { return };
    let r = reference(dir, "anim");
    let c = to_world(&r);
    let mut spec = SceneSpec::builtin("knot").unwrap();
    spec.model = ModelSource::File(dir.join("anim.usda"));
    spec.camera = CameraSpec {
        file: Some(0),
        ..CameraSpec::default()
    };
    let scene = spec.build().unwrap().0;
    assert!(
        !scene.camera_moves.is_empty(),
        "the camera's samples are read"
    );
    let (start, tcps) = (r["start"].as_f64().unwrap(), r["tcps"].as_f64().unwrap());
    for (ti, tc) in r["times"].as_array().unwrap().iter().enumerate() {
        let t = ((tc.as_f64().unwrap() - start) / tcps) as f32;
        let to_world = c * matrix(&r["cameras"][0]["times"][ti]["to_world"]);
        let eye = to_world.transform_point3(DVec3::ZERO);
        let ahead = to_world.transform_vector3(-DVec3::Z).normalize();
        let cam = scene.camera_at(t);
        let ours = cam.eye().as_dvec3();
        eprintln!("time code {tc}: eye {ours} against pxr's {eye}");
        assert!(
            close(ours, eye, 1e-5),
            "time code {tc}: eye {ours} against pxr's {eye}"
        );
        assert!(
            close(-cam.direction().as_dvec3(), ahead, 1e-5),
            "time code {tc}: its direction"
        );
    }
}

/// A frame through the file's camera: each object's pixels are those of a rasterisation of
/// pxr's triangles through pxr's camera (IoU at least 0.99 for each object).
#[test]
fn the_frames_object_ids_are_pxrs_triangles() {
    use painterly::settings::scene_file::{CameraSpec, ModelSource, SceneSpec};
    let Some(dir) = scenes() else { return };
    let r = reference(dir, "still");
    let (w, h) = (640usize, 360usize);
    let mut spec = SceneSpec::builtin("knot").unwrap();
    spec.model = ModelSource::File(dir.join("still.usda"));
    spec.settings.width = w as u32;
    spec.settings.height = h as u32;
    spec.camera = CameraSpec {
        file: Some(0),
        ..CameraSpec::default()
    };
    let scene = spec.build().unwrap().0;
    let frame = common::render(&scene, &spec.settings);
    let ids = &frame.gbuffer.as_ref().unwrap().object;
    let names = scene.object_names();
    // pxr's triangles through pxr's camera, nearest first (view depth).
    let cam = &r["cameras"][0]["times"][0];
    let to_view = matrix(&cam["to_world"]).inverse();
    let proj = matrix(&cam["projection"]);
    let mut theirs = vec![0u32; w * h];
    let mut depth = vec![f64::INFINITY; w * h];
    for e in r["meshes"].as_array().unwrap() {
        let id = 1 + names
            .iter()
            .position(|n| n == e["name"].as_str().unwrap())
            .unwrap() as u32;
        let corners = e["times"][0]["corners"].as_array().unwrap();
        for tri in corners.chunks(3) {
            let v: Vec<(f64, f64, f64)> = tri
                .iter()
                .map(|p| {
                    let q = to_view.transform_point3(vec3(p));
                    let clip = proj * DVec4::new(q.x, q.y, q.z, 1.0);
                    let (x, y) = (clip.x / clip.w, clip.y / clip.w);
                    ((x + 1.0) * 0.5 * w as f64, (1.0 - y) * 0.5 * h as f64, -q.z)
                })
                .collect();
            raster(&v, w, h, |i, z| {
                if z < depth[i] {
                    depth[i] = z;
                    theirs[i] = id;
                }
            });
        }
    }
    let mut ious = HashMap::new();
    for id in 1..=names.len() as u32 {
        let a = ids.iter().filter(|&&x| x == id).count();
        let b = theirs.iter().filter(|&&x| x == id).count();
        let both = ids
            .iter()
            .zip(&theirs)
            .filter(|(x, y)| **x == id && **y == id)
            .count();
        let iou = both as f64 / (a + b - both).max(1) as f64;
        eprintln!(
            "{}: {a} px, pxr's {b} px, IoU {iou:.4}",
            names[id as usize - 1]
        );
        ious.insert(names[id as usize - 1].clone(), (iou, b));
    }
    for (name, (iou, px)) in &ious {
        assert!(
            *px > 0,
            "{name} is not in pxr's frame: the camera misses it"
        );
        assert!(*iou >= 0.99, "{name}: IoU {iou:.4} with pxr's triangles");
    }
}

/// Pixel centres inside screen triangle `v` (x, y in pixels from the top left, view depth),
/// either winding, with their interpolated depth.
fn raster(v: &[(f64, f64, f64)], w: usize, h: usize, mut hit: impl FnMut(usize, f64)) {
    let edge = |a: (f64, f64, f64), b: (f64, f64, f64), x: f64, y: f64| {
        (b.0 - a.0) * (y - a.1) - (b.1 - a.1) * (x - a.0)
    };
    let area = edge(v[0], v[1], v[2].0, v[2].1);
    if area == 0.0 || v.iter().any(|p| p.2 <= 0.0) {
        return;
    }
    let (x0, x1) = (
        v.iter().map(|p| p.0).fold(f64::MAX, f64::min),
        v.iter().map(|p| p.0).fold(f64::MIN, f64::max),
    );
    let (y0, y1) = (
        v.iter().map(|p| p.1).fold(f64::MAX, f64::min),
        v.iter().map(|p| p.1).fold(f64::MIN, f64::max),
    );
    for y in (y0.floor().max(0.0) as usize)..(y1.ceil().min(h as f64) as usize) {
        for x in (x0.floor().max(0.0) as usize)..(x1.ceil().min(w as f64) as usize) {
            let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
            let b = [
                edge(v[1], v[2], px, py) / area,
                edge(v[2], v[0], px, py) / area,
                edge(v[0], v[1], px, py) / area,
            ];
            if b.iter().all(|&c| c >= 0.0) {
                // Perspective-correct depth: 1/z is linear on the screen.
                let inv = b[0] / v[0].2 + b[1] / v[1].2 + b[2] / v[2].2;
                hit(y * w + x, 1.0 / inv);
            }
        }
    }
}

/// The reader says what it leaves out and refuses what it cannot read, naming the file.
#[test]
fn bad_and_partial_usd_files_are_said_so() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("broken.usda");
    std::fs::write(
        &bad,
        "#usda 1.0\ndef Mesh \"M\" {\n  point3f[] points = [(0, 0, 0), (1, 0\n",
    )
    .unwrap();
    let e = load_model(&bad)
        .err()
        .expect("a broken file is refused")
        .to_string();
    assert!(e.contains("broken.usda") && e.contains("USD"), "{e}");
    let bin = dir.path().join("garbage.usdc");
    std::fs::write(&bin, b"PXR-USDC\x00\x07\x00\x00garbage").unwrap();
    let e = load_model(&bin)
        .err()
        .expect("a broken binary file is refused")
        .to_string();
    assert!(e.contains("garbage.usdc"), "{e}");
    // A binary file the fuzzer made, whose section size overflows inside the openusd crate
    // (a panic there; the size check refuses it first): an error naming the file and the size.
    let crash = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/seeds/usd/crash-usdc-section-size-overflow.usdc");
    let e = load_model(&crash)
        .err()
        .expect("the fuzzer's file is refused")
        .to_string();
    assert!(
        e.contains("crash-usdc-section-size-overflow.usdc") && e.contains("past the file"),
        "{e}"
    );
    let none = dir.path().join("empty.usda");
    std::fs::write(
        &none,
        "#usda 1.0\ndef Xform \"W\" {\n  def Sphere \"S\" {}\n}\n",
    )
    .unwrap();
    let e = load_model(&none)
        .err()
        .expect("nothing to draw")
        .to_string();
    assert!(e.contains("no mesh painterly can draw"), "{e}");
    let idx = dir.path().join("index.usda");
    std::fs::write(
        &idx,
        "#usda 1.0\ndef Mesh \"M\" {\n  point3f[] points = [(0,0,0),(1,0,0),(0,1,0)]\n  int[] faceVertexCounts = [3]\n  int[] faceVertexIndices = [0, 1, 7]\n}\n",
    )
    .unwrap();
    let e = load_model(&idx)
        .err()
        .expect("an index past the points")
        .to_string();
    assert!(
        e.contains("/M") && e.contains("faceVertexIndices has 7"),
        "{e}"
    );
}

/// The program reads a USD file in a child process first: files on which the openusd crate
/// aborts (an allocation of a size read from the file) or reaches for 16 GB (both found by the
/// fuzzer) end as an error naming the file and a non-zero exit, never a crash, with no picture.
#[test]
fn files_the_usd_crate_crashes_on_are_errors_of_the_program() {
    let seeds = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/seeds/usd");
    let dir = tempfile::tempdir().unwrap();
    let crashing = [
        "crash-usdc-array-allocation.usdc",
        "crash-usdc-section-size-overflow.usdc",
        "oom-usdc-16-gb.usdc",
        "crash-usda-prim-name-recursion.usda",
        "crash-usdc-path-own-parent.usdc",
        "crash-usda-target-path.usda",
        "hang-usda-xform-op-name.usda",
    ];
    for name in crashing {
        // In this process, with no probe: the size check refuses what openusd would abort on.
        let Err(e) = painterly::scene::mesh::usd::read_usd(&seeds.join(name)) else {
            panic!("{name} reads");
        };
        eprintln!("{name}, read in this process: {e}");
        assert!(e.to_string().contains(name), "{e}");
        let png = dir.path().join("out.png");
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_painterly"))
            .args(["render", "--width", "64", "--height", "64", "--model"])
            .arg(seeds.join(name))
            .arg("--out")
            .arg(&png)
            .output()
            .unwrap();
        let said = String::from_utf8_lossy(&out.stderr);
        eprintln!(
            "{name}: {:?}, {}",
            out.status,
            said.lines().last().unwrap_or("")
        );
        assert_eq!(out.status.code(), Some(1), "{name}: {said}");
        assert!(said.contains(name), "{name}: {said}");
        assert!(
            !said.contains("crashed on it"),
            "{name}: the probe crashed: {said}"
        );
        assert!(!png.exists(), "{name}: a picture was written");
    }
}
