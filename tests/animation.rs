//! Animated glTF models: the GPU's skinning pass equals its CPU twin, the file's keyframes are
//! reproduced, a sequence of the animated figure stays coherent, and broken skins are clear
//! errors. The shared models are read from ../shared/models/gltf (skipped with a reason where
//! absent, a failure under CI).

mod common;

use glam::{Quat, Vec3};
use painterly::frame::types::Vertex;
use painterly::render::{Frame, Object};
use painterly::scene::camera::OrbitCamera;
use painterly::scene::mesh::gltf::parse_gltf;
use painterly::scene::mesh::load_model;
use painterly::scene::mesh::rig::{Property, skin_vertices};
use painterly::{Readback, RenderSettings};

fn gltf_dir() -> Option<std::path::PathBuf> {
    common::shared_models().map(|d| d.join("gltf"))
}

/// GPU-skinned positions within this share of the model's bounding diagonal of the CPU
/// twin's (f32 sums in a different order), normals and directions within this in each
/// component.
const SKIN_TOLERANCE: f32 = 1e-5;

#[test]
fn gpu_skinning_equals_the_cpu_twin() {
    let Some(dir) = gltf_dir() else { return };
    let r = common::renderer();
    for name in [
        "RiggedFigure.gltf",
        "RiggedSimple.gltf",
        "SimpleSkin.gltf",
        "BoxAnimated.gltf",
    ] {
        let mesh = load_model(&dir.join(name)).unwrap().mesh.prepare().unwrap();
        let skin = mesh.skin.clone().expect("an animated model");
        let handle = r.upload_mesh(&mesh).unwrap();
        let s = RenderSettings {
            width: 160,
            height: 120,
            ..RenderSettings::default()
        };
        let camera = OrbitCamera::fit(&mesh.bounds, 30.0, 15.0, 35.0, 160.0 / 120.0);
        let duration = skin.rig.duration();
        assert!(duration > 0.0, "{name}: an animation");
        let diagonal = mesh.bounds.diagonal();
        let mut moved = 0.0f32;
        for k in 0..5 {
            let t = duration * k as f32 / 4.0 + 0.013;
            let objects = [Object::new(&handle).at_time(t)];
            r.render_frame(&Frame::orbit(&objects, &camera, &s), Readback::NONE)
                .unwrap();
            let bytes =
                painterly::gpu::read_buffer(r.gpu(), handle.vertices(), handle.vertices().size())
                    .unwrap();
            let gpu: &[Vertex] = bytemuck::cast_slice(&bytes);
            let cpu = skin_vertices(&mesh.vertices, &skin.vertices, &skin.rig.palette(t));
            let mut worst = 0.0f32;
            for (g, c) in gpu.iter().zip(&cpu) {
                let d = (Vec3::from(g.position) - Vec3::from(c.position)).length();
                worst = worst.max(d / diagonal);
                for (a, b) in g
                    .normal
                    .iter()
                    .zip(&c.normal)
                    .chain(g.direction.iter().zip(&c.direction))
                {
                    assert!((a - b).abs() < 1e-4, "{name} t {t}: {g:?} vs {c:?}");
                }
            }
            assert!(
                worst < SKIN_TOLERANCE,
                "{name} t {t}: position error {worst} of the diagonal"
            );
            let rest = cpu
                .iter()
                .zip(&mesh.vertices)
                .map(|(c, v)| (Vec3::from(c.position) - Vec3::from(v.position)).length())
                .fold(0.0f32, f32::max);
            moved = moved.max(rest);
            eprintln!("{name} t {t:.3}: GPU = CPU within {worst:.1e} of the diagonal");
        }
        assert!(moved > 1e-3 * diagonal, "{name}: the pose moves the mesh");
    }
}

#[test]
fn the_files_keyframes_are_reproduced() {
    let Some(dir) = gltf_dir() else { return };
    // BoxAnimated: at each key time of each channel, the node's local part is the key value.
    for name in [
        "BoxAnimated.gltf",
        "RiggedSimple.gltf",
        "AnimatedTriangle.gltf",
    ] {
        let mesh = load_model(&dir.join(name)).unwrap().mesh;
        let rig = mesh.rig.expect("an animated model");
        let clip = &rig.clips[0];
        for c in &clip.channels {
            let width = if c.path == Property::Rotation { 4 } else { 3 };
            let stride = match c.interpolation {
                painterly::scene::mesh::rig::Interpolation::CubicSpline => 3 * width,
                _ => width,
            };
            let offset = if stride == width { 0 } else { width };
            for (k, &t) in c.times.iter().enumerate() {
                let want = &c.values[k * stride + offset..k * stride + offset + width];
                let got = c.sample(t);
                if c.path == Property::Rotation {
                    let (a, b) = (Quat::from_slice(want).normalize(), Quat::from_array(got));
                    assert!(
                        a.dot(b).abs() > 1.0 - 1e-6,
                        "{name} key {k}: {a:?} vs {b:?}"
                    );
                } else {
                    for (g, w) in got.iter().zip(want) {
                        assert!((g - w).abs() < 1e-5 * w.abs().max(1.0), "{name} key {k}");
                    }
                }
            }
        }
        // The world matrices follow: at the last key the animated node sits where its
        // translation key puts it (relative to its parent).
        if let Some(c) = clip
            .channels
            .iter()
            .find(|c| c.path == Property::Translation)
        {
            let t = *c.times.last().unwrap();
            let world = rig.world(t);
            let parent = rig.parents[c.node].map_or(glam::Mat4::IDENTITY, |p| world[p]);
            let local = parent.inverse() * world[c.node];
            let v = c.sample(t);
            let got = local.w_axis.truncate();
            assert!(
                (got - Vec3::new(v[0], v[1], v[2])).length() < 1e-4,
                "{name}: {got}"
            );
        }
        eprintln!(
            "{name}: {} channels, {:.3} s",
            clip.channels.len(),
            clip.duration
        );
    }
}

/// `painterly animate --time 0..1.25 --fps 8 --anchor surface --coherence`, as the issue names
/// it (at 480x270): eleven frames, consecutive frames keep at least 90 % of their strokes, and
/// a frame rendered alone has the bytes it has in the sequence.
#[test]
fn the_animated_figure_sequence_is_coherent_and_deterministic() {
    let Some(dir) = gltf_dir() else { return };
    let model = dir.join("RiggedFigure.gltf");
    let out = tempfile::tempdir().unwrap();
    let run = |extra: &[&str], to: &std::path::Path| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_painterly"))
            .arg("animate")
            .arg("--model")
            .arg(&model)
            .args(["--time", "0..1.25", "--fps", "8", "--anchor", "surface"])
            .args(["--width", "480", "--height", "270"])
            .args(extra)
            .arg("--out")
            .arg(to)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).to_string()
    };
    let stdout = run(&["--coherence"], out.path());
    eprintln!("{stdout}");
    assert!(out.path().join("frame-00010.png").exists());
    assert!(!out.path().join("frame-00011.png").exists());
    let csv = std::fs::read_to_string(out.path().join("coherence.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| h.contains("persistence"))
        .unwrap();
    for line in csv.lines().skip(1) {
        let p: f64 = line.split(',').nth(col).unwrap().parse().unwrap();
        assert!(p >= 90.0, "persistence {p} % in {line}");
    }
    let alone = tempfile::tempdir().unwrap();
    run(&["--frames", "6..7"], alone.path());
    assert_eq!(
        std::fs::read(out.path().join("frame-00006.png")).unwrap(),
        std::fs::read(alone.path().join("frame-00006.png")).unwrap(),
        "frame 6 alone"
    );
}

/// A triangle skinned by a two-joint skin; `joints` and `weights` are its three vertices'
/// first joint index and first weight (the second weight is 1 - the first, on joint 1).
fn skinned_triangle(joint0: [u16; 3], weight0: [f32; 3]) -> Vec<u8> {
    let mut bin: Vec<u8> = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
        .iter()
        .flat_map(|f| f.to_le_bytes())
        .collect();
    for j in joint0 {
        bin.extend([j, 1, 0, 0].iter().flat_map(|x| x.to_le_bytes()));
    }
    for w in weight0 {
        bin.extend([w, 1.0 - w, 0.0, 0.0].iter().flat_map(|x| x.to_le_bytes()));
    }
    let b64 = base64_encode(&bin);
    format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "scene": 0,
  "scenes": [{{"nodes": [0, 1, 2]}}],
  "nodes": [{{"mesh": 0, "skin": 0}}, {{"translation": [0, 0, 0]}}, {{"translation": [0, 1, 0]}}],
  "skins": [{{"joints": [1, 2]}}],
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0, "JOINTS_0": 1, "WEIGHTS_0": 2}}}}]}}],
  "buffers": [{{"uri": "data:application/octet-stream;base64,{b64}", "byteLength": {}}}],
  "bufferViews": [
    {{"buffer": 0, "byteOffset": 0, "byteLength": 36}},
    {{"buffer": 0, "byteOffset": 36, "byteLength": 24}},
    {{"buffer": 0, "byteOffset": 60, "byteLength": 48}}
  ],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}},
    {{"bufferView": 1, "componentType": 5123, "count": 3, "type": "VEC4"}},
    {{"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC4"}}
  ]
}}"#,
        bin.len()
    )
    .into_bytes()
}

fn base64_encode(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            if k <= c.len() {
                out.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[test]
fn broken_skins_are_clear_errors() {
    let ok = parse_gltf(
        &skinned_triangle([0, 0, 0], [1.0, 0.5, 0.0]),
        "skin.gltf",
        None,
    )
    .unwrap();
    let prepared = ok.mesh.prepare().unwrap();
    // Joint 2 (the second joint node) is one unit up: the vertex with half its weight there
    // moves half a unit.
    let skin = prepared.skin.as_ref().unwrap();
    let posed = skin_vertices(&prepared.vertices, &skin.vertices, &skin.rig.palette(0.0));
    assert!((posed[1].position[1] - 0.5).abs() < 1e-6, "{:?}", posed[1]);
    assert!((posed[2].position[1] - 2.0).abs() < 1e-6, "{:?}", posed[2]);
    let cases: [(&str, Vec<u8>, &str); 3] = [
        (
            "a joint index past the skin",
            skinned_triangle([0, 5, 0], [1.0, 1.0, 1.0]),
            "names joint 5 of a skin with 2 joints",
        ),
        (
            "a NaN weight",
            skinned_triangle([0, 0, 0], [f32::NAN, 1.0, 1.0]),
            "weights must be finite",
        ),
        (
            "a negative weight",
            skinned_triangle([0, 0, 0], [-0.5, 1.0, 1.0]),
            "weights must be finite and not negative",
        ),
    ];
    for (what, bytes, expect) in cases {
        let e = parse_gltf(&bytes, "skin.gltf", None)
            .expect_err(what)
            .to_string();
        eprintln!("{what}: {e}");
        assert!(
            e.starts_with("skin.gltf") && e.contains(expect),
            "{what}: {e}"
        );
    }
}
