//! glTF morph targets: a plane with two targets (a slide along x and a bulge) whose weights an
//! animation takes from 0 to 1 over a second. The loader reads the targets and the track; the
//! GPU draws each time's pose where the CPU's morph puts it; and the mesh moves in place, so
//! its surface strokes keep their ids from frame to frame.

mod common;

use glam::Vec3;
use painterly::render::{Frame, Object};
use painterly::scene::camera::OrbitCamera;
use painterly::scene::mesh::gltf::parse_gltf;
use painterly::{Readback, RenderSettings};

const N: usize = 12;

/// The plane's GLB: (N+1)² vertices over [-1, 1]² at z = 0, facing +z; target 0 slides every
/// vertex by +0.5 in x, target 1 lifts it by 0.5 x² in z; the animation's weights go from
/// (0, 0) at 0 s to (1, 1) at 1 s, linearly.
fn morphing_plane() -> Vec<u8> {
    let side = N + 1;
    let (mut pos, mut nrm, mut slide, mut bulge) = (vec![], vec![], vec![], vec![]);
    for j in 0..side {
        for i in 0..side {
            let (x, y) = (
                i as f32 / N as f32 * 2.0 - 1.0,
                j as f32 / N as f32 * 2.0 - 1.0,
            );
            pos.extend([x, y, 0.0]);
            nrm.extend([0.0, 0.0, 1.0]);
            slide.extend([0.5, 0.0, 0.0]);
            bulge.extend([0.0, 0.0, 0.5 * x * x]);
        }
    }
    let mut idx: Vec<u16> = vec![];
    for j in 0..N {
        for i in 0..N {
            let a = (j * side + i) as u16;
            let (b, c, d) = (a + 1, a + side as u16, a + side as u16 + 1);
            idx.extend([a, b, d, a, d, c]);
        }
    }
    let floats = |v: &[f32]| v.iter().flat_map(|f| f.to_le_bytes()).collect::<Vec<u8>>();
    let mut bin = Vec::new();
    let mut views = Vec::new();
    for part in [
        floats(&pos),
        floats(&nrm),
        floats(&slide),
        floats(&bulge),
        floats(&[0.0, 1.0]),
        floats(&[0.0, 0.0, 1.0, 1.0]),
        idx.iter().flat_map(|i| i.to_le_bytes()).collect(),
    ] {
        views.push(format!(
            r#"{{"buffer": 0, "byteOffset": {}, "byteLength": {}}}"#,
            bin.len(),
            part.len()
        ));
        bin.extend(part);
        while bin.len() % 4 != 0 {
            bin.push(0);
        }
    }
    let v = side * side;
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "scene": 0,
  "scenes": [{{"nodes": [0]}}],
  "nodes": [{{"mesh": 0, "name": "Sheet"}}],
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0, "NORMAL": 1}}, "indices": 6,
                "targets": [{{"POSITION": 2}}, {{"POSITION": 3}}]}}],
              "weights": [0, 0]}}],
  "animations": [{{"channels": [{{"sampler": 0, "target": {{"node": 0, "path": "weights"}}}}],
                   "samplers": [{{"input": 4, "output": 5, "interpolation": "LINEAR"}}]}}],
  "buffers": [{{"byteLength": {}}}],
  "bufferViews": [{}],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": {v}, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]}},
    {{"bufferView": 1, "componentType": 5126, "count": {v}, "type": "VEC3"}},
    {{"bufferView": 2, "componentType": 5126, "count": {v}, "type": "VEC3", "min": [0.5, 0, 0], "max": [0.5, 0, 0]}},
    {{"bufferView": 3, "componentType": 5126, "count": {v}, "type": "VEC3", "min": [0, 0, 0], "max": [0, 0, 0.5]}},
    {{"bufferView": 4, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]}},
    {{"bufferView": 5, "componentType": 5126, "count": 4, "type": "SCALAR"}},
    {{"bufferView": 6, "componentType": 5123, "count": {}, "type": "SCALAR"}}
  ]
}}"#,
        bin.len(),
        views.join(", "),
        idx.len()
    );
    common::glb(&json, &bin)
}

#[test]
fn morph_targets_are_read_drawn_where_the_cpu_puts_them_and_keep_their_strokes() {
    let mesh = parse_gltf(&morphing_plane(), "morph.glb", None)
        .unwrap()
        .mesh;
    assert_eq!(mesh.morph_sets.len(), 1);
    assert_eq!(mesh.morph.len(), (N + 1) * (N + 1));
    let set = &mesh.morph_sets[0];
    assert_eq!(
        (set.name.as_str(), set.weights_at(0.25)),
        ("Sheet", vec![0.25, 0.25])
    );
    let prepared = mesh.prepare().unwrap();
    // The bounds hold every pose: the slide's +0.5 in x, the bulge's 0.5 in z.
    assert!(prepared.bounds.max.x >= 1.5 - 1e-5 && prepared.bounds.max.z >= 0.5 - 1e-5);
    let s = RenderSettings {
        width: 320,
        height: 240,
        ..common::settings(320, 240, 3)
    };
    let r = common::renderer();
    let handle = r.upload_mesh(&prepared).unwrap();
    let camera = OrbitCamera::fit(&prepared.bounds, 0.0, 0.0, 35.0, 320.0 / 240.0);
    let render = |t: f32| {
        let objects = [Object::new(&handle).at_time(t)];
        let frame = Frame::orbit(&objects, &camera, &s);
        let out = r.render_frame(&frame, Readback::ALL).unwrap();
        (out, frame.camera)
    };
    for t in [0.0, 0.5, 1.0] {
        let (out, cam) = render(t);
        // The CPU's pose, projected: its box in pixels against the covered pixels' box.
        let posed = prepared.posed_vertices(t).unwrap();
        let clip = cam.projection * cam.view;
        let (mut lo, mut hi) = (glam::Vec2::splat(f32::MAX), glam::Vec2::splat(f32::MIN));
        for v in &posed {
            let c = clip * Vec3::from(v.position).extend(1.0);
            let p = glam::Vec2::new((c.x / c.w + 1.0) * 160.0, (1.0 - c.y / c.w) * 120.0);
            (lo, hi) = (lo.min(p), hi.max(p));
        }
        let g = out.gbuffer.as_ref().unwrap();
        let (mut glo, mut ghi) = (glam::Vec2::splat(f32::MAX), glam::Vec2::splat(f32::MIN));
        for (i, c) in g.color.iter().enumerate() {
            if c[3] > 0.5 {
                let p = glam::Vec2::new((i % 320) as f32, (i / 320) as f32);
                (glo, ghi) = (glo.min(p), ghi.max(p + 1.0));
            }
        }
        let off = (glo - lo).abs().max((ghi - hi).abs()).max_element();
        println!(
            "t {t}: the CPU's pose spans x {:.1}..{:.1} px, the GPU's {}..{}; off by {off:.2} px",
            lo.x, hi.x, glo.x, ghi.x
        );
        assert!(off <= 1.0, "t {t}: {lo} {hi} against {glo} {ghi}");
    }
    // Frame to frame the seeds stay: the strokes of t = 0.5 are nearly all there at 0.52.
    let ids = |t: f32| -> std::collections::HashSet<u32> {
        render(t).0.strokes.unwrap().iter().map(|s| s.id).collect()
    };
    let (a, b) = (ids(0.5), ids(0.52));
    let kept = a.intersection(&b).count() as f64 / a.len() as f64;
    println!(
        "{} strokes at 0.5 s; {:.1} % of their ids are drawn at 0.52 s",
        a.len(),
        100.0 * kept
    );
    assert!(a.len() > 300 && kept >= 0.95, "{} {kept}", a.len());
}
