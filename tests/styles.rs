//! Styles per object and per material: `strokes.density` thins (and on the surface anchor
//! thickens) each object's strokes, density 0 leaves an object Gooch-shaded, `brush.opacity`
//! reaches each stroke's alpha, both GPU = CPU twin; a glTF file's materials carry their own
//! styles (`extras.painterly`, or a scene file's `[[material]]`, which give the same strokes);
//! bad styles are errors that name the file, the material and the key; a frame without styles
//! compiles none of their code.

mod common;

use std::collections::HashMap;

use common::renderer;
use glam::{Mat4, Vec3};
use painterly::cpu::generate::owner;
use painterly::cpu::surface::{SurfaceObject, strokes as surface_strokes};
use painterly::export::StrokeExport;
use painterly::render::{Frame, MeshHandle, Object};
use painterly::scene::brush::BrushKind;
use painterly::scene::camera::OrbitCamera;
use painterly::scene::mesh::PreparedMesh;
use painterly::scene::mesh::shapes::Builtin;
use painterly::settings::effects::Anchor;
use painterly::{FrameOutput, Readback, RenderSettings, StrokeStyle};

/// The densities of the three planes, left to right.
const DENSITIES: [f32; 3] = [1.0, 0.5, 0.0];

fn settings(anchor: Anchor) -> RenderSettings {
    let mut s = RenderSettings {
        width: 360,
        height: 120,
        cell: 3,
        anchor,
        seeds: 200_000,
        ..RenderSettings::default()
    };
    s.style.bleed = 0.0;
    s.effects.lod_fade = false;
    s
}

struct Planes {
    mesh: PreparedMesh,
    handle: MeshHandle,
    camera: OrbitCamera,
}

fn planes() -> Planes {
    let mesh = Builtin::Plane.mesh().prepare().unwrap();
    let handle = renderer().upload_mesh(&mesh).unwrap();
    let shift = |x: f32| {
        mesh.bounds
            .transformed(&Mat4::from_translation(Vec3::X * x))
    };
    let bounds = shift(-2.3).union(&shift(2.3));
    let camera = OrbitCamera::fit(&bounds, 0.0, 0.0, 35.0, 3.0);
    Planes {
        mesh,
        handle,
        camera,
    }
}

/// Three planes side by side, each in its own style: `style(k)` for plane k.
fn render(p: &Planes, s: &RenderSettings, style: impl Fn(usize) -> StrokeStyle) -> FrameOutput {
    let objects: Vec<Object> = (0..3)
        .map(|k| {
            Object::new(&p.handle)
                .with_transform(Mat4::from_translation(Vec3::X * (k as f32 - 1.0) * 2.3))
                .with_style(style(k))
        })
        .collect();
    renderer()
        .render_frame(&Frame::orbit(&objects, &p.camera, s), Readback::ALL)
        .expect("three planes render")
}

fn dense(s: &RenderSettings, density: f32) -> StrokeStyle {
    StrokeStyle {
        density,
        ..s.style.clone()
    }
}

/// Strokes whose centre lies on each object, and each object's pixels.
fn per_object(f: &FrameOutput) -> ([usize; 3], [usize; 3]) {
    let g = f.gbuffer.as_ref().unwrap();
    let mut strokes = [0; 3];
    for st in f.strokes.as_ref().unwrap() {
        let o = owner(g, (st.center[0] as u32, st.center[1] as u32));
        assert!(
            o >= 1,
            "a stroke centre on the background at {:?}",
            st.center
        );
        strokes[o as usize - 1] += 1;
    }
    let mut pixels = [0; 3];
    for &o in &g.object {
        if o > 0 {
            pixels[o as usize - 1] += 1;
        }
    }
    (strokes, pixels)
}

/// Each object's strokes per pixel over the first's: its density, within 10 %; none on a
/// density-0 object, whose pixels keep the G-buffer's Gooch colour exactly (bleed 0 keeps
/// the others' strokes off it).
fn check_densities(label: &str, f: &FrameOutput, densities: [f32; 3]) {
    let (strokes, pixels) = per_object(f);
    eprintln!("{label}: strokes {strokes:?} over pixels {pixels:?}");
    let rate = |k: usize| strokes[k] as f64 / pixels[k] as f64;
    assert!(strokes[0] > 500, "{label}: {strokes:?}");
    for k in 1..3 {
        let want = f64::from(densities[k] / densities[0]);
        let got = rate(k) / rate(0);
        assert!(
            (got - want).abs() <= 0.1 * want.max(0.0) + f64::EPSILON,
            "{label}: object {} has {got:.3} of the first's strokes per pixel, not {want}",
            k + 1
        );
    }
    let g = f.gbuffer.as_ref().unwrap();
    for (k, d) in densities.iter().enumerate() {
        if *d > 0.0 {
            continue;
        }
        assert_eq!(strokes[k], 0, "{label}: strokes on the strokes-off object");
        let mut checked = 0;
        for (i, &o) in g.object.iter().enumerate() {
            if o as usize == k + 1 {
                let (x, y) = (i as u32 % g.width, i as u32 / g.width);
                let want = g.color[i].map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as i32);
                let got = f.image.get_pixel(x, y).0.map(i32::from);
                assert!(
                    (0..3).all(|c| (got[c] - want[c]).abs() <= 1),
                    "{label}: the strokes-off object's pixel ({x}, {y}) is {got:?}, its Gooch colour {want:?}"
                );
                checked += 1;
            }
        }
        assert!(checked > 1000, "{label}: {checked} pixels checked");
    }
}

#[test]
fn screen_density_thins_each_objects_strokes_and_0_leaves_it_gooch() {
    let p = planes();
    let s = settings(Anchor::Screen);
    let f = render(&p, &s, |k| dense(&s, DENSITIES[k]));
    let v = f.generate.unwrap();
    assert!(v.density && v.object_ids && !v.opacity, "{v:?}");
    common::check_against_cpu("screen densities", &f);
    check_densities("screen", &f, DENSITIES);
}

#[test]
fn surface_density_thins_and_thickens_seeds_with_no_shader_code() {
    let p = planes();
    let s = settings(Anchor::Surface);
    let densities = [1.0, 2.0, 0.0];
    let f = render(&p, &s, |k| dense(&s, densities[k]));
    let v = f.generate.unwrap();
    // The seeds' threshold carries the density: no DENSITY code on this anchor.
    assert!(!v.density && v.object_ids, "{v:?}");
    assert!(!v.defines().contains(&"DENSITY"));
    check_twin("surface densities", &p.mesh, &p.handle, &f, Anchor::Surface);
    check_densities("surface", &f, densities);
    // The same objects at densities 1, 0.5 and 0.
    let f = render(&p, &s, |k| dense(&s, DENSITIES[k]));
    check_densities("surface, thinned", &f, DENSITIES);
}

#[test]
fn opacity_reaches_each_strokes_alpha_on_both_anchors() {
    let p = planes();
    for anchor in [Anchor::Screen, Anchor::Surface] {
        let s = settings(anchor);
        let opacity = [1.0, 0.5, 0.25];
        let f = render(&p, &s, |k| StrokeStyle {
            opacity: opacity[k],
            ..s.style.clone()
        });
        let v = f.generate.unwrap();
        assert!(v.opacity && !v.density, "{v:?}");
        let g = f.gbuffer.as_ref().unwrap();
        let mut seen = [0; 3];
        for st in f.strokes.as_ref().unwrap() {
            let o = owner(g, (st.center[0] as u32, st.center[1] as u32)) as usize - 1;
            let want = (255.0 * opacity[o]).round_ties_even() as u32;
            assert_eq!(
                st.color >> 24,
                want,
                "{anchor:?}: object {}'s stroke alpha",
                o + 1
            );
            seen[o] += 1;
        }
        assert!(seen.iter().all(|&n| n > 500), "{anchor:?}: {seen:?}");
        if anchor == Anchor::Screen {
            common::check_against_cpu("screen opacity", &f);
        } else {
            check_twin("surface opacity", &p.mesh, &p.handle, &f, Anchor::Surface);
        }
    }
}

#[test]
fn a_frame_without_styles_compiles_none_of_their_code() {
    let p = planes();
    for anchor in [Anchor::Screen, Anchor::Surface] {
        let s = settings(anchor);
        let f = render(&p, &s, |_| s.style.clone());
        let v = f.generate.unwrap();
        assert!(!v.density && !v.opacity, "{anchor:?}: {v:?}");
        let src = painterly::render::passes::generate::source(&v);
        assert!(
            !src.contains("density_draw(") && !src.contains(").opacity"),
            "{anchor:?}: the module holds style code"
        );
    }
    // A lone object's style is the frame's own uniform.
    let s = settings(Anchor::Screen);
    let objects = [Object::new(&p.handle).with_style(dense(&s, 0.5))];
    let f = renderer()
        .render_frame(&Frame::orbit(&objects, &p.camera, &s), Readback::ALL)
        .unwrap();
    assert_eq!(f.params.style.density, 0.5);
    assert!(f.generate.is_some_and(|v| v.density && !v.object_ids));
    common::check_against_cpu("a lone object at density 0.5", &f);
}

/// Objects whose styles name different brushes each paint with their own: on each plane the
/// picture is exactly what a frame of that brush alone paints there (bleed 0 keeps each
/// stroke to its object), the export names every stroke's brush, and the brushes differ
/// where they should (so the comparison can fail).
#[test]
fn each_object_paints_with_its_own_brush() {
    let p = planes();
    let kinds = [BrushKind::Bristle, BrushKind::Flat, BrushKind::Splatter];
    for anchor in [Anchor::Screen, Anchor::Surface] {
        let s = settings(anchor);
        let mixed = render(&p, &s, |k| StrokeStyle {
            brush: Some(kinds[k].clone()),
            ..s.style.clone()
        });
        assert_eq!(mixed.brushes, kinds);
        let export = StrokeExport::of_frame(&mixed, s.background).unwrap();
        let mut per = [0; 3];
        for st in &export.strokes {
            assert_eq!(st.brush, kinds[st.object as usize - 1].name());
            per[st.object as usize - 1] += 1;
        }
        assert!(per.iter().all(|&n| n > 300), "{anchor:?}: {per:?}");
        let objects = &mixed.gbuffer.as_ref().unwrap().object;
        for (k, kind) in kinds.iter().enumerate() {
            let alone_settings = RenderSettings {
                brush: kind.clone(),
                ..s.clone()
            };
            let alone = render(&p, &alone_settings, |_| s.style.clone());
            assert_eq!(alone.brushes, std::slice::from_ref(kind));
            assert_eq!(
                alone.strokes, mixed.strokes,
                "{anchor:?}: the strokes moved"
            );
            let (mut same, mut other_differ) = (0, 0);
            for (i, (a, b)) in mixed.image.pixels().zip(alone.image.pixels()).enumerate() {
                if objects[i] == k as u32 + 1 {
                    assert_eq!(
                        a,
                        b,
                        "{anchor:?}: plane {} at pixel {i} is not {kind:?}'s",
                        k + 1
                    );
                    same += 1;
                } else if objects[i] != 0 && a != b {
                    other_differ += 1;
                }
            }
            eprintln!("{anchor:?} {kind:?}: {same} pixels equal, {other_differ} differ elsewhere");
            assert!(same > 5000 && other_differ > 500, "{anchor:?} {kind:?}");
        }
    }
}

/// Objects whose styles differ in bleed each keep to their own: near each plane (within 6 px
/// of it and farther from the others) the picture is exactly what a frame of that bleed alone
/// paints, clipped at 0, faded at 0.5, free at 1 (the per-object clip reads each object's
/// bleed from the styles buffer; a frame of one bleed compiles none of it).
#[test]
fn each_object_bleeds_as_its_own_style_says() {
    let p = planes();
    let bleeds = [0.0, 0.5, 1.0];
    for anchor in [Anchor::Screen, Anchor::Surface] {
        let s = settings(anchor);
        let style = |b: f32| StrokeStyle {
            bleed: b,
            ..s.style.clone()
        };
        let mixed = render(&p, &s, |k| style(bleeds[k]));
        let g = mixed.gbuffer.as_ref().unwrap();
        let (w, h) = (g.width as i64, g.height as i64);
        // Each pixel's nearest plane within 6 px, where only one is that near.
        let mut near = vec![0u32; g.object.len()];
        for y in 0..h {
            for x in 0..w {
                let mut seen = 0u32;
                for dy in -6..=6i64 {
                    for dx in -6..=6i64 {
                        let (u, v) = (x + dx, y + dy);
                        if (0..w).contains(&u) && (0..h).contains(&v) {
                            let o = g.object[(v * w + u) as usize];
                            if o > 0 {
                                seen |= 1 << o;
                            }
                        }
                    }
                }
                if seen.count_ones() == 1 {
                    near[(y * w + x) as usize] = seen.trailing_zeros();
                }
            }
        }
        // The picture without strokes: what the background is where no stroke spills.
        let bare = render(&p, &s, |_| dense(&s, 0.0));
        let mut spill = [0usize; 3];
        for (k, &b) in bleeds.iter().enumerate() {
            let alone = render(&p, &s, |_| style(b));
            assert_eq!(
                alone.strokes, mixed.strokes,
                "{anchor:?}: the strokes moved"
            );
            let (mut same, mut off) = (0, 0);
            let pixels = mixed.image.pixels().zip(alone.image.pixels());
            for (i, ((a, c), d)) in pixels.zip(bare.image.pixels()).enumerate() {
                if near[i] == k as u32 + 1 {
                    assert_eq!(
                        a,
                        c,
                        "{anchor:?}: pixel {i} near plane {} (bleed {b})",
                        k + 1
                    );
                    same += 1;
                    if g.object[i] == 0 && a != d {
                        off += 1;
                    }
                }
            }
            spill[k] = off;
            assert!(same > 9604, "{anchor:?}: {same}");
        }
        eprintln!("{anchor:?}: paint off the planes of bleed 0, 0.5, 1: {spill:?} px");
        assert!(
            spill[0] == 0 && spill[1] > 0 && spill[2] > spill[1],
            "{anchor:?}: {spill:?}"
        );
        let v = painterly::render::passes::paint::source(
            &painterly::settings::effects::PaintVariant::of_settings(&s, true, None),
        );
        assert!(v.contains("styles[out.object"));
    }
}

/// Objects whose styles differ in relief (impasto on) each have their own: on the inner pixels
/// of each plane (those farther than a stroke from the others, bleed 0 keeping each plane's
/// strokes on it) the picture is exactly what a frame of that relief alone paints; relief 0
/// is the painting without impasto there, and the planes' reliefs 0, 0.5, 1 light their
/// strokes increasingly. A frame of one relief compiles none of the per-object code.
#[test]
fn each_object_has_its_own_relief() {
    let p = planes();
    let reliefs = [0.0, 0.5, 1.0];
    for anchor in [Anchor::Screen, Anchor::Surface] {
        let mut s = settings(anchor);
        s.effects.impasto = true;
        let style = |r: f32| StrokeStyle {
            relief: r,
            ..s.style.clone()
        };
        let mixed = render(&p, &s, |k| style(reliefs[k]));
        let inner = inner_pixels(mixed.gbuffer.as_ref().unwrap());
        let mut flat = s.clone();
        flat.effects.impasto = false;
        let plain = render(&p, &flat, |_| flat.style.clone());
        let mut lit = [0usize; 3];
        for (k, &r) in reliefs.iter().enumerate() {
            let alone = render(&p, &s, |_| style(r));
            assert_eq!(
                alone.strokes, mixed.strokes,
                "{anchor:?}: the strokes moved"
            );
            let mut same = 0;
            let pixels = mixed.image.pixels().zip(alone.image.pixels());
            for (i, ((a, c), d)) in pixels.zip(plain.image.pixels()).enumerate() {
                if inner(i) == Some(k as u32 + 1) {
                    assert_eq!(
                        a,
                        c,
                        "{anchor:?}: pixel {i} of plane {} (relief {r})",
                        k + 1
                    );
                    same += 1;
                    lit[k] += (a != d) as usize;
                }
            }
            assert!(same > 5000, "{anchor:?}: {same}");
        }
        eprintln!(
            "{anchor:?}: inner pixels the relief changed on planes of relief 0, 0.5, 1: {lit:?}"
        );
        assert!(
            lit[0] == 0 && lit[1] > 0 && lit[2] >= lit[1],
            "{anchor:?}: {lit:?}"
        );
        let source = |differ: bool| {
            painterly::render::passes::paint::source(
                &painterly::settings::effects::PaintVariant::of_settings(&s, true, Some(0.0))
                    .with_object_relief(differ),
            )
        };
        assert!(source(true).contains("arrayLength(&styles)) - 1u].relief"));
        assert!(!source(false).contains("relief(s.center)"));
    }
}

/// Pixel `i`'s object where its 13x13 neighbourhood is all that object (a stroke's reach: no
/// other object's strokes come there at bleed 0), else `None`.
fn inner_pixels(g: &painterly::cpu::GBufferImages) -> impl Fn(usize) -> Option<u32> + '_ {
    let (w, h) = (g.width as i64, g.height as i64);
    move |i| {
        let (x, y) = (i as i64 % w, i as i64 / w);
        let o = g.object[i];
        let alone = (-6..=6i64).all(|dy| {
            (-6..=6i64).all(|dx| {
                let (u, v) = (x + dx, y + dy);
                (0..w).contains(&u) && (0..h).contains(&v) && g.object[(v * w + u) as usize] == o
            })
        });
        (o > 0 && alone).then_some(o)
    }
}

/// Layers per style: three planes of 1, 2 and 3 coarse-to-fine layers paint, on their inner
/// pixels, byte for byte what a frame of that many layers paints there, on both anchors (a
/// layer's grid and strokes do not depend on how many layers the frame has). Only the screen
/// anchor compiles a test for it (`OBJECT_LAYERS`); the surface anchor dispatches no seeds of
/// an object past its layers.
#[test]
fn each_object_paints_its_own_layers() {
    let p = planes();
    let counts = [1u32, 2, 3];
    for anchor in [Anchor::Screen, Anchor::Surface] {
        let mut s = settings(anchor);
        // Every cell of a finer layer (the planes have no detail to find).
        s.layer_threshold = 0.0;
        let style = |n: u32| StrokeStyle {
            layers: Some(n),
            ..s.style.clone()
        };
        let mixed = render(&p, &s, |k| style(counts[k]));
        let v = mixed.generate.unwrap();
        assert_eq!(
            v.defines().contains(&"OBJECT_LAYERS"),
            anchor == Anchor::Screen
        );
        assert_eq!(
            mixed.layers.len(),
            3,
            "{anchor:?}: the frame paints the most layers"
        );
        if anchor == Anchor::Screen {
            // The CPU twin follows the per-object test stroke for stroke.
            let g = mixed.gbuffer.as_ref().unwrap();
            let (cpu, args) = painterly::cpu::generate::layered_strokes(
                &mixed.params,
                &v,
                g,
                &mixed.styles,
                &mixed.layers,
            );
            assert_eq!(args, mixed.args);
            common::assert_strokes_match(mixed.strokes.as_ref().unwrap(), &cpu);
        }
        let inner = inner_pixels(mixed.gbuffer.as_ref().unwrap());
        let mut drawn = [0usize; 3];
        for (k, &n) in counts.iter().enumerate() {
            let alone = render(&p, &s, |_| style(n));
            let mut same = 0;
            for (i, (a, b)) in mixed.image.pixels().zip(alone.image.pixels()).enumerate() {
                if inner(i) == Some(k as u32 + 1) {
                    assert_eq!(
                        a,
                        b,
                        "{anchor:?}: pixel {i} of plane {} ({n} layers)",
                        k + 1
                    );
                    same += 1;
                }
            }
            assert!(same > 5000, "{anchor:?}: {same}");
            drawn[k] = alone.args.instance_count as usize;
        }
        eprintln!(
            "{anchor:?}: frames of 1, 2, 3 layers draw {drawn:?} strokes; three planes of 1, 2 and 3 layers {}",
            mixed.args.instance_count
        );
        assert!(
            drawn[0] < drawn[1] && drawn[1] < drawn[2],
            "{anchor:?}: {drawn:?}"
        );
    }
}

/// A glTF file of one node whose two primitives, two quads side by side, have the materials
/// "Fine" and "Broad" with these `extras` (JSON, or none).
fn two_material_glb(fine: Option<&str>, broad: Option<&str>) -> Vec<u8> {
    let quad = |x0: f32, x1: f32| {
        [
            [x0, -1.0, 0.0],
            [x1, -1.0, 0.0],
            [x1, 1.0, 0.0],
            [x0, 1.0, 0.0],
        ]
    };
    let mut bin = Vec::new();
    for q in [quad(-2.0, -0.2), quad(0.2, 2.0)] {
        for p in q {
            for c in p {
                bin.extend(f32::to_le_bytes(c));
            }
        }
    }
    for _ in 0..2 {
        for i in [0u16, 1, 2, 0, 2, 3] {
            bin.extend(i.to_le_bytes());
        }
    }
    let extras = |e: Option<&str>| e.map_or(String::new(), |e| format!(r#", "extras": {e}"#));
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "scene": 0,
  "scenes": [{{"nodes": [0]}}],
  "nodes": [{{"mesh": 0}}],
  "materials": [{{"name": "Fine"{}}}, {{"name": "Broad"{}}}],
  "meshes": [{{"primitives": [
    {{"attributes": {{"POSITION": 0}}, "indices": 2, "material": 0}},
    {{"attributes": {{"POSITION": 1}}, "indices": 3, "material": 1}}
  ]}}],
  "buffers": [{{"byteLength": {}}}],
  "bufferViews": [
    {{"buffer": 0, "byteOffset": 0, "byteLength": 48}},
    {{"buffer": 0, "byteOffset": 48, "byteLength": 48}},
    {{"buffer": 0, "byteOffset": 96, "byteLength": 12}},
    {{"buffer": 0, "byteOffset": 108, "byteLength": 12}}
  ],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-2, -1, 0], "max": [-0.2, 1, 0]}},
    {{"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0.2, -1, 0], "max": [2, 1, 0]}},
    {{"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}},
    {{"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"}}
  ]
}}"#,
        extras(fine),
        extras(broad),
        bin.len()
    );
    common::glb(&json, &bin)
}

const SCENE: &str = r#"
[model]
file = "two.glb"
[camera]
yaw = 0.0
pitch = 0.0
[image]
width = 320
height = 160
[strokes]
cell = 4
size_variance = 0.0
[effects]
depth_scale = false
"#;

/// The scene `text` over `glb`, built and rendered: its scene and frame.
fn render_scene_file(
    glb: &[u8],
    text: &str,
) -> anyhow::Result<(painterly::scene::Scene, FrameOutput)> {
    use painterly::settings::scene_file::SceneSpec;
    let dir = tempfile::tempdir()?;
    std::fs::write(dir.path().join("two.glb"), glb)?;
    let spec = SceneSpec::parse(text, "styles.toml", dir.path())?;
    let (scene, _) = spec.build()?;
    let f = renderer().render(&scene, &spec.settings, Readback::ALL)?;
    Ok((scene, f))
}

#[test]
fn each_material_paints_in_its_own_style_from_gltf_extras_or_a_scene_file() {
    let fine = r#"{"painterly": {"brush.size": 1.5, "brush": {"width": 0.9, "kind": "flat"}}}"#;
    let broad = r#"{"painterly": {"brush.size": 6.0, "brush.kind": "splatter", "strokes.angle_variance": 0}}"#;
    let (scene, f) = render_scene_file(&two_material_glb(Some(fine), Some(broad)), SCENE).unwrap();
    // The node's two materials differ in style: two objects.
    assert_eq!(scene.others.len(), 1);
    let lines = scene.style_lines();
    eprintln!("{}", lines.join("\n"));
    assert!(
        lines[0].starts_with("object 1 node 0 (Fine): brush.size 1.5, brush.width 0.9 (")
            && lines[0].contains("material 'Fine' extras.painterly"),
        "{lines:?}"
    );
    assert!(lines[1].contains("strokes.angle_variance 0"), "{lines:?}");
    let g = f.gbuffer.as_ref().unwrap();
    let mut seen = [0; 2];
    for st in f.strokes.as_ref().unwrap() {
        let o = owner(g, (st.center[0] as u32, st.center[1] as u32)) as usize;
        let (length, width) = [(1.5 * 4.0, 0.9), (6.0 * 4.0, 0.45)][o - 1];
        assert!(
            (2.0 * st.half_size[0] - length).abs() < 1e-3
                && (st.half_size[1] / st.half_size[0] - width).abs() < 1e-3,
            "a stroke of material {o} is {:?}",
            st.half_size
        );
        seen[o - 1] += 1;
    }
    assert!(seen.iter().all(|&n| n > 100), "{seen:?}");
    // Each material's strokes are painted with its own brush, and the export says which.
    assert!(lines[0].contains("brush.kind flat"), "{lines:?}");
    let export = StrokeExport::of_frame(&f, Vec3::ONE).unwrap();
    let brushes: Vec<&str> = export.styles.iter().map(|s| s.brush.as_str()).collect();
    assert_eq!(brushes, ["flat", "splatter"]);
    for st in &export.strokes {
        assert_eq!(
            st.brush,
            brushes[st.object as usize - 1],
            "stroke {}",
            st.order
        );
    }

    // The same styles from a scene file's [[material]] entries: the same strokes and picture.
    let text = format!(
        "{SCENE}\n[[material]]\nname = \"Fine\"\nbrush.size = 1.5\nbrush.width = 0.9\n\
         brush.kind = \"flat\"\n[[material]]\nname = \"Broad\"\n\"brush.size\" = 6.0\n\
         \"brush.kind\" = \"splatter\"\nstrokes.angle_variance = 0.0\n"
    );
    let (scene2, f2) = render_scene_file(&two_material_glb(None, None), &text).unwrap();
    assert!(scene2.style_lines()[0].contains("[[material]] 1 'Fine'"));
    assert_eq!(f.strokes, f2.strokes, "extras and [[material]] differ");
    assert!(
        f.image == f2.image,
        "extras and [[material]] paint differently"
    );
    // A scene file's key wins over the file's own.
    let over = format!("{SCENE}\n[[material]]\nname = \"Fine\"\nbrush.size = 2.0\n");
    let (scene3, _) = render_scene_file(&two_material_glb(Some(fine), Some(broad)), &over).unwrap();
    assert!(
        scene3.style_lines()[0].contains("brush.size 2 ("),
        "{:?}",
        scene3.style_lines()
    );

    // Without styles the node stays one object.
    let (plain, _) = render_scene_file(&two_material_glb(None, None), SCENE).unwrap();
    assert!(plain.others.is_empty() && plain.style_lines().is_empty());
}

#[test]
fn a_bad_style_names_the_file_the_material_and_the_key() {
    let err = |glb: Vec<u8>, text: &str| {
        format!(
            "{:#}",
            render_scene_file(&glb, text).map(|_| ()).unwrap_err()
        )
    };
    let e = err(
        two_material_glb(Some(r#"{"painterly": {"brush.sise": 2}}"#), None),
        SCENE,
    );
    assert!(
        e.contains("two.glb material 'Fine' extras.painterly: 'brush.sise' is not a style key"),
        "{e}"
    );
    let e = err(
        two_material_glb(None, Some(r#"{"painterly": {"strokes.density": 5}}"#)),
        SCENE,
    );
    assert!(
        e.contains("material 'Broad' extras.painterly: 'strokes.density' must be a number within 0..=4 (got 5)"),
        "{e}"
    );
    let e = err(
        two_material_glb(None, None),
        &format!("{SCENE}\n[[material]]\nname = \"Fin\"\nbrush.size = 2.0\n"),
    );
    assert!(
        e.contains("[[material]] 'Fin' names no material") && e.contains("Fine, Broad"),
        "{e}"
    );
    let e = err(
        two_material_glb(None, None),
        &format!("{SCENE}\n[[material]]\nname = \"Fine\"\nstrokes.cell = 2\n"),
    );
    assert!(
        e.contains("'strokes.cell' applies to the whole frame"),
        "{e}"
    );
}

/// The plane, facing the camera, with the attributes `_RAMP` (x: 0 at its left edge to 1
/// at its right), `_HALF` (x: 0 over its left half, 1 over its right) and `_FLOW` (30
/// degrees from its u direction, full weight), painted by `maps` and `flow`.
fn painted_plane(maps: &[(usize, &str)], flow: Option<&str>) -> PreparedMesh {
    use painterly::scene::mesh::painted::VertexAttribute;
    let mut m = Builtin::Plane.mesh();
    let attribute = |name: &str, f: &dyn Fn(Vec3) -> [f32; 4]| VertexAttribute {
        name: name.to_string(),
        values: m.positions.iter().map(|&p| Some(f(p))).collect(),
    };
    let (c, s) = (30f32.to_radians().cos(), 30f32.to_radians().sin());
    m.attributes = vec![
        attribute("_RAMP", &|p| [0.5 * (p.x + 1.0), 0.0, 0.0, 0.0]),
        attribute("_HALF", &|p| {
            [if p.x <= 1e-6 { 0.0 } else { 1.0 }, 0.0, 0.0, 0.0]
        }),
        attribute("_FLOW", &|_| [c, s, 0.0, 0.0]),
    ];
    let maps: Vec<_> = maps
        .iter()
        .map(|(slot, src)| (*slot, src.parse().unwrap()))
        .collect();
    m.paint(&maps, flow).unwrap();
    m.prepare().unwrap()
}

/// The plane alone, filling a square frame, at cell 2 on the surface anchor.
fn render_plane(mesh: &PreparedMesh, anchor: Anchor) -> (FrameOutput, MeshHandle) {
    let mut s = settings(anchor);
    (s.width, s.height, s.cell) = (400, 400, 2);
    s.style.angle_variance_deg = 0.0;
    let handle = renderer().upload_mesh(mesh).unwrap();
    let camera = OrbitCamera::fit(&mesh.bounds, 0.0, 0.0, 35.0, 1.0);
    let objects = [Object::new(&handle)];
    let f = renderer()
        .render_frame(&Frame::orbit(&objects, &camera, &s), Readback::ALL)
        .unwrap();
    (f, handle)
}

/// Stroke centres per fifth of the plane's width on screen, and the plane's pixels per fifth.
fn fifths(f: &FrameOutput) -> ([f64; 5], [f64; 5]) {
    let g = f.gbuffer.as_ref().unwrap();
    let covered: Vec<u32> = (0..g.width)
        .filter(|&x| (0..g.height).any(|y| g.color[g.index(x, y)][3] > 0.5))
        .collect();
    let (x0, x1) = (covered[0] as f32, *covered.last().unwrap() as f32 + 1.0);
    let fifth = |x: f32| (((x - x0) / (x1 - x0) * 5.0).floor() as usize).min(4);
    let mut strokes = [0.0; 5];
    for st in f.strokes.as_ref().unwrap() {
        strokes[fifth(st.center[0])] += 1.0;
    }
    let mut pixels = [0.0; 5];
    for (i, c) in g.color.iter().enumerate() {
        if c[3] > 0.5 {
            pixels[fifth((i as u32 % g.width) as f32 + 0.5)] += 1.0;
        }
    }
    (strokes, pixels)
}

#[test]
fn a_painted_density_ramp_sets_strokes_per_area_in_each_fifth() {
    for anchor in [Anchor::Surface, Anchor::Screen] {
        let ramp = painted_plane(&[(0, "_RAMP.x")], None);
        let half = painted_plane(&[(0, "_HALF.x")], None);
        density_ramp(anchor, &ramp, &half);
    }
}

/// A 1024 x 1 texture map, clamped: red a ramp from 0 at its left edge to 1 at its right,
/// green 0 over its left half and 1 over its right.
fn ramp_texture() -> painterly::scene::mesh::painted::MapImage {
    use painterly::scene::mesh::material::Wrap;
    painterly::scene::mesh::painted::MapImage {
        image: image::RgbaImage::from_fn(1024, 1, |x, _| {
            let ramp = (x as f32 / 1023.0 * 255.0).round() as u8;
            image::Rgba([ramp, if x < 512 { 0 } else { 255 }, 0, 255])
        }),
        wrap: [Wrap::Clamp; 2],
    }
}

/// The plane with `maps` (a key's slot, and a channel of [`ramp_texture`]) read from a
/// texture at its UVs (u along x).
fn texture_plane(maps: &[(usize, usize)]) -> PreparedMesh {
    use painterly::scene::mesh::painted::{MapSource, TextureRef};
    let mut m = Builtin::Plane.mesh();
    for (p, uv) in m.positions.iter().zip(&m.uvs) {
        assert!(
            (uv.x - 0.5 * (p.x + 1.0)).abs() < 1e-6,
            "the plane's u runs along x"
        );
    }
    let image = std::sync::Arc::new(ramp_texture());
    let maps: Vec<_> = (maps.iter())
        .map(|&(slot, channel)| {
            let texture = TextureRef::Image(image.clone());
            let wrap = None;
            (
                slot,
                MapSource::Texture {
                    texture,
                    channel,
                    wrap,
                },
            )
        })
        .collect();
    m.paint(&maps, None).unwrap();
    assert!(m.painted.texture.is_some());
    m.prepare().unwrap()
}

#[test]
fn a_texture_density_ramp_sets_strokes_per_area_in_each_fifth() {
    for anchor in [Anchor::Surface, Anchor::Screen] {
        density_ramp(anchor, &texture_plane(&[(0, 0)]), &texture_plane(&[(0, 1)]));
    }
}

/// The density ramp `mesh` (0 at the plane's left edge to 1 at its right) and the half
/// `half` (0 over its left half) on one anchor: strokes per area follow the ramp in each
/// fifth, none is born on the half painted 0, and the GPU's strokes are the CPU twin's.
fn density_ramp(anchor: Anchor, mesh: &PreparedMesh, half: &PreparedMesh) {
    let (plain, _) = render_plane(&painted_plane(&[], None), anchor);
    assert!(!plain.generate.unwrap().maps);
    assert!(plain.gbuffer.as_ref().unwrap().painted.is_empty());
    let (f, handle) = render_plane(mesh, anchor);
    let v = f.generate.unwrap();
    assert!(v.maps && v.defines().contains(&"MAPS"), "{v:?}");
    // The screen anchor reads the maps from the G-buffer's attachment, the surface's at its
    // seeds.
    assert_eq!(
        f.gbuffer.as_ref().unwrap().painted.is_empty(),
        anchor == Anchor::Surface
    );
    let (full, full_px) = fifths(&plain);
    let (ramp, px) = fifths(&f);
    eprintln!("full density {full:?} over {full_px:?}; the ramp {ramp:?} over {px:?}");
    for k in 0..5 {
        let want = (2 * k + 1) as f64 / 10.0;
        let got = (ramp[k] / px[k]) / (full[k] / full_px[k]);
        eprintln!(
            "{anchor:?}: fifth {}: {got:.3} of full density (the ramp's mean {want})",
            k + 1
        );
        assert!(
            (got - want).abs() <= 0.1 * want,
            "{anchor:?}: fifth {}: {got:.3} of full density, not {want}",
            k + 1
        );
    }
    check_twin("the ramp", mesh, &handle, &f, anchor);

    // Painted 0 over the left half: not one stroke centre there.
    let (f, handle) = render_plane(half, anchor);
    let (strokes, _) = fifths(&f);
    let g = f.gbuffer.as_ref().unwrap();
    let mid = (0..g.width)
        .filter(|&x| (0..g.height).any(|y| g.color[g.index(x, y)][3] > 0.5))
        .map(|x| x as f32)
        .sum::<f32>()
        / (0..g.width)
            .filter(|&x| (0..g.height).any(|y| g.color[g.index(x, y)][3] > 0.5))
            .count() as f32
        + 0.5;
    let left = f
        .strokes
        .as_ref()
        .unwrap()
        .iter()
        .filter(|st| st.center[0] < mid - 0.5)
        .count();
    assert_eq!(
        left, 0,
        "stroke centres on the half painted 0 ({strokes:?})"
    );
    assert!(strokes[3] > 1000.0 && strokes[4] > 1000.0, "{strokes:?}");
    check_twin("the half", half, &handle, &f, anchor);
}

/// The CPU twin of a frame whose objects all draw `mesh` (on the surface anchor, one dispatch
/// each), against the GPU's strokes by id: the same ids, colours (alpha included) and lengths.
fn check_twin(
    label: &str,
    mesh: &PreparedMesh,
    handle: &MeshHandle,
    f: &FrameOutput,
    anchor: Anchor,
) {
    if anchor == Anchor::Screen {
        // The whole frame (a size painted 0 makes strokes of size 0, as on the surface).
        let g = f.gbuffer.as_ref().unwrap();
        let (cpu, args) =
            painterly::cpu::strokes(&f.params, f.generate.as_ref().unwrap(), g, &f.styles);
        assert_eq!(f.args, args, "{label}");
        common::assert_strokes_match(f.strokes.as_ref().unwrap(), &cpu);
        eprintln!(
            "{label} on the screen anchor: {} strokes, as the CPU twin's",
            cpu.len()
        );
        return;
    }
    let s = settings(Anchor::Surface);
    let seeds = handle
        .seeds(&renderer().gpu.device, s.seeds, s.seed, None)
        .unwrap()
        .0;
    let objects = SurfaceObject::dispatches(
        &f.surface,
        &f.surface_runs,
        &seeds.set.seeds,
        seeds.seed_maps(),
        mesh,
    );
    let v = f.generate.unwrap();
    let (cpu, _) = surface_strokes(
        &f.params,
        &v,
        f.gbuffer.as_ref().unwrap(),
        &f.styles,
        &objects,
    );
    // The same ids, colours (alpha included) and lengths (within f32 rounding of the depth
    // scale's power).
    let by_id = |l: &[painterly::frame::types::Stroke]| -> HashMap<u32, (u32, f32)> {
        l.iter()
            .map(|s| (s.id, (s.color, 2.0 * s.half_size[0])))
            .collect()
    };
    let (a, b) = (by_id(f.strokes.as_ref().unwrap()), by_id(&cpu));
    let same = |k: &u32, (c, l): &(u32, f32)| {
        b.get(k)
            .is_some_and(|(c2, l2)| c == c2 && (l - l2).abs() <= 1e-5 * l.abs().max(1.0))
    };
    let differ = a.iter().filter(|(k, v)| !same(k, v)).count()
        + b.keys().filter(|k| !a.contains_key(k)).count();
    for (k, v) in a.iter().filter(|(k, v)| !same(k, v)).take(5) {
        eprintln!("{label}: stroke {k}: GPU {v:?}, CPU {:?}", b.get(k));
    }
    eprintln!(
        "{label}: {} strokes, {differ} differ from the CPU twin",
        a.len()
    );
    assert!(
        differ as f64 <= 0.005 * a.len() as f64,
        "{label}: {differ} of {}",
        a.len()
    );
}

#[test]
fn painted_size_and_opacity_maps_scale_each_stroke() {
    for anchor in [Anchor::Surface, Anchor::Screen] {
        size_and_opacity(anchor);
    }
}

/// [`painted_size_and_opacity_maps_scale_each_stroke`] on one anchor.
fn size_and_opacity(anchor: Anchor) {
    // Size by the ramp, opacity by the half: a stroke's length is its style's times the ramp
    // at its seed, and its alpha 0 on the left half.
    let mesh = painted_plane(&[(1, "_RAMP.x"), (2, "_HALF.x")], None);
    let (f, handle) = render_plane(&mesh, anchor);
    let full = f.params.style.length_px;
    let (x0, x1) = f
        .strokes
        .as_ref()
        .unwrap()
        .iter()
        .fold((f32::MAX, f32::MIN), |(a, b), s| {
            (a.min(s.center[0]), b.max(s.center[0]))
        });
    let mut short_left = 0;
    for st in f.strokes.as_ref().unwrap() {
        let t = (st.center[0] - x0) / (x1 - x0);
        let length = 2.0 * st.half_size[0];
        // Size variance is on: the length is within its ±1/3 of the ramp's.
        assert!(length <= full * (t + 0.02) * 1.34 + 1e-3, "{length} at {t}");
        if t < 0.45 {
            assert_eq!(
                st.color >> 24,
                0,
                "an opaque stroke where opacity is painted 0"
            );
            short_left += 1;
        }
    }
    assert!(short_left > 500, "{anchor:?}: {short_left}");
    check_twin("size and opacity", &mesh, &handle, &f, anchor);
}

/// The plane with a flow texture of one texel: at `degrees` from its u direction towards its
/// v (up the plane), full weight.
fn flow_texture_plane(degrees: f32) -> PreparedMesh {
    use painterly::scene::mesh::painted::{MapImage, TextureRef};
    let mut m = Builtin::Plane.mesh();
    let (c, s) = (degrees.to_radians().cos(), degrees.to_radians().sin());
    let code = |x: f32| (128.0 + 127.0 * x).round() as u8;
    let image = MapImage {
        image: image::RgbaImage::from_pixel(1, 1, image::Rgba([code(c), code(s), 0, 255])),
        wrap: [painterly::scene::mesh::material::Wrap::Repeat; 2],
    };
    m.paint_flow_texture(&TextureRef::Image(std::sync::Arc::new(image)), None)
        .unwrap();
    m.prepare().unwrap()
}

#[test]
fn a_flow_map_combs_strokes_at_its_angle_on_both_anchors() {
    for anchor in [Anchor::Surface, Anchor::Screen] {
        let median = |mesh: &PreparedMesh| {
            let (f, _) = render_plane(mesh, anchor);
            let mut a: Vec<f32> = f
                .strokes
                .as_ref()
                .unwrap()
                .iter()
                .map(|s| {
                    let d = s.angle.to_degrees().rem_euclid(180.0);
                    if d > 90.0 { d - 180.0 } else { d }
                })
                .collect();
            assert!(a.len() > 1000, "{anchor:?}: {} strokes", a.len());
            a.sort_by(f32::total_cmp);
            a[a.len() / 2]
        };
        let uv = median(&painted_plane(&[], None));
        let combed = median(&painted_plane(&[], Some("_FLOW")));
        let textured = median(&flow_texture_plane(30.0));
        eprintln!(
            "{anchor:?}: median stroke angle {uv:.2} along u, {combed:.2} combed by the \
             attribute, {textured:.2} by the flow texture"
        );
        assert!(uv.abs() < 2.0, "{anchor:?}: {uv}");
        assert!((combed - 30.0).abs() < 2.0, "{anchor:?}: {combed}");
        assert!((textured - 30.0).abs() < 2.0, "{anchor:?}: {textured}");
    }
}

#[test]
fn the_plan_lists_the_maps_where_a_mesh_is_painted() {
    use painterly::render::plan::Plan;
    let mesh = painted_plane(&[(0, "_RAMP.x")], None);
    for (anchor, painted) in [
        (Anchor::Surface, true),
        (Anchor::Surface, false),
        (Anchor::Screen, true),
        (Anchor::Screen, false),
    ] {
        let s = settings(anchor);
        let layout = renderer().plan_layout(&s).unwrap();
        let plan = Plan::styled(&s, &layout, &mesh, &[None], painted);
        // The surface anchor reads the mesh's maps at its seeds; the screen anchor has the
        // G-buffer write them (reading them as a vertex buffer) and reads the attachment.
        let reads = |pass: &str, name: &str| {
            (plan.passes.iter())
                .filter(|p| p.name.starts_with(pass))
                .all(|p| p.reads.iter().any(|r| r.name == name))
        };
        let writes_painted =
            (plan.passes.iter()).any(|p| p.writes.iter().any(|r| r.name == "gbuffer.painted"));
        let surface = anchor == Anchor::Surface;
        assert_eq!(
            plan.generate.unwrap().defines().contains(&"MAPS"),
            painted,
            "{anchor:?} {painted}"
        );
        assert_eq!(
            reads("generate", "mesh.seed_maps"),
            painted && surface,
            "{anchor:?} {painted}"
        );
        assert_eq!(writes_painted, painted && !surface, "{anchor:?} {painted}");
        assert_eq!(reads("gbuffer", "mesh.maps"), painted && !surface);
        assert_eq!(reads("generate", "gbuffer.painted"), painted && !surface);
    }
}

/// A `.glb` of one square (x and y -1..1) with UVs (u along x) and [`ramp_texture`] as its
/// texture 0 (a PNG in the binary chunk, clamped), its material `Paint` carrying `extras`.
fn texture_map_glb(extras: Option<&str>) -> Vec<u8> {
    let mut png = Vec::new();
    ramp_texture()
        .image
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .unwrap();
    let mut bin = Vec::new();
    for [x, y] in [[-1.0f32, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]] {
        for c in [x, y, 0.0] {
            bin.extend(c.to_le_bytes());
        }
    }
    for [x, y] in [[-1.0f32, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]] {
        for c in [0.5 * (x + 1.0), 0.5 * (1.0 - y)] {
            bin.extend(c.to_le_bytes());
        }
    }
    for i in [0u16, 1, 2, 0, 2, 3] {
        bin.extend(i.to_le_bytes());
    }
    bin.extend(png.iter());
    let extras = extras.map_or(String::new(), |e| format!(r#", "extras": {e}"#));
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "scene": 0,
  "scenes": [{{"nodes": [0]}}],
  "nodes": [{{"mesh": 0}}],
  "materials": [{{"name": "Paint"{extras}}}],
  "samplers": [{{"wrapS": 33071, "wrapT": 33071}}],
  "images": [{{"bufferView": 3, "mimeType": "image/png"}}],
  "textures": [{{"source": 0, "sampler": 0}}],
  "meshes": [{{"primitives": [
    {{"attributes": {{"POSITION": 0, "TEXCOORD_0": 1}}, "indices": 2, "material": 0}}
  ]}}],
  "buffers": [{{"byteLength": {}}}],
  "bufferViews": [
    {{"buffer": 0, "byteOffset": 0, "byteLength": 48}},
    {{"buffer": 0, "byteOffset": 48, "byteLength": 32}},
    {{"buffer": 0, "byteOffset": 80, "byteLength": 12}},
    {{"buffer": 0, "byteOffset": 92, "byteLength": {}}}
  ],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]}},
    {{"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"}},
    {{"bufferView": 2, "componentType": 5123, "count": 6, "type": "SCALAR"}}
  ]
}}"#,
        bin.len(),
        png.len()
    );
    common::glb(&json, &bin)
}

#[test]
fn a_texture_map_from_gltf_extras_or_a_scene_file_paints_the_same_strokes() {
    let scene = SCENE
        .replace("width = 320", "width = 240")
        .replace("height = 160", "height = 240");
    let by_index =
        r#"{"painterly": {"maps": {"strokes.density": {"texture": 0, "channel": "g"}}}}"#;
    let (_, a) = render_scene_file(&texture_map_glb(Some(by_index)), &scene).unwrap();
    // The scene file names the same image by its path beside it (the PNG, as the glb holds it).
    let dir = tempfile::tempdir().unwrap();
    ramp_texture()
        .image
        .save(dir.path().join("half.png"))
        .unwrap();
    let text = format!(
        "{scene}\n[[material]]\nname = \"Paint\"\nmaps = {{ \"strokes.density\" = {{ texture = \"{}\", channel = \"g\", wrap = \"clamp\" }} }}\n",
        dir.path().join("half.png").display()
    );
    let (_, b) = render_scene_file(&texture_map_glb(None), &text).unwrap();
    let (_, plain) = render_scene_file(&texture_map_glb(None), &scene).unwrap();
    let (sa, sb) = (a.strokes.as_ref().unwrap(), b.strokes.as_ref().unwrap());
    let key = |l: &[painterly::frame::types::Stroke]| {
        let mut k: Vec<(u32, [u32; 2])> = l
            .iter()
            .map(|s| (s.id, s.center.map(f32::to_bits)))
            .collect();
        k.sort_unstable();
        k
    };
    assert_eq!(key(sa), key(sb), "the two routes' strokes");
    // No stroke centre on the left half (x < 120 of 240: the square fills the frame's
    // middle), about half the strokes of the unpainted square.
    let g = a.gbuffer.as_ref().unwrap();
    let xs: Vec<u32> = (0..g.width)
        .filter(|&x| (0..g.height).any(|y| g.color[g.index(x, y)][3] > 0.5))
        .collect();
    let mid = 0.5 * (xs[0] + xs.last().unwrap() + 1) as f32;
    let left = sa.iter().filter(|s| s.center[0] < mid - 0.5).count();
    let all = plain.strokes.as_ref().unwrap().len();
    eprintln!(
        "{} strokes by glTF texture 0 and by the scene file's image, {left} left of x = {mid}; {all} unpainted",
        sa.len()
    );
    assert_eq!(left, 0);
    assert!(
        (sa.len() as f64 / all as f64 - 0.5).abs() < 0.1,
        "{} of {all}",
        sa.len()
    );
    // A texture index outside the file, and one in a scene file, say what is wrong.
    let bad = r#"{"painterly": {"maps": {"brush.size": {"texture": 3}}}}"#;
    let err = |glb: Vec<u8>, text: &str| match render_scene_file(&glb, text) {
        Ok(_) => panic!("a bad texture map renders"),
        Err(e) => format!("{e:#}"),
    };
    let e = err(texture_map_glb(Some(bad)), &scene);
    assert!(e.contains("texture 3: the file has 1 textures"), "{e}");
    let text = format!(
        "{scene}\n[[material]]\nname = \"Paint\"\nmaps = {{ \"brush.size\" = {{ texture = 0 }} }}\n"
    );
    let e = err(texture_map_glb(None), &text);
    assert!(e.contains("elsewhere name an image file"), "{e}");
}
