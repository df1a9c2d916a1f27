// Generate's surface anchor (SURFACE): candidates from the object's surface seeds, projected
// with the mesh's current pose and kept by rank, coverage and depth; their colour read
// bilinearly at the seed's sub-pixel position.

@group(0) @binding(7) var<storage, read> seeds: array<Seed>;
// The mesh's Vertex records (10 floats: position, normal, direction) and triangle indices.
@group(0) @binding(8) var<storage, read> vertices: array<f32>;
@group(0) @binding(9) var<storage, read> indices: array<u32>;
@group(0) @binding(10) var<uniform> surface: SurfaceParams;
// The dispatch's run table (src/frame/cull.rs): surface.run_count runs [first thread, first
// seed], threads ascending (a run's threads take consecutive seeds of one cluster), then for
// each workgroup the span [first run, one past its last] its threads fall in.
@group(0) @binding(17) var<storage, read> runs: array<vec2<u32>>;
#if MAPS
// The painted maps at each of the object's seeds (surface.maps == 1; any buffer otherwise):
// its vertices' interpolated, times its texture maps at the seed's UV (made with the seeds,
// src/scene/mesh/painted.rs seed_maps).
@group(0) @binding(18) var<storage, read> maps: array<vec4<f32>>;

fn seed_paint(index: u32) -> vec4<f32> {
    if (surface.maps == 0u) {
        return vec4<f32>(1.0);
    }
    return maps[index];
}
#endif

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
#if MAPS
    c.s.paint = seed_paint(index);
#endif
    // The projection's derivative at the seed carries the triangle's edges to pixels (quotient
    // rule of the perspective divide): twice the screen area, against twice the mesh area.
    let e1 = surface.mvp * vec4<f32>(b - a, 0.0);
    let e2 = surface.mvp * vec4<f32>(d - a, 0.0);
    let k = 0.5 * size / (clip.w * clip.w);
    let s1 = (e1.xy * clip.w - clip.xy * e1.w) * k;
    let s2 = (e2.xy * clip.w - clip.xy * e2.w) * k;
    let det = s1.x * s2.y - s1.y * s2.x;
    // Twice the mesh area times the density, the edges scaled by a power of two first: the
    // same product in any unit, neither overflowing nor underflowing f32.
    let es = surface.edge_scale;
    let area_density = length(cross((b - a) * es, (d - a) * es)) * (surface.density / (es * es));
#if MAPS
    // A painted density scales the rank threshold, as the style's density does.
    let keep_below = abs(det) / area_density * surface.inv_cell_sq * c.s.paint.x;
#else
    let keep_below = abs(det) / area_density * surface.inv_cell_sq;
#endif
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
