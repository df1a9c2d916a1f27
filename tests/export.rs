//! Stroke export: the JSON holds exactly the strokes the GPU drew, field for field, with each
//! stroke's object and layer; the SVG, rasterised by an independent renderer (librsvg's
//! `rsvg-convert`), covers the pixels the frame painted.

mod common;

use painterly::export::{SCHEMA, StrokeExport};
use painterly::scene::mesh::shapes::Builtin;
use painterly::settings::effects::Anchor;
use painterly::settings::scene_file::SceneSpec;
use painterly::{Readback, RenderSettings};

/// Every exported stroke is the instance the GPU drew at its place in paint order.
fn assert_matches_instances(export: &StrokeExport, frame: &painterly::FrameOutput) {
    let drawn = frame.strokes.as_ref().unwrap();
    assert_eq!(export.count, frame.args.instance_count as usize);
    assert_eq!(export.strokes.len(), drawn.len());
    for (i, (e, s)) in export.strokes.iter().zip(drawn).enumerate() {
        let [r, g, b, a] = s.color.to_le_bytes();
        assert_eq!(e.order as usize, i);
        assert_eq!(e.id, s.id);
        assert_eq!(e.center, s.center);
        assert_eq!(e.angle_deg, s.angle.to_degrees());
        assert_eq!(
            (e.length, e.width),
            (2.0 * s.half_size[0], 2.0 * s.half_size[1])
        );
        assert_eq!(
            e.color.map(|c| (c * 255.0).round() as u8),
            [r, g, b],
            "stroke {i}"
        );
        assert_eq!((e.opacity * 255.0).round() as u8, a);
        assert_eq!(e.depth, s.depth);
    }
}

#[test]
fn the_json_is_the_instance_buffer_in_paint_order() {
    for anchor in [Anchor::Screen, Anchor::Surface] {
        let s = RenderSettings {
            anchor,
            ..common::settings(320, 180, 3)
        };
        let scene = common::builtin_scene(Builtin::Knot, &s);
        let frame = common::render(&scene, &s);
        let export = StrokeExport::of_frame(&frame, s.background).unwrap();
        assert!(export.count > 500, "{anchor:?}: {} strokes", export.count);
        assert_matches_instances(&export, &frame);
        assert!(export.strokes.iter().all(|e| e.object == 1 && e.layer == 0));
        // The JSON carries them all, in the documented shape.
        let json: serde_json::Value = serde_json::from_str(&export.to_json()).unwrap();
        assert_eq!(json["schema"], SCHEMA);
        assert_eq!(json["count"], export.count);
        assert_eq!(json["strokes"].as_array().unwrap().len(), export.count);
        let first = &json["strokes"][0];
        for key in [
            "order",
            "id",
            "object",
            "layer",
            "center",
            "angle_deg",
            "length",
            "width",
            "color",
            "opacity",
            "depth",
        ] {
            assert!(!first[key].is_null(), "{anchor:?}: no {key} in {first}");
        }
        assert!(first["points"].is_null(), "a dab has no control points");
    }
}

#[test]
fn each_stroke_names_its_object_and_layer() {
    // The still life: four objects, with both anchors and three layers.
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/still-life.toml");
    for anchor in [Anchor::Screen, Anchor::Surface] {
        let mut spec = SceneSpec::load(path).unwrap();
        spec.settings.anchor = anchor;
        spec.settings.layers = 3;
        (spec.settings.width, spec.settings.height) = (320, 180);
        let (scene, _) = spec.build().unwrap();
        let s = &spec.settings;
        let frame = common::renderer().render(&scene, s, Readback::ALL).unwrap();
        let export = StrokeExport::of_frame(&frame, s.background).unwrap();
        assert_matches_instances(&export, &frame);
        let g = frame.gbuffer.as_ref().unwrap();
        let objects = 1 + scene.others.len() as u32;
        for o in 1..=objects {
            assert!(
                export.strokes.iter().any(|e| e.object == o),
                "{anchor:?}: no stroke of object {o}"
            );
        }
        for k in 0..3 {
            assert!(
                export.strokes.iter().any(|e| e.layer == k),
                "{anchor:?}: no stroke in layer {k}"
            );
        }
        // Paint order is layer order, coarse first.
        assert!(export.strokes.windows(2).all(|w| w[0].layer <= w[1].layer));
        // The screen anchor names a stroke's object by the G-buffer under its centre (where
        // Generate kept it), so only the surface anchor's, read off its seed's dispatch, is
        // checked against the G-buffer: its seed is on that object's visible surface, but for
        // a few on another object's edge.
        if anchor == Anchor::Screen {
            continue;
        }
        let agree = export
            .strokes
            .iter()
            .filter(|e| {
                let (x, y) = (e.center[0] as usize, e.center[1] as usize);
                g.object[y * g.width as usize + x] == e.object
            })
            .count();
        let share = agree as f64 / export.count as f64;
        println!("{anchor:?}: {share:.4} of strokes lie on their own object's pixels");
        assert!(share > 0.95, "{anchor:?}: {share}");
    }
}

#[test]
fn curve_strokes_export_their_control_points() {
    let s = RenderSettings {
        shape: painterly::settings::StrokeShape::Curve,
        ..common::settings(320, 180, 5)
    };
    let scene = common::builtin_scene(Builtin::Knot, &s);
    let frame = common::render(&scene, &s);
    let export = StrokeExport::of_frame(&frame, s.background).unwrap();
    let per = frame.layout.curve_points as usize;
    let curves = frame.curves.as_ref().unwrap();
    assert!(per > 1 && export.count > 100);
    for (i, e) in export.strokes.iter().enumerate() {
        assert_eq!(e.points.as_deref(), Some(&curves[i * per..(i + 1) * per]));
    }
    assert!(export.to_svg().matches("<path ").count() == export.count);
}

/// The pixels that differ from the background by more than a few levels.
fn painted(pixels: &[u8], background: [u8; 3]) -> Vec<bool> {
    pixels
        .chunks_exact(4)
        .map(|p| (0..3).any(|c| (p[c] as i32 - background[c] as i32).abs() > 8))
        .collect()
}

#[test]
fn the_svg_rasterised_by_librsvg_covers_the_painted_strokes() {
    let Ok(out) = std::process::Command::new("rsvg-convert")
        .arg("--version")
        .output()
    else {
        common::skip_or_fail("rsvg-convert (Debian librsvg2-bin) is not installed");
        return;
    };
    assert!(out.status.success());
    let mut s = common::settings(320, 180, 7);
    // The strokes alone: no underpainting under them.
    s.effects.underpainting = false;
    let scene = common::builtin_scene(Builtin::Knot, &s);
    let frame = common::render(&scene, &s);
    let export = StrokeExport::of_frame(&frame, s.background).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let (svg, png) = (dir.path().join("s.svg"), dir.path().join("s.png"));
    std::fs::write(&svg, export.to_svg()).unwrap();
    let status = std::process::Command::new("rsvg-convert")
        .arg(&svg)
        .arg("-o")
        .arg(&png)
        .status()
        .unwrap();
    assert!(status.success());
    let raster = image::open(&png).unwrap().to_rgba8();
    assert_eq!(raster.dimensions(), (320, 180));
    let bg = export.background.map(|c| (c * 255.0).round() as u8);
    let (a, b) = (painted(&frame.image, bg), painted(&raster, bg));
    let both = a.iter().zip(&b).filter(|(x, y)| **x && **y).count();
    let either = a.iter().zip(&b).filter(|(x, y)| **x || **y).count();
    let painted_px = a.iter().filter(|x| **x).count();
    let iou = both as f64 / either as f64;
    let recall = both as f64 / painted_px as f64;
    println!(
        "{} strokes: the SVG covers {:.1} % of the {painted_px} painted pixels; overlap (IoU) {:.1} %",
        export.count,
        100.0 * recall,
        100.0 * iou
    );
    assert!(recall > 0.9, "recall {recall}");
    assert!(iou > 0.8, "IoU {iou}");
}
