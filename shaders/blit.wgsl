// Blit (viewer only, src/render/passes/blit.rs): the painted canvas onto the window's surface, texel for
// texel, under the viewer's panel. The canvas holds sRGB-encoded values; `fs_copy` writes them to a
// non-sRGB surface as they are, `fs_decode` to an sRGB surface as linear values (the surface encodes
// them again). The panel layer (in the surface's format, premultiplied, transparent where there is no
// panel) goes over it as its own blending would have put it straight onto the surface.

@group(0) @binding(0) var canvas: texture_2d<f32>;
@group(0) @binding(1) var panel: texture_2d<f32>;

struct BlitOut {
    @builtin(position) clip: vec4<f32>,
}

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> BlitOut {
    var out: BlitOut;
    out.clip = fullscreen_triangle(i);
    return out;
}

fn texel(clip: vec4<f32>) -> vec4<f32> {
    let size = textureDimensions(canvas);
    let p = min(vec2<u32>(clip.xy), size - vec2<u32>(1u));
    return textureLoad(canvas, p, 0);
}

// `c` under the panel layer's premultiplied texel there.
fn under_panel(clip: vec4<f32>, c: vec3<f32>) -> vec4<f32> {
    let size = textureDimensions(panel);
    let p = min(vec2<u32>(clip.xy), size - vec2<u32>(1u));
    let u = textureLoad(panel, p, 0);
    return vec4<f32>(u.rgb + c * (1.0 - u.a), 1.0);
}

@fragment
fn fs_copy(in: BlitOut) -> @location(0) vec4<f32> {
    return under_panel(in.clip, texel(in.clip).rgb);
}

@fragment
fn fs_decode(in: BlitOut) -> @location(0) vec4<f32> {
    let c = texel(in.clip).rgb;
    let lo = c / 12.92;
    let hi = pow((c + vec3<f32>(0.055)) / 1.055, vec3<f32>(2.4));
    return under_panel(in.clip, select(hi, lo, c <= vec3<f32>(0.04045)));
}
