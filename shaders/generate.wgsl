// Generate: one invocation per grid cell. `count` counts the cells whose jittered sample lies on
// the object, per block of WG cells; after compact.wgsl has turned those counts into offsets,
// `emit` builds each surviving stroke and writes it at its order-preserving index.
// See src/render/passes/generate.rs; the CPU twin is src/cpu/generate.rs.
// Variants (src/settings/effects.rs): DIRECTION_TEXTURE reads the direction attachment (nearest, or
// SAMPLE_BILINEAR, or SAMPLE_TENSOR); DIRECTION_IMAGE takes the isophotes of the colour instead;
// with neither, strokes take the fallback angle. DEPTH_SCALE reads depth; COLOR_JITTER varies
// colour; COLOR_FOOTPRINT averages the colour over the stroke's rectangle. SURFACE takes the
// candidates from the object's surface seeds instead of a screen grid (one dispatch per object;
// DEPTH_TEXTURE is then always on, for their visibility), LOD_FADE fades them in over a band of
// rank. OBJECT_ID (frames of several objects) reads the G-buffer's object ids: a stroke
// belongs to the object under its centre (a seed's to its own), samples only that object's
// texels and takes that object's style. LAYERS (strokes.layers above 1) runs one dispatch
// per coarse-to-fine layer, each over its own grid and blocks (LayerParams; with SURFACE one
// per layer and object, the seeds' uniform carrying the layer's blocks, ids and density); a
// finer layer keeps a candidate only where the colour mips at its stroke scale and the
// coarser layer's differ.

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
#if SURFACE
@group(0) @binding(7) var<storage, read> seeds: array<Seed>;
// The mesh's Vertex records (10 floats: position, normal, direction) and triangle indices.
@group(0) @binding(8) var<storage, read> vertices: array<f32>;
@group(0) @binding(9) var<storage, read> indices: array<u32>;
@group(0) @binding(10) var<uniform> surface: SurfaceParams;
// The dispatch's run table (src/frame/cull.rs): surface.run_count runs [first thread, first
// seed], threads ascending (a run's threads take consecutive seeds of one cluster), then for
// each workgroup the span [first run, one past its last] its threads fall in.
@group(0) @binding(17) var<storage, read> runs: array<vec2<u32>>;
#endif

#if LAYERS
@group(0) @binding(15) var<uniform> layer: LayerParams;
#endif
#if CURVE
// Curve strokes: params.curve_points control points per stroke, at the stroke's index.
@group(0) @binding(16) var<storage, read_write> curves: array<vec2<f32>>;
const MAX_CURVE_POINTS: u32 = 17u;
#endif
#if OBJECT_ID
// Each pixel's object id (0 the background), and each object's style at entry id - 1.
@group(0) @binding(13) var object_tex: texture_2d<u32>;
@group(0) @binding(14) var<storage, read> styles: array<ObjectStyle>;
#endif

const MAX_DIRECTION_SQ: f32 = 4.0;

// One bit per lane: which cells of this workgroup's block keep their stroke.
var<workgroup> keep_bits: array<atomic<u32>, WG / 32u>;

// The exclusive prefix (x) and the total (y) of the lanes' keep flags, in lane order, from a
// workgroup bit mask and bit counts: two barriers, where a general scan needs two per round.
// Every invocation of the workgroup must call it.
fn keep_prefix(lane: u32, keep: u32) -> vec2<u32> {
    if (lane < WG / 32u) {
        atomicStore(&keep_bits[lane], 0u);
    }
    workgroupBarrier();
    if (keep == 1u) {
        atomicOr(&keep_bits[lane / 32u], 1u << (lane % 32u));
    }
    workgroupBarrier();
    var prefix = 0u;
    var total = 0u;
    for (var w = 0u; w < WG / 32u; w = w + 1u) {
        let ones = countOneBits(atomicLoad(&keep_bits[w]));
        total = total + ones;
        if (w < lane / 32u) {
            prefix = prefix + ones;
        }
    }
    let below = (1u << (lane % 32u)) - 1u;
    prefix = prefix + countOneBits(atomicLoad(&keep_bits[lane / 32u]) & below);
    return vec2<u32>(prefix, total);
}

// The hash chain of one stroke: every random attribute is a function of (id, seed) only.
fn stroke_hash(id: u32) -> u32 {
    return pcg(id + pcg(params.seed));
}

// Where a cell samples: a point uniform over the part of the cell inside the image (the last
// column and row of cells may be cut by the image edge), in 16-bit fixed point so that the CPU
// twin finds the same pixel and position bit for bit. `px` is the pixel under `pos`.
struct Sample {
    px: vec2<u32>,
    pos: vec2<f32>,
    // The stroke's object (see owner): only its texels are sampled.
    object: u32,
}

// The grid's columns and cell edge: the layer's, or the frame's.
fn grid_w_cell() -> vec2<u32> {
#if LAYERS
    return vec2<u32>(layer.grid_w, layer.cell);
#else
    return vec2<u32>(params.grid_w, params.cell);
#endif
}

fn sample_point(id: u32, h: u32) -> Sample {
    let g = grid_w_cell();
    let origin = vec2<u32>(id % g.x, id / g.x) * g.y;
    let span = min(vec2<u32>(g.y), vec2<u32>(params.width, params.height) - origin);
    let h1 = pcg(h);
    let h2 = pcg(h1);
    let fixed = vec2<u32>(h1 >> 16u, h2 >> 16u) * span;
    var s: Sample;
    s.px = origin + (fixed >> vec2<u32>(16u));
    s.pos = vec2<f32>(s.px) + vec2<f32>(fixed & vec2<u32>(0xffffu)) * (1.0 / 65536.0);
    s.object = owner(s.px);
    return s;
}

// The object under a pixel: its id with OBJECT_ID, else 1 where covered; 0 is the background.
// Background rejection: a stroke lives iff the pixel under its centre has an owner.
fn owner(px: vec2<u32>) -> u32 {
#if OBJECT_ID
    return textureLoad(object_tex, px, 0).r;
#else
    return select(0u, 1u, textureLoad(color_tex, px, 0).a > 0.5);
#endif
}

// Whether pixel px shows `object` (never 0 for a kept stroke).
fn covered(px: vec2<u32>, object: u32) -> bool {
    return owner(px) == object;
}

// Whether a signed texel position is inside the image and shows `object`.
fn covered_at(p: vec2<i32>, object: u32) -> bool {
    let size = vec2<i32>(i32(params.width), i32(params.height));
    if (any(p < vec2<i32>(0)) || any(p >= size)) {
        return false;
    }
    return covered(vec2<u32>(p), object);
}

// The style of a stroke of `object`: its entry of the styles buffer with OBJECT_ID, else the
// frame's own.
fn style_of(object: u32) -> ObjectStyle {
#if OBJECT_ID
    return styles[object - 1u];
#else
    return ObjectStyle(params.length_px, params.width_ratio, params.size_var, params.angle_var,
        params.color_var, params.fallback_angle, params.conf_min_sq, 0.0);
#endif
}

// Tap k (0..4) of bilinear sampling at the sample's position: one of the four texels around
// it, its bilinear weight, and whether it is inside the image and covered (bilinear direction
// sampling and the surface anchor's colour read both use it).
struct BilinearTap {
    texel: vec2<u32>,
    weight: f32,
    covered: bool,
}

fn bilinear_tap(s: Sample, k: u32) -> BilinearTap {
    let q = s.pos - vec2<f32>(0.5);
    let f = q - floor(q);
    let o = vec2<i32>(i32(k & 1u), i32(k >> 1u));
    let t = vec2<i32>(floor(q)) + o;
    var tap: BilinearTap;
    tap.covered = covered_at(t, s.object);
    tap.texel = vec2<u32>(max(t, vec2<i32>(0)));
    tap.weight = select(1.0 - f.x, f.x, o.x == 1) * select(1.0 - f.y, f.y, o.y == 1);
    return tap;
}

#if DIRECTION_TEXTURE
// The doubled-angle direction at the sample, read as the variant says.
fn sample_direction(s: Sample) -> vec2<f32> {
#if SAMPLE_BILINEAR
    // Bilinear over the four texels around the position, covered texels only, renormalised.
    // The texel under the centre is covered and weighs at least 1/4, so the sum is positive.
    var sum = vec2<f32>(0.0);
    var weight = 0.0;
    for (var k = 0u; k < 4u; k = k + 1u) {
        let tap = bilinear_tap(s, k);
        if (tap.covered) {
            sum = sum + tap.weight * textureLoad(direction_tex, tap.texel, 0).xy;
            weight = weight + tap.weight;
        }
    }
    return sum / weight;
#else
#if SAMPLE_TENSOR
    // The mean doubled-angle vector over a disc: its angle is the dominant orientation of the
    // structure tensor of the field, its length the coherence times the confidence.
    let r = i32(params.tensor_radius);
    let c = vec2<i32>(s.px);
    var sum = vec2<f32>(0.0);
    var n = 0.0;
    for (var dy = -r; dy <= r; dy = dy + 1) {
        for (var dx = -r; dx <= r; dx = dx + 1) {
            let t = c + vec2<i32>(dx, dy);
            if (dx * dx + dy * dy <= r * r && covered_at(t, s.object)) {
                sum = sum + textureLoad(direction_tex, vec2<u32>(t), 0).xy;
                n = n + 1.0;
            }
        }
    }
    return sum / n;
#else
    return textureLoad(direction_tex, s.px, 0).xy;
#endif
#endif
}
#endif

#if DIRECTION_IMAGE
fn luminance(p: vec2<i32>) -> f32 {
    let size = vec2<i32>(i32(params.width), i32(params.height));
    let q = clamp(p, vec2<i32>(0), size - vec2<i32>(1));
    return dot(textureLoad(color_tex, vec2<u32>(q), 0).rgb, vec3<f32>(0.2126, 0.7152, 0.0722));
}

// Below this mean squared luminance gradient (a quarter of an 8-bit step per pixel, squared)
// the image gives no direction.
const MIN_GRADIENT_SQ: f32 = 1e-6;

// The isophote direction as a doubled-angle vector scaled by its coherence: the luminance
// gradient's tensor (central differences, y up), averaged over covered texels of a disc of
// tensor_radius (SAMPLE_TENSOR) or taken at the centre, turned by 90 degrees.
fn image_direction(s: Sample) -> vec2<f32> {
#if SAMPLE_TENSOR
    let r = i32(params.tensor_radius);
#else
    let r = 0;
#endif
    let c = vec2<i32>(s.px);
    var j = vec3<f32>(0.0);
    var n = 0.0;
    for (var dy = -r; dy <= r; dy = dy + 1) {
        for (var dx = -r; dx <= r; dx = dx + 1) {
            let t = c + vec2<i32>(dx, dy);
            if (dx * dx + dy * dy <= r * r && covered_at(t, s.object)) {
                let gx = 0.5 * (luminance(t + vec2<i32>(1, 0)) - luminance(t - vec2<i32>(1, 0)));
                let gy = 0.5 * (luminance(t - vec2<i32>(0, 1)) - luminance(t + vec2<i32>(0, 1)));
                j = j + vec3<f32>(gx * gx, gy * gy, gx * gy);
                n = n + 1.0;
            }
        }
    }
    let trace = j.x + j.y;
    if (!(trace > MIN_GRADIENT_SQ * n)) {
        return vec2<f32>(0.0);
    }
    return -vec2<f32>(j.x - j.y, 2.0 * j.z) / trace;
}
#endif

#if DEPTH_TEXTURE
fn linear_depth(d: f32) -> f32 {
    return params.near * params.far / (params.far - d * (params.far - params.near));
}
#endif

#if COLOR_FOOTPRINT
// The mean colour of params.color_samples texels over the stroke's rectangle: the centre, then
// a rank-1 lattice (golden-ratio rows), skipping texels off the image or off the object.
fn footprint_color(s: Sample, angle: f32, half_len: f32, half_wid: f32) -> vec3<f32> {
    let along = vec2<f32>(cos(angle), -sin(angle));
    let across = vec2<f32>(-along.y, along.x);
    var sum = textureLoad(color_tex, s.px, 0).rgb;
    var n = 1.0;
    let k = params.color_samples;
    for (var i = 1u; i < k; i = i + 1u) {
        let u = (f32(i) - 0.5) / f32(k - 1u) * 2.0 - 1.0;
        let v = fract(f32(i - 1u) * 0.618034 + 0.5) * 2.0 - 1.0;
        let p = s.pos + along * (u * half_len) + across * (v * half_wid);
        let t = vec2<i32>(floor(p));
        if (covered_at(t, s.object)) {
            sum = sum + textureLoad(color_tex, vec2<u32>(t), 0).rgb;
            n = n + 1.0;
        }
    }
    return sum / n;
}
#endif

#if SURFACE
// The colour at the seed's sub-pixel position: bilinear over the four texels around it,
// covered texels only. A seed moves continuously with its surface, and so does this colour;
// the texel under it would jump by a pixel's colour change whenever it crossed into the next.
fn bilinear_color(s: Sample) -> vec3<f32> {
    var sum = vec3<f32>(0.0);
    var weight = 0.0;
    for (var k = 0u; k < 4u; k = k + 1u) {
        let tap = bilinear_tap(s, k);
        if (tap.covered) {
            sum = sum + tap.weight * textureLoad(color_tex, tap.texel, 0).rgb;
            weight = weight + tap.weight;
        }
    }
    return sum / weight;
}
#endif

#if LAYERS
// The colour of mip `level` at the centre of pixel `px`: the bilinear mean of the four texels
// around it, weighted by their coverage too (a silhouette's background texels left out), so a
// linear ramp of shading reads the same at every level.
fn color_between(px: vec2<u32>, level: u32) -> vec3<f32> {
    let size = vec2<i32>(textureDimensions(color_tex, i32(level)));
    let at = (vec2<f32>(px) + 0.5) / f32(1u << level) - 0.5;
    let base = vec2<i32>(floor(at));
    let f = at - floor(at);
    var sum = vec3<f32>(0.0);
    var weight = 0.0;
    for (var k = 0; k < 4; k = k + 1) {
        let o = vec2<i32>(k & 1, k >> 1u);
        let t = base + o;
        if (any(t < vec2<i32>(0)) || any(t >= size)) {
            continue;
        }
        let texel = textureLoad(color_tex, t, i32(level));
        let w = mix(1.0 - f.x, f.x, f32(o.x)) * mix(1.0 - f.y, f.y, f32(o.y)) * texel.a;
        sum = sum + texel.rgb * w;
        weight = weight + w;
    }
    return sum / max(weight, 1e-6);
}

// Whether a finer layer's cell has detail: the colour at its stroke scale (mip fine_level)
// and at the coarser layer's (coarse_level), both interpolated at the sample's pixel, differ
// by at least the threshold in some channel: a band-pass of the image, zero on flat colour and
// on smooth shading, wide as the coarser strokes reach across an edge, wherever the edge falls
// against the texels. A threshold of 0 keeps every cell; the coarsest layer covers the object
// without a test.
fn detailed(s: Sample) -> bool {
    if (layer.index == 0u) {
        return true;
    }
    let d = abs(color_between(s.px, layer.fine_level) - color_between(s.px, layer.coarse_level));
    return max(d.r, max(d.g, d.b)) >= layer.threshold;
}
#endif

fn make_stroke(id: u32, h: u32, s: Sample) -> Stroke {
    let st = style_of(s.object);
#if LAYERS
    let length_px = st.length_px * layer.length_scale;
#else
    let length_px = st.length_px;
#endif
    let h3 = pcg(pcg(pcg(h)));
    let h4 = pcg(h3);
    let h5 = pcg(h4);

#if DEPTH_SCALE
    // A depth outside [near, far] (or NaN, or a negative from an infinite depth) is clamped,
    // with NaN and non-positive values read as the far plane.
    let z_raw = linear_depth(depth_at(s.px));
    var z = params.far;
    if (z_raw > 0.0) {
        z = clamp(z_raw, params.near, params.far);
    }
    // Depth scale: (depth_ref / z)^gamma, clamped; nearer is larger.
    let raw_scale = pow(params.depth_ref / z, params.depth_gamma);
    var scale = params.scale_min;
    if (raw_scale >= params.scale_min) {
        scale = min(raw_scale, params.scale_max);
    }
#else
    let z = 0.0;
    let scale = 1.0;
#endif

    // Orientation: the direction field where it is trusted, else the fallback angle. A vector
    // longer than MAX_DIRECTION_SQ cannot come from a G-buffer (confidence <= 1): Inf, as NaN,
    // counts as untrusted.
    var angle = st.fallback_angle + st.angle_var * signed_float(h3);
#if DIRECTION_TEXTURE
    let doubled = sample_direction(s);
    let conf_sq = dot(doubled, doubled);
    if (conf_sq >= st.conf_min_sq && conf_sq <= MAX_DIRECTION_SQ) {
        let conf = min(sqrt(conf_sq), 1.0);
        angle = 0.5 * atan2(doubled.y, doubled.x) + st.angle_var * signed_float(h3) * (1.0 - conf);
    }
#endif
#if DIRECTION_IMAGE
    let doubled = image_direction(s);
    let conf_sq = dot(doubled, doubled);
    if (conf_sq >= st.conf_min_sq && conf_sq <= MAX_DIRECTION_SQ) {
        let conf = min(sqrt(conf_sq), 1.0);
        angle = 0.5 * atan2(doubled.y, doubled.x) + st.angle_var * signed_float(h3) * (1.0 - conf);
    }
#endif

    let len = length_px * scale * max(1.0 + st.size_var * signed_float(h4), 0.1);
    let wid = len * st.width_ratio * max(1.0 + st.size_var * signed_float(h5), 0.1);

#if COLOR_FOOTPRINT
    var rgb = footprint_color(s, angle, 0.5 * len, 0.5 * wid);
#else
#if SURFACE
    var rgb = bilinear_color(s);
#else
    var rgb = textureLoad(color_tex, s.px, 0).rgb;
#endif
#endif
#if COLOR_JITTER
    let h6 = pcg(h5);
    let h7 = pcg(h6);
    let h8 = pcg(h7);
    rgb = rgb + vec3<f32>(signed_float(h6), signed_float(h7), signed_float(h8)) * st.color_var;
#endif

    var out: Stroke;
    out.center = s.pos;
    out.half_size = vec2<f32>(0.5 * len, 0.5 * wid);
    out.angle = angle;
    out.depth = z;
    out.color = pack4x8unorm(vec4<f32>(clamp(rgb, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0));
    out.id = id;
    return out;
}

#if CURVE
// A doubled-angle field value as a unit direction (pixels, y down) signed to continue `prev`,
// or zero where it is not trusted (the trace stops).
fn trusted_dir(doubled: vec2<f32>, prev: vec2<f32>, st: ObjectStyle) -> vec2<f32> {
    let conf_sq = dot(doubled, doubled);
    if (!(conf_sq >= st.conf_min_sq && conf_sq <= MAX_DIRECTION_SQ)) {
        return vec2<f32>(0.0);
    }
    let a = 0.5 * atan2(doubled.y, doubled.x);
    var d = vec2<f32>(cos(a), -sin(a));
    if (dot(d, prev) < 0.0) {
        d = -d;
    }
    return d;
}

// Whether position p is inside the image and shows `object`.
fn on_object(p: vec2<f32>, object: u32) -> bool {
    let size = vec2<f32>(f32(params.width), f32(params.height));
    return all(p >= vec2<f32>(0.0)) && all(p < size) && covered(vec2<u32>(p), object);
}

// The field's direction at p (on the object) for a stroke of `object`, continuing `prev`;
// without a field read, `prev` itself: a straight trace.
fn field_dir(p: vec2<f32>, object: u32, prev: vec2<f32>, st: ObjectStyle) -> vec2<f32> {
    var s: Sample;
    s.px = vec2<u32>(p);
    s.pos = p;
    s.object = object;
#if DIRECTION_TEXTURE
    return trusted_dir(sample_direction(s), prev, st);
#else
#if DIRECTION_IMAGE
    return trusted_dir(image_direction(s), prev, st);
#else
    return prev;
#endif
#endif
}

// Traces stroke `index` from its centre both ways along the field, a step of curve_length
// stroke lengths over the segments at a time (the forward half of the steps along the
// stroke's angle, the rest against it), stopping where the field is untrusted, the trace
// leaves the object, or the image departs from the stroke's colour by more than
// curve_threshold; writes the points in order, the last repeated to curve_points.
fn trace(stroke: Stroke, s: Sample, index: u32) {
    let n = params.curve_points;
    let m = n - 1u;
    let st = style_of(s.object);
    let step = 2.0 * stroke.half_size.x * params.curve_length / f32(m);
    let color = unpack4x8unorm(stroke.color).rgb;
    let along = vec2<f32>(cos(stroke.angle), -sin(stroke.angle));
    let nb = m / 2u;
    var back: array<vec2<f32>, MAX_CURVE_POINTS>;
    var fwd: array<vec2<f32>, MAX_CURVE_POINTS>;
    var counts = vec2<u32>(0u);
    for (var side = 0u; side < 2u; side = side + 1u) {
        var p = s.pos;
        var d = select(along, -along, side == 0u);
        let steps = select(m - nb, nb, side == 0u);
        for (var i = 0u; i < steps; i = i + 1u) {
            let nd = field_dir(p, s.object, d, st);
            if (all(nd == vec2<f32>(0.0))) {
                break;
            }
            let q = p + nd * step;
            if (!on_object(q, s.object)) {
                break;
            }
            let diff = abs(textureLoad(color_tex, vec2<u32>(q), 0).rgb - color);
            if (max(diff.r, max(diff.g, diff.b)) > params.curve_threshold) {
                break;
            }
            p = q;
            d = nd;
            if (side == 0u) {
                back[i] = q;
            } else {
                fwd[i] = q;
            }
            counts[side] = i + 1u;
        }
    }
    let base = index * n;
    var j = 0u;
    for (var i = counts.x; i > 0u; i = i - 1u) {
        curves[base + j] = back[i - 1u];
        j = j + 1u;
    }
    curves[base + j] = s.pos;
    j = j + 1u;
    var last = s.pos;
    for (var i = 0u; i < counts.y; i = i + 1u) {
        curves[base + j] = fwd[i];
        last = fwd[i];
        j = j + 1u;
    }
    for (; j < n; j = j + 1u) {
        curves[base + j] = last;
    }
}
#endif

// One candidate: whether it yields a stroke, its id (every random attribute derives from it),
// where it samples the G-buffer, and its opacity (the level-of-detail fade).
struct Candidate {
    keep: u32,
    id: u32,
    s: Sample,
    alpha: f32,
    // Surface anchor: the seed's own view depth (the paint pass tests strokes by it).
    z: f32,
}

#if SURFACE
fn vertex_position(i: u32) -> vec3<f32> {
    let b = i * 10u;
    return vec3<f32>(vertices[b], vertices[b + 1u], vertices[b + 2u]);
}

// The seed thread `local` runs: the last run of its workgroup's span starting at or before it,
// then along that run.
fn seed_index(local: u32) -> u32 {
    let span = runs[surface.run_count + local / WG];
    var lo = span.x;
    var hi = span.y;
    while (hi - lo > 1u) {
        let mid = (lo + hi) / 2u;
        if (runs[mid].x <= local) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let run = runs[lo];
    return run.y + (local - run.x);
}

// Thread `local` of this dispatch's object: its seed's point on the current mesh, projected;
// kept if on screen, within the view's density (rank below the target: the triangle's area on
// screen over its seeds), on a covered pixel and not behind the G-buffer's surface there by
// more than the tolerance plus the surface's depth change over a pixel.
fn seed_candidate(local: u32) -> Candidate {
    var c: Candidate;
    c.keep = 0u;
    c.alpha = 0.0;
    c.id = surface.id_base;
    if (local >= surface.seed_count) {
        return c;
    }
    let index = seed_index(local);
    c.id = surface.id_base + index;
    let seed = seeds[index];
    let t = seed.triangle * 3u;
    let a = vertex_position(indices[t]);
    let b = vertex_position(indices[t + 1u]);
    let d = vertex_position(indices[t + 2u]);
    let p = a + (b - a) * seed.bary.x + (d - a) * seed.bary.y;
    let clip = surface.mvp * vec4<f32>(p, 1.0);
    if (!(clip.w > 0.0)) {
        return c;
    }
    let ndc = clip.xyz / clip.w;
    let size = vec2<f32>(f32(params.width), f32(params.height));
    let pos = vec2<f32>((ndc.x + 1.0) * 0.5 * size.x, (1.0 - ndc.y) * 0.5 * size.y);
    if (!(pos.x >= 0.0 && pos.y >= 0.0 && pos.x < size.x && pos.y < size.y && ndc.z >= 0.0 && ndc.z <= 1.0)) {
        return c;
    }
    c.s.px = vec2<u32>(pos);
    c.s.pos = pos;
#if OBJECT_ID
    c.s.object = surface.object;
#else
    c.s.object = 1u;
#endif
    // The projection's derivative at the seed carries the triangle's edges to pixels (quotient
    // rule of the perspective divide): twice the screen area, against twice the mesh area.
    let e1 = surface.mvp * vec4<f32>(b - a, 0.0);
    let e2 = surface.mvp * vec4<f32>(d - a, 0.0);
    let k = 0.5 * size / (clip.w * clip.w);
    let s1 = (e1.xy * clip.w - clip.xy * e1.w) * k;
    let s2 = (e2.xy * clip.w - clip.xy * e2.w) * k;
    let det = s1.x * s2.y - s1.y * s2.x;
    let area = length(cross(b - a, d - a));
    let keep_below = abs(det) / (area * surface.density) * surface.inv_cell_sq;
    if (!(seed.rank < keep_below) || !covered(c.s.px, c.s.object)) {
        return c;
    }
    // The view depth's gradient over the screen, from g . s1 = dz1 and g . s2 = dz2.
    let g = vec2<f32>(e1.w * s2.y - e2.w * s1.y, e2.w * s1.x - e1.w * s2.x) / det;
    let z_surface = linear_depth(depth_at(c.s.px));
    let slack = z_surface * surface.depth_tolerance + length(g);
    if (!(clip.w <= z_surface + slack)) {
        return c;
    }
#if LAYERS
    // A finer layer's seed is kept only where it has detail, as a grid cell is.
    if (!detailed(c.s)) {
        return c;
    }
#endif
    c.keep = 1u;
    c.z = clip.w;
#if LOD_FADE
    c.alpha = clamp((keep_below - seed.rank) / (surface.fade_band * keep_below), 0.0, 1.0);
#else
    c.alpha = 1.0;
#endif
    return c;
}
#endif

fn candidate(local: u32) -> Candidate {
#if SURFACE
    return seed_candidate(local);
#else
    // Grid cell `local`: a stroke iff the pixel under its sample is covered (none for the
    // padding past the last cell).
    var c: Candidate;
    c.keep = 0u;
    c.alpha = 1.0;
#if LAYERS
    c.id = layer.id_base + local;
    if (local < layer.candidates) {
        c.s = sample_point(local, stroke_hash(c.id));
        c.keep = select(0u, 1u, c.s.object != 0u && detailed(c.s));
    }
#else
    c.id = local;
    if (local < params.candidates) {
        c.s = sample_point(local, stroke_hash(local));
        c.keep = select(0u, 1u, c.s.object != 0u);
    }
#endif
    return c;
#endif
}

// This dispatch's first block in the frame's block buffers, and its number of blocks.
fn block_range() -> vec2<u32> {
#if SURFACE
    return vec2<u32>(surface.block_base, surface.num_blocks);
#else
#if LAYERS
    return vec2<u32>(layer.block_base, layer.num_blocks);
#else
    return vec2<u32>(0u, params.num_blocks);
#endif
#endif
}

@compute @workgroup_size(WG)
fn count(
    @builtin(local_invocation_index) lane: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) groups: vec3<u32>,
) {
    let block = wid.x + wid.y * groups.x;
    let range = block_range();
    let total = keep_prefix(lane, candidate(block * WG + lane).keep).y;
    if (block < range.y) {
        if (lane == 0u) {
            block_counts[range.x + block] = total;
        }
        if (lane < WG / 32u) {
            keep_words[(range.x + block) * (WG / 32u) + lane] = atomicLoad(&keep_bits[lane]);
        }
    }
}

// The bit position of the n-th (from 0) set bit of `word`, which has more than n set bits.
fn nth_set_bit(word: u32, n: u32) -> u32 {
    var w = word;
    var k = n;
    var pos = 0u;
    for (var width = 16u; width > 0u; width = width / 2u) {
        let low = countOneBits(w & ((1u << width) - 1u));
        if (k >= low) {
            k = k - low;
            w = w >> width;
            pos = pos + width;
        }
    }
    return pos;
}

@compute @workgroup_size(WG)
fn emit(
    @builtin(local_invocation_index) lane: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) groups: vec3<u32>,
) {
    let block = wid.x + wid.y * groups.x;
    let range = block_range();
    if (block >= range.y) {
        return;
    }
    // Lane j builds the block's j-th kept candidate (found in count's keep words), so the kept
    // work is packed into the first lanes: a SIMD group of lanes runs together, and with one
    // candidate in ten kept, each lane building its own candidate left most groups running for
    // one or two strokes. Stroke order is still candidate order.
    // count wrote the block's total: the lanes past it have nothing to build.
    if (lane >= block_counts[range.x + block]) {
        return;
    }
    let base = (range.x + block) * (WG / 32u);
    var before = 0u;
    var found = WG;
    for (var w = 0u; w < WG / 32u; w = w + 1u) {
        let word = keep_words[base + w];
        let ones = countOneBits(word);
        if (found == WG && lane < before + ones) {
            found = w * 32u + nth_set_bit(word, lane - before);
        }
        before = before + ones;
    }
    if (found == WG) {
        return;
    }
    let index = block_offsets[range.x + block] + lane;
    if (index >= params.capacity) {
        return;
    }
    let c = candidate(block * WG + found);
    var stroke = make_stroke(c.id, stroke_hash(c.id), c.s);
#if SURFACE
    stroke.depth = c.z;
#endif
#if CURVE
    trace(stroke, c.s, index);
#endif
#if LOD_FADE
    stroke.color = (stroke.color & 0x00ffffffu) | (u32(round(c.alpha * 255.0)) << 24u);
#endif
#if SPLIT_STROKES
    if (index < params.split) {
        strokes[index] = stroke;
    } else {
        strokes_high[index - params.split] = stroke;
    }
#else
    strokes[index] = stroke;
#endif
}
