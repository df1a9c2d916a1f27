//! Cryptomatte (`--aov-layers cryptomatte`, Psyop's specification 1.1.0): each pixel's
//! coverage by a plane is the area of the pixel inside the plane's projected quad, as a CPU
//! polygon clip finds it, to the 4x4 sample grid's sixteenths; an independent decoder (the
//! OpenEXR and mmh3 Python packages) finds the manifest's ids are the names' hashes, and pulls
//! from the file mattes that agree with the G-buffer's object ids and hold each material
//! apart; and asking for the layer leaves the painting as it was.

mod common;

use std::path::Path;
use std::process::Command;

use glam::{Mat4, Vec2, Vec3};
use painterly::aov::{AovLayer, write_exr};
use painterly::cryptomatte::{MatteKind, id};
use painterly::render::{Frame, Object};
use painterly::scene::camera::OrbitCamera;
use painterly::scene::mesh::shapes::Builtin;
use painterly::{Readback, RenderSettings};

/// The area of the unit pixel square at `(x, y)` inside the convex polygon `poly` (pixel
/// coordinates, either winding): the square clipped by each of the polygon's edges
/// (Sutherland-Hodgman), then the shoelace formula.
fn pixel_coverage(poly: &[Vec2], x: f32, y: f32) -> f32 {
    let mut shape = vec![
        Vec2::new(x, y),
        Vec2::new(x + 1.0, y),
        Vec2::new(x + 1.0, y + 1.0),
        Vec2::new(x, y + 1.0),
    ];
    let area = |p: &[Vec2]| {
        let mut a = 0.0;
        for i in 0..p.len() {
            a += p[i].perp_dot(p[(i + 1) % p.len()]);
        }
        0.5 * a
    };
    let sign = area(poly).signum();
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        let inside = |p: Vec2| sign * (b - a).perp_dot(p - a) >= 0.0;
        let mut next = Vec::new();
        for j in 0..shape.len() {
            let (p, q) = (shape[j], shape[(j + 1) % shape.len()]);
            if inside(p) {
                next.push(p);
            }
            if inside(p) != inside(q) {
                let (dp, dq) = ((b - a).perp_dot(p - a), (b - a).perp_dot(q - a));
                next.push(p + (q - p) * (dp / (dp - dq)));
            }
        }
        shape = next;
        if shape.is_empty() {
            return 0.0;
        }
    }
    area(&shape).abs()
}

#[test]
fn a_planes_coverage_is_the_area_of_each_pixel_inside_it() {
    let s = RenderSettings {
        width: 160,
        height: 120,
        ..common::settings(160, 120, 3)
    };
    let r = common::renderer();
    let mesh = r
        .upload_mesh(&Builtin::Plane.mesh().prepare().unwrap())
        .unwrap();
    // Tilted and turned, so that its four edges cross the pixel grid at four slopes.
    let transform = Mat4::from_rotation_z(0.3) * Mat4::from_rotation_x(-0.5);
    let objects = [Object::new(&mesh).with_transform(transform).named("plane")];
    let camera = OrbitCamera::fit(&mesh.bounds(), 20.0, 10.0, 35.0, 160.0 / 120.0);
    let frame = Frame::orbit(&objects, &camera, &s);
    let out = r
        .render_frame(
            &frame,
            Readback {
                cryptomatte: 4,
                ..Readback::ALL
            },
        )
        .unwrap();
    let crypto = out.cryptomatte.as_ref().unwrap();
    assert_eq!(
        (crypto.per_side, crypto.objects.clone()),
        (4, vec!["plane".to_string()])
    );
    let gpu = crypto.matte(MatteKind::Object, 3).coverage_of(0);
    // The plane's corners in pixels (x right, y down), through the frame's own camera.
    let clip = frame.camera.projection * frame.camera.view * transform;
    let corners: Vec<Vec2> = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
        .into_iter()
        .map(|(x, y)| {
            let c = clip * Vec3::new(x, y, 0.0).extend(1.0);
            let ndc = c.truncate() / c.w;
            Vec2::new((ndc.x + 1.0) * 80.0, (1.0 - ndc.y) * 60.0)
        })
        .collect();
    let (mut worst, mut edge_err, mut edges) = (0.0f32, 0.0f32, 0);
    for y in 0..120 {
        for x in 0..160 {
            let want = pixel_coverage(&corners, x as f32, y as f32);
            let got = gpu[y * 160 + x];
            worst = worst.max((got - want).abs());
            if want > 0.0 && want < 1.0 {
                edges += 1;
                edge_err += (got - want).abs();
            }
        }
    }
    let mean = edge_err / edges as f32;
    eprintln!("{edges} edge pixels: mean |GPU - area| {mean:.4}, worst {worst:.4}");
    assert!(edges > 200, "{edges} edge pixels");
    // A 4x4 grid counts a straight edge's area to within one sample row's strip (1/8), and a
    // corner's to a little more.
    assert!(worst <= 0.1875 + 1e-6, "worst pixel off by {worst}");
    assert!(mean < 0.05, "mean edge error {mean}");
}

/// The Python this test reads its files with (see [`common::python_with`]).
fn python() -> Option<String> {
    common::python_with(&["OpenEXR", "numpy", "mmh3"], "OpenEXR numpy mmh3")
}

/// The decoder's report and each matte it pulled (by layer type and manifest index).
fn decode(
    py: &str,
    exr: &Path,
    dir: &Path,
) -> (serde_json::Value, impl Fn(&str, usize) -> Vec<f32>) {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/tools/cryptomatte.py");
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
    let matte = move |kind: &str, i: usize| {
        let bytes = std::fs::read(dir.join(format!("{kind}.{i}.f32"))).unwrap();
        (bytes.chunks_exact(4))
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect()
    };
    (report, matte)
}

#[test]
fn a_decoder_pulls_each_object_and_material_from_the_file() {
    let Some(py) = python() else { return };
    let s = common::settings(200, 150, 5);
    let r = common::renderer();
    let ball = r
        .upload_mesh(&Builtin::Sphere.mesh().prepare().unwrap())
        .unwrap();
    let ring = r
        .upload_mesh(&Builtin::Torus.mesh().prepare().unwrap())
        .unwrap();
    // The ground in two materials, left and right of its middle.
    let mut ground = Builtin::Plane.mesh();
    ground.materials = vec!["grass".into(), "stone".into()];
    ground.material_of = (ground.positions.iter())
        .map(|p| (p.x >= 0.0) as u32)
        .collect();
    let ground = r.upload_mesh(&ground.prepare().unwrap()).unwrap();
    let objects = [
        Object::new(&ball)
            .with_transform(
                Mat4::from_translation(Vec3::new(-0.5, 0.0, 0.6))
                    * Mat4::from_scale(Vec3::splat(0.5)),
            )
            .named("ball"),
        Object::new(&ring)
            .with_transform(
                Mat4::from_translation(Vec3::new(0.4, 0.1, 0.5))
                    * Mat4::from_scale(Vec3::splat(0.45)),
            )
            .named("ring"),
        Object::new(&ground)
            .with_transform(Mat4::from_scale(Vec3::splat(1.6)))
            .named("ground"),
    ];
    let camera = OrbitCamera::fit(&ground.bounds(), 0.0, 0.0, 35.0, 200.0 / 150.0);
    let frame = Frame::orbit(&objects, &camera, &s);
    let plain = r.render_frame(&frame, Readback::ALL).unwrap();
    assert!(plain.cryptomatte.is_none());
    let layers = [AovLayer::Object, AovLayer::Cryptomatte];
    let out = r.render_frame(&frame, AovLayer::readback(&layers)).unwrap();
    assert_eq!(
        out.image.as_raw(),
        plain.image.as_raw(),
        "asking for the mattes changed the painting"
    );
    let dir = tempfile::tempdir().unwrap();
    let exr = dir.path().join("mattes.exr");
    write_exr(&out, &layers, &exr).unwrap();
    let (report, matte) = decode(&py, &exr, dir.path());
    eprintln!("{report}");
    for kind in ["CryptoObject", "CryptoMaterial"] {
        let l = &report[kind];
        assert_eq!(l["key_ok"], true, "{kind}: {l}");
        assert_eq!(l["manifest_ok"], true, "{kind}: {l}");
        assert_eq!(
            (l["hash"].as_str(), l["conversion"].as_str()),
            (Some("MurmurHash3_32"), Some("uint32_to_float32"))
        );
        assert_eq!(l["ranks"], 4, "{kind}: two layers of two ranks");
        assert_eq!(l["unknown_ids"], 0, "{kind}: {l}");
        assert!(
            l["max_total"].as_f64().unwrap() <= 1.0 + 1e-6,
            "{kind}: {l}"
        );
    }
    let names = |kind: &str| -> Vec<String> {
        serde_json::from_value(report[kind]["names"].clone()).unwrap()
    };
    let mut objects_named = names("CryptoObject");
    objects_named.sort();
    assert_eq!(objects_named, ["ball", "ground", "ring"]);
    let mut materials_named = names("CryptoMaterial");
    materials_named.sort();
    assert_eq!(materials_named, ["default material", "grass", "stone"]);

    // Each object's matte against the G-buffer's ids: the matte is over half where the id is
    // the object's, on 99 % of the pixels at least; its area is the id's within 2 %; its
    // edges are soft.
    let ids = &out.gbuffer.as_ref().unwrap().object;
    let n = ids.len();
    for (k, name) in ["ball", "ring", "ground"].iter().enumerate() {
        let i = names("CryptoObject")
            .iter()
            .position(|m| m == name)
            .unwrap();
        let m = matte("CryptoObject", i);
        let agree = (0..n)
            .filter(|&p| (m[p] > 0.5) == (ids[p] as usize == k + 1))
            .count();
        let area: f32 = m.iter().sum();
        let id_area = ids.iter().filter(|&&o| o as usize == k + 1).count() as f32;
        let soft = m.iter().filter(|&&c| c > 0.0 && c < 1.0).count();
        eprintln!(
            "{name}: agrees on {:.2} % of pixels, area {area:.0} (ids {id_area}), {soft} soft pixels",
            100.0 * agree as f64 / n as f64
        );
        assert!(agree as f64 >= 0.99 * n as f64, "{name}: {agree} of {n}");
        assert!(
            (area - id_area).abs() <= 0.02 * id_area,
            "{name}: {area} vs {id_area}"
        );
        assert!(soft >= 40, "{name}: {soft} soft pixels");
    }
    // The ground's two materials split it at its middle: grass covers the left of it only.
    let (grass, stone) = (
        matte(
            "CryptoMaterial",
            names("CryptoMaterial")
                .iter()
                .position(|m| m == "grass")
                .unwrap(),
        ),
        matte(
            "CryptoMaterial",
            names("CryptoMaterial")
                .iter()
                .position(|m| m == "stone")
                .unwrap(),
        ),
    );
    let ground_px: Vec<usize> = (0..n).filter(|&p| ids[p] == 3).collect();
    let left = |p: usize| p % 200 < 100;
    let grass_right = ground_px
        .iter()
        .filter(|&&p| grass[p] > 0.5 && !left(p))
        .count();
    let stone_left = ground_px
        .iter()
        .filter(|&&p| stone[p] > 0.5 && left(p))
        .count();
    let grass_px = ground_px.iter().filter(|&&p| grass[p] > 0.5).count();
    let stone_px = ground_px.iter().filter(|&&p| stone[p] > 0.5).count();
    eprintln!(
        "ground: {} px, grass {grass_px}, stone {stone_px}",
        ground_px.len()
    );
    assert!(grass_px > ground_px.len() / 3 && stone_px > ground_px.len() / 3);
    assert!(
        grass_right + stone_left <= ground_px.len() / 100,
        "{grass_right} + {stone_left}"
    );
    // The file's ids are the library's: the float of each name's hash.
    let mut ids_in_file = out
        .cryptomatte
        .as_ref()
        .unwrap()
        .matte(MatteKind::Object, 3)
        .names;
    ids_in_file.sort();
    assert_eq!(ids_in_file, objects_named);
    assert!(id("ball").is_normal());
}
