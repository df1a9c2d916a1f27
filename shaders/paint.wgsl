// Paint: the underpainting (the Gooch image over the background, where its coverage says so)
// and then the strokes, one instanced brush quad each, alpha blended in buffer order.
// See src/render/passes/paint.rs.
// Variants (src/settings/effects.rs PaintVariant): CLIP keeps a stroke to its own object's
// coverage (bleed 0: a fragment off it is discarded); CLIP_SOFT fades it over a distance past
// the silhouette instead (0 < bleed < 1); OBJECT_ID takes the object from the G-buffer's ids
// (frames of several objects) rather than its coverage. Bleed 1 has none of it. IMPASTO writes
// the stroke's relief (its brush mask as a height, scaled to its size) into a second target,
// blended as the colour is, for the relief pass to light (src/render/passes/relief.rs); CANVAS lets a
// weave fixed to the screen thin the paint and darken it in its valleys. STROKE_ID adds
// `stroke_id_fs`, the stroke-id pass's: the stroke's id + 1 where its brush covers at least half
// (the EXR's `stroke.id`), built only for a frame that reads the ids back. BRUSHES (objects
// whose styles name different brushes) binds the frame's brushes as one array, and each stroke
// takes the layer of the object under its centre (the one Generate kept it for). OBJECT_BLEED
// (objects whose bleeds differ) is CLIP_SOFT with each stroke's fade from its object's style.
// OBJECT_RELIEF (objects whose reliefs differ, with IMPASTO) scales each stroke's height by the
// relief of the object under its centre; the relief pass then lights the heights at 1.

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(0) @binding(1) var gbuffer_color: texture_2d<f32>;
#if BRUSHES
@group(0) @binding(2) var brush_tex: texture_2d_array<f32>;
#else
@group(0) @binding(2) var brush_tex: texture_2d<f32>;
#endif
@group(0) @binding(3) var brush_sampler: sampler;
#if OBJECT_ID
@group(0) @binding(4) var object_ids: texture_2d<u32>;
#elif BRUSHES
@group(0) @binding(4) var object_ids: texture_2d<u32>;
#elif OBJECT_RELIEF
@group(0) @binding(4) var object_ids: texture_2d<u32>;
#endif
#if BRUSHES
// Each object's style, by id - 1 (src/frame/types.rs ObjectStyle): its brush layer (and with
// OBJECT_BLEED its bleed).
@group(0) @binding(8) var<storage, read> styles: array<ObjectStyle>;
#elif OBJECT_BLEED
// Each object's style, by id - 1 (src/frame/types.rs ObjectStyle): its bleed.
@group(0) @binding(8) var<storage, read> styles: array<ObjectStyle>;
#elif OBJECT_RELIEF
// Each object's style, by id - 1 (src/frame/types.rs ObjectStyle): its relief.
@group(0) @binding(8) var<storage, read> styles: array<ObjectStyle>;
#endif
#if CURVE
// Curve strokes: frame.curve.x control points per stroke, by instance.
@group(0) @binding(7) var<storage, read> curves: array<vec2<f32>>;
#endif
#if CANVAS
@group(0) @binding(5) var canvas_tex: texture_2d<f32>;
@group(0) @binding(6) var canvas_sampler: sampler;
#endif

struct UnderOut {
    @builtin(position) clip: vec4<f32>,
}

@vertex
fn underpaint_vs(@builtin(vertex_index) i: u32) -> UnderOut {
    var out: UnderOut;
    out.clip = fullscreen_triangle(i);
    return out;
}

#if IMPASTO
// The colour, and the height the relief pass lights: (height, -, -, how much of the height below
// it replaces).
struct PaintOut {
    @location(0) color: vec4<f32>,
    @location(1) height: vec4<f32>,
}

// The underpainting leaves the height alone (its target's writes are masked off).
@fragment
fn underpaint_fs(in: UnderOut) -> PaintOut {
    var out: PaintOut;
    out.color = textureLoad(gbuffer_color, vec2<u32>(in.clip.xy), 0);
    out.height = vec4<f32>(0.0);
    return out;
}
#else
@fragment
fn underpaint_fs(in: UnderOut) -> @location(0) vec4<f32> {
    return textureLoad(gbuffer_color, vec2<u32>(in.clip.xy), 0);
}
#endif

struct StrokeIn {
    @location(0) center: vec2<f32>,
    @location(1) half_size: vec2<f32>,
    @location(2) angle: f32,
    @location(3) color: vec4<f32>,
    @location(4) depth: f32,
#if STROKE_ID
    @location(5) id: u32,
#endif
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
#if CLIP
    // The stroke's centre and its object (the owner of the pixel under the centre, which
    // Generate kept it for).
    @location(2) @interpolate(flat) center: vec2<f32>,
    @location(3) @interpolate(flat) object: u32,
#if CLIP_SOFT
    // Pixels past the silhouette over which the stroke fades out.
    @location(4) @interpolate(flat) fade: f32,
#endif
#endif
#if IMPASTO
    // The stroke's half width in pixels, for its height (stroke_height).
    @location(5) @interpolate(flat) half_width: f32,
#endif
#if STROKE_ID
    @location(6) @interpolate(flat) id: u32,
#endif
#if BRUSHES
    // The layer of its object's brush.
    @location(7) @interpolate(flat) brush: u32,
#endif
#if OBJECT_RELIEF
    // Its object's relief, which scales its height.
    @location(8) @interpolate(flat) relief: f32,
#endif
}

#if IMPASTO
// The relief's slope per brush texel of height difference, at relief 1.
const RELIEF_SLOPE: f32 = 16.0;

// A stroke's height per unit of coverage. Lit per fragment (before the relief pass), the slope
// was RELIEF_SLOPE times the mask's change over two of its texels; two texels across the stroke
// are 4 half_size.y / mask width pixels, so this height has that slope across the stroke on the
// screen. (Along it a texel is longer, and the per-fragment slope was steeper by the stroke's
// length over its width; the screen's gradient has one scale both ways. The light's ratio has
// about the spread it had: standard deviation 0.039 against 0.042 on the default scene, 0.087
// against 0.072 on scenes/oil.toml.)
// (From the fragment stage: the brush's binding is the fragment's.)
fn stroke_height(half_width: f32) -> f32 {
    let texels = f32(textureDimensions(brush_tex, 0).x);
    return RELIEF_SLOPE * 4.0 * half_width / texels;
}
#endif

#if CLIP
// The object under a pixel position: its id with OBJECT_ID, else 1 where covered; 0 off the
// image or on the background (Generate's owner).
fn paint_owner(p: vec2<f32>) -> u32 {
    let size = vec2<i32>(frame.viewport.xy);
    let px = vec2<i32>(floor(p));
    if (any(px < vec2<i32>(0)) || any(px >= size)) {
        return 0u;
    }
#if OBJECT_ID
    return textureLoad(object_ids, vec2<u32>(px), 0).r;
#else
    return select(0u, 1u, textureLoad(gbuffer_color, vec2<u32>(px), 0).a > 0.5);
#endif
}
#endif

#if OBJECT_RELIEF
// The relief of the object under a stroke's centre (the frame's, 1, off the objects).
fn object_relief(center: vec2<f32>) -> f32 {
    let px = clamp(vec2<i32>(floor(center)), vec2<i32>(0), vec2<i32>(frame.viewport.xy) - 1);
    let id = textureLoad(object_ids, vec2<u32>(px), 0).r;
    let own = styles[clamp(id, 1u, arrayLength(&styles)) - 1u].relief;
    return select(frame.paint.y, own, id > 0u && id <= arrayLength(&styles));
}
#endif

#if BRUSHES
// The brush layer of the object under a stroke's centre (the first brush off the objects).
fn brush_layer(center: vec2<f32>) -> u32 {
    let size = vec2<i32>(frame.viewport.xy);
    let px = clamp(vec2<i32>(floor(center)), vec2<i32>(0), size - 1);
    let id = textureLoad(object_ids, vec2<u32>(px), 0).r;
    if (id == 0u || id > arrayLength(&styles)) {
        return 0u;
    }
    return styles[id - 1u].brush;
}
#endif

#if CLIP_SOFT
// Taps from a fragment to its stroke's centre that measure how far outside its object it is.
const CLIP_TAPS: u32 = 4u;
#endif

#if CURVE
// A curve stroke's ribbon vertex `v` (two a control point, its sides across the curve's
// tangent) of the stroke at `instance`: its pixel position and brush uv (u the arc length
// over the ribbon's, v across it).
struct Ribbon {
    px: vec2<f32>,
    uv: vec2<f32>,
}

// The trace's point that ribbon point `i` is drawn at: the i-th of the points Generate's trace
// marked as drawn (`drawn`, bit j: point j; curves.wgsl drawn_points), and past the last of
// them the trace's last point (k, after k steps), so the ribbon's remaining triangles have no
// area and are not rasterised.
fn ribbon_point(i: u32, k: u32, drawn: u32) -> u32 {
    var m = drawn;
    for (var c = 0u; c < i && m != 0u; c = c + 1u) {
        m = m & (m - 1u);
    }
    return select(k, min(firstTrailingBit(m), k), m != 0u);
}

fn ribbon(v: u32, instance: u32, s: StrokeIn) -> Ribbon {
    let n = frame.curve.x;
    let base = instance * n;
    let side = f32(v & 1u) * 2.0 - 1.0;
    // The brush's u is the arc length's share: Generate's trace takes steps of one length and
    // repeats its last point to fill the ribbon, so the arc length to point j is min(j, k)
    // steps, k the steps it took (written after the points, with the mask of those drawn).
    let steps = curves[frame.curve.y + instance];
    let k = u32(steps.x);
    let j = min(ribbon_point(min(v / 2u, n - 1u), k, u32(steps.y)), n - 1u);
    let p = curves[base + j];
    var t = curves[base + min(j + 1u, n - 1u)] - curves[base + select(j - 1u, 0u, j == 0u)];
    let t_len = length(t);
    if (t_len > 1e-4) {
        t = t / t_len;
    } else {
        t = vec2<f32>(cos(s.angle), -sin(s.angle));
    }
    var r: Ribbon;
    r.px = p + vec2<f32>(-t.y, t.x) * (side * s.half_size.y);
    r.uv = vec2<f32>(select(0.5, f32(min(j, k)) / f32(k), k > 0u), side * 0.5 + 0.5);
    return r;
}
#endif

@vertex
fn stroke_vs(
    @builtin(vertex_index) corner_index: u32,
    @builtin(instance_index) instance: u32,
    s: StrokeIn,
) -> StrokeOut {
    let along = vec2<f32>(cos(s.angle), sin(s.angle));
    var out: StrokeOut;
#if CURVE
    let r = ribbon(corner_index, instance, s);
    out.clip = pixel_to_clip(r.px, frame.viewport.xy);
    out.uv = r.uv;
#else
    // Triangle-strip corners (-1,-1), (1,-1), (-1,1), (1,1): x along the stroke, y across it.
    let corner = vec2<f32>(f32(corner_index & 1u) * 2.0 - 1.0, f32(corner_index >> 1u) * 2.0 - 1.0);
    let across = vec2<f32>(-along.y, along.x);
    // The angle is y-up; pixels are y-down.
    let offset = along * (corner.x * s.half_size.x) + across * (corner.y * s.half_size.y);
    let px = vec2<f32>(s.center.x + offset.x, s.center.y - offset.y);
    out.clip = pixel_to_clip(px, frame.viewport.xy);
    out.uv = corner * 0.5 + 0.5;
#endif
    out.clip.z = stroke_depth(s.depth);
    out.color = s.color;
#if IMPASTO
    out.half_width = s.half_size.y;
#endif
#if STROKE_ID
    out.id = s.id;
#endif
#if BRUSHES
    out.brush = brush_layer(s.center);
#endif
#if OBJECT_RELIEF
    out.relief = object_relief(s.center);
#endif
#if CLIP
    out.center = s.center;
    out.object = paint_owner(s.center);
#if CLIP_SOFT
#if OBJECT_BLEED
    // The stroke's own object's bleed: at 1 no clip (a fade below 0 says so), at 0 a hard one.
    var b = 1.0;
    if (out.object > 0u && out.object <= arrayLength(&styles)) {
        b = styles[out.object - 1u].bleed;
    }
    out.fade = select(s.half_size.y * b / max(1.0 - b, 1e-6), -1.0, b >= 1.0);
#else
    let b = frame.paint.x;
    out.fade = s.half_size.y * b / max(1.0 - b, 1e-6);
#endif
#endif
#endif
    return out;
}

// A stroke's fragment: its colour and its alpha (the brush's `coverage` there times the
// opacity).
fn stroke_paint(in: StrokeOut, coverage: f32) -> vec4<f32> {
    // The quad's own edge, antialiased: a fragment's distance in pixels to the nearest edge,
    // from the screen derivatives of uv, fades its coverage over the last pixel.
    let to_edge = min(in.uv, 1.0 - in.uv) / max(fwidth(in.uv), vec2<f32>(1e-6));
    let edge = clamp(min(to_edge.x, to_edge.y), 0.0, 1.0);
    var alpha = in.color.a * coverage * edge;
    var rgb = in.color.rgb;
#if CANVAS
    // Fixed to the screen: the canvas is the support the picture is painted on, which stays
    // put when the model turns (as the paper under a flipbook's drawings), one texel a pixel.
    let weave = textureSample(canvas_tex, canvas_sampler, in.clip.xy / frame.paint.w).r;
    let strength = frame.paint.z;
    alpha = alpha * mix(1.0, weave, strength);
    rgb = rgb * mix(1.0, 0.75 + 0.25 * weave, strength);
#endif
#if CLIP
#if CLIP_SOFT
    // How far outside its object the fragment is: from the fragment towards the centre (which
    // is on the object), the share of the way walked before the first tap on it.
    let to_center = in.center - in.clip.xy;
    var k = 0u;
    for (; k < CLIP_TAPS; k = k + 1u) {
        if (paint_owner(in.clip.xy + to_center * (f32(k) / f32(CLIP_TAPS))) == in.object) {
            break;
        }
    }
    let outside = length(to_center) * f32(k) / f32(CLIP_TAPS);
#if OBJECT_BLEED
    if (in.fade == 0.0 && outside > 0.0) {
        discard;
    }
    if (in.fade > 0.0) {
        alpha = alpha * (1.0 - smoothstep(0.0, in.fade, outside));
    }
#else
    alpha = alpha * (1.0 - smoothstep(0.0, in.fade, outside));
#endif
#else
    if (paint_owner(in.clip.xy) != in.object) {
        discard;
    }
#endif
#endif
    return vec4<f32>(clamp(rgb, vec3<f32>(0.0), vec3<f32>(1.0)), alpha);
}

// The brush's coverage at the fragment.
fn brush_coverage(in: StrokeOut) -> f32 {
#if BRUSHES
    return textureSample(brush_tex, brush_sampler, in.uv, in.brush).r;
#else
    return textureSample(brush_tex, brush_sampler, in.uv).r;
#endif
}

#if IMPASTO
// The colour, and the height: the brush's coverage times the stroke's height, replacing what is
// below in proportion to twice the paint's alpha (the stroke's own relief shows where it covers
// at least half, and its fringe fades into the paint below as the colour does).
@fragment
fn stroke_fs(in: StrokeOut) -> PaintOut {
    let coverage = brush_coverage(in);
    var out: PaintOut;
    out.color = stroke_paint(in, coverage);
    var h = coverage * stroke_height(in.half_width);
#if OBJECT_RELIEF
    h = h * in.relief;
#endif
    out.height = vec4<f32>(h, 0.0, 0.0, min(1.0, 2.0 * out.color.a));
    return out;
}
#else
@fragment
fn stroke_fs(in: StrokeOut) -> @location(0) vec4<f32> {
    return stroke_paint(in, brush_coverage(in));
}
#endif

#if STROKE_ID
// The stroke on top at a pixel is the last one drawn there whose brush covers at least half of
// it (its alpha over its opacity): fainter fringes keep the id below.
@fragment
fn stroke_id_fs(in: StrokeOut) -> @location(0) u32 {
    let alpha = stroke_paint(in, brush_coverage(in)).a;
    if (!(in.color.a > 0.0) || alpha < 0.5 * in.color.a) {
        discard;
    }
    return in.id + 1u;
}
#endif
