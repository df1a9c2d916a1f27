//! Frames of several objects: each pixel's object id in the G-buffer, strokes that never take
//! a colour from another object, each object's own stroke style, GPU = CPU twin with object
//! ids (both anchors), and the scene file's per-object style keys.

mod common;

use std::collections::HashMap;

use common::renderer;
use glam::{Mat4, Vec3};
use painterly::cpu::generate::owner;
use painterly::cpu::surface::{SurfaceObject, strokes as surface_strokes};
use painterly::frame::types::Stroke;
use painterly::render::{Frame, MeshHandle, Object};
use painterly::scene::camera::OrbitCamera;
use painterly::scene::mesh::PreparedMesh;
use painterly::scene::mesh::shapes::Builtin;
use painterly::settings::effects::{Anchor, ColorSampling};
use painterly::{FrameOutput, Readback, RenderSettings, StrokeStyle};

const RED: Vec3 = Vec3::new(0.9, 0.1, 0.1);
const GREEN: Vec3 = Vec3::new(0.1, 0.8, 0.2);

/// Shading that paints the albedo itself (no tones, highlight or jitter) and no depth scale or
/// size variance: a stroke's colour is its object's colour and its length its style's.
fn settings(anchor: Anchor) -> RenderSettings {
    let mut s = RenderSettings {
        width: 320,
        height: 200,
        cell: 3,
        anchor,
        seeds: 80_000,
        ..RenderSettings::default()
    };
    common::paint_the_albedo(&mut s);
    s.effects.color_variance = false;
    s.effects.depth_scale = false;
    s.style.size_variance = 0.0;
    s.style.length = 6.0;
    // Footprint colour: each stroke averages 16 texels over its rectangle, which reaches
    // across the boundary between the two spheres.
    s.accuracy.color_sampling = ColorSampling::Footprint;
    s.accuracy.color_samples = 16;
    s
}

fn small_style(s: &RenderSettings) -> StrokeStyle {
    StrokeStyle {
        length: 1.5,
        width_ratio: 0.8,
        ..s.style.clone()
    }
}

struct Two {
    mesh: PreparedMesh,
    handle: MeshHandle,
    camera: OrbitCamera,
}

/// One sphere mesh drawn twice: red at the origin, green to its right and nearer, overlapping
/// it on screen.
fn two_spheres() -> Two {
    let mesh = Builtin::Sphere.mesh().prepare().unwrap();
    let handle = renderer().upload_mesh(&mesh).unwrap();
    let bounds = mesh.bounds.union(&painterly::scene::mesh::Bounds::of(&[
        Vec3::new(0.4, -1.2, -0.8),
        Vec3::new(2.8, 1.2, 1.6),
    ]));
    let camera = OrbitCamera::fit(&bounds, 0.0, 0.0, 35.0, 320.0 / 200.0);
    Two {
        mesh,
        handle,
        camera,
    }
}

fn render(t: &Two, s: &RenderSettings, styled: bool) -> FrameOutput {
    let second = Object::new(&t.handle)
        .with_transform(Mat4::from_translation(Vec3::new(1.6, 0.0, 0.4)))
        .with_color(GREEN);
    let second = if styled {
        second.with_style(small_style(s))
    } else {
        second
    };
    let objects = [Object::new(&t.handle).with_color(RED), second];
    renderer()
        .render_frame(&Frame::orbit(&objects, &t.camera, s), Readback::ALL)
        .expect("a frame of two objects renders")
}

fn unpack(c: u32) -> Vec3 {
    let b = c.to_le_bytes();
    Vec3::new(b[0] as f32, b[1] as f32, b[2] as f32) / 255.0
}

/// Every stroke's object (under its centre), colour and size are its object's own.
fn check_strokes_keep_to_their_object(label: &str, f: &FrameOutput, by_object: &[u32]) {
    let g = f.gbuffer.as_ref().unwrap();
    let strokes = f.strokes.as_ref().unwrap();
    let mut per = [0usize; 2];
    for (st, &object) in strokes.iter().zip(by_object) {
        let k = object as usize - 1;
        per[k] += 1;
        let want = [RED, GREEN][k];
        let got = unpack(st.color);
        assert!(
            (got - want).abs().max_element() < 0.02,
            "{label}: a stroke of object {object} at {:?} is {got}, not {want}",
            st.center
        );
        let length = [6.0, 1.5][k] * 3.0;
        assert!(
            (st.half_size[0] - 0.5 * length).abs() < 1e-4,
            "{label}: object {object}'s stroke is {} long, not {length}",
            2.0 * st.half_size[0]
        );
    }
    eprintln!(
        "{label}: {} strokes of the red sphere, {} of the green",
        per[0], per[1]
    );
    assert!(per[0] > 200 && per[1] > 200, "{label}: {per:?}");
    // Both ids are in the G-buffer, and the background is 0.
    for id in 0..=2 {
        assert!(g.object.contains(&id), "{label}: no pixel of object {id}");
    }
    assert!(g.object.iter().all(|&id| id <= 2));
}

#[test]
fn screen_strokes_keep_to_their_own_object_and_style() {
    let t = two_spheres();
    let s = settings(Anchor::Screen);
    let f = render(&t, &s, true);
    assert!(f.generate.is_some_and(|v| v.object_ids));
    common::check_against_cpu("two spheres, screen", &f);
    let g = f.gbuffer.as_ref().unwrap();
    let owners: Vec<u32> = f
        .strokes
        .as_ref()
        .unwrap()
        .iter()
        .map(|st| owner(g, (st.center[0] as u32, st.center[1] as u32)))
        .collect();
    check_strokes_keep_to_their_object("screen", &f, &owners);
}

#[test]
fn without_object_ids_footprint_colours_mix_across_the_boundary() {
    // The same picture as one object is what the ids fix: the green sphere's strokes near
    // the boundary average red texels in. (Rendered as one mesh holding both spheres.)
    let t = two_spheres();
    let s = settings(Anchor::Screen);
    let mut both = Builtin::Sphere.mesh();
    let second = Builtin::Sphere.mesh();
    let n = both.positions.len() as u32;
    let shift = Vec3::new(1.6, 0.0, 0.4);
    both.positions
        .extend(second.positions.iter().map(|p| *p + shift));
    both.normals.extend(second.normals.iter().copied());
    both.uvs.extend(second.uvs.iter().copied());
    both.indices.extend(second.indices.iter().map(|i| i + n));
    both.colors = [RED, GREEN]
        .iter()
        .flat_map(|c| std::iter::repeat_n(c.extend(1.0), n as usize))
        .collect();
    let mesh = both.prepare().unwrap();
    let handle = renderer().upload_mesh(&mesh).unwrap();
    let objects = [Object::new(&handle).with_color(Vec3::ONE)];
    let f = renderer()
        .render_frame(&Frame::orbit(&objects, &t.camera, &s), Readback::ALL)
        .unwrap();
    assert!(f.generate.is_some_and(|v| !v.object_ids));
    let mixed = f
        .strokes
        .as_ref()
        .unwrap()
        .iter()
        .filter(|st| {
            let c = unpack(st.color);
            (c - RED).abs().max_element() > 0.02 && (c - GREEN).abs().max_element() > 0.02
        })
        .count();
    eprintln!("one mesh, no object ids: {mixed} strokes of mixed colour");
    assert!(
        mixed > 10,
        "the boundary mixes colours without ids: {mixed}"
    );
}

#[test]
fn surface_strokes_keep_to_their_own_object_and_style() {
    let t = two_spheres();
    let s = settings(Anchor::Surface);
    let f = render(&t, &s, true);
    let v = f.generate.unwrap();
    assert!(v.object_ids && v.surface.is_some());
    let g = f.gbuffer.as_ref().unwrap();
    let gpu = f.strokes.as_ref().unwrap();
    // The CPU twin over both objects' seeds (one mesh, so one seed set), from the GPU's
    // G-buffer and uniforms.
    let seeds = t
        .handle
        .seeds(&renderer().gpu.device, s.seeds, s.seed, None)
        .unwrap()
        .0;
    let objects = SurfaceObject::dispatches(
        &f.surface,
        &f.surface_runs,
        &seeds.set.seeds,
        seeds.seed_maps(),
        &t.mesh,
    );
    let (cpu, _) = surface_strokes(&f.params, &v, g, &f.styles, &objects);
    let ids =
        |list: &[Stroke]| -> HashMap<u32, Stroke> { list.iter().map(|s| (s.id, *s)).collect() };
    let (a, b) = (ids(gpu), ids(&cpu));
    let differ = a.keys().filter(|k| !b.contains_key(k)).count()
        + b.keys().filter(|k| !a.contains_key(k)).count();
    assert!(
        differ as f64 <= 0.005 * a.len() as f64,
        "{differ} of {} ids differ",
        a.len()
    );
    // A stroke's object is its seed's: ids from the second object's id base on.
    let base = f.surface[1].id_base;
    let by_object: Vec<u32> = gpu.iter().map(|st| 1 + (st.id >= base) as u32).collect();
    check_strokes_keep_to_their_object("surface", &f, &by_object);
    // And each seed is kept only where the G-buffer shows its own object.
    for (st, &object) in gpu.iter().zip(&by_object) {
        assert_eq!(
            owner(g, (st.center[0] as u32, st.center[1] as u32)),
            object,
            "a seed of object {object} shows through at {:?}",
            st.center
        );
    }
}

#[test]
fn one_object_has_no_ids_and_a_style_that_is_the_frames() {
    let t = two_spheres();
    let s = settings(Anchor::Screen);
    let objects = [Object::new(&t.handle).with_color(RED)];
    let f = renderer()
        .render_frame(&Frame::orbit(&objects, &t.camera, &s), Readback::ALL)
        .unwrap();
    assert!(f.generate.is_some_and(|v| !v.object_ids));
    assert!(f.gbuffer.as_ref().unwrap().object.is_empty());
}

#[test]
fn scene_files_give_objects_their_own_style() {
    use painterly::settings::scene_file::SceneSpec;
    let parse = |text: &str| SceneSpec::parse(text, "objects.toml", std::path::Path::new("."));
    let spec = parse(
        r#"
        [brush]
        size = 4.0
        [[object]]
        builtin = "sphere"
        [object.brush]
        width = 0.9
        [object.strokes]
        angle_variance = 40.0
        [[object]]
        builtin = "torus"
        "#,
    )
    .unwrap();
    let st = spec.objects[0]
        .style
        .as_ref()
        .expect("the first object has a style");
    // Its own keys, and the scene's for the rest.
    assert_eq!(st.width_ratio, 0.9);
    assert_eq!(st.angle_variance_deg, 40.0);
    assert_eq!(st.length, 4.0);
    assert!(spec.objects[1].style.is_none());
    for (bad, says) in [
        (
            "[object.strokes]\ncell = 3\n",
            "strokes.cell applies to the whole frame",
        ),
        ("[object.brush]\nkind = \"round\"\n", "brush.kind"),
        ("[object.strokes]\nanchor = \"surface\"\n", "whole frame"),
        ("[object.brush]\nsize = 1000.0\n", "brush.size"),
        ("[object.strokes]\ndepth_gamma = 2.0\n", "whole frame"),
    ] {
        let e = parse(&format!("[[object]]\nbuiltin = \"sphere\"\n{bad}"))
            .map(|_| ())
            .expect_err(bad);
        let e = format!("{e:#}");
        assert!(e.contains(says) && e.contains("[[object]] 1"), "{bad}: {e}");
    }
}

#[test]
fn the_plan_lists_object_ids_only_for_several_objects() {
    use painterly::render::plan::Plan;
    let t = two_spheres();
    let s = settings(Anchor::Screen);
    let layout = renderer().plan_layout(&s).unwrap();
    let one = Plan::new(&s, &layout, &t.mesh, 1);
    let two = Plan::new(&s, &layout, &t.mesh, 2);
    let reads = |p: &Plan, pass: &str| -> Vec<&str> {
        p.passes
            .iter()
            .find(|x| x.name == pass)
            .unwrap()
            .reads
            .iter()
            .map(|r| r.name)
            .collect()
    };
    assert!(!one.attachments().contains(&"gbuffer.object_ids"));
    assert!(one.removed.iter().any(|r| r.starts_with("one object")));
    assert!(two.attachments().contains(&"gbuffer.object_ids"));
    assert!(reads(&two, "generate.emit").contains(&"styles"));
    assert!(reads(&two, "generate.count").contains(&"gbuffer.object_ids"));
    assert!(two.gbuffer.defines().contains(&"OBJECT_ID"));
    // 2 bytes a pixel more.
    assert_eq!(
        two.bytes_written() - one.bytes_written(),
        2 * 320 * 200,
        "{two}"
    );
    // The vertex pipeline reads no ids, so writes none.
    let vertex = RenderSettings {
        pipeline: painterly::Pipeline::Vertex,
        ..s.clone()
    };
    let layout = renderer().plan_layout(&vertex).unwrap();
    assert!(!Plan::new(&vertex, &layout, &t.mesh, 2).gbuffer.object_ids);
}

/// A static glTF file of two mesh nodes: two objects, each with its own id in the frame.
#[test]
fn a_gltf_files_mesh_nodes_are_objects() {
    use painterly::settings::scene_file::SceneSpec;
    let dir = tempfile::tempdir().unwrap();
    // A unit quad (two triangles) in the xy plane, drawn by two nodes 3 apart.
    let mut bin: Vec<u8> = [
        0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0,
    ]
    .iter()
    .flat_map(|f| f.to_le_bytes())
    .collect();
    bin.extend([0u16, 1, 2, 0, 2, 3].iter().flat_map(|i| i.to_le_bytes()));
    std::fs::write(dir.path().join("quad.bin"), &bin).unwrap();
    let json = r#"{
      "asset": {"version": "2.0"},
      "scene": 0,
      "scenes": [{"nodes": [0]}],
      "nodes": [{"children": [1, 2]}, {"mesh": 0}, {"mesh": 0, "translation": [3, 0, 0]}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
      "buffers": [{"uri": "quad.bin", "byteLength": 60}],
      "bufferViews": [
        {"buffer": 0, "byteOffset": 0, "byteLength": 48},
        {"buffer": 0, "byteOffset": 48, "byteLength": 12}
      ],
      "accessors": [
        {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
         "min": [0, 0, 0], "max": [1, 1, 0]},
        {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}
      ]
    }"#;
    let path = dir.path().join("two.gltf");
    std::fs::write(&path, json).unwrap();
    let model = painterly::scene::mesh::load_model(&path).unwrap();
    assert_eq!(model.parts, vec![0..6, 6..12]);
    let parts = model.objects();
    assert_eq!(parts.len(), 2);
    assert!(
        parts
            .iter()
            .all(|m| m.positions.len() == 4 && m.indices.len() == 6)
    );
    assert_eq!(parts[1].positions[1], Vec3::new(4.0, 0.0, 0.0));
    let mut spec = SceneSpec::parse(
        &format!(
            "[model]\nfile = {:?}\n[camera]\nyaw = 0.0\npitch = 0.0\n",
            path
        ),
        "two.toml",
        dir.path(),
    )
    .unwrap();
    spec.settings.width = 320;
    spec.settings.height = 120;
    // Compared with the screen grid's CPU twin.
    spec.settings.anchor = painterly::settings::effects::Anchor::Screen;
    let (scene, _) = spec.build().unwrap();
    assert_eq!(
        scene.others.len(),
        1,
        "the second node is an object of its own"
    );
    let f = common::render(&scene, &spec.settings);
    let g = f.gbuffer.as_ref().unwrap();
    let pixels = |id: u32| g.object.iter().filter(|&&o| o == id).count();
    eprintln!("node 1: {} pixels, node 2: {} pixels", pixels(1), pixels(2));
    assert!(pixels(1) > 500 && pixels(2) > 500);
    common::check_against_cpu("two nodes", &f);
}

/// An animated file of two mesh nodes (BoxAnimated): two objects, each posed by the whole rig.
#[test]
fn an_animated_files_mesh_nodes_are_objects_posed_together() {
    use painterly::settings::scene_file::SceneSpec;
    let Some(dir) = common::shared_models() else {
        return;
    };
    let path = dir.join("gltf/BoxAnimated.gltf");
    let model = painterly::scene::mesh::load_model(&path).unwrap();
    let parts = model.objects();
    assert_eq!(parts.len(), 2, "BoxAnimated has two mesh nodes");
    assert!(
        parts
            .iter()
            .all(|m| m.rig.is_some() && !m.joints.is_empty())
    );
    let mut spec = SceneSpec::parse(
        &format!("[model]\nfile = {:?}\n", path),
        "box.toml",
        dir.as_path(),
    )
    .unwrap();
    spec.settings.width = 320;
    spec.settings.height = 200;
    // Compared with the screen grid's CPU twin.
    spec.settings.anchor = painterly::settings::effects::Anchor::Screen;
    let (mut scene, _) = spec.build().unwrap();
    assert_eq!(scene.others.len(), 1);
    for t in [0.0, 1.5] {
        scene.time = t;
        let f = common::render(&scene, &spec.settings);
        let g = f.gbuffer.as_ref().unwrap();
        let pixels = |id: u32| g.object.iter().filter(|&&o| o == id).count();
        eprintln!("t {t}: node pixels {} and {}", pixels(1), pixels(2));
        assert!(pixels(1) > 100 && pixels(2) > 100, "t {t}");
        common::check_against_cpu("BoxAnimated", &f);
    }
}
