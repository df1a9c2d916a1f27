//! Smooth vertex normals, area weighted, welded by exact position so UV seams do not crease.

use std::collections::HashMap;

use glam::Vec3;

/// Maps each vertex to the first vertex with bit-identical position.
pub(crate) fn weld(positions: &[Vec3]) -> Vec<u32> {
    let mut first: HashMap<[u32; 3], u32> = HashMap::with_capacity(positions.len());
    positions
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let key = p.to_array().map(|c| if c == 0.0 { 0 } else { c.to_bits() });
            *first.entry(key).or_insert(i as u32)
        })
        .collect()
}

/// Area-weighted smooth normals. A vertex whose faces are all degenerate gets +Z, so the
/// result is always finite and unit length.
pub fn smooth_normals(positions: &[Vec3], indices: &[u32]) -> Vec<Vec3> {
    let welded = weld(positions);
    let mut acc = vec![Vec3::ZERO; positions.len()];
    for tri in indices.chunks_exact(3) {
        let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| positions[i as usize]);
        // The cross product's length is twice the area: the weighting is by area.
        let n = (b - a).cross(c - a);
        if n.is_finite() {
            for &i in tri {
                acc[welded[i as usize] as usize] += n;
            }
        }
    }
    (0..positions.len())
        .map(|i| acc[welded[i] as usize].try_normalize().unwrap_or(Vec3::Z))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::mesh::shapes;

    #[test]
    fn sphere_normals_point_outwards() {
        let m = shapes::uv_sphere(32, 16);
        let n = smooth_normals(&m.positions, &m.indices);
        for (p, n) in m.positions.iter().zip(&n) {
            assert!((n.length() - 1.0).abs() < 1e-5);
            assert!(n.dot(p.normalize()) > 0.99, "normal {n} at {p}");
        }
    }

    #[test]
    fn degenerate_faces_still_give_unit_normals() {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::X * 2.0];
        let n = smooth_normals(&p, &[0, 1, 2]);
        assert!(n.iter().all(|n| (n.length() - 1.0).abs() < 1e-6));
    }
}
