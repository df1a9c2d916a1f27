// Compact: one workgroup turns the per-block counts of generate.wgsl `count` into exclusive
// offsets (an order-preserving prefix sum) and writes the indirect draw arguments, with the
// instance count clamped to the buffer's capacity. See src/render/passes/compact.rs; CPU twin
// src/cpu/compact.rs.

@group(0) @binding(0) var<uniform> params: StrokeParams;
@group(0) @binding(1) var<storage, read> block_counts: array<u32>;
@group(0) @binding(2) var<storage, read_write> block_offsets: array<u32>;
@group(0) @binding(3) var<storage, read_write> draw_args: DrawArgs;

@compute @workgroup_size(WG)
fn main(@builtin(local_invocation_index) lane: u32) {
    var running = 0u;
    let chunks = (params.num_blocks + WG - 1u) / WG;
    for (var chunk = 0u; chunk < chunks; chunk = chunk + 1u) {
        let b = chunk * WG + lane;
        var value = 0u;
        if (b < params.num_blocks) {
            value = block_counts[b];
        }
        var total = 0u;
        let exclusive = workgroup_exclusive_scan(lane, value, &total);
        if (b < params.num_blocks) {
            block_offsets[b] = running + exclusive;
        }
        running = running + total;
    }
    if (lane == 0u) {
        draw_args = DrawArgs(params.strip_vertices, min(running, params.capacity), 0u, 0u, running, 0u, 0u, 0u);
    }
}
