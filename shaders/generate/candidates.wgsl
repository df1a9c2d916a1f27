// Generate's candidates: where a candidate samples the G-buffer, whose it is, and the
// workgroup's keep mask; the grid's cells and the dispatch's blocks (surface.wgsl adds the
// seeds' candidates).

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
#if MAPS
    // The painted maps at the seed: density, size, opacity and colour-variance scales.
    paint: vec4<f32>,
#endif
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
#if MAPS
#if !SURFACE
    // The painted maps under the sample (the G-buffer's; 1 on an object without maps).
    s.paint = textureLoad(painted_tex, s.px, 0);
#endif
#endif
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
    return params.style;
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
#if DENSITY
    if (c.keep == 1u && !(density_draw(c.id) < cell_density(c.s))) {
        c.keep = 0u;
    }
#endif
    return c;
#endif
}

#if DENSITY
// The draw a grid cell's density test compares with its density: uniform in [0, 1), from its
// own branch of the stroke's hash chain.
fn density_draw(id: u32) -> f32 {
    return unit_float(pcg(stroke_hash(id) ^ 0x9e3779b9u));
}

// A grid cell's chance of a stroke: its style's density, times the painted density under its
// sample (MAPS).
fn cell_density(s: Sample) -> f32 {
#if MAPS
    return style_of(s.object).density * s.paint.x;
#else
    return style_of(s.object).density;
#endif
}
#endif

// This dispatch's first block in the frame's block buffers, and its number of blocks.
fn block_range() -> vec2<u32> {
#if SURFACE
    return vec2<u32>(surface.block_base, surface.num_blocks);
#elif LAYERS
    return vec2<u32>(layer.block_base, layer.num_blocks);
#else
    return vec2<u32>(0u, params.num_blocks);
#endif
}
