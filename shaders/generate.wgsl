// Generate: one invocation per grid cell. `count` counts the cells whose jittered sample lies on
// the object, per block of WG cells; after compact.wgsl has turned those counts into offsets,
// `emit` builds each surviving stroke and writes it at its order-preserving index.
// See src/passes/generate.rs; the CPU twin is src/cpu/generate.rs.

@group(0) @binding(0) var<uniform> params: StrokeParams;
@group(0) @binding(1) var color_tex: texture_2d<f32>;
@group(0) @binding(2) var direction_tex: texture_2d<f32>;
@group(0) @binding(3) var depth_tex: texture_depth_2d;
@group(0) @binding(4) var<storage, read_write> block_counts: array<u32>;
@group(0) @binding(5) var<storage, read> block_offsets: array<u32>;
@group(0) @binding(6) var<storage, read_write> strokes: array<Stroke>;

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

// The pixel a cell samples: its origin plus an integer jitter, uniform over the part of the cell
// inside the image (the last column and row of cells may be cut by the image edge).
fn sample_pixel(id: u32, h: u32) -> vec2<u32> {
    let origin = vec2<u32>(id % params.grid_w, id / params.grid_w) * params.cell;
    let span = min(vec2<u32>(params.cell), vec2<u32>(params.width, params.height) - origin);
    let h1 = pcg(h);
    let h2 = pcg(h1);
    return origin + vec2<u32>(h1 % span.x, h2 % span.y);
}

// Background rejection: a stroke lives iff the pixel under its centre is covered by the object.
fn covered(px: vec2<u32>) -> bool {
    return textureLoad(color_tex, px, 0).a > 0.5;
}

fn linear_depth(d: f32) -> f32 {
    return params.near * params.far / (params.far - d * (params.far - params.near));
}

fn make_stroke(id: u32, h: u32, px: vec2<u32>) -> Stroke {
    let h3 = pcg(pcg(pcg(h)));
    let h4 = pcg(h3);
    let h5 = pcg(h4);
    let h6 = pcg(h5);
    let h7 = pcg(h6);
    let h8 = pcg(h7);

    let texel = textureLoad(color_tex, px, 0);
    let doubled = textureLoad(direction_tex, px, 0).xy;
    // A depth outside [near, far] (or NaN, or a negative from an infinite depth) is clamped,
    // with NaN and non-positive values read as the far plane.
    let z_raw = linear_depth(textureLoad(depth_tex, px, 0));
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

    // Orientation: the direction field where it is trusted, else the fallback angle. A vector
    // longer than MAX_DIRECTION_SQ cannot come from a G-buffer (confidence <= 1): Inf, as NaN,
    // counts as untrusted.
    let conf_sq = dot(doubled, doubled);
    var angle: f32;
    if (conf_sq >= params.conf_min_sq && conf_sq <= MAX_DIRECTION_SQ) {
        let conf = min(sqrt(conf_sq), 1.0);
        angle = 0.5 * atan2(doubled.y, doubled.x) + params.angle_var * signed_float(h3) * (1.0 - conf);
    } else {
        angle = params.fallback_angle + params.angle_var * signed_float(h3);
    }

    let len = params.length_px * scale * max(1.0 + params.size_var * signed_float(h4), 0.1);
    let wid = len * params.width_ratio * max(1.0 + params.size_var * signed_float(h5), 0.1);

    let jitter = vec3<f32>(signed_float(h6), signed_float(h7), signed_float(h8)) * params.color_var;
    let rgb = clamp(texel.rgb + jitter, vec3<f32>(0.0), vec3<f32>(1.0));

    var s: Stroke;
    s.center = vec2<f32>(f32(px.x) + 0.5, f32(px.y) + 0.5);
    s.half_size = vec2<f32>(0.5 * len, 0.5 * wid);
    s.angle = angle;
    s.depth = z;
    s.color = pack4x8unorm(vec4<f32>(rgb, 1.0));
    s.id = id;
    return s;
}

// 1 where the cell `id` yields a stroke, else 0 (also for the padding past the last cell).
fn keep_flag(id: u32) -> u32 {
    if (id >= params.candidates) {
        return 0u;
    }
    return select(0u, 1u, covered(sample_pixel(id, stroke_hash(id))));
}

@compute @workgroup_size(WG)
fn count(
    @builtin(local_invocation_index) lane: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) groups: vec3<u32>,
) {
    let block = wid.x + wid.y * groups.x;
    let total = keep_prefix(lane, keep_flag(block * WG + lane)).y;
    if (lane == 0u && block < params.num_blocks) {
        block_counts[block] = total;
    }
}

@compute @workgroup_size(WG)
fn emit(
    @builtin(local_invocation_index) lane: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) groups: vec3<u32>,
) {
    let block = wid.x + wid.y * groups.x;
    let id = block * WG + lane;
    let keep = keep_flag(id);
    let local = keep_prefix(lane, keep).x;
    if (keep == 1u && block < params.num_blocks) {
        let index = block_offsets[block] + local;
        if (index < params.capacity) {
            let h = stroke_hash(id);
            strokes[index] = make_stroke(id, h, sample_pixel(id, h));
        }
    }
}
