//! Whether a mesh is a closed surface wound outwards: then, seen from outside, the nearest
//! surface along every ray is a front face, and the G-buffer may skip its back faces
//! (`GBufferVariant::cull_back`) without changing a pixel.
//!
//! A ray from outside that meets a back face there is leaving the solid, so it entered through a
//! nearer front face first. That holds for a surface whose every edge is shared by exactly two
//! triangles that run it in opposite directions (so no hole, no fin and no flipped triangle), with
//! a positive enclosed volume (counter-clockwise seen from outside). Vertices under a millionth of
//! the mesh's size apart are joined first, so the seams where a mesh splits a vertex for its UVs or
//! normals are not holes; a wider crack is.

use glam::Vec3;
use rustc_hash::FxHashMap as HashMap;

/// Whether `triangles` (three indices into `positions` each) bound a solid, every edge shared
/// by two triangles running it in opposite directions, wound counter-clockwise seen from
/// outside. Triangles whose corners join into fewer than three points cover nothing and are
/// left out; a position that is not finite, or an index past `positions`, makes it false.
pub fn closed_outward(positions: &[Vec3], triangles: &[u32]) -> bool {
    if triangles.is_empty() || triangles.len() % 3 != 0 {
        return false;
    }
    if positions.iter().any(|p| !p.is_finite()) {
        return false;
    }
    let point = join_points(positions);
    let mut edges: HashMap<(u32, u32), u32> =
        HashMap::with_capacity_and_hasher(triangles.len(), Default::default());
    let mut volume = 0.0f64;
    for t in triangles.chunks_exact(3) {
        let (Some(&a), Some(&b), Some(&d)) = (
            point.get(t[0] as usize),
            point.get(t[1] as usize),
            point.get(t[2] as usize),
        ) else {
            return false;
        };
        let c = [a, b, d];
        if c[0] == c[1] || c[1] == c[2] || c[2] == c[0] {
            continue;
        }
        for k in 0..3 {
            *edges.entry((c[k], c[(k + 1) % 3])).or_insert(0) += 1;
        }
        let [a, b, d] = [0, 1, 2].map(|k| positions[c[k] as usize].as_dvec3());
        volume += a.dot(b.cross(d));
    }
    !edges.is_empty()
        && volume > 0.0
        && edges
            .iter()
            .all(|(&(u, v), &n)| n == 1 && edges.get(&(v, u)) == Some(&1))
}

/// Joins vertices within half of `JOIN` times the mesh's bounding-box diagonal of each other:
/// each vertex's point is the first vertex that close to it. (A seam's twin vertices differ by the
/// rounding of what made them, as `sin(2 pi)` from `sin(0)`: about 1e-7 of the size in f32.)
const JOIN: f32 = 1e-6;

/// Whether a prepared mesh is a closed surface wound outwards ([`closed_outward`] of its
/// positions and triangles).
pub(crate) fn prepared_mesh(mesh: &super::PreparedMesh) -> bool {
    let positions: Vec<Vec3> = mesh
        .vertices
        .iter()
        .map(|v| Vec3::from(v.position))
        .collect();
    closed_outward(&positions, &mesh.indices)
}

fn join_points(positions: &[Vec3]) -> Vec<u32> {
    let b = crate::scene::mesh::Bounds::of(positions);
    let eps = (JOIN * (b.max - b.min).length()).max(f32::MIN_POSITIVE);
    // Points by grid cell of edge eps: a point within eps / 2 of p lies in one of the eight
    // cells around the grid corner nearest p.
    let mut cells: HashMap<[i64; 3], Vec<u32>> =
        HashMap::with_capacity_and_hasher(positions.len(), Default::default());
    let cell = |p: Vec3| (p / eps).floor().as_i64vec3().to_array();
    positions
        .iter()
        .enumerate()
        .map(|(i, &p)| {
            let corner = (p / eps).round().as_i64vec3();
            let near = (0..8).find_map(|k| {
                let c = corner - glam::I64Vec3::new(k & 1, (k >> 1) & 1, (k >> 2) & 1);
                cells
                    .get(&c.to_array())?
                    .iter()
                    .copied()
                    .find(|&j| positions[j as usize].distance(p) <= 0.5 * eps)
            });
            near.unwrap_or_else(|| {
                cells.entry(cell(p)).or_default().push(i as u32);
                i as u32
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit cube's corners and its twelve triangles, counter-clockwise seen from outside.
    fn cube() -> (Vec<Vec3>, Vec<u32>) {
        let p: Vec<Vec3> = (0..8)
            .map(|i| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32))
            .collect();
        #[rustfmt::skip]
        let t = vec![
            0, 2, 1, 1, 2, 3, // z = 0, facing -z
            4, 5, 6, 5, 7, 6, // z = 1
            0, 1, 4, 1, 5, 4, // y = 0
            2, 6, 3, 3, 6, 7, // y = 1
            0, 4, 2, 2, 4, 6, // x = 0
            1, 3, 5, 3, 7, 5, // x = 1
        ];
        (p, t)
    }

    #[test]
    fn a_cube_is_closed_and_outward() {
        let (p, t) = cube();
        assert!(closed_outward(&p, &t));
    }

    #[test]
    fn inward_open_flipped_or_finned_cubes_are_not() {
        let (p, t) = cube();
        let inward: Vec<u32> = t.chunks(3).flat_map(|c| [c[0], c[2], c[1]]).collect();
        assert!(!closed_outward(&p, &inward), "wound inwards");
        assert!(!closed_outward(&p, &t[3..]), "a triangle missing");
        let mut flipped = t.clone();
        flipped.swap(0, 1);
        assert!(!closed_outward(&p, &flipped), "one triangle flipped");
        let mut fin = t.clone();
        fin.extend([0, 1, 6]);
        assert!(!closed_outward(&p, &fin), "a fin on three edges");
        let mut twice = t.clone();
        twice.extend_from_slice(&t);
        assert!(!closed_outward(&p, &twice), "every face twice");
    }

    #[test]
    fn split_vertices_are_joined_and_cracks_are_not() {
        let (mut p, mut t) = cube();
        // The x = 1 face gets vertices of its own at the same positions (a UV seam).
        let base = p.len() as u32;
        p.extend([p[1], p[3], p[5], p[7]]);
        for (k, v) in t[30..].iter_mut().enumerate() {
            *v = base + [0, 1, 2, 1, 3, 2][k];
        }
        assert!(closed_outward(&p, &t), "a seam of split vertices");
        p[base as usize].x += 1e-3;
        assert!(!closed_outward(&p, &t), "a crack");
    }

    #[test]
    fn degenerate_triangles_and_bad_input() {
        let (p, mut t) = cube();
        t.extend([0, 0, 1]);
        assert!(
            closed_outward(&p, &t),
            "a triangle of two points covers nothing"
        );
        let mut bad = p.clone();
        bad[3].y = f32::NAN;
        assert!(!closed_outward(&bad, &t));
        assert!(!closed_outward(&p, &[0, 1, 99]));
        assert!(!closed_outward(&p, &[]));
        assert!(!closed_outward(&p, &t[..5]));
    }

    #[test]
    fn the_built_in_solids_are_closed_and_the_plane_is_not() {
        use crate::scene::mesh::shapes::Builtin;
        for (b, closed) in [
            (Builtin::Sphere, true),
            (Builtin::Torus, true),
            (Builtin::Knot, true),
            (Builtin::Plane, false),
        ] {
            let m = b.mesh().prepare().unwrap();
            let p: Vec<Vec3> = m.vertices.iter().map(|v| Vec3::from(v.position)).collect();
            assert_eq!(closed_outward(&p, &m.indices), closed, "{b:?}");
        }
    }
}
