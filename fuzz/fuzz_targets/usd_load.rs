//! Any bytes through the USD reader (openusd's text or binary parser and composition, then the
//! meshes, instancers, cameras and time samples) and mesh preparation: an error is fine, a
//! panic, a hang or a non-finite prepared vertex is a bug. The bytes are a `.usdc` where they
//! start as one, a `.usdz` where they are a zip, else a `.usda`, written to one file of this
//! process (the reader opens files by path); what they reference is looked for beside it.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let ext = if data.starts_with(b"PXR-USDC") {
        "usdc"
    } else if data.starts_with(b"PK") {
        "usdz"
    } else {
        "usda"
    };
    let path = std::env::temp_dir().join(format!("painterly-fuzz-{}.{ext}", std::process::id()));
    std::fs::write(&path, data).unwrap();
    let Ok(model) = painterly::scene::mesh::load_model(&path) else {
        return;
    };
    let mesh = model.mesh;
    if mesh.positions.len() > 20_000 || mesh.indices.len() > 60_000 {
        return;
    }
    if let Ok(prepared) = mesh.prepare() {
        for v in &prepared.vertices {
            assert!(v.position.iter().chain(&v.normal).chain(&v.direction).all(|c| c.is_finite()), "{v:?}");
        }
    }
});
