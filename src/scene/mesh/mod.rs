//! Mesh preparation, once per model on the CPU: load, validate, normals, stroke directions.

mod direction;
mod load;
mod normals;
pub mod seeds;
pub mod shapes;

pub use direction::{DirectionSource, DirectionStats, stroke_directions};
pub use load::{MeshError, load_obj, parse_obj};
pub use normals::smooth_normals;

use glam::{Vec2, Vec3};

use crate::frame::types::Vertex;

/// An indexed triangle mesh as loaded or generated.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Per-vertex normals; empty when the source had none.
    pub normals: Vec<Vec3>,
    /// Per-vertex texture coordinates; empty when the source had none.
    pub uvs: Vec<Vec2>,
    /// Three indices per triangle.
    pub indices: Vec<u32>,
}

/// Axis-aligned bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Smallest corner.
    pub min: Vec3,
    /// Largest corner.
    pub max: Vec3,
}

impl Bounds {
    /// The bounds of `points`.
    pub fn of(points: &[Vec3]) -> Self {
        let init = Bounds {
            min: Vec3::splat(f32::INFINITY),
            max: Vec3::splat(f32::NEG_INFINITY),
        };
        points.iter().fold(init, |b, &p| Bounds {
            min: b.min.min(p),
            max: b.max.max(p),
        })
    }
    /// The box's centre.
    pub fn center(&self) -> Vec3 {
        0.5 * (self.min + self.max)
    }
    /// The box's diagonal length.
    pub fn diagonal(&self) -> f32 {
        (self.max - self.min).length()
    }
}

/// A mesh ready for the G-buffer pass.
#[derive(Clone, Debug)]
pub struct PreparedMesh {
    /// One vertex record each (position, normal, direction).
    pub vertices: Vec<Vertex>,
    /// Three indices per triangle.
    pub indices: Vec<u32>,
    /// Object-space bounds.
    pub bounds: Bounds,
    /// Where the directions came from.
    pub directions: DirectionStats,
    /// True when the normals were computed here rather than read from the source.
    pub computed_normals: bool,
}

impl Mesh {
    /// Checks the mesh can be drawn: at least one triangle, indices in range, finite positions.
    pub fn validate(&self) -> Result<(), MeshError> {
        if self.positions.is_empty() {
            return Err(MeshError::NoVertices);
        }
        if self.indices.len() < 3 {
            return Err(MeshError::NoFaces);
        }
        if let Some(i) = self.positions.iter().position(|p| !p.is_finite()) {
            return Err(MeshError::NonFinite {
                vertex: i,
                value: self.positions[i].to_array(),
            });
        }
        let n = self.positions.len();
        if let Some(&i) = self.indices.iter().find(|&&i| i as usize >= n) {
            return Err(MeshError::IndexOutOfRange {
                index: i as usize,
                vertices: n,
            });
        }
        Ok(())
    }

    /// Validates, fills in missing normals, computes stroke directions (UV tangents where
    /// they exist, the surface direction elsewhere).
    pub fn prepare(self) -> Result<PreparedMesh, MeshError> {
        self.prepare_with(Some(DirectionSource::Auto))
    }

    /// As [`Mesh::prepare`], with the directions from `source`; `None` skips computing them
    /// (the frame does not align strokes to the mesh) and leaves zero directions.
    pub fn prepare_with(
        mut self,
        source: Option<DirectionSource>,
    ) -> Result<PreparedMesh, MeshError> {
        self.validate()?;
        let bounds = Bounds::of(&self.positions);
        let computed_normals = self.normals.len() != self.positions.len()
            || self
                .normals
                .iter()
                .any(|n| !n.is_finite() || n.length_squared() == 0.0);
        if computed_normals {
            self.normals = smooth_normals(&self.positions, &self.indices);
        }
        let (dirs, directions) = match source {
            Some(source) => stroke_directions(&self, source),
            None => (
                vec![[0.0; 4]; self.positions.len()],
                DirectionStats::default(),
            ),
        };
        let vertices = self
            .positions
            .iter()
            .zip(&self.normals)
            .zip(&dirs)
            .map(|((p, n), d)| Vertex {
                position: p.to_array(),
                normal: n.to_array(),
                direction: *d,
            })
            .collect();
        Ok(PreparedMesh {
            vertices,
            indices: self.indices,
            bounds,
            directions,
            computed_normals,
        })
    }
}
