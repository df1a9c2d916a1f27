// Skin pass (compute): moves a mesh's rest vertices by the joint palette of this frame, linear
// blend skinning with four joints a vertex. See src/render/passes/skin.rs; the CPU twin is
// skin_vertices in src/scene/mesh/rig.rs. Vertex records are 10 floats (position, normal,
// direction with its confidence), read and written as plain floats.

@group(0) @binding(0) var<uniform> params: SkinParams;
@group(0) @binding(1) var<storage, read> rest: array<f32>;
@group(0) @binding(2) var<storage, read> skin: array<SkinVertex>;
@group(0) @binding(3) var<storage, read> palette: array<mat4x4<f32>>;
@group(0) @binding(4) var<storage, read_write> skinned: array<f32>;

const VERTEX_FLOATS: u32 = 10u;

fn joint(j: u32) -> mat4x4<f32> {
    if (j < params.palette_len) {
        return palette[j];
    }
    return mat4x4<f32>(
        vec4<f32>(1.0, 0.0, 0.0, 0.0),
        vec4<f32>(0.0, 1.0, 0.0, 0.0),
        vec4<f32>(0.0, 0.0, 1.0, 0.0),
        vec4<f32>(0.0, 0.0, 0.0, 1.0)
    );
}

fn normalize_or_zero(v: vec3<f32>) -> vec3<f32> {
    let l = length(v);
    if (l > 0.0) {
        return v / l;
    }
    return vec3<f32>(0.0);
}

@compute @workgroup_size(WG)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if (i >= params.vertex_count) {
        return;
    }
    let s = skin[i];
    var m = mat4x4<f32>(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0));
    for (var k = 0u; k < 4u; k++) {
        if (s.weights[k] != 0.0) {
            m += joint(s.joints[k]) * s.weights[k];
        }
    }
    let b = i * VERTEX_FLOATS;
    let p = vec3<f32>(rest[b], rest[b + 1u], rest[b + 2u]);
    let n = vec3<f32>(rest[b + 3u], rest[b + 4u], rest[b + 5u]);
    let d = vec3<f32>(rest[b + 6u], rest[b + 7u], rest[b + 8u]);
    let c0 = m[0].xyz;
    let c1 = m[1].xyz;
    let c2 = m[2].xyz;
    let moved = (m * vec4<f32>(p, 1.0)).xyz;
    // The normal by the cofactor matrix (the inverse transpose times the determinant), its
    // sign kept: no division, defined for any blend.
    let det = dot(c0, cross(c1, c2));
    var sign = 1.0;
    if (det < 0.0) {
        sign = -1.0;
    }
    let normal = normalize_or_zero(sign * (cross(c1, c2) * n.x + cross(c2, c0) * n.y + cross(c0, c1) * n.z));
    let dir = normalize_or_zero(c0 * d.x + c1 * d.y + c2 * d.z);
    skinned[b] = moved.x;
    skinned[b + 1u] = moved.y;
    skinned[b + 2u] = moved.z;
    skinned[b + 3u] = normal.x;
    skinned[b + 4u] = normal.y;
    skinned[b + 5u] = normal.z;
    skinned[b + 6u] = dir.x;
    skinned[b + 7u] = dir.y;
    skinned[b + 8u] = dir.z;
    skinned[b + 9u] = rest[b + 9u];
}
