// The tile compositor (`--paint tiles`, an experiment of issue 26 against the indirect draw):
// the strokes Generate wrote are binned to TILE x TILE screen tiles in paint order, and each
// tile composites its strokes front to back, a lane a block of pixels, each block stopping once
// it is opaque. The picture is the paint pass's (shaders/paint.wgsl, free variant: no clip, canvas,
// impasto or curves): the same quad, brush sample (its mip level written out), edge
// antialiasing and depth test, over the same underpainting.
// See src/render/passes/tiles.rs. Entry points, in frame order:
//   tiles_args     one lane: the binning dispatches' sizes from the stroke count
//   tiles_count    a lane per stroke: how many strokes touch each tile
//   tiles_offsets  one workgroup: each tile's start in the list (exclusive prefix sum)
//   tiles_scatter  a lane per stroke: its index into every tile it touches (any order)
//   tiles_paint    a workgroup per tile: sorts its list (bitonic, in place), then composites

// Edge of a tile in pixels; a tile is one workgroup (8 beat 16 and 4 at every density measured).
const TILE: u32 = 8u;
// A pixel stops compositing once what shows through it is below half an 8-bit level.
const OPAQUE_LEFT: f32 = 0.5 / 255.0;

override DEPTH_TEST: bool = true;
override UNDERPAINTING: bool = true;

struct TileParams {
    // Tiles across and down; the list's capacity in entries.
    tiles: vec2<u32>,
    list_capacity: u32,
    _pad: u32,
}

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(0) @binding(1) var<uniform> params: TileParams;
@group(0) @binding(2) var<storage, read> strokes: array<Stroke>;
@group(0) @binding(3) var<storage, read> draw_args: DrawArgs;
// Per tile: strokes touching it (counted), then its start and its end (after the scatter).
@group(0) @binding(4) var<storage, read_write> tile_counts: array<atomic<u32>>;
@group(0) @binding(5) var<storage, read_write> tile_starts: array<u32>;
@group(0) @binding(6) var<storage, read_write> tile_ends: array<atomic<u32>>;
@group(0) @binding(7) var<storage, read_write> tile_list: array<u32>;
// The list's total entries, and whether they overflowed its capacity.
@group(0) @binding(8) var<storage, read_write> tile_status: array<u32, 2>;
@group(0) @binding(9) var gbuffer_color: texture_2d<f32>;
@group(0) @binding(10) var gbuffer_depth: texture_depth_2d;
@group(0) @binding(11) var brush_tex: texture_2d<f32>;
@group(0) @binding(12) var brush_sampler: sampler;
@group(0) @binding(13) var canvas: texture_storage_2d<rgba8unorm, write>;

// The strokes drawn (the draw's instance count).
fn stroke_count() -> u32 {
    return draw_args.instance_count;
}

// Workgroups of the binning dispatches, over two dimensions past 65,535.
const MAX_GROUPS: u32 = 65535u;

// The binning dispatches' indirect arguments (tiles_args writes them; a group of its own, since
// the dispatches that read them as arguments may not bind them).
@group(1) @binding(0) var<storage, read_write> dispatch_args: array<u32, 3>;

@compute @workgroup_size(1)
fn tiles_args() {
    let g = binning_groups();
    dispatch_args[0] = g.x;
    dispatch_args[1] = g.y;
    dispatch_args[2] = 1u;
}

// The binning dispatches' workgroups: x across, y rows of MAX_GROUPS.
fn binning_groups() -> vec2<u32> {
    let groups = (stroke_count() + WG - 1u) / WG;
    return vec2<u32>(min(groups, MAX_GROUPS), (groups + MAX_GROUPS - 1u) / MAX_GROUPS);
}

// The stroke of a binning lane (at or past the count for the last group's idle lanes).
fn binning_stroke(wid: vec3<u32>, lid: u32) -> u32 {
    return (wid.y * binning_groups().x + wid.x) * WG + lid;
}

// The tiles a stroke's quad touches: its corners' bounding box, [min, max] inclusive; empty
// (min > max) off the screen or for a stroke that is not a number.
fn stroke_tiles(s: Stroke) -> vec4<i32> {
    let c = abs(cos(s.angle));
    let sn = abs(sin(s.angle));
    let extent = vec2<f32>(c * s.half_size.x + sn * s.half_size.y, sn * s.half_size.x + c * s.half_size.y);
    let lo = s.center - extent;
    let hi = s.center + extent;
    let size = frame.viewport.xy;
    // NaN fails every comparison: such a stroke touches nothing.
    if (!(lo.x < size.x && lo.y < size.y && hi.x > 0.0 && hi.y > 0.0)) {
        return vec4<i32>(0, 0, -1, -1);
    }
    let last = vec2<i32>(params.tiles) - 1;
    let t0 = clamp(vec2<i32>(floor(lo / f32(TILE))), vec2<i32>(0), last);
    let t1 = clamp(vec2<i32>(floor(hi / f32(TILE))), vec2<i32>(0), last);
    return vec4<i32>(t0, t1);
}

@compute @workgroup_size(WG)
fn tiles_count(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let i = binning_stroke(wid, lid);
    if (i >= stroke_count()) {
        return;
    }
    let r = stroke_tiles(strokes[i]);
    for (var y = r.y; y <= r.w; y = y + 1) {
        for (var x = r.x; x <= r.z; x = x + 1) {
            atomicAdd(&tile_counts[u32(y) * params.tiles.x + u32(x)], 1u);
        }
    }
}

var<workgroup> scan_lanes: array<u32, WG>;

// One workgroup: tile_starts and tile_ends = the exclusive prefix sum of the counts, each lane
// summing a run of tiles; the list's total and its overflow into tile_status.
@compute @workgroup_size(WG)
fn tiles_offsets(@builtin(local_invocation_index) lid: u32) {
    let n = params.tiles.x * params.tiles.y;
    let per_lane = (n + WG - 1u) / WG;
    let first = min(lid * per_lane, n);
    let last = min(first + per_lane, n);
    var sum = 0u;
    for (var t = first; t < last; t = t + 1u) {
        sum = sum + atomicLoad(&tile_counts[t]);
    }
    scan_lanes[lid] = sum;
    workgroupBarrier();
    for (var offset = 1u; offset < WG; offset = offset << 1u) {
        var add = 0u;
        if (lid >= offset) {
            add = scan_lanes[lid - offset];
        }
        workgroupBarrier();
        scan_lanes[lid] = scan_lanes[lid] + add;
        workgroupBarrier();
    }
    var start = scan_lanes[lid] - sum;
    for (var t = first; t < last; t = t + 1u) {
        tile_starts[t] = start;
        atomicStore(&tile_ends[t], start);
        start = start + atomicLoad(&tile_counts[t]);
    }
    if (lid == WG - 1u) {
        tile_status[0] = scan_lanes[WG - 1u];
        tile_status[1] = select(0u, 1u, scan_lanes[WG - 1u] > params.list_capacity);
    }
}

@compute @workgroup_size(WG)
fn tiles_scatter(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let i = binning_stroke(wid, lid);
    if (i >= stroke_count()) {
        return;
    }
    let r = stroke_tiles(strokes[i]);
    for (var y = r.y; y <= r.w; y = y + 1) {
        for (var x = r.x; x <= r.z; x = x + 1) {
            let slot = atomicAdd(&tile_ends[u32(y) * params.tiles.x + u32(x)], 1u);
            if (slot < params.list_capacity) {
                tile_list[slot] = i;
            }
        }
    }
}

var<workgroup> tile_range: vec2<u32>;

// Sorts tile_list[start, start + n) ascending in place: the bitonic network whose first
// comparison of each merge mirrors its block, so every comparison is ascending and a pair
// past n (a virtual infinity) never swaps. Every lane calls it (it has barriers).
fn sort_tile(start: u32, n: u32, lid: u32) {
    var m = 1u;
    while (m < n) {
        m = m << 1u;
    }
    for (var k = 2u; k <= m; k = k << 1u) {
        for (var j = k >> 1u; j > 0u; j = j >> 1u) {
            for (var q = lid; q < m / 2u; q = q + LANES) {
                var a: u32;
                var b: u32;
                if (j == k >> 1u) {
                    let off = q % j;
                    a = (q / j) * k + off;
                    b = (q / j) * k + k - 1u - off;
                } else {
                    a = (q / j) * 2u * j + q % j;
                    b = a + j;
                }
                if (b < n) {
                    let va = tile_list[start + a];
                    let vb = tile_list[start + b];
                    if (va > vb) {
                        tile_list[start + a] = vb;
                        tile_list[start + b] = va;
                    }
                }
            }
            storageBarrier();
        }
    }
}

// paint.wgsl's stroke_depth: the stroke's depth-buffer value, pulled towards the camera.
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

// What the draw paints below the strokes: the G-buffer colour over the background by its
// coverage, stored in 8 bits as the canvas holds it.
fn underpainting(px: vec2<u32>) -> vec3<f32> {
    let bg = frame.background.rgb;
    if (!UNDERPAINTING) {
        return bg;
    }
    let g = textureLoad(gbuffer_color, px, 0);
    return round((g.rgb * g.a + bg * (1.0 - g.a)) * 255.0) / 255.0;
}

// A stroke as the compositor reads it: its quad's frame scaled so the quad is [-1, 1]^2, the
// screen derivatives of its uv, its depth-buffer value and its colour.
struct Quad {
    center: vec2<f32>,
    // corner = (dot(o, u_axis), dot(o, v_axis)), o the pixel's offset y-up.
    u_axis: vec2<f32>,
    v_axis: vec2<f32>,
    ddx: vec2<f32>,
    ddy: vec2<f32>,
    // The edge fade: 1 / fwidth(uv).
    inv_fw: vec2<f32>,
    depth: f32,
    lod: f32,
    color: vec4<f32>,
}

// paint.wgsl's stroke_vs with the quad's uv and its screen derivatives written out.
fn quad_of(s: Stroke) -> Quad {
    let along = vec2<f32>(cos(s.angle), sin(s.angle));
    let across = vec2<f32>(-along.y, along.x);
    var q: Quad;
    q.center = s.center;
    q.u_axis = along / s.half_size.x;
    q.v_axis = across / s.half_size.y;
    // d(uv)/dx and d(uv)/dy in pixels (y down; the angle is y-up).
    q.ddx = vec2<f32>(q.u_axis.x, q.v_axis.x) * 0.5;
    q.ddy = -vec2<f32>(q.u_axis.y, q.v_axis.y) * 0.5;
    q.inv_fw = 1.0 / max(abs(q.ddx) + abs(q.ddy), vec2<f32>(1e-6));
    q.depth = stroke_depth(s.depth);
    let texels = f32(textureDimensions(brush_tex, 0).x);
    // The mip level the sampler picks from these derivatives (the longer axis; a sample at a
    // level given once a stroke costs less than the sampler's per-pixel gradients).
    q.lod = 0.5 * log2(max(dot(q.ddx, q.ddx), dot(q.ddy, q.ddy)) * texels * texels);
    let c = unpack4x8unorm(s.color);
    q.color = vec4<f32>(clamp(c.rgb, vec3<f32>(0.0), vec3<f32>(1.0)), c.a);
    return q;
}

// The quad's alpha at pixel centre `p` (0 off it or behind the surface at `depth`):
// paint.wgsl's stroke_paint.
fn quad_alpha(q: Quad, p: vec2<f32>, depth: f32) -> f32 {
    let o = vec2<f32>(p.x - q.center.x, q.center.y - p.y);
    let corner = vec2<f32>(dot(o, q.u_axis), dot(o, q.v_axis));
    if (!(abs(corner.x) <= 1.0 && abs(corner.y) <= 1.0)) {
        return 0.0;
    }
    if (DEPTH_TEST && !(q.depth <= depth)) {
        return 0.0;
    }
    let uv = corner * 0.5 + 0.5;
    let coverage = textureSampleLevel(brush_tex, brush_sampler, uv, q.lod).r;
    let to_edge = min(uv, 1.0 - uv) * q.inv_fw;
    let edge = clamp(min(to_edge.x, to_edge.y), 0.0, 1.0);
    return q.color.a * coverage * edge;
}

// Each lane of a tile's workgroup paints a BLOCK x BLOCK block of its pixels (an invocation
// costs llvmpipe about 22 ns before it does anything, and each stroke it reads is a gather:
// a block shares both).
const BLOCK: u32 = 2u;
const PIXELS: u32 = BLOCK * BLOCK;
const LANES: u32 = (TILE / BLOCK) * (TILE / BLOCK);

@compute @workgroup_size(4, 4)
fn tiles_paint(
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(local_invocation_id) lid3: vec3<u32>,
    @builtin(local_invocation_index) lid: u32,
) {
    let tile = wid.y * params.tiles.x + wid.x;
    if (lid == 0u) {
        let start = tile_starts[tile];
        let end = min(atomicLoad(&tile_ends[tile]), params.list_capacity);
        tile_range = vec2<u32>(start, end - min(start, end));
    }
    let range = workgroupUniformLoad(&tile_range);
    sort_tile(range.x, range.y, lid);

    let base = wid.xy * TILE + lid3.xy * BLOCK;
    let size = vec2<u32>(frame.viewport.xy);
    // The block's pixel centres, x fastest, and the depth under each (1 without the test);
    // what the strokes above let through (0 off the image) and the colour they gave.
    var p: array<vec2<f32>, PIXELS>;
    var depth: array<f32, PIXELS>;
    var through: array<f32, PIXELS>;
    var rgb: array<vec3<f32>, PIXELS>;
    for (var k = 0u; k < PIXELS; k = k + 1u) {
        let px = base + vec2<u32>(k % BLOCK, k / BLOCK);
        p[k] = vec2<f32>(px) + 0.5;
        depth[k] = 1.0;
        through[k] = select(0.0, 1.0, all(px < size));
        if (DEPTH_TEST && all(px < size)) {
            depth[k] = textureLoad(gbuffer_depth, px, 0);
        }
    }
    // Front to back, until the whole block is opaque.
    var left = 1.0;
    for (var i = range.y; i > 0u && left >= OPAQUE_LEFT; i = i - 1u) {
        let q = quad_of(strokes[tile_list[range.x + i - 1u]]);
        left = 0.0;
        for (var k = 0u; k < PIXELS; k = k + 1u) {
            let a = quad_alpha(q, p[k], depth[k]);
            rgb[k] = rgb[k] + through[k] * a * q.color.rgb;
            through[k] = through[k] * (1.0 - a);
            left = max(left, through[k]);
        }
    }
    let bad = tile_status[1] != 0u;
    for (var k = 0u; k < PIXELS; k = k + 1u) {
        let px = base + vec2<u32>(k % BLOCK, k / BLOCK);
        if (all(px < size)) {
            var c = rgb[k] + through[k] * underpainting(px);
            if (bad) {
                // The list overflowed: magenta, never a silently wrong picture.
                c = vec3<f32>(1.0, 0.0, 1.0);
            }
            textureStore(canvas, px, vec4<f32>(c, 1.0));
        }
    }
}
