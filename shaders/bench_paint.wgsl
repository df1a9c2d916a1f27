// Benchmark-only paint variant (src/render/passes/bench.rs), composed after paint.wgsl: the same
// stroke quads, blended the same way, with a constant colour and no brush texture: the floor
// the stroke draw is measured against.

@fragment
fn flat_fs(in: StrokeOut) -> @location(0) vec4<f32> {
    return vec4<f32>(0.5, 0.5, 0.5, 0.5);
}
