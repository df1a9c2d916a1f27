//! Any bytes through glTF / GLB parsing, the file checks, the node walk and mesh preparation:
//! an error is fine, a panic, a hang or a non-finite prepared vertex is a bug. External files
//! are not read (no folder is given), so only embedded data and the .glb chunk count.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(scene) = painterly::scene::mesh::gltf::parse_gltf(data, "fuzz.gltf", None) else {
        return;
    };
    let mesh = scene.mesh;
    if mesh.positions.len() > 20_000 || mesh.indices.len() > 60_000 {
        return;
    }
    if let Ok(prepared) = mesh.prepare() {
        for v in &prepared.vertices {
            assert!(v.position.iter().chain(&v.normal).chain(&v.direction).all(|c| c.is_finite()), "{v:?}");
        }
        if let Some(m) = &prepared.material {
            assert_eq!(m.vertices.len(), prepared.vertices.len());
        }
    }
});
