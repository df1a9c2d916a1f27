// Paint: the underpainting (the Gooch image over the background, where its coverage says so)
// and then the strokes, one instanced brush quad each, alpha blended in buffer order.
// See src/render/passes/paint.rs.

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(0) @binding(1) var gbuffer_color: texture_2d<f32>;
@group(0) @binding(2) var brush_tex: texture_2d<f32>;
@group(0) @binding(3) var brush_sampler: sampler;

struct UnderOut {
    @builtin(position) clip: vec4<f32>,
}

@vertex
fn underpaint_vs(@builtin(vertex_index) i: u32) -> UnderOut {
    var out: UnderOut;
    out.clip = fullscreen_triangle(i);
    return out;
}

@fragment
fn underpaint_fs(in: UnderOut) -> @location(0) vec4<f32> {
    return textureLoad(gbuffer_color, vec2<u32>(in.clip.xy), 0);
}

struct StrokeIn {
    @location(0) center: vec2<f32>,
    @location(1) half_size: vec2<f32>,
    @location(2) angle: f32,
    @location(3) color: vec4<f32>,
    @location(4) depth: f32,
}

// Where a stroke's linear view depth lies in the depth buffer, pulled towards the camera by
// STROKE_DEPTH_PULL of itself (a flat quad over a curved or slanted surface); 0 without a depth.
const STROKE_DEPTH_PULL: f32 = 0.03;
fn stroke_depth(z: f32) -> f32 {
    let near = frame.viewport.z;
    let far = frame.viewport.w;
    if (!(z > 0.0) || !(far > near)) {
        return 0.0;
    }
    let zp = max(z * (1.0 - STROKE_DEPTH_PULL), near);
    return clamp(far * (zp - near) / (zp * (far - near)), 0.0, 1.0);
}

struct StrokeOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) color: vec4<f32>,
}

@vertex
fn stroke_vs(@builtin(vertex_index) corner_index: u32, s: StrokeIn) -> StrokeOut {
    // Triangle-strip corners (-1,-1), (1,-1), (-1,1), (1,1): x along the stroke, y across it.
    let corner = vec2<f32>(f32(corner_index & 1u) * 2.0 - 1.0, f32(corner_index >> 1u) * 2.0 - 1.0);
    let along = vec2<f32>(cos(s.angle), sin(s.angle));
    let across = vec2<f32>(-along.y, along.x);
    // The angle is y-up; pixels are y-down.
    let offset = along * (corner.x * s.half_size.x) + across * (corner.y * s.half_size.y);
    let px = vec2<f32>(s.center.x + offset.x, s.center.y - offset.y);
    var out: StrokeOut;
    out.clip = pixel_to_clip(px, frame.viewport.xy);
    out.clip.z = stroke_depth(s.depth);
    out.uv = corner * 0.5 + 0.5;
    out.color = s.color;
    return out;
}

@fragment
fn stroke_fs(in: StrokeOut) -> @location(0) vec4<f32> {
    let coverage = textureSample(brush_tex, brush_sampler, in.uv).r;
    // The quad's own edge, antialiased: a fragment's distance in pixels to the nearest edge,
    // from the screen derivatives of uv, fades its coverage over the last pixel.
    let to_edge = min(in.uv, 1.0 - in.uv) / max(fwidth(in.uv), vec2<f32>(1e-6));
    let edge = clamp(min(to_edge.x, to_edge.y), 0.0, 1.0);
    return vec4<f32>(in.color.rgb, in.color.a * coverage * edge);
}
