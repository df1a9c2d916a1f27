//! Which of an object's surface seeds a frame's Generate runs over: for each seed cluster (see
//! [`crate::scene::mesh::seeds`]) the largest rank any of its seeds can be kept with in this
//! view, and from it the prefix of each of the cluster's spans (one per rank band, rank
//! ascending within one) as a **run** of threads. Generate looks a thread's seed up in the run table (`seed_index` in
//! `shaders/generate/surface.wgsl`, `cpu::surface::seed_index` on the CPU): the runs, then for each
//! workgroup the span of runs its threads fall in, so a thread searches one or two runs, not
//! all of them. A seed keeps its id, its place in the draw order and its look whichever runs
//! a view dispatches.
//!
//! The bound is conservative, not a guess: Generate keeps a seed below `screen area / (mesh area
//! x density x cell^2)`, and a triangle's area on screen per unit of mesh area at a view-space
//! point `P` (depth `Z`) is `a fx fy |n . P| / Z^3` (`a` the transform's area scale, at most the
//! square of its largest axis scale; `n` the unit normal in view space; `fx`, `fy` the focal
//! lengths in pixels). Over the cluster's bounding sphere and normal cone that is at most
//! `s^2 fx fy (|C| + r) cos_max / max(Z_C - r, near)^3`, where `cos_max` is the largest
//! `|cos|` between a normal of the cone and a ray to a point of the sphere. A cluster wholly
//! outside a frustum plane runs no seed at all. A skinned mesh's clusters move with its pose, so
//! there each cluster takes the object-wide bound
//! ([`surface_rank_bound`]) instead.

use glam::{Mat3, Mat4, Vec3};

use crate::scene::mesh::seeds::{Cluster, Seed};

/// What bounds a cluster's ranks in one view.
#[derive(Clone, Copy, Debug)]
pub struct ClusterView {
    /// Object to view space.
    pub view_model: Mat4,
    /// View to clip space.
    pub projection: Mat4,
    /// The near plane's distance.
    pub near: f32,
    /// The frame's size in pixels.
    pub size: (u32, u32),
    /// The dispatch's cell edge (its target density is 1 / cell^2).
    pub cell: u32,
    /// The object's seeds per unit of object-space area.
    pub density: f64,
    /// `Some(bound)`: the mesh deforms, every cluster takes this object-wide rank bound.
    pub deforming: Option<f64>,
}

/// A dispatch's runs (`[first thread, first seed]`, threads ascending) and its thread count.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Runs {
    /// The runs, one per cluster with seeds to run, in cluster order.
    pub runs: Vec<[u32; 2]>,
    /// Threads (seeds) dispatched in all.
    pub threads: u32,
}

impl Runs {
    /// The run table Generate reads: the runs, then for each workgroup of `WORKGROUP_SIZE`
    /// threads `[first run, one past its last run]`.
    pub fn table(&self) -> Vec<[u32; 2]> {
        let wg = crate::frame::types::WORKGROUP_SIZE;
        let run_of = |t: u32| self.runs.partition_point(|r| r[0] <= t) as u32 - 1;
        let blocks = self.threads.div_ceil(wg);
        let mut table = self.runs.clone();
        table.extend((0..blocks).map(|b| {
            let last = (b * wg + wg).min(self.threads) - 1;
            [run_of(b * wg), run_of(last) + 1]
        }));
        table
    }
}

/// The runs of `clusters` (of `seeds`) in view `v`: rank band by rank band, cluster by
/// cluster, each span's seeds below its cluster's bound (the seeds' own order).
pub fn runs(seeds: &[Seed], clusters: &[Cluster], v: &ClusterView) -> Runs {
    let bounds: Vec<f64> = clusters
        .iter()
        .map(|c| v.deforming.unwrap_or_else(|| cluster_bound(c, v)))
        .collect();
    let mut out = Runs::default();
    for band in 0..crate::scene::mesh::seeds::RANK_BANDS {
        for (c, &bound) in clusters.iter().zip(&bounds) {
            let [start, end] = c.spans[band];
            let span = &seeds[start as usize..end as usize];
            let n = span.partition_point(|s| (s.rank as f64) < bound) as u32;
            if n > 0 {
                out.runs.push([out.threads, start]);
                out.threads += n;
            }
        }
    }
    out
}

/// The largest rank a seed of `c` can be kept with in view `v` (0 where none can be seen).
pub fn cluster_bound(c: &Cluster, v: &ClusterView) -> f64 {
    let m = Mat3::from_mat4(v.view_model);
    let scales = [m.x_axis, m.y_axis, m.z_axis].map(|a| a.length() as f64);
    let s_max = scales.iter().copied().fold(0.0, f64::max);
    let center = v.view_model.transform_point3(c.center);
    // A little more than the radius: the seeds are projected in f32.
    let r = (c.radius as f64 * s_max) * (1.0 + 1e-5) + 1e-6 * center.length() as f64;
    if outside_frustum(v.projection, center, r) {
        return 0.0;
    }
    let dist = center.length() as f64;
    let z_min = (-(center.z as f64) - r).max(v.near as f64);
    let cos_max = if similarity(m, &scales) && c.cos_spread > -1.0 {
        let axis = (m * c.axis).normalize_or_zero();
        let to_center = if dist > 0.0 {
            center / dist as f32
        } else {
            Vec3::Z
        };
        let theta = (axis.dot(to_center) as f64).clamp(-1.0, 1.0).acos();
        let spread = (c.cos_spread as f64).clamp(-1.0, 1.0).acos();
        let seen = if dist > r {
            (r / dist).asin()
        } else {
            std::f64::consts::FRAC_PI_2
        };
        let lo = (theta - spread - seen).max(0.0);
        let hi = (theta + spread + seen).min(std::f64::consts::PI);
        // |cos| over [lo, hi] is largest at an end; a margin covers the shader's rounding.
        (lo.cos().abs().max(hi.cos().abs()) + 1e-4).min(1.0)
    } else {
        1.0
    };
    let fx = v.projection.x_axis.x.abs() as f64 * 0.5 * v.size.0 as f64;
    let fy = v.projection.y_axis.y.abs() as f64 * 0.5 * v.size.1 as f64;
    let area_scale = s_max * s_max;
    let per_area = area_scale * fx * fy * (dist + r) * cos_max / z_min.powi(3);
    per_area / (v.density * (v.cell as f64).powi(2)) * (1.0 + 1e-4)
}

/// Whether a view-space sphere lies wholly outside one of the clip volume's planes
/// (`-w <= x, y <= w`, `0 <= z <= w`).
fn outside_frustum(projection: Mat4, center: Vec3, r: f64) -> bool {
    let rows = [0, 1, 2, 3].map(|i| projection.row(i));
    let planes = [
        rows[3] + rows[0],
        rows[3] - rows[0],
        rows[3] + rows[1],
        rows[3] - rows[1],
        rows[2],
        rows[3] - rows[2],
    ];
    planes.iter().any(|p| {
        let n = p.truncate().length() as f64;
        n > 0.0 && (p.truncate().dot(center) + p.w) as f64 / n < -r
    })
}

/// Whether `m` is a rotation (or reflection) times one scale, so that it carries a cone of
/// normals to a cone of the same angle.
fn similarity(m: Mat3, scales: &[f64; 3]) -> bool {
    let s = scales[0];
    let same = scales.iter().all(|&k| (k - s).abs() <= 1e-4 * s);
    let a = [m.x_axis, m.y_axis, m.z_axis];
    let square = (s * s) as f32;
    same && s > 0.0
        && a[0].dot(a[1]).abs() <= 1e-4 * square
        && a[0].dot(a[2]).abs() <= 1e-4 * square
        && a[1].dot(a[2]).abs() <= 1e-4 * square
}

/// The largest rank a seed of an object can be kept with in this view (infinite where the
/// object reaches the near plane): Generate keeps a seed below `area on screen / (area on the
/// mesh x density x cell^2)`, and a triangle's area on screen is at most its mesh area times
/// `s^2 fx fy / z^2` (`s` the transform's largest scale, `fx`, `fy` the focal lengths in pixels,
/// `z` the nearest view depth of the object's bounding sphere). With `margin` 0 instead of 1,
/// `z` is the depth of the sphere's centre: the rank a surface facing the camera there needs
/// (past 1, the view asks for more seeds than the mesh has).
#[allow(clippy::too_many_arguments)] // reason: the one place these values meet
pub fn surface_rank_bound(
    view: glam::Mat4,
    projection: glam::Mat4,
    model: glam::Mat4,
    bounds: &crate::scene::mesh::Bounds,
    near: f32,
    (width, height): (u32, u32),
    cell: u32,
    density: f64,
    margin: f64,
) -> f64 {
    let m = glam::Mat3::from_mat4(model);
    let scale = m
        .x_axis
        .length()
        .max(m.y_axis.length())
        .max(m.z_axis.length()) as f64;
    let centre = model.transform_point3(bounds.center());
    let radius = 0.5 * bounds.diagonal() as f64 * scale;
    let z = -(view.transform_point3(centre).z as f64) - margin * radius;
    if z.is_nan() || z <= near as f64 {
        return f64::INFINITY;
    }
    let fx = projection.x_axis.x.abs() as f64 * 0.5 * width as f64;
    let fy = projection.y_axis.y.abs() as f64 * 0.5 * height as f64;
    scale * scale * fx * fy / (z * z * density * (cell as f64).powi(2))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpu::surface::seed_index;
    use crate::scene::mesh::seeds::seeds;
    use crate::scene::mesh::shapes::uv_sphere;

    fn view(model: Mat4, eye: Vec3) -> ClusterView {
        ClusterView {
            view_model: Mat4::look_at_rh(eye, Vec3::ZERO, Vec3::Y) * model,
            projection: Mat4::perspective_rh(0.6, 16.0 / 9.0, 0.1, 100.0),
            near: 0.1,
            size: (640, 360),
            cell: 6,
            density: 0.0,
            deforming: None,
        }
    }

    /// The rank each seed's own triangle allows in the view, as Generate computes it (the
    /// projection's derivative at the seed), in f64.
    fn exact_rank(m: &crate::scene::mesh::Mesh, s: &Seed, v: &ClusterView) -> f64 {
        let t = s.triangle as usize * 3;
        let p = |k: usize| m.positions[m.indices[t + k] as usize].as_dvec3();
        let (a, b, d) = (p(0), p(1), p(2));
        let pt = a + (b - a) * s.bary[0] as f64 + (d - a) * s.bary[1] as f64;
        let mvp = (v.projection * v.view_model).as_dmat4();
        let clip = mvp * pt.extend(1.0);
        if clip.w <= 0.0 {
            return 0.0;
        }
        let ndc = clip.truncate() / clip.w;
        if ndc.x.abs() > 1.0 || ndc.y.abs() > 1.0 || ndc.z < 0.0 || ndc.z > 1.0 {
            return 0.0;
        }
        let size = glam::DVec2::new(v.size.0 as f64, v.size.1 as f64);
        let e = |q: glam::DVec3| mvp * q.extend(0.0);
        let (e1, e2) = (e(b - a), e(d - a));
        let k = 0.5 * size / (clip.w * clip.w);
        let s1 = (e1.truncate().truncate() * clip.w - clip.truncate().truncate() * e1.w) * k;
        let s2 = (e2.truncate().truncate() * clip.w - clip.truncate().truncate() * e2.w) * k;
        let det = s1.x * s2.y - s1.y * s2.x;
        det.abs() / ((b - a).cross(d - a).length() * v.density * (v.cell as f64).powi(2))
    }

    #[test]
    fn no_seed_a_view_keeps_is_left_out_of_the_runs() {
        let m = uv_sphere(48, 24);
        let set = seeds(&m.positions, &m.indices, 40_000, 2).unwrap();
        let mut cut = 0;
        for (model, eye) in [
            (Mat4::IDENTITY, Vec3::new(0.0, 0.5, 3.0)),
            (Mat4::from_scale(Vec3::splat(2.0)), Vec3::new(0.5, 0.0, 2.2)),
            // The camera inside the sphere, and a mirroring, non-uniformly scaled transform.
            (Mat4::IDENTITY, Vec3::new(0.1, 0.0, 0.3)),
            (
                Mat4::from_scale(Vec3::new(-1.0, 1.5, 0.7)),
                Vec3::new(2.0, 1.0, 2.0),
            ),
        ] {
            let mut v = view(model, eye);
            v.density = set.density();
            let runs = runs(&set.seeds, &set.clusters, &v);
            let table = runs.table();
            let count = runs.runs.len() as u32;
            let mut dispatched = vec![false; set.seeds.len()];
            for (k, r) in runs.runs.iter().enumerate() {
                let end = runs.runs.get(k + 1).map_or(runs.threads, |n| n[0]);
                for i in 0..end - r[0] {
                    dispatched[(r[1] + i) as usize] = true;
                    // The table's per-workgroup spans find the same seed.
                    assert_eq!(seed_index(&table, count, r[0] + i), r[1] + i);
                }
            }
            for (i, s) in set.seeds.iter().enumerate() {
                let allowed = exact_rank(&m, s, &v);
                assert!(
                    dispatched[i] || (s.rank as f64) >= allowed,
                    "eye {eye}: seed {i} rank {} below its view's {allowed} but not run",
                    s.rank
                );
            }
            eprintln!(
                "eye {eye}: {} of {} seeds run in {} runs",
                runs.threads,
                set.seeds.len(),
                runs.runs.len()
            );
            cut += set.seeds.len() - runs.threads as usize;
        }
        // The bound is not trivial: most seeds of these views are never run.
        assert!(cut > 80_000, "only {cut} of 160,000 seeds cut");
    }

    #[test]
    fn a_cluster_behind_the_camera_or_off_screen_runs_nothing_and_a_deforming_mesh_takes_the_object_bound()
     {
        let m = uv_sphere(32, 16);
        let set = seeds(&m.positions, &m.indices, 10_000, 2).unwrap();
        let mut v = view(
            Mat4::from_translation(Vec3::new(0.0, 0.0, 10.0)),
            Vec3::ZERO,
        );
        v.view_model = Mat4::look_at_rh(Vec3::ZERO, Vec3::NEG_Z, Vec3::Y)
            * Mat4::from_translation(Vec3::new(0.0, 0.0, 10.0));
        v.density = set.density();
        assert_eq!(runs(&set.seeds, &set.clusters, &v), Runs::default());
        v.view_model = Mat4::look_at_rh(Vec3::ZERO, Vec3::NEG_Z, Vec3::Y)
            * Mat4::from_translation(Vec3::new(50.0, 0.0, -10.0));
        assert_eq!(runs(&set.seeds, &set.clusters, &v).threads, 0);
        v.deforming = Some(0.5);
        let r = runs(&set.seeds, &set.clusters, &v);
        let half = set.seeds.iter().filter(|s| s.rank < 0.5).count();
        assert_eq!(r.threads as usize, half);
        let spans = set
            .clusters
            .iter()
            .flat_map(|c| c.spans[..crate::scene::mesh::seeds::RANK_BANDS - 1].iter())
            .filter(|s| s[1] > s[0])
            .count();
        assert_eq!(r.runs.len(), spans);
    }
}
