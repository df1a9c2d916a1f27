//! CPU twin of `shaders/compact.wgsl` (and of the workgroup scan in `shaders/scan.wgsl`).

use crate::frame::types::{DrawArgs, StrokeParams};

/// Exclusive prefix sum of the block counts and the draw arguments with the count clamped.
pub fn scan(p: &StrokeParams, block_counts: &[u32]) -> (Vec<u32>, DrawArgs) {
    let mut running = 0u32;
    let offsets = block_counts[..p.num_blocks as usize]
        .iter()
        .map(|&c| {
            let o = running;
            running += c;
            o
        })
        .collect();
    let args = DrawArgs {
        vertex_count: p.strip_vertices,
        instance_count: running.min(p.capacity),
        first_vertex: 0,
        first_instance: 0,
        kept: running,
        _pad: [0; 3],
    };
    (offsets, args)
}
