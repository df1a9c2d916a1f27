//! Procedural test meshes with analytic normals and UVs. Seam vertices are duplicated (as UV
//! seams are in real files), so the welding in normal and direction code is exercised.

use std::f32::consts::TAU;

use glam::{DVec3, Vec2, Vec3};

use super::Mesh;

/// A (rings+1) x (segments+1) grid of vertices from `f(u, v) -> (position, normal)`, u and v in
/// [0, 1], triangulated into quads split along one diagonal.
fn grid(segments: u32, rings: u32, f: impl Fn(f32, f32) -> (Vec3, Vec3)) -> Mesh {
    let mut m = Mesh::default();
    for j in 0..=rings {
        for i in 0..=segments {
            let (u, v) = (i as f32 / segments as f32, j as f32 / rings as f32);
            let (p, n) = f(u, v);
            m.positions.push(p);
            m.normals.push(n);
            m.uvs.push(Vec2::new(u, v));
        }
    }
    let row = segments + 1;
    for j in 0..rings {
        for i in 0..segments {
            let (a, b, c, d) = (
                j * row + i,
                j * row + i + 1,
                (j + 1) * row + i,
                (j + 1) * row + i + 1,
            );
            m.indices.extend_from_slice(&[a, b, d, a, d, c]);
        }
    }
    m
}

/// Unit sphere; u is longitude, v latitude from the south pole.
pub fn uv_sphere(segments: u32, rings: u32) -> Mesh {
    grid(segments, rings, |u, v| {
        let (theta, phi) = (u * TAU, (v - 0.5) * std::f32::consts::PI);
        // Exact poles, so the pole's duplicates weld into one vertex.
        let ring = if v == 0.0 || v == 1.0 { 0.0 } else { phi.cos() };
        let p = Vec3::new(ring * theta.cos(), phi.sin(), -ring * theta.sin());
        (p, p)
    })
}

/// Torus around the z axis; u runs around the ring, v around the tube.
pub fn torus(major: f32, minor: f32, segments: u32, rings: u32) -> Mesh {
    grid(segments, rings, |u, v| {
        let (theta, phi) = (u * TAU, v * TAU);
        let radial = Vec3::new(theta.cos(), theta.sin(), 0.0);
        let n = radial * phi.cos() + Vec3::Z * phi.sin();
        (radial * major + n * minor, n)
    })
}

/// A (p, q) torus knot swept by a tube; u runs along the knot, v around the tube.
pub fn torus_knot(p: u32, q: u32, tube: f32, segments: u32, rings: u32) -> Mesh {
    let (p, q) = (f64::from(p), f64::from(q));
    // The curve and its first two derivatives in closed form, in f64: the Frenet frame of a
    // closed curve is periodic, so the tube's last ring is its first and the seam closes. (A
    // frame from f32 finite differences turned by up to 16 degrees from one ring to the next
    // and missed its first ring by 0.04 after a turn.)
    let frame = move |t: f64| {
        let (sp, cp) = (p * t).sin_cos();
        let (sq, cq) = (q * t).sin_cos();
        let (r, r1, r2) = (2.0 + cq, -q * sq, -q * q * cq);
        let c = DVec3::new(r * cp, r * sp, -sq);
        let d1 = DVec3::new(r1 * cp - p * r * sp, r1 * sp + p * r * cp, -q * cq);
        let d2 = DVec3::new(
            r2 * cp - 2.0 * p * r1 * sp - p * p * r * cp,
            r2 * sp + 2.0 * p * r1 * cp - p * p * r * sp,
            q * q * sq,
        );
        let tangent = d1.normalize();
        let normal = (d2 - tangent * d2.dot(tangent)).normalize();
        (c, tangent, normal)
    };
    grid(segments, rings, move |u, v| {
        // u = 1 is u = 0 again and v = 1 is v = 0, bit for bit.
        let (c, tangent, normal) = frame(f64::from(u.fract()) * std::f64::consts::TAU);
        // normal x tangent (not tangent x normal): the tube's v then runs so that the grid's
        // triangles wind counter-clockwise around the outward normal, as the other shapes'.
        let binormal = normal.cross(tangent);
        let phi = f64::from(v.fract()) * std::f64::consts::TAU;
        let n = normal * phi.cos() + binormal * phi.sin();
        ((c + n * f64::from(tube)).as_vec3(), n.as_vec3())
    })
}

/// A flat n x n grid in the xy plane, facing +z.
pub fn plane(n: u32) -> Mesh {
    grid(n, n, |u, v| {
        (Vec3::new(u * 2.0 - 1.0, v * 2.0 - 1.0, 0.0), Vec3::Z)
    })
}

/// The built-in scenes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "app", derive(clap::ValueEnum))]
pub enum Builtin {
    /// A UV sphere.
    Sphere,
    /// A torus.
    Torus,
    /// A (2, 3) torus knot.
    Knot,
    /// A square facing the camera: every pixel at the same depth.
    Plane,
}

impl Builtin {
    /// Every built-in model.
    pub const ALL: [Builtin; 4] = [
        Builtin::Sphere,
        Builtin::Torus,
        Builtin::Knot,
        Builtin::Plane,
    ];

    /// The name the command line and scene files use.
    pub fn name(self) -> &'static str {
        match self {
            Builtin::Sphere => "sphere",
            Builtin::Torus => "torus",
            Builtin::Knot => "knot",
            Builtin::Plane => "plane",
        }
    }

    /// The built-in's mesh.
    pub fn mesh(self) -> Mesh {
        match self {
            Builtin::Sphere => uv_sphere(96, 48),
            Builtin::Torus => torus(1.0, 0.4, 128, 64),
            Builtin::Knot => torus_knot(2, 3, 0.45, 512, 48),
            Builtin::Plane => plane(32),
        }
    }

    /// A view that shows the shape well (yaw, pitch in degrees).
    pub fn view(self) -> (f32, f32) {
        match self {
            Builtin::Sphere => (20.0, 15.0),
            Builtin::Torus => (0.0, 50.0),
            Builtin::Knot => (0.0, 20.0),
            Builtin::Plane => (0.0, 0.0),
        }
    }
}
