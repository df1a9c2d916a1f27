// Generate's core bindings (src/render/passes/generate.rs, `GenerateBinding`, states the
// same table; tests/shader_validation.rs checks the two against each other by reflection).
// A feature's own bindings live in its file: surface.wgsl, layers.wgsl, curves.wgsl.

@group(0) @binding(0) var<uniform> params: StrokeParams;
@group(0) @binding(1) var color_tex: texture_2d<f32>;
#if DIRECTION_TEXTURE
@group(0) @binding(2) var direction_tex: texture_2d<f32>;
#endif
#if DEPTH_TEXTURE
#if DEPTH_COPY
// The G-buffer's depth, its bits copied into an R32Uint attachment, for backends whose shader
// translation cannot load a depth texture (wgpu's GL backend, where R32Float cannot be
// rendered to): the same values as the depth texture, bit for bit.
@group(0) @binding(3) var depth_tex: texture_2d<u32>;
fn depth_at(px: vec2<u32>) -> f32 {
    return bitcast<f32>(textureLoad(depth_tex, px, 0).r);
}
#else
@group(0) @binding(3) var depth_tex: texture_depth_2d;
fn depth_at(px: vec2<u32>) -> f32 {
    return textureLoad(depth_tex, px, 0);
}
#endif
#endif
@group(0) @binding(4) var<storage, read_write> block_counts: array<u32>;
@group(0) @binding(5) var<storage, read> block_offsets: array<u32>;
@group(0) @binding(6) var<storage, read_write> strokes: array<Stroke>;
#if SPLIT_STROKES
// The strokes past the first binding's (the same buffer, from params.split on).
@group(0) @binding(12) var<storage, read_write> strokes_high: array<Stroke>;
#endif
// `count`'s keep flags, WG / 32 words per block: `emit` reads them instead of deciding again,
// and builds only the kept candidates.
@group(0) @binding(11) var<storage, read_write> keep_words: array<u32>;
#if OBJECT_ID
// Each pixel's object id (0 the background), and each object's style at entry id - 1.
@group(0) @binding(13) var object_tex: texture_2d<u32>;
@group(0) @binding(14) var<storage, read> styles: array<ObjectStyle>;
#endif
#if MAPS
#if !SURFACE
// Screen anchor: the painted maps under each pixel (the G-buffer's; 1 on objects without).
@group(0) @binding(19) var painted_tex: texture_2d<f32>;
#endif
#endif
