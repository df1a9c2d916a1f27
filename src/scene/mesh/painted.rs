//! Painted maps and flow: what a style's `maps` and `flow` read from a mesh's named vertex
//! attributes (glTF `COLOR_n` past the first, and application attributes `_NAME`).
//!
//! - **Maps** scale four per-stroke values by a channel of an attribute (0..1): the density
//!   (0: no stroke is born there), the size, the opacity and the colour variance. The mesh
//!   carries them per vertex ([`Mesh::painted`]); the surface anchor's Generate interpolates
//!   them at each seed (its `MAPS` variant, bound only for a frame with maps).
//! - **Flow** is a vector attribute in the mesh's space: projected onto each vertex's tangent
//!   plane it replaces the UV or surface direction where its length (up to 1, the weight) is
//!   above 0, blended by the weight. It is baked into the vertices' directions once, so both
//!   anchors follow it with no shader code, and surface seeds keep it frame to frame.

use glam::{Vec3, Vec4};

use super::Mesh;

/// A named per-vertex attribute: four floats per vertex (fewer components padded with 0),
/// `None` for the vertices of primitives that lack it.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexAttribute {
    /// Its name in the file: `COLOR_1`, `_PAINTERLY_DENSITY`.
    pub name: String,
    /// One value per vertex of the mesh.
    pub values: Vec<Option<[f32; 4]>>,
}

/// The keys a map may scale, in the order of a vertex's four map values.
pub const MAP_KEYS: [&str; 4] = [
    "strokes.density",
    "brush.size",
    "brush.opacity",
    "strokes.color_variance",
];

/// Where a map reads: a channel of a named attribute (`COLOR_1.r`, `_WEIGHT.x`).
#[derive(Clone, Debug, PartialEq)]
pub struct MapSource {
    /// The attribute's name.
    pub attribute: String,
    /// Its channel, 0..4 (`r`/`x` to `a`/`w`).
    pub channel: usize,
}

impl std::str::FromStr for MapSource {
    type Err = String;
    /// `NAME.c` with `c` one of r g b a or x y z w.
    fn from_str(s: &str) -> Result<Self, String> {
        let (attribute, c) = s.rsplit_once('.').ok_or_else(|| {
            format!("'{s}' names no channel: write the attribute and its channel, as COLOR_1.r")
        })?;
        let channel = match c {
            "r" | "x" => 0,
            "g" | "y" => 1,
            "b" | "z" => 2,
            "a" | "w" => 3,
            _ => {
                return Err(format!(
                    "'{s}': the channel must be one of r g b a (or x y z w)"
                ));
            }
        };
        Ok(Self {
            attribute: attribute.to_string(),
            channel,
        })
    }
}

/// What a style paints onto its mesh: per-vertex map values and a flow attribute.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Painted {
    /// Per vertex: the density, size, opacity and colour-variance scales (1 where no map
    /// reads); `None` where the style has no maps.
    pub maps: Option<Vec<[f32; 4]>>,
    /// Per vertex: the flow vector (mesh space; its length, up to 1, the weight); `None`
    /// where the style has no flow.
    pub flow: Option<Vec<Vec3>>,
}

impl Mesh {
    /// The attribute called `name`, or an error that lists the mesh's attributes.
    pub fn attribute(&self, name: &str) -> Result<&VertexAttribute, String> {
        self.attributes
            .iter()
            .find(|a| a.name == name)
            .ok_or_else(|| {
                let names: Vec<&str> = self.attributes.iter().map(|a| a.name.as_str()).collect();
                format!(
                    "the mesh has no vertex attribute {name} (its attributes: {})",
                    if names.is_empty() {
                        "none past POSITION, NORMAL, TEXCOORD and COLOR_0".to_string()
                    } else {
                        names.join(", ")
                    }
                )
            })
    }

    /// Reads `maps` (a key of [`MAP_KEYS`] by index, and its source) and `flow` (an
    /// attribute's name) from the mesh's attributes into [`Mesh::painted`]. A map value is
    /// clamped to 0..1; a vertex without the attribute keeps 1 (its map has no effect there)
    /// and no flow.
    pub fn paint(&mut self, maps: &[(usize, MapSource)], flow: Option<&str>) -> Result<(), String> {
        let n = self.positions.len();
        if !maps.is_empty() {
            let mut values = vec![[1.0f32; 4]; n];
            for (slot, source) in maps {
                let a = self.attribute(&source.attribute)?;
                for (v, x) in values.iter_mut().zip(&a.values) {
                    if let Some(x) = x {
                        let c = x[source.channel];
                        v[*slot] = if c.is_finite() {
                            c.clamp(0.0, 1.0)
                        } else {
                            1.0
                        };
                    }
                }
            }
            self.painted.maps = Some(values);
        }
        if let Some(name) = flow {
            let a = self.attribute(name)?;
            // In the mesh's own space: turned by the node transform baked into the vertex
            // (its weight, the length, kept).
            let baked = |i: usize, v: Vec3| match self.node_of.get(i) {
                Some(&k) => (self.node_linear[k as usize] * v).normalize_or_zero() * v.length(),
                None => v,
            };
            let flow = (a.values.iter().enumerate())
                .map(|(i, x)| {
                    let v = x.map_or(Vec3::ZERO, |x| Vec3::new(x[0], x[1], x[2]));
                    baked(i, v.clamp_length_max(1.0))
                })
                .map(|v| if v.is_finite() { v } else { Vec3::ZERO })
                .collect();
            self.painted.flow = Some(flow);
        }
        Ok(())
    }
}

/// `directions` (a vertex's unit direction and confidence, [`super::stroke_directions`]) with
/// the flow painted over them: where a vertex's flow has a weight above 0, its direction
/// turns towards the flow projected onto the tangent plane (a line field: the flow's sign is
/// matched to the direction's first) by the weight, and its confidence rises to 1 by it.
pub fn comb(directions: &mut [[f32; 4]], normals: &[Vec3], flow: &[Vec3]) {
    for ((d, n), f) in directions.iter_mut().zip(normals).zip(flow) {
        let w = f.length().min(1.0);
        let along = (*f - *n * n.dot(*f)).normalize_or_zero();
        if w.is_nan() || w <= 0.0 || along == Vec3::ZERO {
            continue;
        }
        let old = Vec4::from(*d);
        let before = old.truncate();
        let along = if before.dot(along) < 0.0 {
            -along
        } else {
            along
        };
        let dir = (before * (1.0 - w) + along * w).normalize_or(along);
        *d = dir.extend(old.w + (1.0 - old.w) * w).to_array();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_sources_parse_and_say_what_is_wrong() {
        let m: MapSource = "COLOR_1.r".parse().unwrap();
        assert_eq!((m.attribute.as_str(), m.channel), ("COLOR_1", 0));
        let m: MapSource = "_PAINTERLY.MAPS.w".parse().unwrap();
        assert_eq!((m.attribute.as_str(), m.channel), ("_PAINTERLY.MAPS", 3));
        assert!(
            "COLOR_1"
                .parse::<MapSource>()
                .unwrap_err()
                .contains("no channel")
        );
        assert!(
            "COLOR_1.q"
                .parse::<MapSource>()
                .unwrap_err()
                .contains("one of r g b a")
        );
    }

    #[test]
    fn flow_turns_directions_by_its_weight_in_the_tangent_plane() {
        let n = [Vec3::Z; 4];
        let mut d = [
            [1.0, 0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0, 0.2],
            [1.0, 0.0, 0.0, 1.0],
            [0.0; 4],
        ];
        // Full weight along y (with a normal part that the projection drops); half weight;
        // none; a vertex with no direction of its own.
        let flow = [
            Vec3::new(0.0, 2.0, 5.0),
            Vec3::new(0.0, -0.5, 0.0),
            Vec3::ZERO,
            Vec3::new(0.0, 1.0, 0.0),
        ];
        comb(&mut d, &n, &flow);
        let close = |a: [f32; 4], b: [f32; 4]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-5);
        assert!(close(d[0], [0.0, 1.0, 0.0, 1.0]), "{:?}", d[0]);
        let h = std::f32::consts::FRAC_1_SQRT_2;
        // -y matched to +x's side: halfway between x and -y, confidence 0.2 + 0.8 * 0.5.
        assert!(close(d[1], [h, -h, 0.0, 0.6]), "{:?}", d[1]);
        assert_eq!(d[2], [1.0, 0.0, 0.0, 1.0]);
        assert!(close(d[3], [0.0, 1.0, 0.0, 1.0]), "{:?}", d[3]);
    }
}
