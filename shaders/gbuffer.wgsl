// G-buffer pass: Gooch colour with a highlight, coverage in alpha, the screen-space stroke
// direction as a doubled-angle vector scaled by confidence, and depth. See src/render/passes/gbuffer.rs.
// Variants (src/settings/effects.rs): DIRECTION keeps the direction attribute, its projection and the
// direction attachment; HIGHLIGHT keeps the highlight; DEPTH_COPY writes the depth to a colour
// attachment too (backends whose compute shaders cannot load a depth texture).

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(1) @binding(0) var<uniform> object: ObjectUniforms;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
#if DIRECTION
    @location(2) direction: vec4<f32>,
#endif
}

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) view_pos: vec3<f32>,
    @location(1) view_normal: vec3<f32>,
    // (c cos 2a, c sin 2a): a line field, so a direction and its opposite are the same value and
    // interpolate without cancelling; c is the confidence.
#if DIRECTION
    @location(2) doubled: vec2<f32>,
#endif
}

struct GBufferOut {
    @location(0) color: vec4<f32>,
#if DIRECTION
    @location(1) direction: vec2<f32>,
#endif
    // The depth again, as a colour, for Generate on backends that cannot load a depth texture.
#if DEPTH_COPY
#if DIRECTION
    @location(2) depth_copy: u32,
#else
    @location(1) depth_copy: u32,
#endif
#endif
}

#if DIRECTION

// Below this share of the tangent lying in the image plane the direction is not trusted at all;
// above FORESHORTEN_FULL it is fully trusted.
const FORESHORTEN_NONE: f32 = 0.15;
const FORESHORTEN_FULL: f32 = 0.5;

// Screen-space (pixels, y up) direction of the world tangent `t` at the point with clip
// position `c`, as the doubled-angle vector scaled by `conf`.
fn project_direction(c: vec4<f32>, t: vec3<f32>, conf: f32) -> vec2<f32> {
    let dc = frame.view_proj * vec4<f32>(t, 0.0);
    let t_view = (frame.view * vec4<f32>(t, 0.0)).xyz;
    let t_len = length(t_view);
    if (abs(c.w) < 1e-20 || t_len < 1e-20 || conf <= 0.0) {
        return vec2<f32>(0.0);
    }
    // d(ndc)/ds by the quotient rule, then to pixels.
    let d_px = (dc.xy * c.w - c.xy * dc.w) * frame.viewport.xy;
    let d_len = length(d_px);
    if (!(d_len > 0.0)) {
        return vec2<f32>(0.0);
    }
    let u = d_px / d_len;
    let in_plane = length(t_view.xy) / t_len;
    let trust = clamp((in_plane - FORESHORTEN_NONE) / (FORESHORTEN_FULL - FORESHORTEN_NONE), 0.0, 1.0);
    return vec2<f32>(u.x * u.x - u.y * u.y, 2.0 * u.x * u.y) * (conf * trust);
}
#endif

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    let world = object.model * vec4<f32>(v.position, 1.0);
    out.clip = frame.view_proj * world;
    out.view_pos = (frame.view * world).xyz;
    out.view_normal = (frame.view * (object.normal * vec4<f32>(v.normal, 0.0))).xyz;
#if DIRECTION
    let tangent = (object.model * vec4<f32>(v.direction.xyz, 0.0)).xyz;
    out.doubled = project_direction(out.clip, tangent, clamp(v.direction.w, 0.0, 1.0));
#endif
    return out;
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> GBufferOut {
    var n = in.view_normal;
    let n_len = length(n);
    let to_eye = normalize(-in.view_pos);
    if (n_len > 1e-20) {
        n = n / n_len;
    } else {
        n = to_eye;
    }
    if (!front) {
        n = -n;
    }
    let l = frame.light_dir.xyz;
    // Gooch, Gooch, Shirley and Cohen 1998: blend cool to warm by (1 + n.l) / 2.
    let t = clamp((1.0 + dot(n, l)) * 0.5, 0.0, 1.0);
    var color = mix(object.k_cool.rgb, object.k_warm.rgb, t);
#if HIGHLIGHT
    // A small Blinn-Phong highlight, blended towards white.
    let h = normalize(l + to_eye);
    let s = frame.highlight.x * pow(max(dot(n, h), 0.0), frame.highlight.y);
    color = mix(color, vec3<f32>(1.0), clamp(s, 0.0, 1.0));
#endif
    var out: GBufferOut;
    out.color = vec4<f32>(clamp(color, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
#if DIRECTION
    out.direction = in.doubled;
#endif
#if DEPTH_COPY
    out.depth_copy = bitcast<u32>(in.clip.z);
#endif
    return out;
}
