//! Morph targets (glTF's blend shapes): per vertex, each target's position and normal offset;
//! per set (a glTF mesh node's targets), its weights, fixed or animated. A pose is the rest
//! vertices plus the weighted offsets ([`morph_vertices`]); a skinned mesh is morphed first,
//! then skinned, as glTF orders them. The renderer moves a morphed mesh in place at each
//! frame's time, so its surface seeds, and with them its strokes, stay.

use glam::Vec3;

use super::rig::Interpolation;
use crate::frame::types::Vertex;

/// The most targets a set draws (a file's further targets are left out with a warning).
pub const MAX_TARGETS: usize = 8;

/// [`MorphVertex::set`] of a vertex no set moves.
pub const NO_SET: u32 = u32::MAX;

/// One vertex's morph offsets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MorphVertex {
    /// Its set's index in [`crate::scene::mesh::Mesh::morph_sets`] ([`NO_SET`]: none).
    pub set: u32,
    /// Each target's position offset (xyz) and normal offset (xyz), in the vertex's space.
    pub deltas: [[f32; 6]; MAX_TARGETS],
}

impl Default for MorphVertex {
    fn default() -> Self {
        Self {
            set: NO_SET,
            deltas: [[0.0; 6]; MAX_TARGETS],
        }
    }
}

/// A set of targets and its weights.
#[derive(Clone, Debug, PartialEq)]
pub struct MorphSet {
    /// Its node's name, for messages.
    pub name: String,
    /// Its weights when not animated (the node's, else its mesh's, else zeros), one a target.
    pub weights: Vec<f32>,
    /// Its weights over the first animation, where that animates them.
    pub track: Option<WeightTrack>,
}

impl MorphSet {
    /// Its weights at `t` seconds.
    pub fn weights_at(&self, t: f32) -> Vec<f32> {
        match &self.track {
            Some(track) => track.sample(t, self.weights.len()),
            None => self.weights.clone(),
        }
    }
}

/// An animation's weights of one set: `n` values a key (`3n` for cubic splines: in-tangents,
/// values, out-tangents).
#[derive(Clone, Debug, PartialEq)]
pub struct WeightTrack {
    /// Key times, seconds, increasing.
    pub times: Vec<f32>,
    /// Key values.
    pub values: Vec<f32>,
    /// How keys are joined.
    pub interpolation: Interpolation,
}

impl WeightTrack {
    /// The `n` weights at `t` seconds (clamped to the first and last keys), interpolated as
    /// the glTF specification's appendix says.
    pub fn sample(&self, t: f32, n: usize) -> Vec<f32> {
        let cubic = self.interpolation == Interpolation::CubicSpline;
        let stride = if cubic { 3 * n } else { n };
        let value = |i: usize, k: usize| self.values[i * stride + if cubic { n } else { 0 } + k];
        let keys = self.times.len();
        if keys == 0 || n == 0 || self.values.len() < keys * stride {
            return vec![0.0; n];
        }
        if keys == 1 || t <= self.times[0] {
            return (0..n).map(|k| value(0, k)).collect();
        }
        if t >= self.times[keys - 1] {
            return (0..n).map(|k| value(keys - 1, k)).collect();
        }
        let i = self.times.partition_point(|&k| k <= t) - 1;
        let dt = self.times[i + 1] - self.times[i];
        let u = if dt > 0.0 {
            (t - self.times[i]) / dt
        } else {
            0.0
        };
        (0..n)
            .map(|k| match self.interpolation {
                Interpolation::Step => value(i, k),
                Interpolation::Linear => value(i, k) + (value(i + 1, k) - value(i, k)) * u,
                Interpolation::CubicSpline => {
                    let (u2, u3) = (u * u, u * u * u);
                    let out_tangent = self.values[i * stride + 2 * n + k];
                    let in_tangent = self.values[(i + 1) * stride + k];
                    (2.0 * u3 - 3.0 * u2 + 1.0) * value(i, k)
                        + (u3 - 2.0 * u2 + u) * dt * out_tangent
                        + (-2.0 * u3 + 3.0 * u2) * value(i + 1, k)
                        + (u3 - u2) * dt * in_tangent
                }
            })
            .collect()
    }

    /// Its last key time.
    pub fn duration(&self) -> f32 {
        self.times.last().copied().unwrap_or(0.0)
    }
}

/// A mesh's morphs, ready for the GPU: each vertex's offsets and the sets' weights.
#[derive(Clone, Debug, PartialEq)]
pub struct MorphData {
    /// The sets.
    pub sets: Vec<MorphSet>,
    /// Per vertex, as the prepared mesh's vertices.
    pub vertices: Vec<MorphVertex>,
}

impl MorphData {
    /// Every set's weights at `t` seconds.
    pub fn weights_at(&self, t: f32) -> Vec<Vec<f32>> {
        self.sets.iter().map(|s| s.weights_at(t)).collect()
    }

    /// The longest animated set's last key (0 where none is animated).
    pub fn duration(&self) -> f32 {
        (self.sets.iter())
            .filter_map(|s| s.track.as_ref().map(WeightTrack::duration))
            .fold(0.0, f32::max)
    }

    /// Each vertex's farthest corners for weights in 0..1: the rest position plus the sum of
    /// its negative offsets, and plus the sum of its positive ones (a box that holds every
    /// such pose).
    pub fn extremes(&self, rest: &[Vertex]) -> Vec<Vec3> {
        let mut out = Vec::with_capacity(2 * rest.len());
        for (v, m) in rest.iter().zip(&self.vertices) {
            let p = Vec3::from(v.position);
            let (mut lo, mut hi) = (p, p);
            if m.set != NO_SET {
                for d in &m.deltas {
                    let d = Vec3::new(d[0], d[1], d[2]);
                    lo += d.min(Vec3::ZERO);
                    hi += d.max(Vec3::ZERO);
                }
            }
            out.extend([lo, hi]);
        }
        out
    }
}

/// `rest` morphed by `weights` (each set's): each vertex's position plus its set's weighted
/// position offsets, its normal plus the weighted normal offsets, renormalised (kept where
/// that vanishes); the stroke direction kept. The CPU's and the renderer's morph alike.
pub fn morph_vertices(rest: &[Vertex], morph: &[MorphVertex], weights: &[Vec<f32>]) -> Vec<Vertex> {
    rest.iter()
        .zip(morph)
        .map(|(v, m)| {
            let Some(w) = weights.get(m.set as usize) else {
                return *v;
            };
            let (mut p, mut n) = (Vec3::from(v.position), Vec3::from(v.normal));
            for (d, &wk) in m.deltas.iter().zip(w) {
                p += wk * Vec3::new(d[0], d[1], d[2]);
                n += wk * Vec3::new(d[3], d[4], d[5]);
            }
            Vertex {
                position: p.to_array(),
                normal: n.try_normalize().unwrap_or(Vec3::from(v.normal)).to_array(),
                direction: v.direction,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_interpolate_and_vertices_move_by_them() {
        let track = WeightTrack {
            times: vec![0.0, 1.0, 2.0],
            values: vec![0.0, 1.0, 1.0, 0.0, 0.5, 0.5],
            interpolation: Interpolation::Linear,
        };
        assert_eq!(track.sample(0.5, 2), [0.5, 0.5]);
        assert_eq!(track.sample(1.5, 2), [0.75, 0.25]);
        assert_eq!(track.sample(9.0, 2), [0.5, 0.5]);
        let step = WeightTrack {
            interpolation: Interpolation::Step,
            ..track.clone()
        };
        assert_eq!(step.sample(1.5, 2), [1.0, 0.0]);
        let rest = [Vertex {
            position: [1.0, 0.0, 0.0],
            normal: [0.0, 0.0, 1.0],
            direction: [1.0, 0.0, 0.0, 1.0],
        }];
        let mut m = MorphVertex {
            set: 0,
            ..Default::default()
        };
        m.deltas[0] = [0.0, 2.0, 0.0, 0.0, 1.0, -1.0];
        m.deltas[1] = [0.0, 0.0, 4.0, 0.0, 0.0, 0.0];
        let posed = morph_vertices(&rest, &[m], &[vec![0.5, 0.25]]);
        assert_eq!(posed[0].position, [1.0, 1.0, 1.0]);
        let n = Vec3::from(posed[0].normal);
        assert!(
            (n - Vec3::new(0.0, 1.0, 1.0).normalize()).length() < 1e-6,
            "{n}"
        );
        let data = MorphData {
            sets: vec![],
            vertices: vec![m],
        };
        assert_eq!(
            data.extremes(&rest),
            [Vec3::new(1.0, 0.0, 0.0), Vec3::new(1.0, 2.0, 4.0)]
        );
    }
}
