//! Any bytes through OBJ parsing, validation and mesh preparation: an error is fine, a panic,
//! a hang or a non-finite prepared vertex is a bug.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(mesh) = painterly::scene::mesh::parse_obj(data, "fuzz.obj", None) else { return };
    // Keep each input fast: huge meshes are legal but not what the fuzzer is for.
    if mesh.positions.len() > 20_000 || mesh.indices.len() > 60_000 {
        return;
    }
    if let Ok(prepared) = mesh.prepare() {
        for v in &prepared.vertices {
            assert!(v.position.iter().chain(&v.normal).chain(&v.direction).all(|c| c.is_finite()), "{v:?}");
            assert!((0.0..=1.0).contains(&v.direction[3]), "{v:?}");
        }
    }
});
