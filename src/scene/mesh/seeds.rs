//! Surface seeds: points on a mesh stored as (triangle, barycentric coordinates), so a moving or
//! deforming mesh carries them, each with a **rank** in [0, 1) for level of detail.
//!
//! - **Area-weighted, stratified**: seed `i` takes the triangle under `(i + u_i) / n` of the
//!   cumulative area (one sample per equal-area stratum, in triangle order), and a uniform point
//!   in it. Zero-area triangles have a zero stratum and get no seeds.
//! - **Progressive rank** (hierarchical dart throwing): seeds are visited in a random order,
//!   and each takes the coarsest level `L` of a hierarchy of 3D grids (cell edge shrinking by
//!   sqrt(2) per level, so a level about doubles the seeds placed) whose cell around it holds no
//!   seed yet and where no seed already placed lies nearer than 0.7 of the level's cell edge.
//!   Ranks order seeds by level, then by the random order: every prefix by rank is all of the
//!   coarser levels (a Poisson-disk set at the last one's spacing) plus a random part of the
//!   next, itself at most about as many seeds again. The unit test measures the nearest-neighbour
//!   distance's coefficient of variation of prefixes against plain random sampling (on a sphere:
//!   0.12 and 0.18 for 250 and 1,000 of 4,000 seeds, random 0.54 and 0.51; the grid cells alone,
//!   halving, gave 0.36 and 0.34), and `painterly bench anchors` what it does to coverage.
//!   The seeds no level places (the crowded quarter or so of the random points) come last, in
//!   random order.
//! - **Deterministic**: a function of the mesh, the count and the seed only.
//!
//! - **Clusters and rank bands**: a cluster is a leaf of a median split of the seeds by
//!   position and normal, with a bounding sphere of its points and a cone of its triangles'
//!   normals, from which a frame bounds the rank any of its seeds can be kept with
//!   ([`crate::frame::cull`]), so Generate runs over each cluster's keepable seeds instead of the
//!   whole mesh's. The seeds are stored by rank band (octaves of rank: [0.5, 1), [0.25, 0.5),
//!   ..., coarsest first), then cluster, then rank: a cluster's keepable seeds are a prefix of
//!   each of its spans, and the draw order (seed order) still paints coarse to fine, band by
//!   band. (Cluster by cluster instead, a 1-degree turn of the knot measured 1.05 levels of
//!   difference against 0.95 in rank order: the order strokes are blended in shows.)
//!
//! Sample elimination (Yuksel 2015) spreads a prefix more evenly still, at the cost of a kd-tree
//! and a heap over all samples; this is a few hash-map probes per seed and level.

use glam::Vec3;

use crate::hash::{pcg, unit_float};

/// One seed, 16 bytes: mirrored by `Seed` in `shaders/shared.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Seed {
    /// Barycentric weights of the triangle's second and third vertex (the first has
    /// `1 - b1 - b2`).
    pub bary: [f32; 2],
    /// The triangle (index into the mesh's triangles).
    pub triangle: u32,
    /// Level-of-detail rank in [0, 1): a frame keeps the seeds whose rank is below its target.
    pub rank: f32,
}

/// Why a mesh has no seeds.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SeedError {
    /// Every triangle has zero (or non-finite) area.
    #[error(
        "the mesh has no area: every triangle is degenerate, so no stroke can sit on its surface"
    )]
    NoArea,
}

/// Most clusters a mesh's seeds are split into.
pub const MAX_CLUSTERS: usize = 1024;
/// How close two seeds of one level may be, in that level's cell edges.
const SPACING: f32 = 0.7;

/// Seeds a level tries per cell of its grid, at most.
const TRIES: f64 = 16.0;

/// Fewest seeds a cluster is made for (a smaller set gets fewer clusters).
pub const CLUSTER_SEEDS: usize = 256;

/// The clusters `n` seeds are split into: the largest power of two up to [`MAX_CLUSTERS`]
/// that leaves [`CLUSTER_SEEDS`] seeds or more to each (one for fewer seeds).
pub fn cluster_count(n: usize) -> usize {
    1 << (n / CLUSTER_SEEDS).clamp(1, MAX_CLUSTERS).ilog2()
}

/// Rank bands the seeds are stored by: band 0 holds ranks below 2^-(RANK_BANDS - 1), band
/// `k > 0` ranks in [2^(k - RANK_BANDS), 2^(k + 1 - RANK_BANDS)).
pub const RANK_BANDS: usize = 16;

/// The rank band of `rank` (see [`RANK_BANDS`]).
pub fn rank_band(rank: f32) -> usize {
    if rank > 0.0 {
        (rank.log2().floor() as i32 + RANK_BANDS as i32).clamp(0, RANK_BANDS as i32 - 1) as usize
    } else {
        0
    }
}

/// Seeds close together on the surface, with bounds a frame culls them by.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cluster {
    /// Its seeds of each rank band: `[first, one past the last]` in [`SeedSet::seeds`], rank
    /// ascending within a span.
    pub spans: [[u32; 2]; RANK_BANDS],
    /// Centre of a sphere holding its seeds' points (object space).
    pub center: Vec3,
    /// That sphere's radius.
    pub radius: f32,
    /// Unit axis of a cone holding its seeds' triangles' unit normals (either winding).
    pub axis: Vec3,
    /// Cosine of that cone's half-angle: every normal `n` has `n . axis >= cos_spread` (-1: no
    /// cone).
    pub cos_spread: f32,
}

/// A mesh's seeds, by rank band, then cluster, then rank.
#[derive(Clone, Debug, PartialEq)]
pub struct SeedSet {
    /// The seeds.
    pub seeds: Vec<Seed>,
    /// The clusters; their spans cover every seed once.
    pub clusters: Vec<Cluster>,
    /// The mesh's surface area (object space).
    pub area: f64,
}

impl SeedSet {
    /// Seeds per unit of object-space area.
    pub fn density(&self) -> f64 {
        self.seeds.len() as f64 / self.area
    }
}

/// The cross product of a triangle's edges `b - a` and `c - a`, both first scaled by the power
/// of two that brings the larger coordinate near 1, and that scale squared. A power of two
/// changes no rounding, so `cross / scale²` is the plain f32 product wherever that is finite;
/// and in a model's own units (edges of 1e-16 or 1e16) the scaled product neither underflows
/// nor overflows where the plain one does.
fn edge_cross(a: Vec3, b: Vec3, c: Vec3) -> (Vec3, f32) {
    let (u, v) = (b - a, c - a);
    let m = u.abs().max_element().max(v.abs().max_element());
    if !(m.is_finite() && m > 0.0) {
        return (u.cross(v), 1.0);
    }
    let s = (-m.log2().round()).exp2();
    ((u * s).cross(v * s), s * s)
}

/// `n` seeds on the triangles `indices` of `positions`, from `seed`.
pub fn seeds(positions: &[Vec3], indices: &[u32], n: u32, seed: u32) -> Result<SeedSet, SeedError> {
    let tri = |t: usize| {
        let v = |k: usize| positions[indices[3 * t + k] as usize];
        (v(0), v(1), v(2))
    };
    let triangles = indices.len() / 3;
    // Cumulative area; degenerate or non-finite triangles add nothing.
    let mut cumulative = Vec::with_capacity(triangles);
    let mut total = 0.0f64;
    for t in 0..triangles {
        let (a, b, c) = tri(t);
        let (cross, s2) = edge_cross(a, b, c);
        let area = 0.5 * (cross.length() / s2) as f64;
        if area.is_finite() {
            total += area;
        }
        cumulative.push(total);
    }
    if total.is_nan() || total <= 0.0 || n == 0 {
        return Err(SeedError::NoArea);
    }
    let base = pcg(seed ^ 0x5eed_5eed);
    let unranked: Vec<Seed> = (0..n)
        .map(|i| {
            let h = pcg(i.wrapping_add(base));
            let (h1, h2, h3) = (pcg(h), pcg(pcg(h)), pcg(pcg(pcg(h))));
            let target = (i as f64 + unit_float(h1) as f64) / n as f64 * total;
            // The first triangle whose cumulative area passes the target (never a zero-area one:
            // its cumulative value equals its predecessor's).
            let t = cumulative
                .partition_point(|&c| c <= target)
                .min(triangles - 1);
            // Uniform in the triangle: b1 = sqrt(r1) (1 - r2), b2 = sqrt(r1) r2.
            let (r1, r2) = (unit_float(h2).sqrt(), unit_float(h3));
            Seed {
                triangle: t as u32,
                bary: [r1 * (1.0 - r2), r1 * r2],
                rank: 0.0,
            }
        })
        .collect();
    let points: Vec<Vec3> = unranked
        .iter()
        .map(|s| {
            let (a, b, c) = tri(s.triangle as usize);
            a * (1.0 - s.bary[0] - s.bary[1]) + b * s.bary[0] + c * s.bary[1]
        })
        .collect();
    let levels = rank_levels(&points, total, base);
    // Rank order: level, then the random visiting order.
    let order_key = |i: usize| (levels[i], pcg(i as u32 ^ base));
    let mut by_rank: Vec<usize> = (0..unranked.len()).collect();
    by_rank.sort_by_cached_key(|&i| order_key(i));
    let mut ranked: Vec<Seed> = unranked.clone();
    for (r, &i) in by_rank.iter().enumerate() {
        ranked[i].rank = (r as f64 / n as f64) as f32;
    }
    let normals: Vec<Vec3> = unranked
        .iter()
        .map(|s| {
            let (a, b, c) = tri(s.triangle as usize);
            edge_cross(a, b, c).0.normalize_or_zero()
        })
        .collect();
    let (seeds, clusters) = cluster(&ranked, &points, &normals);
    Ok(SeedSet {
        seeds,
        clusters,
        area: total,
    })
}

/// The seeds reordered by rank band, cluster and rank, and the clusters (with their spans): the
/// leaves of a median split on position and normal (the normal weighted by a quarter of the
/// points' extent, so that a leaf is a patch of similar facing), as many as a power of two up
/// to [`MAX_CLUSTERS`] allows with [`CLUSTER_SEEDS`] seeds each.
fn cluster(seeds: &[Seed], points: &[Vec3], normals: &[Vec3]) -> (Vec<Seed>, Vec<Cluster>) {
    let n = seeds.len();
    let leaves = cluster_count(n);
    let extent = super::Bounds::of(points).diagonal();
    let w = 0.25 * extent;
    let key = |i: usize, axis: usize| -> f32 {
        if axis < 3 {
            points[i][axis]
        } else {
            normals[i][axis - 3] * w
        }
    };
    let mut order: Vec<usize> = (0..n).collect();
    // Split every range at its median along its widest of the six axes until there are
    // `leaves`: depth-first, the two halves of the first splits on threads of their own (the
    // leaves come out in the same order either way).
    let depth = leaves.trailing_zeros();
    let threads = std::thread::available_parallelism().map_or(1, |p| p.get());
    let mut ranges = Vec::with_capacity(leaves);
    split(&mut order, 0, depth, threads, &key, &mut ranges);
    let mut leaf = vec![0u32; n];
    let mut clusters = Vec::with_capacity(ranges.len());
    for (c, &(lo, hi)) in ranges.iter().enumerate() {
        let part = &order[lo..hi];
        for &i in part {
            leaf[i] = c as u32;
        }
        let bounds = super::Bounds::of(&part.iter().map(|&i| points[i]).collect::<Vec<_>>());
        let center = bounds.center();
        let radius = part
            .iter()
            .map(|&i| points[i].distance(center))
            .fold(0.0f32, f32::max);
        let mean: Vec3 = part.iter().map(|&i| normals[i]).sum();
        let axis = mean.normalize_or_zero();
        let cos_spread = if axis == Vec3::ZERO {
            -1.0
        } else {
            part.iter()
                .map(|&i| normals[i].dot(axis))
                .fold(1.0f32, f32::min)
        };
        clusters.push(Cluster {
            spans: [[0, 0]; RANK_BANDS],
            center,
            radius,
            axis,
            cos_spread,
        });
    }
    // Band, then cluster, then rank; each (band, cluster) a span. (A rank is in [0, 1), where
    // the bits order as the values.)
    let mut by_band: Vec<usize> = (0..n).collect();
    by_band.sort_by_cached_key(|&i| (rank_band(seeds[i].rank), leaf[i], seeds[i].rank.to_bits()));
    let out: Vec<Seed> = by_band.iter().map(|&i| seeds[i]).collect();
    let mut k = 0;
    for band in 0..RANK_BANDS {
        for (c, cluster) in clusters.iter_mut().enumerate() {
            let start = k;
            while k < n && rank_band(out[k].rank) == band && leaf[by_band[k]] == c as u32 {
                k += 1;
            }
            cluster.spans[band] = [start as u32, k as u32];
        }
    }
    (out, clusters)
}

/// Splits `part` (the seeds from `offset` on) at its median along its widest axis, `depth`
/// times over, and appends the leaves' ranges in order; with `threads` > 1 the halves split
/// at once.
fn split(
    part: &mut [usize],
    offset: usize,
    depth: u32,
    threads: usize,
    key: &(impl Fn(usize, usize) -> f32 + Sync),
    out: &mut Vec<(usize, usize)>,
) {
    if depth == 0 {
        out.push((offset, offset + part.len()));
        return;
    }
    let spread: [f32; 6] = std::array::from_fn(|axis| {
        let (mn, mx) = part.iter().fold((f32::MAX, f32::MIN), |(a, b), &i| {
            let k = key(i, axis);
            (a.min(k), b.max(k))
        });
        mx - mn
    });
    let axis = (0..6)
        .max_by(|&a, &b| spread[a].total_cmp(&spread[b]))
        .unwrap_or(0);
    let mid = part.len() / 2;
    if mid > 0 {
        part.select_nth_unstable_by(mid, |&a, &b| {
            key(a, axis).total_cmp(&key(b, axis)).then(a.cmp(&b))
        });
    }
    let (low, high) = part.split_at_mut(mid);
    if threads > 1 && low.len() > 4096 {
        let mut right = Vec::new();
        std::thread::scope(|s| {
            s.spawn(|| split(high, offset + mid, depth - 1, threads / 2, key, &mut right));
            split(low, offset, depth - 1, threads - threads / 2, key, out);
        });
        out.append(&mut right);
    } else {
        split(low, offset, depth - 1, 1, key, out);
        split(high, offset + mid, depth - 1, 1, key, out);
    }
}

/// Each point's level in the hierarchy of levels (see the module comment).
fn rank_levels(points: &[Vec3], area: f64, base: u32) -> Vec<u32> {
    let n = points.len();
    // Level 0: cells of edge sqrt(area), about one per unit of the surface's extent; each level
    // the edge shrinks by sqrt(2), so a level about doubles the seeds placed; at the finest,
    // cells are well under the seeds' mean spacing.
    let finest = ((n as f64).log2().ceil() as u32 + 2).min(50);
    let edge0 = area.sqrt() as f32;
    let edge = |level: u32| edge0 * (-0.5 * level as f32).exp2();
    let mut levels = vec![u32::MAX; n];
    let mut visit: Vec<usize> = (0..n).collect();
    visit.sort_by_cached_key(|&i| pcg(i as u32 ^ base));
    // floor() without a libm call (the cast saturates: a coordinate past i32 only makes cells
    // collide, as the key's wrapping does).
    let floor = |v: f32| {
        let t = v as i32;
        (t - i32::from(v < t as f32)) as i64
    };
    let cell = |p: Vec3, inv: f32| {
        let q = p * inv;
        [floor(q.x), floor(q.y), floor(q.z)]
    };
    // 21 bits per axis, wrapping: two cells that collide only cost evenness, not correctness.
    let pack = |c: [i64; 3]| -> u64 {
        let w = |v: i64| (v as u64) & 0x1f_ffff;
        w(c[0]) | (w(c[1]) << 21) | (w(c[2]) << 42)
    };
    let key = |p: Vec3, inv: f32| pack(cell(p, inv));
    let hasher = std::hash::BuildHasherDefault::<CellHasher>::default();
    // The seeds placed so far by their cell of the level being placed: the first in each cell,
    // then a list through `next` (a cell of a finer grid can hold more than one coarser seed).
    let mut head = std::collections::HashMap::with_capacity_and_hasher(n, hasher);
    let mut next = vec![u32::MAX; n];
    for level in 0..=finest {
        let inv = 1.0 / edge(level);
        head.clear();
        for (i, &l) in levels.iter().enumerate() {
            if l < level {
                next[i] = head
                    .insert(key(points[i], inv), i as u32)
                    .unwrap_or(u32::MAX);
            }
        }
        // A seed takes this level where its cell is empty and no placed seed is nearer than
        // `SPACING` cell edges (cells alone let two seeds meet across a cell boundary). A
        // coarse level has few cells: the first unplaced seeds of the random visiting order,
        // `TRIES` per cell, fill it about as well as all of them would.
        let reach = SPACING * edge(level);
        let tries = (TRIES * area / (edge(level) as f64).powi(2)).min(n as f64) as usize;
        visit.retain(|&i| levels[i] == u32::MAX);
        for &i in &visit[..tries.min(visit.len())] {
            let p = points[i];
            let own = key(p, inv);
            if head.contains_key(&own) {
                continue;
            }
            // The cells the ball of radius `reach` reaches: two or three a side.
            let lo = cell(p - Vec3::splat(reach), inv);
            let hi = cell(p + Vec3::splat(reach), inv);
            let crowded = (lo[0]..=hi[0]).any(|x| {
                (lo[1]..=hi[1]).any(|y| {
                    (lo[2]..=hi[2]).any(|z| {
                        let mut j = head.get(&pack([x, y, z])).copied().unwrap_or(u32::MAX);
                        while j != u32::MAX {
                            if points[j as usize].distance_squared(p) < reach * reach {
                                return true;
                            }
                            j = next[j as usize];
                        }
                        false
                    })
                })
            });
            if !crowded {
                levels[i] = level;
                head.insert(own, i as u32);
                next[i] = u32::MAX;
            }
        }
    }
    for l in &mut levels {
        *l = (*l).min(finest + 1);
    }
    levels
}

/// A multiplicative hash for packed cell keys (the keys are already well mixed per axis).
#[derive(Default)]
struct CellHasher(u64);

impl std::hash::Hasher for CellHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ b as u64).wrapping_mul(0x100_0000_01b3);
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (v ^ (v >> 29)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        self.0 ^= self.0 >> 32;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::mesh::shapes::uv_sphere;

    fn nearest_cv(points: &[Vec3]) -> f64 {
        // Brute force: the sets here are small.
        let d: Vec<f64> = points
            .iter()
            .enumerate()
            .map(|(i, p)| {
                points
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| j != i)
                    .map(|(_, q)| (*p - *q).length() as f64)
                    .fold(f64::INFINITY, f64::min)
            })
            .collect();
        let mean = d.iter().sum::<f64>() / d.len() as f64;
        let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / d.len() as f64;
        var.sqrt() / mean
    }

    fn point(m: &crate::scene::mesh::Mesh, s: &Seed) -> Vec3 {
        let v = |k: usize| m.positions[m.indices[3 * s.triangle as usize + k] as usize];
        v(0) * (1.0 - s.bary[0] - s.bary[1]) + v(1) * s.bary[0] + v(2) * s.bary[1]
    }

    #[test]
    fn every_prefix_is_evenly_spread() {
        let m = uv_sphere(64, 32);
        let set = seeds(&m.positions, &m.indices, 4000, 7).unwrap();
        assert_eq!(set.seeds.len(), 4000);
        let mut by_rank = set.seeds.clone();
        by_rank.sort_by(|a, b| a.rank.total_cmp(&b.rank));
        assert!(by_rank.windows(2).all(|w| w[0].rank < w[1].rank));
        // Plain random sampling of the same surface for comparison: area-weighted, uniform in
        // each triangle, independent points (no strata, no ranks).
        let areas: Vec<f32> = m
            .indices
            .chunks_exact(3)
            .map(|t| {
                let v = |k: usize| m.positions[t[k] as usize];
                0.5 * (v(1) - v(0)).cross(v(2) - v(0)).length()
            })
            .collect();
        let total: f32 = areas.iter().sum();
        let random_point = |i: u32| {
            let h = pcg(i ^ 0xabcd);
            let mut target = unit_float(h) * total;
            let t = areas
                .iter()
                .position(|&a| {
                    target -= a;
                    target < 0.0
                })
                .unwrap_or(areas.len() - 1);
            let (r1, r2) = (unit_float(pcg(h)).sqrt(), unit_float(pcg(pcg(h))));
            point(
                &m,
                &Seed {
                    triangle: t as u32,
                    bary: [r1 * (1.0 - r2), r1 * r2],
                    rank: 0.0,
                },
            )
        };
        // Prefixes of every size, not only where a level ends; past the last level (the whole
        // set here) the random remainder brings it towards random sampling.
        for (k, within) in [
            (250, 0.4),
            (600, 0.5),
            (1000, 0.5),
            (1700, 0.6),
            (4000, 0.9),
        ] {
            let ours: Vec<Vec3> = by_rank[..k].iter().map(|s| point(&m, s)).collect();
            let theirs: Vec<Vec3> = (0..k as u32).map(random_point).collect();
            let (a, b) = (nearest_cv(&ours), nearest_cv(&theirs));
            eprintln!("prefix {k}: nearest-neighbour CV {a:.3} (random {b:.3})");
            assert!(a < within * b, "prefix {k}: CV {a:.3} vs random {b:.3}");
        }
    }

    #[test]
    fn seeds_are_area_weighted_and_deterministic() {
        // Two triangles, one three times the other's area: a quarter of the seeds on the first.
        let positions = [
            Vec3::ZERO,
            Vec3::X,
            Vec3::Y,
            Vec3::new(10.0, 0.0, 0.0),
            Vec3::new(13.0, 0.0, 0.0),
            Vec3::new(10.0, 1.0, 0.0),
        ];
        let indices = [0, 1, 2, 3, 4, 5];
        let set = seeds(&positions, &indices, 1000, 1).unwrap();
        let first = set.seeds.iter().filter(|s| s.triangle == 0).count();
        assert!((first as i32 - 250).abs() <= 1, "{first}");
        assert!(set.seeds.iter().all(|s| {
            let [b1, b2] = s.bary;
            b1 >= 0.0 && b2 >= 0.0 && b1 + b2 <= 1.0 && s.rank >= 0.0 && s.rank < 1.0
        }));
        assert_eq!(set, seeds(&positions, &indices, 1000, 1).unwrap());
        assert_ne!(set, seeds(&positions, &indices, 1000, 2).unwrap());
    }

    #[test]
    fn clusters_cover_the_seeds_and_bound_their_points_and_normals() {
        let m = uv_sphere(64, 32);
        let set = seeds(&m.positions, &m.indices, 20_000, 5).unwrap();
        // 20,000 / 256 = 78 clusters at most, a power of two: 64.
        assert_eq!(set.clusters.len(), 64);
        // The spans tile the seeds in order: band by band, cluster by cluster.
        let mut next = 0;
        for band in 0..RANK_BANDS {
            for c in &set.clusters {
                assert_eq!(c.spans[band][0], next);
                next = c.spans[band][1];
            }
        }
        assert_eq!(next, 20_000);
        let mut widest = 1.0f32;
        for c in &set.clusters {
            let size: u32 = c.spans.iter().map(|s| s[1] - s[0]).sum();
            assert!((312..=313).contains(&size), "{size}");
            for (band, span) in c.spans.iter().enumerate() {
                let run = &set.seeds[span[0] as usize..span[1] as usize];
                assert!(run.windows(2).all(|w| w[0].rank < w[1].rank));
                for s in run {
                    assert_eq!(rank_band(s.rank), band);
                    assert!(point(&m, s).distance(c.center) <= c.radius * (1.0 + 1e-6));
                    let t = s.triangle as usize * 3;
                    let v = |k: usize| m.positions[m.indices[t + k] as usize];
                    let n = (v(1) - v(0)).cross(v(2) - v(0)).normalize();
                    assert!(n.dot(c.axis) >= c.cos_spread - 1e-6);
                }
            }
            widest = widest.min(c.cos_spread);
        }
        // A sphere's patches of 1/64 of its area face within about 30 degrees of their axis.
        assert!(widest > 0.8, "widest cone cos {widest}");
        // Every seed is in exactly one span: the ranks are those of a plain ranking.
        let mut ranks: Vec<f32> = set.seeds.iter().map(|s| s.rank).collect();
        ranks.sort_by(f32::total_cmp);
        assert!(
            ranks
                .iter()
                .enumerate()
                .all(|(i, &r)| r == (i as f64 / 20_000.0) as f32)
        );
        assert_eq!(
            (rank_band(0.0), rank_band(0.75), rank_band(0.3)),
            (0, 15, 14)
        );
        assert_eq!(rank_band(1e-9), 0);
    }

    #[test]
    fn degenerate_triangles_get_no_seeds_and_no_area_is_an_error() {
        let positions = [
            Vec3::ZERO,
            Vec3::X,
            Vec3::Y,
            Vec3::new(5.0, 5.0, 5.0),
            Vec3::new(f32::NAN, 0.0, 0.0),
        ];
        // A needle (collinear), a zero-area point triangle, a NaN one and a good one.
        let indices = [0, 1, 1, 3, 3, 3, 4, 0, 1, 0, 1, 2];
        let set = seeds(&positions, &indices, 500, 3).unwrap();
        assert!(
            set.seeds.iter().all(|s| s.triangle == 3),
            "seeds on degenerate triangles"
        );
        assert!(
            set.seeds
                .iter()
                .all(|s| s.bary.iter().all(|b| b.is_finite()))
        );
        assert_eq!(
            seeds(&positions, &indices[..9], 500, 3),
            Err(SeedError::NoArea)
        );
    }
}
