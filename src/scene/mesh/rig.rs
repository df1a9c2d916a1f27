//! Animation: a glTF file's node hierarchy, its animation clips (translation, rotation and scale
//! channels with step, linear and cubic-spline interpolation, as the glTF 2.0 specification
//! defines them) and its skins, reduced to one **joint palette**: the matrices a vertex is moved
//! by. A skinned vertex blends up to four palette entries (linear blend skinning); a vertex of
//! an animated but unskinned node has one entry, its node's world matrix, with weight 1. The
//! GPU's skinning pass (`src/render/passes/skin.rs`) and its CPU twin ([`skin_vertices`]) apply
//! the palette of a time, [`Rig::palette`].

use glam::{Mat4, Quat, Vec3};

use crate::pod::{SkinVertex, Vertex};

/// A node's transform relative to its parent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Local {
    /// A matrix (a glTF node with `matrix`: it cannot be animated).
    Matrix(Mat4),
    /// Translation, rotation, scale (the rest pose; channels replace each part).
    Trs(Vec3, Quat, Vec3),
}

/// Which part of a node a channel animates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Property {
    /// Translation (three values a key).
    Translation,
    /// Rotation (a unit quaternion x, y, z, w a key).
    Rotation,
    /// Scale (three values a key).
    Scale,
}

/// How a channel's value goes from one key to the next.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    /// The earlier key's value until the next key.
    Step,
    /// Linear (rotations: spherical linear, the shorter way).
    Linear,
    /// Cubic Hermite spline; each key holds an in-tangent, a value and an out-tangent.
    CubicSpline,
}

/// One animated property of one node.
#[derive(Clone, Debug, PartialEq)]
pub struct Channel {
    /// The node (index into [`Rig::nodes`]).
    pub node: usize,
    /// The property.
    pub path: Property,
    /// The interpolation.
    pub interpolation: Interpolation,
    /// Key times in seconds, increasing.
    pub times: Vec<f32>,
    /// Key values, `width` floats each (three times that for cubic splines: in-tangent, value,
    /// out-tangent).
    pub values: Vec<f32>,
}

impl Channel {
    fn width(&self) -> usize {
        match self.path {
            Property::Rotation => 4,
            _ => 3,
        }
    }

    /// The channel's value at `t` seconds (clamped to its first and last keys), as the glTF
    /// specification's appendix on interpolation defines it; rotations come back unit length.
    pub fn sample(&self, t: f32) -> [f32; 4] {
        let w = self.width();
        let cubic = self.interpolation == Interpolation::CubicSpline;
        let stride = if cubic { 3 * w } else { w };
        // Element k of key i: its value, or for cubic splines the value between the tangents.
        let value = |i: usize| -> [f32; 4] {
            let base = i * stride + if cubic { w } else { 0 };
            let mut v = [0.0; 4];
            v[..w].copy_from_slice(&self.values[base..base + w]);
            v
        };
        let n = self.times.len();
        if n == 0 {
            return [0.0, 0.0, 0.0, 1.0];
        }
        if n == 1 || t <= self.times[0] {
            return value(0);
        }
        if t >= self.times[n - 1] {
            return value(n - 1);
        }
        // The key interval [t0, t1) holding t.
        let i = self.times.partition_point(|&k| k <= t) - 1;
        let (t0, t1) = (self.times[i], self.times[i + 1]);
        let dt = t1 - t0;
        let u = if dt > 0.0 { (t - t0) / dt } else { 0.0 };
        let mut out = match self.interpolation {
            Interpolation::Step => value(i),
            Interpolation::Linear if self.path == Property::Rotation => {
                let q0 = Quat::from_array(value(i));
                let q1 = Quat::from_array(value(i + 1));
                q0.slerp(q1, u).to_array()
            }
            Interpolation::Linear => {
                let (a, b) = (value(i), value(i + 1));
                std::array::from_fn(|k| a[k] + (b[k] - a[k]) * u)
            }
            Interpolation::CubicSpline => {
                // p(u) = (2u³-3u²+1) v0 + (u³-2u²+u) dt b0 + (-2u³+3u²) v1 + (u³-u²) dt a1,
                // b0 the out-tangent of key i, a1 the in-tangent of key i + 1.
                let (u2, u3) = (u * u, u * u * u);
                let (h00, h10, h01, h11) = (
                    2.0 * u3 - 3.0 * u2 + 1.0,
                    u3 - 2.0 * u2 + u,
                    -2.0 * u3 + 3.0 * u2,
                    u3 - u2,
                );
                let out_tangent = i * stride + 2 * w;
                let in_tangent = (i + 1) * stride;
                let (v0, v1) = (value(i), value(i + 1));
                std::array::from_fn(|k| {
                    if k >= w {
                        return 0.0;
                    }
                    h00 * v0[k]
                        + h10 * dt * self.values[out_tangent + k]
                        + h01 * v1[k]
                        + h11 * dt * self.values[in_tangent + k]
                })
            }
        };
        if self.path == Property::Rotation {
            let q = Quat::from_array(out).normalize();
            out = if q.is_finite() {
                q.to_array()
            } else {
                Quat::IDENTITY.to_array()
            };
        }
        out
    }
}

/// An animation: channels sharing one clock.
#[derive(Clone, Debug, PartialEq)]
pub struct Clip {
    /// Its name in the file, or `animation N`.
    pub name: String,
    /// Its channels.
    pub channels: Vec<Channel>,
    /// The last key time of any channel, seconds.
    pub duration: f32,
}

/// One palette entry: a node whose world matrix moves vertices, times an inverse bind matrix
/// (identity for an unskinned node's own vertices).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaletteEntry {
    /// The node.
    pub node: usize,
    /// Bind space to the joint's space.
    pub inverse_bind: Mat4,
}

/// A file's animated hierarchy.
#[derive(Clone, Debug, PartialEq)]
pub struct Rig {
    /// Each node's parent.
    pub parents: Vec<Option<usize>>,
    /// Each node's rest transform.
    pub nodes: Vec<Local>,
    /// Nodes in an order where every parent comes before its children.
    pub order: Vec<usize>,
    /// The matrices vertices are moved by.
    pub palette: Vec<PaletteEntry>,
    /// The file's animations.
    pub clips: Vec<Clip>,
}

impl Rig {
    /// Each node's world matrix with the first clip (if any) at `t` seconds.
    pub fn world(&self, t: f32) -> Vec<Mat4> {
        let mut local = self.nodes.clone();
        if let Some(clip) = self.clips.first() {
            for c in &clip.channels {
                let v = c.sample(t);
                let (mut tr, mut r, mut s) = match local[c.node] {
                    Local::Trs(tr, r, s) => (tr, r, s),
                    Local::Matrix(m) => {
                        let (s, r, tr) = m.to_scale_rotation_translation();
                        (tr, r, s)
                    }
                };
                match c.path {
                    Property::Translation => tr = Vec3::new(v[0], v[1], v[2]),
                    Property::Rotation => r = Quat::from_array(v),
                    Property::Scale => s = Vec3::new(v[0], v[1], v[2]),
                }
                local[c.node] = Local::Trs(tr, r, s);
            }
        }
        let mut world = vec![Mat4::IDENTITY; self.nodes.len()];
        for &n in &self.order {
            let m = match local[n] {
                Local::Matrix(m) => m,
                Local::Trs(t, r, s) => Mat4::from_scale_rotation_translation(s, r, t),
            };
            world[n] = match self.parents[n] {
                Some(p) => world[p] * m,
                None => m,
            };
        }
        world
    }

    /// The palette's matrices at `t` seconds.
    pub fn palette(&self, t: f32) -> Vec<Mat4> {
        let world = self.world(t);
        self.palette
            .iter()
            .map(|e| world[e.node] * e.inverse_bind)
            .collect()
    }

    /// The first clip's length in seconds (0 without animation).
    pub fn duration(&self) -> f32 {
        self.clips.first().map_or(0.0, |c| c.duration)
    }
}

/// Linear blend skinning of `rest` by `palette`, as the GPU's skinning pass does it: position
/// `Σ wᵢ Mᵢ p`; the normal by the blended matrix's cofactor matrix (its inverse transpose
/// times its determinant, the determinant's sign kept), renormalised; the direction by the
/// blended matrix, renormalised, its confidence kept. A joint index past the palette counts as
/// the identity. The CPU twin of `shaders/skin.wgsl`.
pub fn skin_vertices(rest: &[Vertex], skin: &[SkinVertex], palette: &[Mat4]) -> Vec<Vertex> {
    rest.iter()
        .zip(skin)
        .map(|(v, s)| {
            let mut m = Mat4::ZERO;
            for k in 0..4 {
                if s.weights[k] != 0.0 {
                    let j = palette
                        .get(s.joints[k] as usize)
                        .copied()
                        .unwrap_or(Mat4::IDENTITY);
                    m += j * s.weights[k];
                }
            }
            let p = m.transform_point3(Vec3::from(v.position));
            let (c0, c1, c2) = (
                m.x_axis.truncate(),
                m.y_axis.truncate(),
                m.z_axis.truncate(),
            );
            let sign = if c0.dot(c1.cross(c2)) < 0.0 {
                -1.0
            } else {
                1.0
            };
            let n = Vec3::from(v.normal);
            let normal = (sign * (c1.cross(c2) * n.x + c2.cross(c0) * n.y + c0.cross(c1) * n.z))
                .normalize_or_zero();
            let d = Vec3::new(v.direction[0], v.direction[1], v.direction[2]);
            let dir = (c0 * d.x + c1 * d.y + c2 * d.z).normalize_or_zero();
            Vertex {
                position: p.to_array(),
                normal: normal.to_array(),
                direction: [dir.x, dir.y, dir.z, v.direction[3]],
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn channel(
        path: Property,
        interpolation: Interpolation,
        times: &[f32],
        values: &[f32],
    ) -> Channel {
        Channel {
            node: 0,
            path,
            interpolation,
            times: times.to_vec(),
            values: values.to_vec(),
        }
    }

    #[test]
    fn step_holds_the_earlier_key() {
        let c = channel(
            Property::Translation,
            Interpolation::Step,
            &[0.0, 1.0],
            &[0.0, 0.0, 0.0, 2.0, 4.0, 6.0],
        );
        assert_eq!(c.sample(0.99)[..3], [0.0, 0.0, 0.0]);
        assert_eq!(c.sample(1.0)[..3], [2.0, 4.0, 6.0]);
    }

    #[test]
    fn linear_is_exact_at_keys_and_proportional_between() {
        let c = channel(
            Property::Scale,
            Interpolation::Linear,
            &[1.0, 3.0],
            &[1.0, 1.0, 1.0, 3.0, 5.0, 7.0],
        );
        assert_eq!(c.sample(1.0)[..3], [1.0, 1.0, 1.0]);
        assert_eq!(c.sample(3.0)[..3], [3.0, 5.0, 7.0]);
        // A quarter of the way: 1 + 0.25 (3 - 1) = 1.5, and so on.
        let v = c.sample(1.5);
        for (got, want) in v[..3].iter().zip([1.5, 2.0, 2.5]) {
            assert!((got - want).abs() < 1e-6, "{v:?}");
        }
        // Before the first key and after the last: clamped.
        assert_eq!(c.sample(0.0)[..3], [1.0, 1.0, 1.0]);
        assert_eq!(c.sample(9.0)[..3], [3.0, 5.0, 7.0]);
    }

    #[test]
    fn rotations_slerp_at_constant_speed() {
        // 0 to 90 degrees about z: a third of the time is 30 degrees.
        let q1 = Quat::from_rotation_z(std::f32::consts::FRAC_PI_2);
        let c = channel(
            Property::Rotation,
            Interpolation::Linear,
            &[0.0, 3.0],
            &[0.0, 0.0, 0.0, 1.0, q1.x, q1.y, q1.z, q1.w],
        );
        let q = Quat::from_array(c.sample(1.0));
        let want = Quat::from_rotation_z(30f32.to_radians());
        assert!(q.angle_between(want) < 1e-5, "{q:?}");
        assert!((q.length() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn cubic_spline_follows_the_hermite_basis() {
        // One component: keys at t = 0 (value 0, out-tangent 2) and t = 2 (in-tangent -1,
        // value 1). At u = 0.5 (t = 1), dt = 2: h00 = 0.5, h10 = 0.125, h01 = 0.5, h11 = -0.125,
        // so p = 0.5*0 + 0.125*2*2 + 0.5*1 + (-0.125)*2*(-1) = 0.5 + 0.5 + 0.25 = 1.25.
        let c = channel(
            Property::Translation,
            Interpolation::CubicSpline,
            &[0.0, 2.0],
            &[
                9.0, 9.0, 9.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, // key 0: in, value, out
                -1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 9.0, 9.0, 9.0, // key 1: in, value, out
            ],
        );
        assert!(
            (c.sample(1.0)[0] - 1.25).abs() < 1e-6,
            "{:?}",
            c.sample(1.0)
        );
        // At the keys, the values (never the tangents).
        assert_eq!(c.sample(0.0)[..3], [0.0, 0.0, 0.0]);
        assert_eq!(c.sample(2.0)[..3], [1.0, 0.0, 0.0]);
    }

    #[test]
    fn skinning_blends_the_palette() {
        let rest = [Vertex {
            position: [1.0, 0.0, 0.0],
            normal: [0.0, 1.0, 0.0],
            direction: [1.0, 0.0, 0.0, 0.5],
        }];
        let skin = [SkinVertex {
            joints: [0, 1, 0, 0],
            weights: [0.25, 0.75, 0.0, 0.0],
        }];
        let palette = [
            Mat4::IDENTITY,
            Mat4::from_translation(Vec3::new(0.0, 4.0, 0.0)),
        ];
        let out = skin_vertices(&rest, &skin, &palette);
        assert_eq!(out[0].position, [1.0, 3.0, 0.0]);
        assert_eq!(out[0].normal, [0.0, 1.0, 0.0]);
        assert_eq!(out[0].direction, [1.0, 0.0, 0.0, 0.5]);
    }
}
