//! Broken meshes get an error that names the file or the value, never a panic.

use std::path::Path;

use painterly::scene::mesh::{MeshError, load_obj};

fn load_text(
    dir: &Path,
    name: &str,
    bytes: &[u8],
) -> Result<painterly::scene::mesh::PreparedMesh, MeshError> {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    load_obj(&path).and_then(|m| m.prepare())
}

fn expect_err(result: Result<painterly::scene::mesh::PreparedMesh, MeshError>, expected: &str) {
    match result {
        Ok(_) => panic!("loaded, expected an error containing '{expected}'"),
        Err(e) => assert!(
            e.to_string().contains(expected),
            "'{e}' does not contain '{expected}'"
        ),
    }
}

const TRIANGLE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

#[test]
fn broken_obj_files_are_errors_that_say_what_is_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    expect_err(
        load_text(d, "empty.obj", b""),
        "empty.obj: no vertices and no faces",
    );
    expect_err(
        load_text(
            d,
            "garbage.obj",
            &[0u8, 159, 146, 150, 255, 1, 2, 3, 10, 200, 201],
        ),
        "garbage.obj",
    );
    expect_err(
        load_text(d, "no_faces.obj", TRIANGLE.as_bytes()),
        "no_faces.obj: vertices but no faces",
    );
    expect_err(
        load_text(d, "range.obj", format!("{TRIANGLE}f 1 2 9\n").as_bytes()),
        "range.obj",
    );
    expect_err(
        load_text(d, "zero.obj", format!("{TRIANGLE}f 0 1 2\n").as_bytes()),
        "zero.obj",
    );
    expect_err(
        load_text(
            d,
            "negative.obj",
            format!("{TRIANGLE}f -1 -2 -7\n").as_bytes(),
        ),
        "negative.obj",
    );
    expect_err(
        load_text(d, "nan.obj", b"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"),
        "non-finite",
    );
    expect_err(
        load_text(d, "inf.obj", b"v 0 0 0\nv 1 inf 0\nv 0 1 0\nf 1 2 3\n"),
        "non-finite",
    );
    expect_err(
        load_text(d, "two.obj", format!("{TRIANGLE}f 1 2\n").as_bytes()),
        "two.obj",
    );
    expect_err(
        load_text(
            d,
            "latin1.obj",
            b"# caf\xe9\nv 0 0 0\nv 1 0 \xff\nf 1 2 3\n",
        ),
        "latin1.obj",
    );
    expect_err(
        load_obj(&d.join("absent.obj")).and_then(|m| m.prepare()),
        "absent.obj: no such file",
    );
    expect_err(load_obj(d).and_then(|m| m.prepare()), "is a directory");
}

#[test]
fn a_missing_material_library_still_loads() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = load_text(
        dir.path(),
        "mtl.obj",
        format!("mtllib missing.mtl\n{TRIANGLE}usemtl red\nf 1 2 3\n").as_bytes(),
    );
    assert_eq!(mesh.unwrap().indices.len(), 3);
}

#[test]
fn a_single_polygon_of_100000_vertices_is_triangulated() {
    let n = 100_000;
    let mut text = String::new();
    for i in 0..n {
        let a = i as f32 / n as f32 * std::f32::consts::TAU;
        text += &format!("v {} {} 0\n", a.cos(), a.sin());
    }
    text += "f";
    for i in 1..=n {
        text += &format!(" {i}");
    }
    text += "\n";
    let dir = tempfile::tempdir().unwrap();
    let mesh = load_text(dir.path(), "ngon.obj", text.as_bytes()).unwrap();
    assert_eq!(mesh.indices.len(), 3 * (n - 2));
    assert!(
        mesh.vertices
            .iter()
            .all(|v| v.normal.iter().chain(&v.direction).all(|c| c.is_finite()))
    );
}

#[test]
fn formats_painterly_does_not_read_are_named_with_those_it_does() {
    let dir = tempfile::tempdir().unwrap();
    // A USD layer once read as OBJ ("no vertices and no faces"): now read as USD, and this
    // one's mesh, without faces, is an error naming its prim; from bytes, USD is refused with
    // what to do (its references are read beside its file).
    let usda =
        "#usda 1.0\ndef Mesh \"Box\" { point3f[] points = [(0, 0, 0), (1, 0, 0), (0, 1, 0)] }\n";
    let box_usda = dir.path().join("box.usda");
    std::fs::write(&box_usda, usda).unwrap();
    let e = painterly::scene::mesh::load_model(&box_usda)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("/Box: it has no faceVertexCounts"), "{e}");
    let e = painterly::scene::mesh::parse_model(usda.as_bytes(), "box.usda")
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("read from its file"), "{e}");
    for (name, format) in [("rig.fbx", "FBX"), ("Scene.BLEND", "Blender (.blend)")] {
        let path = dir.path().join(name);
        std::fs::write(&path, usda).unwrap();
        let e = painterly::scene::mesh::load_model(&path)
            .err()
            .unwrap()
            .to_string();
        assert!(
            e.contains(&format!("does not read {format} files")) && e.contains("USD (.usd"),
            "{name}: {e}"
        );
        let bytes = painterly::scene::mesh::parse_model(usda.as_bytes(), name)
            .err()
            .unwrap();
        assert!(bytes.to_string().contains(format), "{name}: {bytes}");
    }
    // The command line says the same and writes no picture.
    let path = dir.path().join("rig.fbx");
    let png = dir.path().join("out.png");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_painterly"))
        .arg("render")
        .arg("--model")
        .arg(&path)
        .arg("--out")
        .arg(&png)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("does not read FBX files"),
        "{err}"
    );
    assert!(!png.exists());
}
