// G-buffer pass: Gooch colour with a highlight, coverage in alpha, the screen-space stroke
// direction as a doubled-angle vector scaled by confidence, and depth. See src/render/passes/gbuffer.rs.
// Variants (src/settings/effects.rs): DIRECTION keeps the direction attribute, its projection and the
// direction attachment; HIGHLIGHT keeps the highlight; DEPTH_COPY writes the depth to a colour
// attachment too (backends whose compute shaders cannot load a depth texture); OBJECT_ID writes
// the object's id (frames of several objects); PAINTED writes the painted maps' scales (a
// screen-anchor frame with maps: MAPS reads the object's from a vertex buffer, else 1, and
// MAP_TEXTURE multiplies in its texture maps at the UVs); FLOW_TEXTURE turns the direction
// towards the mesh's flow texture at the UVs; NORMAL writes the view-space normal (only for a
// frame whose EXR asks for it: no pass reads it); SHADOW compares each fragment with the shadow
// pass's map (the `shadows` effect); VERTEX_COLOR and
// TEXTURE multiply the albedo by the mesh's material vertex colour and its base-colour texture
// (either one binds the material vertex buffer); UNDERPAINT writes the colour into the frame's
// canvas too, as the paint pass's underpainting, with alpha 1 (opaque) or with UNDERPAINT_COVER 0
// (impasto: the canvas's alpha counts the strokes' cover).

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(1) @binding(0) var<uniform> object: ObjectUniforms;
#if TEXTURE
// One layer per texture of the mesh, all at the largest one's size, mipmapped; the wrap mode
// is applied here (per vertex: its layer's), the sampler is the mesh's (bilinear, or nearest
// where every texture asks for it).
@group(2) @binding(0) var albedo_texture: texture_2d_array<f32>;
@group(2) @binding(1) var albedo_sampler: sampler;

const NO_TEXTURE: u32 = 0xffffffffu;

// glTF's wrap modes: 0 repeat, 1 clamp to edge, 2 mirrored repeat (MaterialVertex::sampling).
fn wrap(t: f32, mode: u32) -> f32 {
    if (mode == 1u) {
        return clamp(t, 0.0, 1.0);
    }
    if (mode == 2u) {
        return 1.0 - abs(fract(t * 0.5) * 2.0 - 1.0);
    }
    return fract(t);
}
#endif

#if MAP_TEXTURE
// The texture maps (channel k: map slot k's scale, 1 where no texture reads it), bilinear,
// addressed by their wrap modes. Group 2's slots are numbered by the variant
// (src/render/passes/gbuffer.rs material_bindings).
@group(2) @binding(MAP_TEXTURE_SLOT) var map_texture: texture_2d<f32>;
@group(2) @binding(MAP_SAMPLER_SLOT) var map_sampler: sampler;
#endif
#if FLOW_TEXTURE
// The painted flow: red and green the direction along the texture's u and v (128 none), its
// length (up to 1) the weight.
@group(2) @binding(FLOW_TEXTURE_SLOT) var flow_texture: texture_2d<f32>;
@group(2) @binding(FLOW_SAMPLER_SLOT) var flow_sampler: sampler;

// The doubled-angle direction `doubled` turned towards the flow under the fragment by its
// weight: the flow's uv direction carried to pixels by the inverse of the uv's screen
// derivatives `du` (per pixel right) and `dv` (per pixel down).
fn comb_by_texture(doubled: vec2<f32>, uv: vec2<f32>, du: vec2<f32>, dv: vec2<f32>) -> vec2<f32> {
    let texel = textureSampleLevel(flow_texture, flow_sampler, uv, 0.0).rg;
    let f = clamp((texel * 255.0 - 128.0) / 127.0, vec2<f32>(-1.0), vec2<f32>(1.0));
    let w = min(length(f), 1.0);
    let det = du.x * dv.y - dv.x * du.y;
    if (!(w > 0.0) || !(abs(det) > 1e-30)) {
        return doubled;
    }
    // Pixels (y down) along which the uv moves by f, then y up as the attachment holds it.
    let s = vec2<f32>(dv.y * f.x - dv.x * f.y, du.x * f.y - du.y * f.x) / det;
    let len = length(s);
    if (!(len > 0.0)) {
        return doubled;
    }
    let u = vec2<f32>(s.x, -s.y) / len;
    return mix(doubled, vec2<f32>(u.x * u.x - u.y * u.y, 2.0 * u.x * u.y), w);
}
#endif

#if SHADOW
@group(3) @binding(0) var<uniform> shadow: ShadowUniforms;
@group(3) @binding(1) var shadow_map: texture_depth_2d;
@group(3) @binding(2) var shadow_sampler: sampler_comparison;

// How much of the light reaches a fragment at light clip position `c`: the shadow map compared
// at four texels around it (each bilinearly, so 4x4 texels in all), 1 lit, 0 hidden. Outside the
// map (nothing there to cast a shadow) it is lit.
fn light_reaching(c: vec4<f32>) -> f32 {
    let p = c.xyz / c.w;
    let uv = vec2<f32>(p.x * 0.5 + 0.5, 0.5 - p.y * 0.5);
    if (any(uv < vec2<f32>(0.0)) || any(uv > vec2<f32>(1.0)) || p.z > 1.0) {
        return 1.0;
    }
    var lit = 0.0;
    for (var k = 0; k < 4; k = k + 1) {
        let o = (vec2<f32>(f32(k & 1), f32(k >> 1u)) - 0.5) * shadow.texel;
        lit = lit + textureSampleCompareLevel(shadow_map, shadow_sampler, uv + o, p.z - shadow.bias);
    }
    return lit * 0.25;
}
#endif

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
#if DIRECTION
    @location(2) direction: vec4<f32>,
#endif
#if VERTEX_COLOR
    @location(3) color: vec4<f32>,
#endif
#if TEXTURE
    @location(4) uv: vec2<f32>,
    @location(5) layer: u32,
    @location(6) sampling: u32,
#endif
#if MAPS
    @location(7) paint: vec4<f32>,
#endif
#if MAP_TEXTURE
    @location(8) map_uv: vec2<f32>,
#endif
#if FLOW_TEXTURE
    @location(9) flow_uv: vec2<f32>,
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
#if VERTEX_COLOR
    @location(3) color: vec3<f32>,
#endif
#if TEXTURE
    @location(4) uv: vec2<f32>,
    @location(5) @interpolate(flat) layer: u32,
    @location(6) @interpolate(flat) sampling: u32,
#endif
#if SHADOW
    @location(7) light_clip: vec4<f32>,
#endif
#if MAPS
    @location(8) paint: vec4<f32>,
#endif
#if MAP_TEXTURE
    @location(9) map_uv: vec2<f32>,
#endif
#if FLOW_TEXTURE
    @location(10) flow_uv: vec2<f32>,
#endif
}

// Fixed locations: a variant leaves gaps (its pipeline's targets are None there).
struct GBufferOut {
    @location(0) color: vec4<f32>,
#if DIRECTION
    @location(1) direction: vec2<f32>,
#endif
    // The depth again, as a colour, for Generate on backends that cannot load a depth texture.
#if DEPTH_COPY
    @location(2) depth_copy: u32,
#endif
    // The object's id (0 stays the background): frames of more than one object.
#if OBJECT_ID
    @location(3) object: u32,
#endif
    // The shaded normal in view space (x right, y up, z towards the camera), w 1 on the object.
#if NORMAL
    @location(4) normal: vec4<f32>,
#endif
#if PAINTED
    // The painted maps' scales: interpolated from the object's vertices (MAPS), else 1.
    @location(5) painted: vec4<f32>,
#endif
    // The colour again, into the frame's canvas: the paint pass's underpainting, written here
    // rather than by a full-screen draw of its own. Its location is the one after the variant's
    // others (src/render/shaders.rs fills it in), so it adds no gap.
#if UNDERPAINT
    @location(UNDERPAINT) underpaint: vec4<f32>,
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
#if SHADOW
    out.light_clip = shadow.light_view_proj * world;
#endif
#if DIRECTION
    let tangent = (object.model * vec4<f32>(v.direction.xyz, 0.0)).xyz;
    out.doubled = project_direction(out.clip, tangent, clamp(v.direction.w, 0.0, 1.0));
#endif
#if VERTEX_COLOR
    out.color = v.color.rgb;
#endif
#if TEXTURE
    out.uv = v.uv;
    out.layer = v.layer;
    out.sampling = v.sampling;
#endif
#if MAPS
    out.paint = v.paint;
#endif
#if MAP_TEXTURE
    out.map_uv = v.map_uv;
#endif
#if FLOW_TEXTURE
    out.flow_uv = v.flow_uv;
#endif
    return out;
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> GBufferOut {
    // The albedo: the object's kd times the vertex colour times the texture.
    var albedo = object.kd.rgb;
#if VERTEX_COLOR
    albedo = albedo * in.color;
#endif
#if TEXTURE
    // The derivatives of the unwrapped uv (in uniform control flow) pick the mip, so a wrap
    // seam does not jump to the smallest level.
    let uv_dx = dpdx(in.uv);
    let uv_dy = dpdy(in.uv);
    if (in.layer != NO_TEXTURE) {
        let uv = vec2<f32>(wrap(in.uv.x, in.sampling & 3u), wrap(in.uv.y, (in.sampling >> 2u) & 3u));
        let texel = textureSampleGrad(albedo_texture, albedo_sampler, uv, in.layer, uv_dx, uv_dy);
        albedo = albedo * texel.rgb;
    }
#endif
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
    // Gooch, Gooch, Shirley and Cohen 1998: blend cool to warm by (1 + n.l) / 2, each tone
    // made of the pixel's albedo.
    let k_cool = vec3<f32>(0.0, 0.0, object.gooch.x) + object.gooch.z * albedo;
    let k_warm = vec3<f32>(object.gooch.y, object.gooch.y, 0.0) + object.gooch.w * albedo;
    var facing = dot(n, l);
#if SHADOW
    // Hidden from the light, a surface facing it takes the terminator's tone: the light's share
    // scales only the facing side, so the side turned away (already cool) is unchanged and a
    // grazing surface, whose two tones nearly agree, shows no acne.
    let lit = light_reaching(in.light_clip);
    facing = select(facing, facing * lit, facing > 0.0);
#endif
    let t = clamp((1.0 + facing) * 0.5, 0.0, 1.0);
    var color = mix(k_cool, k_warm, t);
#if HIGHLIGHT
    // A small Blinn-Phong highlight, blended towards white.
    let h = normalize(l + to_eye);
    var s = frame.highlight.x * pow(max(dot(n, h), 0.0), frame.highlight.y);
#if SHADOW
    s = s * lit;
#endif
    color = mix(color, vec3<f32>(1.0), clamp(s, 0.0, 1.0));
#endif
    var out: GBufferOut;
    out.color = vec4<f32>(clamp(color, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
#if DIRECTION
    out.direction = in.doubled;
#endif
#if FLOW_TEXTURE
    out.direction = comb_by_texture(in.doubled, in.flow_uv, dpdx(in.flow_uv), dpdy(in.flow_uv));
#endif
#if DEPTH_COPY
    out.depth_copy = bitcast<u32>(in.clip.z);
#endif
#if OBJECT_ID
    out.object = object.id;
#endif
#if NORMAL
    out.normal = vec4<f32>(n, 1.0);
#endif
#if MAP_TEXTURE
    out.painted = in.paint * textureSampleLevel(map_texture, map_sampler, in.map_uv, 0.0);
#elif MAPS
    out.painted = in.paint;
#elif PAINTED
    out.painted = vec4<f32>(1.0);
#endif
#if UNDERPAINT
    // The canvas's alpha as it was cleared (all four channels written: no read-modify-write).
#if UNDERPAINT_COVER
    out.underpaint = vec4<f32>(out.color.rgb, 0.0);
#else
    out.underpaint = vec4<f32>(out.color.rgb, 1.0);
#endif
#endif
    return out;
}
