// Benchmark-only compute variants (src/render/passes/bench.rs), composed after generate.wgsl so they
// reuse its bindings (group 0) and functions:
// - floor_load: computes each cell's sample pixel and loads the colour, direction and depth
//   texels Generate loads there, and nothing else: the floor Generate is measured against;
// - atomic_emit: Generate with an atomic append instead of count + prefix sum + emit, to price
//   order-preserving compaction (its order, hence the picture, varies from run to run).

@group(1) @binding(0) var<storage, read_write> sink: array<u32>;
@group(1) @binding(1) var<storage, read_write> append_count: atomic<u32>;
@group(1) @binding(2) var<storage, read_write> appended: array<Stroke>;

@compute @workgroup_size(WG)
fn floor_load(
    @builtin(local_invocation_index) lane: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) groups: vec3<u32>,
) {
    let id = (wid.x + wid.y * groups.x) * WG + lane;
    if (id >= params.candidates) {
        return;
    }
    let px = sample_point(id, stroke_hash(id)).px;
    let c = textureLoad(color_tex, px, 0);
    let d = textureLoad(direction_tex, px, 0);
    let z = textureLoad(depth_tex, px, 0);
    // Never true for real texels, but the compiler cannot know: the loads stay.
    if (c.a + c.r + d.x + d.y + z == -1234.5) {
        sink[0] = id;
    }
}

@compute @workgroup_size(WG)
fn atomic_emit(
    @builtin(local_invocation_index) lane: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) groups: vec3<u32>,
) {
    let id = (wid.x + wid.y * groups.x) * WG + lane;
    if (candidate(id).keep == 1u) {
        let index = atomicAdd(&append_count, 1u);
        if (index < params.capacity) {
            let h = stroke_hash(id);
            appended[index] = make_stroke(id, h, sample_point(id, h));
        }
    }
}
