//! glTF scenes: every shared sample model loads, renders and matches the CPU twin; the textured
//! and vertex-coloured boxes paint each face in its own colours; broken files are clear errors.
//! The shared models are read from ../shared/models/gltf (skipped with a reason where absent, a
//! failure under CI); the broken files are written here.

mod common;

use glam::{Vec2, Vec3, Vec4};
use painterly::scene::camera::unproject;
use painterly::scene::mesh::gltf::{FileProjection, parse_gltf};
use painterly::scene::mesh::material::AlbedoTexture;
use painterly::scene::mesh::{Mesh, MeshError, load_model};
use painterly::{RenderSettings, Scene};

fn gltf_dir() -> Option<std::path::PathBuf> {
    common::shared_models().map(|d| d.join("gltf"))
}

#[test]
fn every_shared_gltf_model_renders_and_matches_the_cpu_twin() {
    let Some(dir) = gltf_dir() else { return };
    let paths = common::files_with_extension(&dir, "gltf");
    assert_eq!(
        paths.len(),
        8,
        "the eight sample models in {}",
        dir.display()
    );
    for path in paths {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let model = load_model(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        let mesh = model.mesh.prepare().unwrap();
        let s = RenderSettings {
            width: 320,
            height: 240,
            cell: 3,
            anchor: painterly::settings::effects::Anchor::Screen,
            ..RenderSettings::default()
        };
        let scene = Scene::fitted(mesh, 30.0, 15.0, 320.0 / 240.0);
        let frame = common::render(&scene, &s);
        let strokes = frame.strokes.as_ref().unwrap();
        assert!(
            strokes.len() > 300,
            "{name}: only {} strokes",
            strokes.len()
        );
        common::check_against_cpu(&name, &frame);
    }
}

#[test]
fn the_files_materials_and_cameras_are_read() {
    let Some(dir) = gltf_dir() else { return };
    let textured = load_model(&dir.join("BoxTextured.gltf")).unwrap().mesh;
    assert_eq!(textured.textures.len(), 1);
    assert_eq!(textured.textures[0].image.dimensions(), (256, 256));
    assert_eq!(textured.texture_of.len(), textured.positions.len());
    // u reaches 6: the sampler repeats.
    assert!(textured.uvs.iter().any(|t| t.x > 1.5));
    let colored = load_model(&dir.join("BoxVertexColors.gltf")).unwrap().mesh;
    assert_eq!(colored.colors.len(), colored.positions.len());
    assert!(colored.textures.is_empty());
    // Two materials, two meshes, placed by their nodes.
    let animated = load_model(&dir.join("BoxAnimated.gltf")).unwrap().mesh;
    assert_eq!(animated.indices.len() / 3, 254);
    let distinct: std::collections::HashSet<[u32; 3]> = animated
        .colors
        .iter()
        .map(|c| c.truncate().to_array().map(f32::to_bits))
        .collect();
    assert_eq!(distinct.len(), 2, "one colour per material");
    // Cameras.gltf: a perspective camera (yfov 0.7, aspect 1) and an orthographic one.
    let cams = load_model(&dir.join("Cameras.gltf")).unwrap().cameras;
    assert_eq!(cams.len(), 2);
    assert!(cams.iter().any(|c| matches!(c.projection,
        FileProjection::Perspective { yfov, aspect: Some(a), .. } if (yfov - 0.7).abs() < 1e-6 && a == 1.0)));
    assert!(cams.iter().any(|c| matches!(c.projection,
        FileProjection::Orthographic { xmag, ymag, .. } if xmag == 1.0 && ymag == 1.0)));
    for c in &cams {
        assert!(c.view.is_finite(), "{c:?}");
    }
}

/// Gooch constants that make the shaded colour the albedo itself, no highlight or jitter: the
/// painted colour is then the surface's own.
fn albedo_settings() -> RenderSettings {
    let mut s = RenderSettings {
        width: 400,
        height: 300,
        cell: 3,
        ..RenderSettings::default()
    };
    common::paint_the_albedo(&mut s);
    s.effects.color_variance = false;
    s
}

/// A planar face of a box: its triangles (indices into the mesh) and its outward normal.
struct Face {
    triangles: Vec<[usize; 3]>,
    normal: Vec3,
}

fn box_faces(mesh: &Mesh) -> Vec<Face> {
    let mut faces: Vec<Face> = Vec::new();
    for t in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| i as usize);
        let p = |i: usize| mesh.positions[i];
        let n = (p(b) - p(a)).cross(p(c) - p(a)).normalize();
        match faces.iter_mut().find(|f| f.normal.dot(n) > 0.999) {
            Some(f) => f.triangles.push([a, b, c]),
            None => faces.push(Face {
                triangles: vec![[a, b, c]],
                normal: n,
            }),
        }
    }
    faces
}

fn bilinear_repeat(t: &AlbedoTexture, uv: Vec2) -> Vec3 {
    let (w, h) = t.image.dimensions();
    let x = uv.x * w as f32 - 0.5;
    let y = uv.y * h as f32 - 0.5;
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let texel = |dx: f32, dy: f32| {
        let xi = ((x0 + dx) as i64).rem_euclid(w as i64) as u32;
        let yi = ((y0 + dy) as i64).rem_euclid(h as i64) as u32;
        let p = t.image.get_pixel(xi, yi).0;
        Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32) / 255.0
    };
    texel(0.0, 0.0)
        .lerp(texel(1.0, 0.0), fx)
        .lerp(texel(0.0, 1.0).lerp(texel(1.0, 1.0), fx), fy)
}

/// For each face turned towards the camera, the mean painted colour over the pixels of its
/// inner part (the face shrunk to 60 % about its centre, away from the stroke spill at its
/// edges) and the mean surface colour there from the mesh's own data (each pixel's ray hit on
/// the face plane, its barycentric colour and uv, the texture sampled bilinearly on the CPU).
fn face_means(mesh: &Mesh, s: &RenderSettings) -> Vec<(Vec3, Vec3, usize)> {
    let prepared = mesh.clone().prepare().unwrap();
    let aspect = s.width as f32 / s.height as f32;
    let scene = Scene::fitted(prepared, 35.0, 25.0, aspect);
    let frame = common::render(&scene, s);
    let cam = scene.camera.camera(aspect);
    let vp = cam.view_projection();
    let inv = vp.inverse();
    let eye = scene.camera.eye();
    let viewport = (s.width as f32, s.height as f32);
    let mut out = Vec::new();
    for face in box_faces(mesh) {
        let verts: Vec<usize> = face.triangles.iter().flatten().copied().collect();
        let centre = verts.iter().map(|&i| mesh.positions[i]).sum::<Vec3>() / verts.len() as f32;
        if face.normal.dot(eye - centre) <= 0.0 {
            continue;
        }
        let (mut painted, mut expected, mut n) = (Vec3::ZERO, Vec3::ZERO, 0usize);
        for y in 0..s.height {
            for x in 0..s.width {
                let (px, py) = (x as f32 + 0.5, y as f32 + 0.5);
                let near = unproject(&inv, viewport, px, py, 0.0);
                let far = unproject(&inv, viewport, px, py, 1.0);
                let dir = far - near;
                let denom = dir.dot(face.normal);
                if denom.abs() < 1e-9 {
                    continue;
                }
                let hit = near + dir * ((centre - near).dot(face.normal) / denom);
                // The point of the unshrunk face that the shrunk one maps here.
                let q = centre + (hit - centre) / 0.6;
                if !face
                    .triangles
                    .iter()
                    .any(|t| barycentric(q, t.map(|i| mesh.positions[i])).is_some())
                {
                    continue;
                }
                // The surface colour at `hit`, itself inside the face.
                let hb = face
                    .triangles
                    .iter()
                    .find_map(|t| Some((*t, barycentric(hit, t.map(|i| mesh.positions[i]))?)));
                let Some((ht, hb)) = hb else { continue };
                let lerp = |attr: &dyn Fn(usize) -> Vec4| {
                    attr(ht[0]) * hb.x + attr(ht[1]) * hb.y + attr(ht[2]) * hb.z
                };
                let mut c = if mesh.colors.is_empty() {
                    Vec3::ONE
                } else {
                    lerp(&|i| mesh.colors[i]).truncate()
                };
                if let Some(t) = mesh.textures.first().filter(|_| s.effects.texture) {
                    let uv = lerp(&|i| mesh.uvs[i].extend(0.0).extend(0.0));
                    c *= bilinear_repeat(t, Vec2::new(uv.x, uv.y));
                }
                let p = frame.image.get_pixel(x, y).0;
                painted += Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32) / 255.0;
                expected += c;
                n += 1;
            }
        }
        assert!(n > 200, "a visible face covers {n} pixels");
        out.push((painted / n as f32, expected / n as f32, n));
    }
    out
}

fn barycentric(p: Vec3, [a, b, c]: [Vec3; 3]) -> Option<Vec3> {
    let (v0, v1, v2) = (b - a, c - a, p - a);
    let (d00, d01, d11) = (v0.dot(v0), v0.dot(v1), v1.dot(v1));
    let (d20, d21) = (v2.dot(v0), v2.dot(v1));
    let den = d00 * d11 - d01 * d01;
    let v = (d11 * d20 - d01 * d21) / den;
    let w = (d00 * d21 - d01 * d20) / den;
    let u = 1.0 - v - w;
    (u >= -1e-4 && v >= -1e-4 && w >= -1e-4).then_some(Vec3::new(u, v, w))
}

/// Mean colour of each visible face within this of the mean of its texture (or its vertex
/// colours) under the face, per channel: strokes sample the G-buffer at their centres and
/// overlap, so the painted mean follows the surface's mean but not each pixel.
const FACE_TOLERANCE: f32 = 0.03;

#[test]
fn textured_box_faces_take_their_texture_mean() {
    let Some(dir) = gltf_dir() else { return };
    let mesh = load_model(&dir.join("BoxTextured.gltf")).unwrap().mesh;
    let s = albedo_settings();
    let means = face_means(&mesh, &s);
    assert_eq!(means.len(), 3, "three faces face the camera");
    for (painted, expected, n) in &means {
        eprintln!("face ({n} px): painted {painted:.3} texture mean {expected:.3}");
        assert!(
            (*painted - *expected).abs().max_element() < FACE_TOLERANCE,
            "painted {painted} vs texture {expected}"
        );
        // Not white: the texture is there.
        assert!(expected.min_element() < 0.9, "{expected}");
    }
    // The texture effect off: every face the flat object colour (white kd, no texture).
    let mut off = s.clone();
    off.effects.texture = false;
    for (painted, expected, _) in face_means(&mesh, &off) {
        assert!(
            (painted - expected).abs().max_element() < FACE_TOLERANCE,
            "{painted}"
        );
        assert!(expected.min_element() > 0.99);
    }
}

#[test]
fn vertex_coloured_box_faces_take_their_vertex_colour_mean() {
    let Some(dir) = gltf_dir() else { return };
    let mesh = load_model(&dir.join("BoxVertexColors.gltf")).unwrap().mesh;
    let means = face_means(&mesh, &albedo_settings());
    assert_eq!(means.len(), 3);
    let mut distinct = Vec::new();
    for (painted, expected, n) in means {
        eprintln!("face ({n} px): painted {painted:.3} vertex colour mean {expected:.3}");
        assert!(
            (painted - expected).abs().max_element() < FACE_TOLERANCE,
            "painted {painted} vs vertex colours {expected}"
        );
        distinct.push(expected);
    }
    assert!(
        (distinct[0] - distinct[1]).abs().max_element() > 0.1,
        "faces differ: {distinct:?}"
    );
}

// ---- broken files, written here ----

/// One triangle: three f32 positions, then three u16 indices and two bytes of padding.
fn triangle_bin() -> Vec<u8> {
    let mut b: Vec<u8> = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
        .iter()
        .flat_map(|f| f.to_le_bytes())
        .collect();
    b.extend([0u16, 1, 2].iter().flat_map(|i| i.to_le_bytes()));
    b.extend([0, 0]);
    b
}

/// The JSON of one triangle whose buffer is `uri` (None: the .glb's binary chunk), with
/// `position_count` positions declared and `extra` spliced into the root object.
fn triangle_json(uri: Option<&str>, position_count: u64, mode: u32, nodes: &str) -> String {
    let uri = uri.map_or(String::new(), |u| format!(r#""uri": "{u}", "#));
    format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "scene": 0,
  "scenes": [{{"nodes": [0]}}],
  "nodes": {nodes},
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}, "indices": 1, "mode": {mode}}}]}}],
  "buffers": [{{{uri}"byteLength": 44}}],
  "bufferViews": [
    {{"buffer": 0, "byteOffset": 0, "byteLength": 36}},
    {{"buffer": 0, "byteOffset": 36, "byteLength": 6}}
  ],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": {position_count}, "type": "VEC3",
      "min": [0, 0, 0], "max": [1, 1, 0]}},
    {{"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}}
  ]
}}"#
    )
}

const ONE_NODE: &str = r#"[{"mesh": 0}]"#;

use common::glb;

fn load(bytes: &[u8], dir: &std::path::Path) -> Result<Mesh, MeshError> {
    parse_gltf(bytes, "test.gltf", Some(dir)).map(|s| s.mesh)
}

#[test]
fn tiny_glb_and_external_buffer_files_load() {
    let dir = tempfile::tempdir().unwrap();
    let g = glb(&triangle_json(None, 3, 4, ONE_NODE), &triangle_bin());
    let from_glb = load(&g, dir.path()).unwrap();
    assert_eq!(from_glb.positions.len(), 3);
    assert_eq!(from_glb.indices, vec![0, 1, 2]);
    // The same file through load_model and its .glb extension.
    let path = dir.path().join("t.glb");
    std::fs::write(&path, &g).unwrap();
    assert_eq!(
        load_model(&path).unwrap().mesh.positions,
        from_glb.positions
    );
    std::fs::write(dir.path().join("tri.bin"), triangle_bin()).unwrap();
    let external = load(
        triangle_json(Some("tri.bin"), 3, 4, ONE_NODE).as_bytes(),
        dir.path(),
    )
    .unwrap();
    assert_eq!(external.positions, from_glb.positions);
    // No normals in the file: computed on load, unit, along the triangle's normal.
    let prepared = external.prepare().unwrap();
    assert!(
        prepared
            .vertices
            .iter()
            .all(|v| (v.normal[2].abs() - 1.0).abs() < 1e-5)
    );
    // A node transform is applied: translate by (5, 0, 0).
    let moved = load(
        triangle_json(
            Some("tri.bin"),
            3,
            4,
            r#"[{"mesh": 0, "translation": [5, 0, 0]}]"#,
        )
        .as_bytes(),
        dir.path(),
    )
    .unwrap();
    assert_eq!(moved.positions[1], Vec3::new(6.0, 0.0, 0.0));
}

fn error_of(bytes: &[u8], dir: &std::path::Path) -> String {
    let e = load(bytes, dir).expect_err("a broken file must not load");
    let text = e.to_string();
    assert!(
        text.starts_with("test.gltf"),
        "the error names the file: {text}"
    );
    text
}

#[test]
fn broken_gltf_files_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("tri.bin"), triangle_bin()).unwrap();
    let good = glb(&triangle_json(None, 3, 4, ONE_NODE), &triangle_bin());
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        (
            "truncated .glb",
            good[..good.len() - 10].to_vec(),
            "truncated",
        ),
        (
            "a .glb cut inside its header",
            good[..16].to_vec(),
            "truncated",
        ),
        (
            "bad JSON",
            b"{\"asset\": {\"version\": \"2.0\"".to_vec(),
            "not a valid glTF",
        ),
        (
            "a missing external buffer",
            triangle_json(Some("missing.bin"), 3, 4, ONE_NODE).into_bytes(),
            "missing.bin",
        ),
        (
            "an accessor index out of range",
            triangle_json(Some("tri.bin"), 3, 4, ONE_NODE)
                .replace(r#""POSITION": 0"#, r#""POSITION": 7"#)
                .into_bytes(),
            "not a valid glTF",
        ),
        (
            "an accessor past its buffer view",
            triangle_json(Some("tri.bin"), 4, 4, ONE_NODE).into_bytes(),
            "past the 36 bytes",
        ),
        (
            "an accessor with no elements (found by cargo fuzz: the gltf crate underflows)",
            triangle_json(Some("tri.bin"), 0, 4, ONE_NODE).into_bytes(),
            "declares no elements",
        ),
        (
            "an attribute of the wrong type",
            triangle_json(Some("tri.bin"), 3, 4, ONE_NODE)
                .replace(r#""type": "VEC3""#, r#""type": "VEC2""#)
                .into_bytes(),
            "does not allow there",
        ),
        (
            "a huge declared count",
            triangle_json(Some("tri.bin"), u32::MAX as u64, 4, ONE_NODE).into_bytes(),
            "past the 36 bytes",
        ),
        (
            "a node cycle",
            triangle_json(
                Some("tri.bin"),
                3,
                4,
                r#"[{"mesh": 0, "children": [1]}, {"children": [0]}]"#,
            )
            .into_bytes(),
            "reached twice",
        ),
        (
            "only non-triangle primitives",
            triangle_json(Some("tri.bin"), 3, 1, ONE_NODE).into_bytes(),
            "no triangles",
        ),
        (
            "a buffer shorter than declared",
            triangle_json(Some("tri.bin"), 3, 4, ONE_NODE)
                .replace(r#""byteLength": 44"#, r#""byteLength": 4000"#)
                .into_bytes(),
            "declares 4000 bytes",
        ),
    ];
    for (what, bytes, expect) in cases {
        let text = error_of(&bytes, dir.path());
        eprintln!("{what}: {text}");
        assert!(
            text.contains(expect),
            "{what}: '{text}' should say '{expect}'"
        );
    }
    // NaN positions load (the file is well formed) and are refused by the mesh check.
    let mut nan = triangle_bin();
    nan[0..4].copy_from_slice(&f32::NAN.to_le_bytes());
    std::fs::write(dir.path().join("nan.bin"), nan).unwrap();
    let mesh = load(
        triangle_json(Some("nan.bin"), 3, 4, ONE_NODE).as_bytes(),
        dir.path(),
    )
    .unwrap();
    let e = mesh.prepare().unwrap_err().to_string();
    assert!(e.contains("non-finite"), "{e}");
}

#[test]
fn obj_materials_give_kd_colours_and_map_kd_textures() {
    let dir = tempfile::tempdir().unwrap();
    let green = image::RgbaImage::from_pixel(4, 4, image::Rgba([20, 200, 40, 255]));
    green.save(dir.path().join("green.png")).unwrap();
    std::fs::write(
        dir.path().join("two.mtl"),
        "newmtl red\nKd 0.9 0.1 0.1\nnewmtl leaf\nKd 1 1 1\nmap_Kd green.png\n",
    )
    .unwrap();
    // Two unit quads side by side, facing +z: the left one red, the right one textured.
    let obj = "mtllib two.mtl\n\
        v -1 -0.5 0\nv 0 -0.5 0\nv 0 0.5 0\nv -1 0.5 0\n\
        v 0 -0.5 0\nv 1 -0.5 0\nv 1 0.5 0\nv 0 0.5 0\n\
        vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n\
        usemtl red\nf 1/1 2/2 3/3 4/4\n\
        usemtl leaf\nf 5/1 6/2 7/3 8/4\n";
    let path = dir.path().join("two.obj");
    std::fs::write(&path, obj).unwrap();
    let mesh = load_model(&path).unwrap().mesh;
    assert_eq!(mesh.textures.len(), 1);
    assert_eq!(mesh.colors.len(), mesh.positions.len());
    let s = albedo_settings();
    let prepared = mesh.prepare().unwrap();
    let scene = Scene::fitted(prepared, 0.0, 0.0, s.width as f32 / s.height as f32);
    let frame = common::render(&scene, &s);
    let mean = |x0: u32, x1: u32| {
        let (mut sum, mut n) = (Vec3::ZERO, 0.0);
        for y in s.height / 2 - 10..s.height / 2 + 10 {
            for x in x0..x1 {
                let p = frame.image.get_pixel(x, y).0;
                sum += Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32) / 255.0;
                n += 1.0;
            }
        }
        sum / n
    };
    let (w, _) = (s.width, s.height);
    let left = mean(w / 2 - w / 6 - 10, w / 2 - w / 6 + 10);
    let right = mean(w / 2 + w / 6 - 10, w / 2 + w / 6 + 10);
    eprintln!("left {left:.3} right {right:.3}");
    assert!(
        (left - Vec3::new(0.9, 0.1, 0.1)).abs().max_element() < FACE_TOLERANCE,
        "{left}"
    );
    let leaf = Vec3::new(20.0, 200.0, 40.0) / 255.0;
    assert!(
        (right - leaf).abs().max_element() < FACE_TOLERANCE,
        "{right}"
    );
}

/// `--camera N`: the file's perspective camera is reproduced exactly (same pixels for the
/// model's corners as the file's own view and projection), its orthographic one to within a
/// pixel (a 1° perspective from far away); a camera index past the file's is a clear error.
#[test]
fn file_cameras_are_looked_through() {
    use painterly::scene::camera::project;
    use painterly::settings::scene_file::{CameraSpec, ModelSource, SceneSpec};
    let Some(dir) = gltf_dir() else { return };
    let path = dir.join("Cameras.gltf");
    let model = load_model(&path).unwrap();
    let corners: Vec<Vec3> = model.mesh.positions.clone();
    let mut spec = SceneSpec::builtin("knot").unwrap();
    spec.model = ModelSource::File(path);
    spec.settings.width = 400;
    spec.settings.height = 300;
    let viewport = (400.0, 300.0);
    let aspect = 400.0 / 300.0;
    for (i, fc) in model.cameras.iter().enumerate() {
        spec.camera = CameraSpec {
            file: Some(i),
            ..CameraSpec::default()
        };
        let scene = spec.build().unwrap().0;
        let ours = scene.camera.camera(aspect).view_projection();
        let theirs = match fc.projection {
            FileProjection::Perspective { yfov, znear, .. } => {
                glam::Mat4::perspective_rh(yfov, aspect, znear, 100.0) * fc.view
            }
            FileProjection::Orthographic { ymag, .. } => {
                glam::Mat4::orthographic_rh(-ymag * aspect, ymag * aspect, -ymag, ymag, 0.01, 100.0)
                    * fc.view
            }
        };
        for &p in &corners {
            let a = project(&ours, viewport, p).unwrap().0;
            let b = project(&theirs, viewport, p).unwrap().0;
            let err = Vec2::from(a).distance(Vec2::from(b));
            eprintln!("camera {i}: {p} at {a:?}, the file's {b:?}");
            let bound = if matches!(fc.projection, FileProjection::Perspective { .. }) {
                0.05
            } else {
                1.0
            };
            assert!(err < bound, "camera {i}: corner {p} {err} px off");
        }
    }
    spec.camera.file = Some(2);
    let e = spec.build().err().expect("no third camera").to_string();
    assert!(e.contains("has 2 camera(s)"), "{e}");
}

/// A scene file with a model and two `[[object]]` entries: each object drawn where its
/// transform puts it, in its own colour; a bad entry is a clear error.
#[test]
fn scene_file_objects_take_their_own_place_and_colour() {
    use painterly::settings::scene_file::SceneSpec;
    let text = r#"
        [model]
        builtin = "sphere"
        [[object]]
        builtin = "sphere"
        translation = [3.0, 0.0, 0.0]
        scale = [0.8, 0.8, 0.8]
        color = [0.1, 0.8, 0.2]
        [[object]]
        builtin = "torus"
        translation = [-3.0, 0.0, 0.0]
        rotation = [90.0, 0.0, 0.0]
        color = [0.2, 0.3, 0.9]
        [gooch]
        object_color = [0.9, 0.2, 0.1]
        [camera]
        yaw = 0.0
        pitch = 0.0
    "#;
    let mut spec = SceneSpec::parse(text, "objects.toml", std::path::Path::new(".")).unwrap();
    assert_eq!(spec.objects.len(), 2);
    let s = albedo_settings();
    spec.settings = RenderSettings {
        gooch: painterly::Gooch {
            object_color: spec.settings.gooch.object_color,
            ..s.gooch.clone()
        },
        ..s.clone()
    };
    let (scene, _) = spec.build().unwrap();
    assert_eq!(scene.others.len(), 2);
    let frame = common::render(&scene, &spec.settings);
    let g = frame.gbuffer.as_ref().unwrap();
    let aspect = s.width as f32 / s.height as f32;
    let vp = scene.camera.camera(aspect).view_projection();
    // Where each object's centre (the torus: a point on its ring) lands, and its colour.
    let probes = [
        (Vec3::ZERO, Vec3::new(0.9, 0.2, 0.1)),
        (Vec3::new(3.0, 0.0, 0.0), Vec3::new(0.1, 0.8, 0.2)),
        (Vec3::new(-2.0, 0.0, 0.0), Vec3::new(0.2, 0.3, 0.9)),
    ];
    for (p, want) in probes {
        let (at, _) =
            painterly::scene::camera::project(&vp, (s.width as f32, s.height as f32), p).unwrap();
        let (x, y) = (at[0] as u32, at[1] as u32);
        let c = g.color[(y * g.width + x) as usize];
        let got = Vec3::new(c[0], c[1], c[2]);
        eprintln!("object at {p}: pixel ({x}, {y}) albedo {got:.3}, want {want}");
        assert!(c[3] > 0.5, "{p} is covered");
        assert!(
            (got - want).abs().max_element() < 0.02,
            "{p}: {got} vs {want}"
        );
    }
    let e = SceneSpec::parse(
        "[[object]]\nbuiltin = \"cube\"\n",
        "bad.toml",
        std::path::Path::new("."),
    )
    .map(|_| ())
    .expect_err("an unknown built-in")
    .to_string();
    assert!(e.contains("[[object]] 1"), "{e}");
    let e = SceneSpec::parse(
        "[[object]]\nbuiltin = \"knot\"\nscale = [0, 1, 1]\n",
        "bad.toml",
        std::path::Path::new("."),
    )
    .map(|_| ())
    .expect_err("a zero scale")
    .to_string();
    assert!(e.contains("scale above 0"), "{e}");
}

/// More textures than the device's texture array has layers: a clear upload error.
#[test]
fn more_textures_than_array_layers_is_a_clear_error() {
    let r = common::renderer();
    let layers = r.gpu().device.limits().max_texture_array_layers as usize;
    let mut mesh = painterly::scene::mesh::shapes::Builtin::Plane.mesh();
    let n = mesh.positions.len();
    mesh.textures = (0..=layers)
        .map(|_| AlbedoTexture {
            image: image::RgbaImage::new(1, 1),
            wrap: [painterly::scene::mesh::material::Wrap::Repeat; 2],
            nearest: false,
        })
        .collect();
    mesh.texture_of = (0..n as u32).map(|i| i % (layers as u32 + 1)).collect();
    let prepared = mesh.prepare().unwrap();
    let e = r.upload_mesh(&prepared).unwrap_err().to_string();
    assert!(e.contains(&format!("{} textures", layers + 1)), "{e}");
}

/// An application-specific attribute (`_NAME`, which glTF 2.0 allows and Blender's exporter
/// writes for custom attributes) is read, not refused: the mesh is the one without it, with
/// the attribute beside it by name.
#[test]
fn application_attributes_load() {
    let dir = tempfile::tempdir().unwrap();
    let plain = triangle_json(None, 3, 4, ONE_NODE);
    let custom = plain.replace(
        r#""attributes": {"POSITION": 0}"#,
        r#""attributes": {"POSITION": 0, "_PAINTERLY_DENSITY": 0}"#,
    );
    assert_ne!(plain, custom);
    let with = load(&glb(&custom, &triangle_bin()), dir.path()).unwrap();
    let without = load(&glb(&plain, &triangle_bin()), dir.path()).unwrap();
    assert_eq!(with.positions, without.positions);
    assert_eq!(with.indices, without.indices);
    // It is kept by name for a style's maps and flow (here it reads the positions' accessor:
    // three floats a vertex, padded to four with 0).
    assert!(without.attributes.is_empty());
    assert_eq!(with.attributes.len(), 1);
    let a = &with.attributes[0];
    assert_eq!(a.name, "_PAINTERLY_DENSITY");
    let want: Vec<Option<[f32; 4]>> = with
        .positions
        .iter()
        .map(|p| Some([p.x, p.y, p.z, 0.0]))
        .collect();
    assert_eq!(a.values, want);
}

/// A flow attribute is a direction in the mesh's own space: a node turned a quarter about z
/// (and scaled by 2) turns its flow with its positions, the flow's length (its weight) kept.
#[test]
fn a_flow_turns_with_its_nodes_transform() {
    let dir = tempfile::tempdir().unwrap();
    let turned = r#"[{"mesh": 0, "rotation": [0, 0, 0.70710678, 0.70710678], "scale": [2, 2, 2]}]"#;
    let json = triangle_json(None, 3, 4, turned).replace(
        r#""attributes": {"POSITION": 0}"#,
        r#""attributes": {"POSITION": 0, "_FLOW": 0}"#,
    );
    let mut mesh = load(&glb(&json, &triangle_bin()), dir.path()).unwrap();
    // The positions are baked: (1, 0, 0) is at (0, 2, 0).
    assert!((mesh.positions[1] - glam::Vec3::new(0.0, 2.0, 0.0)).length() < 1e-5);
    mesh.paint(&[], Some("_FLOW")).unwrap();
    let flow = mesh.painted.flow.as_ref().unwrap();
    let want = [glam::Vec3::ZERO, glam::Vec3::Y, -glam::Vec3::X];
    for (got, want) in flow.iter().zip(want) {
        assert!((*got - want).length() < 1e-5, "{got} is not {want}");
    }
    // An untransformed node's flow is as written.
    let mut plain = load(
        &glb(
            &triangle_json(None, 3, 4, ONE_NODE).replace(
                r#""attributes": {"POSITION": 0}"#,
                r#""attributes": {"POSITION": 0, "_FLOW": 0}"#,
            ),
            &triangle_bin(),
        ),
        dir.path(),
    )
    .unwrap();
    plain.paint(&[], Some("_FLOW")).unwrap();
    assert_eq!(plain.painted.flow.as_ref().unwrap()[1], glam::Vec3::X);
    assert!(plain.node_of.is_empty());
}
