//! Every real model in ../shared/models renders with strokes on it and no NaN in any stroke
//! attribute. Skipped, with a printed reason, where that folder is absent (a failure under CI).

mod common;

use painterly::scene::mesh::load_obj;
use painterly::{RenderSettings, Scene};

#[test]
fn every_shared_model_renders_with_finite_strokes() {
    let Some(dir) = common::shared_models() else {
        return;
    };
    let paths = common::files_with_extension(&dir, "obj");
    assert!(!paths.is_empty(), "no .obj in {}", dir.display());
    for path in paths {
        let mesh = load_obj(&path).unwrap().prepare().unwrap();
        let directions = mesh.directions;
        let s = RenderSettings {
            width: 320,
            height: 240,
            cell: 3,
            ..RenderSettings::default()
        };
        let scene = Scene::fitted(mesh, 30.0, 15.0, 320.0 / 240.0);
        let frame = common::render(&scene, &s);
        let strokes = frame.strokes.unwrap();
        let name = path.file_name().unwrap().to_string_lossy();
        eprintln!(
            "{name}: {} strokes, directions {directions:?}",
            strokes.len()
        );
        assert!(
            strokes.len() > 500,
            "{name}: only {} strokes",
            strokes.len()
        );
        common::assert_finite(&name, &strokes);
        // Some strokes follow the surface: the direction field is not all fallback.
        assert!(directions.mean_confidence > 0.05, "{name}: {directions:?}");
    }
}
