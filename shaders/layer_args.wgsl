// Layer args (src/render/passes/layer_args.rs): a layered frame's stroke buffer holds its
// coarse-to-fine layers one after another (each layer's cells' blocks after the coarser
// layers', compacted in block order), so each layer is a run of it: from the block offset of
// its first block to the next layer's (or the frame's drawn count), clamped to what was drawn.
// One thread writes each run as draw arguments of its own, for the stroke layer of each
// (an OpenRaster file's), drawn from its first instance.

// The layers' count, then each one's first block.
@group(0) @binding(0) var<storage, read> layers: array<u32>;
@group(0) @binding(1) var<storage, read> block_offsets: array<u32>;
@group(0) @binding(2) var<storage, read> draw_args: DrawArgs;
@group(0) @binding(3) var<storage, read_write> layer_args: array<DrawArgs>;

@compute @workgroup_size(1)
fn main() {
    let n = layers[0];
    let drawn = draw_args.instance_count;
    for (var k = 0u; k < n; k = k + 1u) {
        let first = min(block_offsets[layers[1u + k]], drawn);
        var end = drawn;
        if (k + 1u < n) {
            end = min(block_offsets[layers[2u + k]], drawn);
        }
        let count = end - first;
        layer_args[k] = DrawArgs(draw_args.vertex_count, count, 0u, first, count, 0u, 0u, 0u);
    }
}
