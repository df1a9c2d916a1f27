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

/// Rewinds each triangle that turns clockwise around its own vertex normals (swapping its last
/// two corners) and returns how many it rewound. The G-buffer turns a back face's normal to
/// the viewer, so a triangle wound against its normals is shaded from inside: a file whose
/// normals and winding disagree (or a generator's slip) would paint its lit side in shadow.
/// In f64, so a mesh's scale cannot underflow the cross product; degenerate triangles and
/// those whose normals lie in their plane are left as they are.
pub fn wind_with_normals(positions: &[Vec3], normals: &[Vec3], indices: &mut [u32]) -> usize {
    let mut rewound = 0;
    for tri in indices.chunks_exact_mut(3) {
        let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| positions[i as usize].as_dvec3());
        let n = [tri[0], tri[1], tri[2]]
            .map(|i| normals[i as usize].as_dvec3())
            .iter()
            .sum::<glam::DVec3>();
        if (b - a).cross(c - a).dot(n) < 0.0 {
            tri.swap(1, 2);
            rewound += 1;
        }
    }
    rewound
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
    fn every_builtin_winds_around_its_normals() {
        for b in shapes::Builtin::ALL {
            let mut m = b.mesh();
            let rewound = wind_with_normals(&m.positions, &m.normals, &mut m.indices);
            assert_eq!(
                rewound, 0,
                "{b:?}: {rewound} triangles wound against their normals"
            );
        }
    }

    #[test]
    fn triangles_wound_against_their_normals_are_rewound() {
        let mut m = shapes::uv_sphere(16, 8);
        let before = m.indices.clone();
        // Every other triangle turned inside out.
        for t in m.indices.chunks_exact_mut(6) {
            t.swap(1, 2);
        }
        let turned = before.len() / 6;
        let rewound = wind_with_normals(&m.positions, &m.normals, &mut m.indices);
        // The pole's degenerate triangles have no winding: they stay as they are.
        assert!(
            rewound <= turned && rewound + 16 >= turned,
            "{rewound} of {turned}"
        );
        assert_eq!(
            wind_with_normals(&m.positions, &m.normals, &mut m.indices),
            0
        );
        // At 1e-15 of the size, the same.
        let tiny: Vec<Vec3> = m.positions.iter().map(|p| *p * 1e-15).collect();
        let mut inside_out = m.indices.clone();
        for t in inside_out.chunks_exact_mut(3) {
            t.swap(1, 2);
        }
        let n = wind_with_normals(&tiny, &m.normals, &mut inside_out);
        assert!(n + 32 >= m.indices.len() / 3, "{n}");
    }

    #[test]
    fn degenerate_faces_still_give_unit_normals() {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::X * 2.0];
        let n = smooth_normals(&p, &[0, 1, 2]);
        assert!(n.iter().all(|n| (n.length() - 1.0).abs() < 1e-6));
    }
}
