//! A glTF file's own light (`KHR_lights_punctual`) shades the scene from where the file puts
//! it: the picture is the one `--light` gives with that light seen from the camera; `--light`
//! overrides it; a named light can be chosen. Extensions exporters write load (Blender's
//! marks its light extension required); an unknown required one is an error naming it; an
//! animation channel the `gltf` crate would panic on is an error.

mod common;

use std::path::{Path, PathBuf};

use glam::{Quat, Vec3};
use painterly::scene::mesh::gltf::parse_gltf;
use painterly::settings::scene_file::{FileLightChoice, ModelSource, SceneSpec};
use painterly::{Readback, RenderSettings};

/// A unit cube's faces (four vertices each, their outward normal, counter-clockwise) as
/// positions, normals and u16 indices, in one binary chunk.
fn cube_bin() -> (Vec<u8>, usize, usize) {
    let mut pos = Vec::new();
    let mut nor = Vec::new();
    let mut idx: Vec<u16> = Vec::new();
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            let mut n = Vec3::ZERO;
            n[axis] = sign;
            let (u, v) = (
                n.any_orthonormal_vector(),
                n.cross(n.any_orthonormal_vector()),
            );
            let base = pos.len() as u16;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                pos.push(n + u * a + v * b);
                nor.push(n);
            }
            let quad = [0, 1, 2, 0, 2, 3].map(|k| base + k);
            // Counter-clockwise around n: (u x v) must point along n.
            if u.cross(v).dot(n) > 0.0 {
                idx.extend(quad);
            } else {
                idx.extend(quad.iter().rev());
            }
        }
    }
    let mut bin: Vec<u8> = pos
        .iter()
        .flat_map(|p| p.to_array())
        .flat_map(f32::to_le_bytes)
        .collect();
    bin.extend(
        nor.iter()
            .flat_map(|p| p.to_array())
            .flat_map(f32::to_le_bytes),
    );
    bin.extend(idx.iter().flat_map(|i| i.to_le_bytes()));
    // An animation's key: one time and one rotation (accessors 3 and 4).
    bin.extend([0u8; 2]);
    bin.extend(
        [0.0f32, 0.0, 0.0, 0.0, 1.0]
            .iter()
            .flat_map(|f| f.to_le_bytes()),
    );
    (bin, pos.len(), idx.len())
}

/// A cube and whatever `extra` adds to the root (`"extensions"`, `"animations"`, ...), with
/// the light nodes `lights` (JSON objects) after the cube's node.
fn cube_gltf(lights: &[&str], extra: &str) -> Vec<u8> {
    let (bin, verts, indices) = cube_bin();
    let nodes: Vec<String> = std::iter::once(r#"{"mesh": 0}"#.to_string())
        .chain(lights.iter().map(|l| l.to_string()))
        .collect();
    let roots: Vec<String> = (0..nodes.len()).map(|i| i.to_string()).collect();
    let vb = verts * 12;
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "scene": 0,
  "scenes": [{{"nodes": [{roots}]}}],
  "nodes": [{nodes}],
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0, "NORMAL": 1}}, "indices": 2}}]}}],
  "buffers": [{{"byteLength": {len}}}],
  "bufferViews": [
    {{"buffer": 0, "byteOffset": 0, "byteLength": {vb}}},
    {{"buffer": 0, "byteOffset": {vb}, "byteLength": {vb}}},
    {{"buffer": 0, "byteOffset": {ib}, "byteLength": {il}}},
    {{"buffer": 0, "byteOffset": {kb}, "byteLength": 4}},
    {{"buffer": 0, "byteOffset": {qb}, "byteLength": 16}}
  ],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": {verts}, "type": "VEC3", "min": [-1, -1, -1], "max": [1, 1, 1]}},
    {{"bufferView": 1, "componentType": 5126, "count": {verts}, "type": "VEC3"}},
    {{"bufferView": 2, "componentType": 5123, "count": {indices}, "type": "SCALAR"}},
    {{"bufferView": 3, "componentType": 5126, "count": 1, "type": "SCALAR", "min": [0], "max": [0]}},
    {{"bufferView": 4, "componentType": 5126, "count": 1, "type": "VEC4"}}
  ]{extra}
}}"#,
        roots = roots.join(", "),
        nodes = nodes.join(", "),
        len = bin.len(),
        ib = 2 * vb,
        il = indices * 2,
        kb = 2 * vb + indices * 2 + 2,
        qb = 2 * vb + indices * 2 + 6,
    );
    common::glb(&json, &bin)
}

/// The lights extension's root part: `lights` (JSON objects), required as Blender writes it.
fn lights_extension(lights: &[&str]) -> String {
    format!(
        r#",
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensionsRequired": ["KHR_lights_punctual"],
  "extensions": {{"KHR_lights_punctual": {{"lights": [{}]}}}}"#,
        lights.join(", ")
    )
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

fn spec(path: &Path, light: FileLightChoice) -> SceneSpec {
    let mut spec = SceneSpec::builtin("knot").unwrap();
    spec.model = ModelSource::File(path.to_path_buf());
    spec.camera = Default::default();
    spec.file_light = light;
    spec.settings = RenderSettings {
        width: 160,
        height: 120,
        ..common::settings(160, 120, 5)
    };
    spec
}

/// The picture of `spec`'s scene, and the scene's light seen from its camera (if any).
fn picture(spec: &SceneSpec) -> (Vec<u8>, Option<Vec3>) {
    let (scene, _) = spec.build().unwrap();
    let view_light = scene
        .light
        .as_ref()
        .map(|l| scene.camera.view().transform_vector3(l.towards).normalize());
    let f = common::renderer()
        .render(&scene, &spec.settings, Readback::default())
        .unwrap();
    (f.image.into_raw(), view_light)
}

#[test]
fn a_directional_and_a_point_light_shade_the_cube_from_where_they_are() {
    let dir = tempfile::tempdir().unwrap();
    // A sun tilted down over the cube, and a lamp off to its side.
    let sun = Quat::from_rotation_y(0.6) * Quat::from_rotation_x(-0.9);
    let shines = sun * -Vec3::Z;
    let lamp = Vec3::new(4.0, 1.0, 3.0);
    let lights = [
        r#"{"name": "Sun", "type": "directional"}"#,
        r#"{"name": "Lamp", "type": "point", "intensity": 100}"#,
    ];
    let nodes = [
        format!(
            r#"{{"name": "Sun", "rotation": [{}, {}, {}, {}], "extensions": {{"KHR_lights_punctual": {{"light": 0}}}}}}"#,
            sun.x, sun.y, sun.z, sun.w
        ),
        format!(
            r#"{{"name": "Lamp", "translation": [{}, {}, {}], "extensions": {{"KHR_lights_punctual": {{"light": 1}}}}}}"#,
            lamp.x, lamp.y, lamp.z
        ),
    ];
    let nodes: Vec<&str> = nodes.iter().map(String::as_str).collect();
    let path = write(
        dir.path(),
        "lit.glb",
        &cube_gltf(&nodes, &lights_extension(&lights)),
    );
    let file = parse_gltf(&std::fs::read(&path).unwrap(), "lit.glb", None).unwrap();
    assert_eq!(file.lights.len(), 2);
    assert!((file.lights[0].direction - shines).length() < 1e-5);
    assert!((file.lights[1].position - lamp).length() < 1e-5);

    let (default_light, none) = picture(&spec(&path, FileLightChoice::Off));
    assert!(none.is_none());
    for (choice, towards) in [
        (FileLightChoice::First, -shines),
        (FileLightChoice::Named("Lamp".into()), lamp.normalize()),
    ] {
        let (lit, seen) = picture(&spec(&path, choice.clone()));
        let seen = seen.unwrap();
        // The same picture as --light with the light where the camera sees it.
        let mut by_hand = spec(&path, FileLightChoice::Off);
        by_hand.settings.light_dir = seen;
        let (given, _) = picture(&by_hand);
        assert_eq!(lit, given, "{choice:?}");
        assert_ne!(lit, default_light, "{choice:?} changed nothing");
        let (scene, _) = spec(&path, choice.clone()).build().unwrap();
        let world = scene.light.unwrap().towards;
        assert!(
            (world - towards).length() < 1e-4,
            "{choice:?}: {world} against {towards}"
        );
    }
    let e = spec(&path, FileLightChoice::Named("Moon".into()))
        .build()
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("no light named 'Moon'") && e.contains("Sun, Lamp"),
        "{e}"
    );
}

#[test]
fn the_light_stays_in_the_world_as_the_camera_turns() {
    // Turning the camera around the cube turns the view-space light the other way.
    let dir = tempfile::tempdir().unwrap();
    let path = write(
        dir.path(),
        "sun.glb",
        &cube_gltf(
            &[r#"{"extensions": {"KHR_lights_punctual": {"light": 0}}}"#],
            &lights_extension(&[r#"{"type": "directional"}"#]),
        ),
    );
    let at = |yaw: f32| {
        let mut s = spec(&path, FileLightChoice::First);
        s.camera.yaw = Some(yaw);
        picture(&s).1.unwrap()
    };
    let (a, b) = (at(0.0), at(90.0));
    // The sun shines along -z (towards +z): seen from yaw 0 and from a quarter turn.
    assert!(a.angle_between(b) > 1.0, "{a} {b}");
}

#[test]
fn exporters_extensions_load_and_unknown_required_ones_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let used = r#",
  "extensionsUsed": ["KHR_texture_transform", "KHR_materials_emissive_strength", "EXT_made_up"]"#;
    let ok = cube_gltf(&[], used);
    assert!(parse_gltf(&ok, "used.glb", None).is_ok());
    let required = r#",
  "extensionsUsed": ["EXT_meshopt_compression"],
  "extensionsRequired": ["EXT_meshopt_compression"]"#;
    let e = parse_gltf(&cube_gltf(&[], required), "req.glb", None)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("requires the glTF extension EXT_meshopt_compression")
            && e.contains("KHR_lights_punctual"),
        "{e}"
    );
    // A spot light without its cone is the crate's validation error, not a panic.
    let bad_spot = cube_gltf(
        &[r#"{"extensions": {"KHR_lights_punctual": {"light": 0}}}"#],
        &lights_extension(&[r#"{"type": "spot"}"#]),
    );
    let e = parse_gltf(&bad_spot, "spot.glb", None)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("not a valid glTF"), "{e}");
    // A node naming a light the file does not have.
    let missing = cube_gltf(
        &[r#"{"extensions": {"KHR_lights_punctual": {"light": 3}}}"#],
        &lights_extension(&[r#"{"type": "point"}"#]),
    );
    let e = parse_gltf(&missing, "missing.glb", None)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("not a valid glTF"), "{e}");
    let _ = dir;
}

#[test]
fn animation_channels_the_gltf_crate_would_panic_on_are_errors() {
    // Found by fuzzing gltf_load: a target path that is none of glTF's four ("rotatRon"), and
    // a target node past the file's nodes.
    let animation = |node: u32, path: &str| {
        format!(
            r#",
  "animations": [{{"channels": [{{"sampler": 0, "target": {{"node": {node}, "path": "{path}"}}}}],
                   "samplers": [{{"input": 3, "output": 4}}]}}]"#
        )
    };
    for (node, path, want) in [
        (0, "rotatRon", "target path is none of"),
        (7, "rotation", "targets node 7, but the file has 1"),
    ] {
        let e = parse_gltf(&cube_gltf(&[], &animation(node, path)), "anim.glb", None)
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains(want), "{path}: {e}");
    }
}

#[test]
fn the_command_line_picks_or_overrides_the_files_light() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(
        dir.path(),
        "sun.glb",
        &cube_gltf(
            &[
                r#"{"name": "Sun", "rotation": [-0.38, 0, 0, 0.92], "extensions": {"KHR_lights_punctual": {"light": 0}}}"#,
            ],
            &lights_extension(&[r#"{"name": "Sun", "type": "directional"}"#]),
        ),
    );
    let run = |extra: &[&str], out: &str| {
        std::process::Command::new(env!("CARGO_BIN_EXE_painterly"))
            .args([
                "render",
                "--model",
                path.to_str().unwrap(),
                "--width",
                "96",
                "--height",
                "72",
            ])
            .args(extra)
            .args(["--out", dir.path().join(out).to_str().unwrap()])
            .output()
            .unwrap()
    };
    let png = |name: &str| std::fs::read(dir.path().join(name)).unwrap();
    for (extra, out) in [
        (&[][..], "file.png"),
        (&["--file-light", "Sun"][..], "named.png"),
        (&["--file-light", "none"][..], "none.png"),
        (&["--light", "-0.4,0.7,0.6"][..], "light.png"),
    ] {
        let o = run(extra, out);
        assert!(
            o.status.success(),
            "{extra:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    assert_eq!(png("file.png"), png("named.png"));
    // --light is the view's light, as with no file light at all (the default direction).
    assert_eq!(png("light.png"), png("none.png"));
    assert_ne!(png("file.png"), png("none.png"));
    let o = run(&["--file-light", "Moon"], "moon.png");
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("no light named 'Moon'") && e.contains("Sun"),
        "{e}"
    );
}
