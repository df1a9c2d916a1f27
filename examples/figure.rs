//! Writes `scenes/figure.glb`, the art-directed figure of the README: a head of fine strokes
//! (of the flat brush),
//! a body of broad ones, an arm whose strokes are combed along it by a painted flow, and a
//! ground with no strokes at all, each set by its material's `extras.painterly`.
//!
//! `cargo run --release --example figure [-- OUT.glb]`, then
//! `painterly render --scene scenes/figure.toml`.

use glam::{Mat4, Quat, Vec3};
use painterly::scene::mesh::Mesh;
use painterly::scene::mesh::shapes::{plane, uv_sphere};
use serde_json::json;

/// One part of the figure: its mesh placed in the world, its material's name and style, and
/// its flow (a vector per vertex, written as the `_FLOW` attribute) if it has one.
struct Part {
    name: &'static str,
    mesh: Mesh,
    color: [f32; 3],
    style: serde_json::Value,
    flow: Option<Vec<Vec3>>,
}

fn placed(mut m: Mesh, to_world: Mat4) -> Mesh {
    let normals = Mat4::from_mat3(glam::Mat3::from_mat4(to_world).inverse().transpose());
    for p in &mut m.positions {
        *p = to_world.transform_point3(*p);
    }
    for n in &mut m.normals {
        *n = normals.transform_vector3(*n).normalize();
    }
    m
}

fn parts() -> Vec<Part> {
    // The arm: a sphere stretched along its pole (y), its UV direction running around it, then
    // hung from the shoulder at 35 degrees; the flow runs along it.
    let tilt = Quat::from_rotation_z(35f32.to_radians());
    let arm = placed(
        uv_sphere(48, 32),
        Mat4::from_scale_rotation_translation(
            Vec3::new(0.22, 0.9, 0.22),
            tilt,
            Vec3::new(0.95, 0.55, 0.1),
        ),
    );
    let along = tilt * Vec3::Y;
    let arm_flow = vec![along; arm.positions.len()];
    vec![
        Part {
            name: "Skin",
            mesh: placed(
                uv_sphere(64, 32),
                Mat4::from_scale_rotation_translation(
                    Vec3::splat(0.42),
                    Quat::IDENTITY,
                    Vec3::new(0.0, 1.75, 0.0),
                ),
            ),
            color: [0.85, 0.62, 0.5],
            style: json!({"brush.size": 1.5, "brush.width": 0.35, "brush.kind": "flat", "strokes.color_variance": 0.06}),
            flow: None,
        },
        Part {
            name: "Cloth",
            mesh: placed(
                uv_sphere(64, 32),
                Mat4::from_scale_rotation_translation(
                    Vec3::new(0.75, 1.0, 0.5),
                    Quat::IDENTITY,
                    Vec3::new(0.0, 0.45, 0.0),
                ),
            ),
            color: [0.2, 0.32, 0.6],
            style: json!({"brush.size": 5.0, "brush.width": 0.7, "strokes.color_variance": 0.08}),
            flow: None,
        },
        Part {
            name: "Sleeve",
            mesh: arm,
            color: [0.25, 0.45, 0.3],
            style: json!({"brush.size": 6.0, "brush.width": 0.18, "strokes.color_variance": 0.12, "flow": "_FLOW"}),
            flow: Some(arm_flow),
        },
        Part {
            name: "Ground",
            mesh: placed(
                plane(8),
                Mat4::from_rotation_translation(
                    Quat::from_rotation_x(-90f32.to_radians()),
                    Vec3::new(0.0, -0.55, 0.0),
                ) * Mat4::from_scale(Vec3::splat(3.0)),
            ),
            color: [0.55, 0.5, 0.42],
            style: json!({"strokes.density": 0}),
            flow: None,
        },
    ]
}

/// The parts as one glTF binary: a node, a mesh and a material each.
fn glb(parts: &[Part]) -> Vec<u8> {
    let mut bin: Vec<u8> = Vec::new();
    let (mut views, mut accessors, mut meshes, mut materials, mut nodes) =
        (vec![], vec![], vec![], vec![], vec![]);
    let mut push = |bin: &mut Vec<u8>, bytes: &[u8], accessor: serde_json::Value| {
        let view = views.len();
        views.push(json!({"buffer": 0, "byteOffset": bin.len(), "byteLength": bytes.len()}));
        bin.extend_from_slice(bytes);
        let mut a = accessor;
        a["bufferView"] = json!(view);
        accessors.push(a);
        accessors.len() - 1
    };
    for (k, p) in parts.iter().enumerate() {
        let vec3 = |v: &[Vec3]| -> Vec<u8> {
            v.iter()
                .flat_map(|p| p.to_array())
                .flat_map(f32::to_le_bytes)
                .collect()
        };
        let n = p.mesh.positions.len();
        let (lo, hi) = p
            .mesh
            .positions
            .iter()
            .fold((Vec3::MAX, Vec3::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        let pos = push(
            &mut bin,
            &vec3(&p.mesh.positions),
            json!({"componentType": 5126, "count": n, "type": "VEC3", "min": lo.to_array(), "max": hi.to_array()}),
        );
        let nor = push(
            &mut bin,
            &vec3(&p.mesh.normals),
            json!({"componentType": 5126, "count": n, "type": "VEC3"}),
        );
        let uvs: Vec<u8> = p
            .mesh
            .uvs
            .iter()
            .flat_map(|t| t.to_array())
            .flat_map(f32::to_le_bytes)
            .collect();
        let uv = push(
            &mut bin,
            &uvs,
            json!({"componentType": 5126, "count": n, "type": "VEC2"}),
        );
        let idx: Vec<u8> = p
            .mesh
            .indices
            .iter()
            .flat_map(|i| i.to_le_bytes())
            .collect();
        let ind = push(
            &mut bin,
            &idx,
            json!({"componentType": 5125, "count": p.mesh.indices.len(), "type": "SCALAR"}),
        );
        let mut attributes = json!({"POSITION": pos, "NORMAL": nor, "TEXCOORD_0": uv});
        if let Some(f) = &p.flow {
            attributes["_FLOW"] = json!(push(
                &mut bin,
                &vec3(f),
                json!({"componentType": 5126, "count": n, "type": "VEC3"})
            ));
        }
        meshes.push(json!({"name": p.name, "primitives": [{"attributes": attributes, "indices": ind, "material": k}]}));
        materials.push(json!({
            "name": p.name,
            "pbrMetallicRoughness": {"baseColorFactor": [p.color[0], p.color[1], p.color[2], 1.0]},
            "extras": {"painterly": p.style},
        }));
        nodes.push(json!({"name": p.name, "mesh": k}));
    }
    let doc = json!({
        "asset": {"version": "2.0", "generator": "painterly examples/figure.rs"},
        "scene": 0,
        "scenes": [{"nodes": (0..parts.len()).collect::<Vec<_>>()}],
        "nodes": nodes, "meshes": meshes, "materials": materials,
        "buffers": [{"byteLength": bin.len()}], "bufferViews": views, "accessors": accessors,
    });
    let mut j = serde_json::to_vec(&doc).expect("the document serialises");
    j.resize(j.len().next_multiple_of(4), b' ');
    bin.resize(bin.len().next_multiple_of(4), 0);
    let mut out = Vec::new();
    out.extend(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend(((12 + 8 + j.len() + 8 + bin.len()) as u32).to_le_bytes());
    out.extend((j.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(j);
    out.extend((bin.len() as u32).to_le_bytes());
    out.extend(b"BIN\0");
    out.extend(bin);
    out
}

fn main() -> anyhow::Result<()> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "scenes/figure.glb".into());
    let bytes = glb(&parts());
    std::fs::write(&out, &bytes)?;
    println!("wrote {out} ({} bytes)", bytes.len());
    Ok(())
}
