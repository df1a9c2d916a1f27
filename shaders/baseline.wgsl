// The seed project's approach, kept for comparison (src/render/passes/baseline.rs): a CPU-built grid of
// quads; the vertex shader samples the Gooch image at each corner and rejects corners whose colour
// is within a tolerance of the background; the fragment shader discards rejected fragments and
// paints the corner colours, interpolated, through the brush mask. Binds what paint.wgsl binds.

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(0) @binding(1) var gbuffer_color: texture_2d<f32>;
@group(0) @binding(2) var brush_tex: texture_2d<f32>;
@group(0) @binding(3) var brush_sampler: sampler;

struct CornerIn {
    @location(0) position: vec2<f32>,
    @location(1) uv: vec2<f32>,
    @location(2) jitter: vec4<f32>,
}

struct CornerOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) color: vec3<f32>,
    @location(2) rejected: f32,
}

@vertex
fn vs_main(c: CornerIn) -> CornerOut {
    let size = vec2<i32>(frame.viewport.xy);
    let texel = clamp(vec2<i32>(floor(c.position)), vec2<i32>(0), size - 1);
    let sampled = textureLoad(gbuffer_color, texel, 0).rgb;
    var out: CornerOut;
    out.clip = pixel_to_clip(c.position, frame.viewport.xy);
    out.uv = c.uv;
    out.color = clamp(sampled + c.jitter.rgb, vec3<f32>(0.0), vec3<f32>(1.0));
    out.rejected = select(0.0, 1.0, distance(sampled, frame.background.rgb) <= frame.background.w);
    return out;
}

@fragment
fn fs_main(in: CornerOut) -> @location(0) vec4<f32> {
    if (in.rejected > 0.5) {
        discard;
    }
    return vec4<f32>(in.color, textureSample(brush_tex, brush_sampler, in.uv).r);
}
