// Generate's curve strokes (CURVE): emit traces each stroke along the direction field into
// the curve buffer.

// Curve strokes: params.curve_points control points per stroke, at the stroke's index.
@group(0) @binding(16) var<storage, read_write> curves: array<vec2<f32>>;
const MAX_CURVE_POINTS: u32 = 17u;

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
#elif DIRECTION_IMAGE
    return trusted_dir(image_direction(s), prev, st);
#else
    return prev;
#endif
}

// Traces stroke `index` from its centre both ways along the field, a step of curve_length
// stroke lengths over the segments at a time (the forward half of the steps along the
// stroke's angle, the rest against it), stopping where the field is untrusted, the trace
// leaves the object, or the image departs from the stroke's colour by more than
// curve_threshold; writes the points in order, the last repeated to curve_points, and past the
// points of every stroke (FrameLayout::curve_buffer_bytes) the count of steps taken (every step
// is `step` long, so the ribbon's arc length to a point is its index up to that count) and the
// mask of the points its ribbon draws (drawn_points).
fn trace(stroke: Stroke, s: Sample, index: u32) {
    let n = params.curve_points;
    let m = n - 1u;
    let st = style_of(s.object);
    let step = 2.0 * stroke.half_size.x * params.curve_length / f32(m);
    let color = unpack4x8unorm(stroke.color).rgb;
    let along = vec2<f32>(cos(stroke.angle), -sin(stroke.angle));
    let nb = m / 2u;
    // The back side's points as traced (outwards); then the points in order along the stroke,
    // the forward side's written in place after the back side's and the centre.
    var back: array<vec2<f32>, MAX_CURVE_POINTS>;
    var pts: array<vec2<f32>, MAX_CURVE_POINTS>;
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
                pts[counts.x + 1u + i] = q;
            }
            counts[side] = i + 1u;
        }
    }
    for (var i = 0u; i < counts.x; i = i + 1u) {
        pts[i] = back[counts.x - 1u - i];
    }
    pts[counts.x] = s.pos;
    // The last point repeated to n.
    for (var j = counts.x + counts.y + 1u; j < n; j = j + 1u) {
        pts[j] = pts[j - 1u];
    }
    let base = index * n;
    for (var i = 0u; i < n; i = i + 1u) {
        curves[base + i] = pts[i];
    }
    // (A trace of length 0 stays at its centre: no steps.)
    let steps = select(0u, counts.x + counts.y, step > 0.0);
    curves[params.capacity * n + index] = vec2<f32>(f32(steps), f32(drawn_points(&pts, steps)));
}

// Whether every point of `pts` strictly between a and c lies within curve_tolerance pixels of
// the chord from point a to point c.
fn chord_holds(pts: ptr<function, array<vec2<f32>, MAX_CURVE_POINTS>>, a: u32, c: u32) -> bool {
    let p = (*pts)[a];
    let d = (*pts)[c] - p;
    let dd = dot(d, d);
    for (var i = a + 1u; i < c; i = i + 1u) {
        let q = (*pts)[i] - p;
        let t = select(0.0, clamp(dot(q, d) / dd, 0.0, 1.0), dd > 0.0);
        if (!(length(q - d * t) <= params.curve_tolerance)) {
            return false;
        }
    }
    return true;
}

// The points of a trace of `k` steps that its ribbon draws, as a mask (bit i: point i): the
// first, then each time the farthest point whose chord from the last one drawn passes within
// curve_tolerance pixels of the points between, up to the last (point k). Every point with a
// tolerance of 0. (Below 2^24, so the curve buffer's f32 holds it exactly.)
fn drawn_points(pts: ptr<function, array<vec2<f32>, MAX_CURVE_POINTS>>, k: u32) -> u32 {
    if (!(params.curve_tolerance > 0.0)) {
        return (2u << k) - 1u;
    }
    var mask = 1u;
    var a = 0u;
    while (a < k) {
        var c = a + 1u;
        while (c < k && chord_holds(pts, a, c + 1u)) {
            c = c + 1u;
        }
        mask = mask | (1u << c);
        a = c;
    }
    return mask;
}
