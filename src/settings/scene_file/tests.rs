//! The scene file's unit tests.

use super::*;

#[test]
fn knot_scene_file_spells_out_the_defaults() {
    let spec = SceneSpec::builtin("knot").unwrap();
    assert_eq!(spec.settings, RenderSettings::default());
    assert_eq!(spec.model, ModelSource::Builtin(Builtin::Knot));
    assert_eq!(spec.camera.fov, CameraSpec::default().fov);
}

#[test]
fn the_output_table_names_the_exr_and_its_layers() {
    use crate::aov::AovLayer;
    let spec = SceneSpec::parse(
        "[output]\naov = \"out/frame.exr\"\naov_layers = [\"depth\", \"stroke\"]\n",
        "t.toml",
        Path::new("/jobs"),
    )
    .unwrap();
    assert_eq!(spec.output.aov, Some(PathBuf::from("/jobs/out/frame.exr")));
    assert_eq!(
        spec.output.aov_layers,
        Some(vec![AovLayer::Depth, AovLayer::Stroke])
    );
    let bad = |text: &str| {
        SceneSpec::parse(text, "t.toml", Path::new("."))
            .unwrap_err()
            .to_string()
    };
    let e = bad("[output]\naov = \"a.exr\"\naov_layers = [\"depht\"]\n");
    assert!(e.contains("output.aov_layers"), "{e}");
    let e = bad("[output]\naov_layers = [\"depth\"]\n");
    assert!(e.contains("needs output.aov"), "{e}");
    let e = bad("[output]\nexr = \"a.exr\"\n");
    assert!(e.contains("unknown field"), "{e}");
}

#[test]
fn every_builtin_scene_parses() {
    for (name, _) in BUILTIN_SCENES {
        let spec = SceneSpec::builtin(name).unwrap();
        assert_eq!(
            spec.model,
            ModelSource::Builtin(parse_builtin(name).unwrap())
        );
    }
}

#[test]
fn knot_scene_file_writes_every_parameter_row_with_its_default() {
    let (_, text) = BUILTIN_SCENES[0];
    let doc: toml::Table = toml::from_str(text).unwrap();
    for p in crate::settings::params::PARAMS {
        let (table, key) = p.key.split_once('.').unwrap();
        let v = doc
            .get(table)
            .and_then(|t| t.get(key))
            .unwrap_or_else(|| panic!("scenes/knot.toml does not write {}", p.key));
        let v = v
            .as_float()
            .or(v.as_integer().map(|i| i as f64))
            .unwrap_or_else(|| panic!("{} is not a number in knot.toml", p.key));
        assert!(
            (v - p.default).abs() <= 1e-6 * p.default.abs().max(1.0),
            "{}: knot.toml says {v}, the row says {}",
            p.key,
            p.default
        );
    }
}

#[test]
fn an_empty_file_is_the_defaults() {
    let spec = SceneSpec::parse("", "empty.toml", Path::new(".")).unwrap();
    assert_eq!(spec.settings, RenderSettings::default());
}

fn error(text: &str) -> String {
    format!(
        "{:#}",
        SceneSpec::parse(text, "bad.toml", Path::new(".")).unwrap_err()
    )
}

#[test]
fn unknown_keys_are_named() {
    let e = error("[strokes]\ncel = 4\n");
    assert!(e.contains("cel") && e.contains("line 2"), "{e}");
    let e = error("[effect]\ndepth_scale = false\n");
    assert!(e.contains("effect"), "{e}");
    let e = error("[effects]\ndepth_scael = false\n");
    assert!(e.contains("depth_scael"), "{e}");
}

#[test]
fn bad_values_are_named() {
    let e = error("[strokes]\nsize_variance = 2.0\n");
    assert!(e.contains("strokes.size_variance"), "{e}");
    let e = error("[effects]\ndirection = \"sideways\"\n");
    assert!(e.contains("sideways") && e.contains("direction"), "{e}");
    let e = error("[effects]\ndepth_scale = \"yes\"\n");
    assert!(e.contains("depth_scale"), "{e}");
    let e = error("[image]\nwidth = -3\n");
    assert!(e.contains("width"), "{e}");
    let e = error("[camera]\nfov = 0\n");
    assert!(e.contains("camera.fov"), "{e}");
    let e = error("[model]\nbuiltin = \"teapot\"\n");
    assert!(e.contains("model.builtin") && e.contains("teapot"), "{e}");
    let e = error("[accuracy]\ncolor_samples = 0\n");
    assert!(e.contains("accuracy.color_samples"), "{e}");
}

#[test]
fn values_are_read() {
    let spec = SceneSpec::parse(
        "[model]\nfile = \"m.obj\"\n[effects]\ndepth_scale = false\ndirection = \"image\"\n\
         [accuracy]\ndirection_sampling = \"tensor\"\ntensor_radius = 3\nprecision = \"f32\"\n\
         [strokes]\ncell = 7\n[camera]\ndistance = 4.5\n",
        "s.toml",
        Path::new("dir"),
    )
    .unwrap();
    assert_eq!(spec.model, ModelSource::File(PathBuf::from("dir/m.obj")));
    let s = &spec.settings;
    assert!(!s.effects.depth_scale && s.effects.highlight);
    assert_eq!(
        s.effects.direction,
        crate::settings::effects::DirectionSource::Image
    );
    assert_eq!(s.accuracy.tensor_radius, 3);
    assert_eq!(
        s.accuracy.precision,
        crate::settings::effects::Precision::F32
    );
    assert_eq!(s.cell, 7);
    assert_eq!(spec.camera.distance, Some(4.5));
}

#[test]
fn objects_are_named_apart_as_blender_numbers_names() {
    let spec = SceneSpec::parse(
        "[model]\nbuiltin = \"sphere\"\n[[object]]\nbuiltin = \"sphere\"\n\
         [[object]]\nbuiltin = \"plane\"\n[[object]]\nbuiltin = \"sphere\"\n",
        "s.toml",
        Path::new("."),
    )
    .unwrap();
    let (scene, _) = spec.build().unwrap();
    let names: Vec<&str> = std::iter::once(&scene.own)
        .chain(scene.others.iter().map(|o| &o.own))
        .map(|o| o.name.as_str())
        .collect();
    assert_eq!(names, ["sphere", "sphere.001", "plane", "sphere.002"]);
}

#[test]
fn a_flag_over_the_scenes_style_reaches_the_keys_an_object_does_not_set() {
    let mut spec = SceneSpec::parse(
        "[model]\nbuiltin = \"sphere\"\n[[object]]\nbuiltin = \"plane\"\n[object.brush]\nsize = 2.0\n",
        "s.toml",
        Path::new("."),
    )
    .unwrap();
    // As `--bleed 0` sets it, after the file is read.
    spec.settings.style.bleed = 0.0;
    let (scene, _) = spec.build().unwrap();
    let own = scene.others[0].style.as_ref().unwrap();
    assert_eq!((own.length, own.bleed), (2.0, 0.0));
}
