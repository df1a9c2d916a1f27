//! Per-vertex stroke directions with a confidence, for every mesh.
//!
//! - **UV tangents** (MikkTSpace, through `bevy_mikktspace`) where the mesh has UVs and the
//!   tangent exists and is finite: confidence 1.
//! - **Surface direction** everywhere else: the direction of largest principal curvature
//!   (strokes run around the form, "cross-contour"), from a least-squares fit of the shape
//!   operator to the normals of each vertex's one-ring, then smoothed twice over the ring as a line
//!   field. Confidence is the curvature anisotropy `(|k1| - |k2|) / (|k1| + |k2|)` times the
//!   agreement of the ring after smoothing: 0 on flat and umbilic regions (a plane, a sphere),
//!   where no direction is meaningful and the fallback angle takes over.

use glam::{Mat3, Vec2, Vec3};

use super::Mesh;
use super::normals::weld;

/// Which source of direction to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DirectionSource {
    /// UV tangents where they exist, the surface direction elsewhere.
    Auto,
    /// UV tangents only; vertices without one get no direction (confidence 0).
    Uv,
    /// Principal curvature only, even where the mesh has UVs.
    Surface,
}

/// How the directions of a mesh were obtained.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DirectionStats {
    /// Vertices whose direction is a UV tangent (the file's or MikkTSpace's).
    pub from_uv: usize,
    /// Vertices whose direction is a curvature direction.
    pub from_surface: usize,
    /// Mean confidence over all vertices.
    pub mean_confidence: f32,
}

/// Curvature magnitudes below this (in units of 1 / bounding-box diagonal) count as flat.
const FLAT_CURVATURE: f32 = 1e-3;
const SMOOTHING_ITERATIONS: usize = 2;

/// Returns `[x, y, z, confidence]` per vertex, the direction unit length or zero.
pub fn stroke_directions(mesh: &Mesh, source: DirectionSource) -> (Vec<[f32; 4]>, DirectionStats) {
    let n = mesh.positions.len();
    let mut out = vec![[0.0f32; 4]; n];
    let mut have = vec![false; n];
    // The file's own tangents first (glTF TANGENT): what its author meant by the u direction.
    if source != DirectionSource::Surface && mesh.tangents.len() == n {
        for (i, t) in mesh.tangents.iter().enumerate() {
            let t = t.truncate();
            if t.is_finite() && t.length_squared() > 1e-12 {
                out[i] = t.normalize().extend(1.0).to_array();
                have[i] = true;
            }
        }
    }
    if source != DirectionSource::Surface && mesh.uvs.len() == n && have.iter().any(|h| !h) {
        for (i, t) in uv_tangents(mesh).into_iter().enumerate() {
            if let (Some(t), false) = (t, have[i]) {
                out[i] = [t.x, t.y, t.z, 1.0];
                have[i] = true;
            }
        }
    }
    let from_uv = have.iter().filter(|&&h| h).count();
    if from_uv < n && source != DirectionSource::Uv {
        let surface = surface_directions(mesh);
        for i in (0..n).filter(|&i| !have[i]) {
            out[i] = surface[i];
        }
    }
    let mean_confidence = if n == 0 {
        0.0
    } else {
        out.iter().map(|d| d[3]).sum::<f32>() / n as f32
    };
    (
        out,
        DirectionStats {
            from_uv,
            from_surface: if source == DirectionSource::Uv {
                0
            } else {
                n - from_uv
            },
            mean_confidence,
        },
    )
}

struct MikkGeometry<'a> {
    mesh: &'a Mesh,
    tangents: Vec<Option<Vec3>>,
}

impl MikkGeometry<'_> {
    fn vertex(&self, face: usize, vert: usize) -> usize {
        self.mesh.indices[face * 3 + vert] as usize
    }
}

impl bevy_mikktspace::Geometry for MikkGeometry<'_> {
    fn num_faces(&self) -> usize {
        self.mesh.indices.len() / 3
    }
    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }
    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.positions[self.vertex(face, vert)].to_array()
    }
    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.normals[self.vertex(face, vert)].to_array()
    }
    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        self.mesh.uvs[self.vertex(face, vert)].to_array()
    }
    fn set_tangent(&mut self, ts: Option<bevy_mikktspace::TangentSpace>, face: usize, vert: usize) {
        let v = self.vertex(face, vert);
        let t = ts
            .map(|ts| Vec3::from_array(ts.tangent()))
            .filter(|t| t.is_finite() && t.length_squared() > 0.25);
        if let Some(t) = t {
            self.tangents[v] = Some(t.normalize());
        }
    }
}

fn uv_tangents(mesh: &Mesh) -> Vec<Option<Vec3>> {
    let mut g = MikkGeometry {
        mesh,
        tangents: vec![None; mesh.positions.len()],
    };
    if bevy_mikktspace::generate_tangents(&mut g).is_err() {
        return vec![None; mesh.positions.len()];
    }
    g.tangents
}

/// A unit vector perpendicular to `n`.
fn any_perpendicular(n: Vec3) -> Vec3 {
    let helper = if n.x.abs() < 0.9 { Vec3::X } else { Vec3::Y };
    n.cross(helper).normalize()
}

/// Largest-curvature direction and anisotropy per vertex, smoothed as a line field.
fn surface_directions(mesh: &Mesh) -> Vec<[f32; 4]> {
    let n = mesh.positions.len();
    let welded = weld(&mesh.positions);
    let scale = 1.0
        / super::Bounds::of(&mesh.positions)
            .diagonal()
            .max(f32::MIN_POSITIVE);
    // One-rings over welded vertices.
    let mut ring: Vec<Vec<u32>> = vec![Vec::new(); n];
    for tri in mesh.indices.chunks_exact(3) {
        let w = [tri[0], tri[1], tri[2]].map(|i| welded[i as usize]);
        for k in 0..3 {
            let (a, b) = (w[k], w[(k + 1) % 3]);
            if a != b {
                ring[a as usize].push(b);
                ring[b as usize].push(a);
            }
        }
    }
    for r in &mut ring {
        r.sort_unstable();
        r.dedup();
    }
    // The smooth normal of the representative (normals are per vertex; seams share positions).
    let normal = |i: usize| mesh.normals[i].try_normalize().unwrap_or(Vec3::Z);

    let mut dir = vec![Vec3::ZERO; n];
    let mut conf = vec![0.0f32; n];
    for i in (0..n).filter(|&i| welded[i] as usize == i) {
        let ni = normal(i);
        let e1 = any_perpendicular(ni);
        let e2 = ni.cross(e1);
        let (mut ata, mut atb) = (Mat3::ZERO, Vec3::ZERO);
        for &j in &ring[i] {
            let dp = (mesh.positions[j as usize] - mesh.positions[i]) * scale;
            let dn = normal(j as usize) - ni;
            let u = Vec2::new(dp.dot(e1), dp.dot(e2));
            let w = Vec2::new(dn.dot(e1), dn.dot(e2));
            // Rows [u1 u2 0] -> w1 and [0 u1 u2] -> w2 of S = [[a b] [b c]].
            for (row, rhs) in [
                (Vec3::new(u.x, u.y, 0.0), w.x),
                (Vec3::new(0.0, u.x, u.y), w.y),
            ] {
                ata += Mat3::from_cols(row * row.x, row * row.y, row * row.z);
                atb += row * rhs;
            }
        }
        // A ring too small or too flat to determine S (also NaN) leaves the vertex untrusted.
        let well_posed =
            ata.determinant().abs() > 1e-12 * ata.col(0).length().powi(3).max(f32::MIN_POSITIVE);
        if !well_posed {
            continue;
        }
        let [a, b, c] = (ata.inverse() * atb).to_array();
        let half_trace = 0.5 * (a + c);
        let radius = (0.25 * (a - c) * (a - c) + b * b).sqrt();
        let (l_hi, l_lo) = (half_trace + radius, half_trace - radius);
        let mut phi = 0.5 * (2.0 * b).atan2(a - c);
        if l_lo.abs() > l_hi.abs() {
            phi += std::f32::consts::FRAC_PI_2;
        }
        let (k1, k2) = (l_hi.abs().max(l_lo.abs()), l_hi.abs().min(l_lo.abs()));
        let anisotropy = if k1 + k2 > FLAT_CURVATURE {
            (k1 - k2) / (k1 + k2)
        } else {
            0.0
        };
        let d = e1 * phi.cos() + e2 * phi.sin();
        if d.is_finite() && anisotropy.is_finite() {
            dir[i] = d;
            conf[i] = anisotropy;
        }
    }

    // Smooth as a line field: align each neighbour's sign to the vertex before averaging.
    for _ in 0..SMOOTHING_ITERATIONS {
        let (prev_dir, prev_conf) = (dir.clone(), conf.clone());
        for i in (0..n).filter(|&i| welded[i] as usize == i) {
            let ni = normal(i);
            let own = prev_dir[i];
            let mut sum = own * prev_conf[i];
            let mut weight = prev_conf[i];
            for &j in &ring[i] {
                let dj = prev_dir[j as usize];
                let s = if dj.dot(own) < 0.0 { -1.0 } else { 1.0 };
                sum += dj * (s * prev_conf[j as usize]);
                weight += prev_conf[j as usize];
            }
            let tangent = sum - ni * sum.dot(ni);
            match tangent.try_normalize() {
                Some(t) if weight > 0.0 => {
                    // Agreement of the ring: 1 when all aligned, towards 0 when they disagree.
                    let agreement = (sum.length() / weight).min(1.0);
                    dir[i] = t;
                    conf[i] = prev_conf[i].max(0.0) * agreement;
                }
                _ => {
                    dir[i] = Vec3::ZERO;
                    conf[i] = 0.0;
                }
            }
        }
    }
    (0..n)
        .map(|i| {
            let r = welded[i] as usize;
            let d = dir[r];
            [d.x, d.y, d.z, conf[r].clamp(0.0, 1.0)]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::mesh::{shapes, smooth_normals};

    fn without_uvs(mut m: Mesh) -> Mesh {
        m.uvs.clear();
        m.normals = smooth_normals(&m.positions, &m.indices);
        m
    }

    /// On a torus the largest curvature runs around the tube; the fit must find it.
    #[test]
    fn torus_surface_direction_runs_around_the_tube() {
        let (major, minor) = (1.0, 0.35);
        let m = without_uvs(shapes::torus(major, minor, 96, 48));
        let (dirs, stats) = stroke_directions(&m, DirectionSource::Surface);
        assert_eq!(stats.from_surface, m.positions.len());
        let mut errors: Vec<f32> = Vec::new();
        for (p, d) in m.positions.iter().zip(&dirs) {
            // Around the tube: perpendicular to the ring's tangent (-y, x, 0) and to the normal.
            let ring_tangent = Vec3::new(-p.y, p.x, 0.0).normalize();
            let centre = Vec3::new(p.x, p.y, 0.0).normalize() * major;
            let normal = (*p - centre).normalize();
            let truth = normal.cross(ring_tangent);
            let got = Vec3::new(d[0], d[1], d[2]);
            errors.push(got.dot(truth).abs().clamp(0.0, 1.0).acos().to_degrees());
            assert!(d[3] >= 0.0 && d[3] <= 1.0);
        }
        errors.sort_by(f32::total_cmp);
        let median = errors[errors.len() / 2];
        let p95 = errors[errors.len() * 95 / 100];
        eprintln!("torus surface direction: median {median:.2} deg, p95 {p95:.2} deg, {stats:?}");
        assert!(median < 3.0 && p95 < 10.0, "median {median} p95 {p95}");
        assert!(stats.mean_confidence > 0.2, "{stats:?}");
    }

    /// A sphere is umbilic: every direction is principal, so the confidence must be low.
    #[test]
    fn sphere_has_no_trusted_surface_direction() {
        let m = without_uvs(shapes::uv_sphere(48, 24));
        let (dirs, stats) = stroke_directions(&m, DirectionSource::Surface);
        assert!(stats.mean_confidence < 0.15, "{stats:?}");
        assert!(dirs.iter().flatten().all(|v| v.is_finite()));
    }

    /// A flat grid has no curvature at all: confidence exactly zero, directions finite.
    #[test]
    fn plane_has_zero_confidence() {
        let m = without_uvs(shapes::plane(8));
        let (dirs, _) = stroke_directions(&m, DirectionSource::Surface);
        assert!(
            dirs.iter()
                .all(|d| d[3] == 0.0 && d.iter().all(|v| v.is_finite()))
        );
    }

    #[test]
    fn uv_tangents_win_where_uvs_exist() {
        let m = shapes::torus(1.0, 0.35, 48, 24);
        let (dirs, stats) = stroke_directions(&m, DirectionSource::Auto);
        assert_eq!(stats.from_uv, m.positions.len());
        // u runs around the ring: the tangent is (-y, x, 0) up to sign.
        for (p, d) in m.positions.iter().zip(&dirs) {
            let ring_tangent = Vec3::new(-p.y, p.x, 0.0).normalize();
            assert!(Vec3::new(d[0], d[1], d[2]).dot(ring_tangent).abs() > 0.99);
            assert_eq!(d[3], 1.0);
        }
    }
}

#[cfg(test)]
mod degenerate_uv_tests {
    use super::*;
    use crate::scene::mesh::shapes;

    /// All UVs equal: every UV triangle has zero area. Whatever MikkTSpace returns, each
    /// direction is finite and unit or zero, and its confidence in [0, 1].
    #[test]
    fn zero_area_uv_triangles_give_finite_directions() {
        let mut m = shapes::torus(1.0, 0.35, 32, 16);
        m.uvs.iter_mut().for_each(|uv| *uv = Vec2::splat(0.5));
        let (dirs, stats) = stroke_directions(&m, DirectionSource::Auto);
        eprintln!("zero-area UVs: {stats:?}");
        for d in &dirs {
            let len = Vec3::new(d[0], d[1], d[2]).length();
            assert!(d.iter().all(|v| v.is_finite()), "{d:?}");
            assert!(len < 1e-6 || (len - 1.0).abs() < 1e-4, "{d:?}");
            assert!((0.0..=1.0).contains(&d[3]));
        }
    }
}
