//! Mesh preparation, once per model on the CPU: load, validate, normals, stroke directions.

pub mod closed;
mod direction;
pub mod gltf;
mod load;
pub mod material;
pub mod morph;
mod normals;
pub mod painted;
pub mod rig;
pub mod seed_cache;
pub mod seeds;
pub mod shapes;
#[cfg(feature = "usd")]
pub mod usd;

pub use direction::{DirectionSource, DirectionStats, stroke_directions};
pub use load::{MeshError, load_model, load_obj, parse_model, parse_obj};

/// A model file's mesh and its cameras (glTF; an OBJ file has none).
pub struct LoadedModel {
    /// Everything the file draws, as one mesh.
    pub mesh: Mesh,
    /// The index ranges of `mesh` that are objects of their own (a glTF file's mesh nodes); one
    /// range over the whole mesh otherwise.
    pub parts: Vec<std::ops::Range<usize>>,
    /// The file's cameras.
    pub cameras: Vec<gltf::FileCamera>,
    /// The file's lights.
    pub lights: Vec<gltf::FileLight>,
    /// What the file says of its parts' and materials' styles (glTF `extras.painterly`).
    pub styles: ModelStyles,
}

/// What a model file says of its parts' styles: each part's own (a glTF node's
/// `extras.painterly`), its primitives' materials and theirs.
#[derive(Clone, Debug, Default)]
pub struct ModelStyles {
    /// One per part of [`LoadedModel::parts`], in order (none for a file without nodes).
    pub parts: Vec<PartStyle>,
    /// The file's materials, by index.
    pub materials: Vec<FileMaterial>,
}

/// One part's style and its primitives' materials.
#[derive(Clone, Debug, Default)]
pub struct PartStyle {
    /// Its name: the glTF node's (`node N` for one without).
    pub name: String,
    /// How errors and `--explain` name it: `node 'Body'`.
    pub label: String,
    /// Its own style keys.
    pub style: crate::settings::style::Style,
    /// Each primitive's index range of the model's mesh and its material (an index into
    /// [`ModelStyles::materials`]; `None`: the default material).
    pub primitives: Vec<(std::ops::Range<usize>, Option<usize>)>,
}

/// A model file's material, as styles name it.
#[derive(Clone, Debug, Default)]
pub struct FileMaterial {
    /// Its name in the file (scene files' `[[material]]` entries name it so).
    pub name: Option<String>,
    /// Its own style keys.
    pub style: crate::settings::style::Style,
}

/// One object of a model, with the style its file and a scene's materials give it.
#[derive(Clone, Debug)]
pub struct StyledPart {
    /// Its triangles.
    pub mesh: Mesh,
    /// Its name for `--explain`: the node and its material(s).
    pub label: String,
    /// The node's name (empty for a file without nodes): a style's split of one node keeps
    /// it, one object to Cryptomatte.
    pub name: String,
    /// Its keys over the scene's: its materials', then its node's.
    pub style: crate::settings::style::Style,
}

impl LoadedModel {
    /// The file's objects: one mesh per part (a glTF file's mesh nodes each get their own
    /// object id; an animated file's parts each carry the whole rig), or the whole mesh.
    pub fn objects(&self) -> Vec<Mesh> {
        (0..self.parts.len().max(1))
            .map(|k| self.object(k))
            .collect()
    }

    /// Object `k` of [`LoadedModel::objects`]: the whole mesh for a file of one part, else
    /// part `k`.
    fn object(&self, k: usize) -> Mesh {
        if self.parts.len() <= 1 {
            self.mesh.clone()
        } else {
            self.mesh.part(self.parts[k].clone())
        }
    }

    /// The file's objects with their styles: as [`LoadedModel::objects`], except that a part
    /// whose materials have different styles becomes one object per style (so that each
    /// material's strokes take its own). `scene` gives a material's style in a scene file, by
    /// name, over the file's own.
    pub fn styled_objects(
        &self,
        scene: &dyn Fn(&str) -> Option<crate::settings::style::Style>,
    ) -> Vec<StyledPart> {
        if self.styles.parts.len() != self.parts.len() {
            return self
                .objects()
                .into_iter()
                .map(|mesh| StyledPart {
                    mesh,
                    label: String::new(),
                    name: String::new(),
                    style: Default::default(),
                })
                .collect();
        }
        let mut out = Vec::new();
        for (k, part) in self.styles.parts.iter().enumerate() {
            // The part's primitives grouped by their materials' styles, in first-use order:
            // (the style, the index slots of its triangles, the materials' names).
            let mut groups: Vec<(crate::settings::style::Style, Vec<usize>, Vec<String>)> =
                Vec::new();
            for (range, m) in &part.primitives {
                let file = m.and_then(|i| self.styles.materials.get(i));
                let own = file.map(|f| f.style.clone()).unwrap_or_default();
                let name = file.and_then(|f| f.name.clone());
                let style = match name.as_deref().and_then(scene) {
                    Some(s) => s.over(&own),
                    None => own,
                };
                let name = name.unwrap_or_else(|| {
                    m.map_or("default material".into(), |i| format!("material {i}"))
                });
                let at = match groups.iter().position(|g| g.0 == style) {
                    Some(at) => at,
                    None => {
                        groups.push((style, Vec::new(), Vec::new()));
                        groups.len() - 1
                    }
                };
                groups[at].1.extend(range.clone());
                if !groups[at].2.contains(&name) {
                    groups[at].2.push(name);
                }
            }
            if groups.is_empty() {
                groups.push(Default::default());
            }
            let split = groups.len() > 1;
            for (style, slots, names) in groups {
                // One style: the part as `objects` makes it; several: each style's triangles.
                let mesh = if split {
                    self.mesh
                        .part_of(slots.iter().map(|&i| self.mesh.indices[i]))
                } else {
                    self.object(k)
                };
                out.push(StyledPart {
                    name: part.name.clone(),
                    mesh,
                    label: format!("{} ({})", part.label, names.join(", ")),
                    style: part.style.over(&style),
                });
            }
        }
        out
    }

    /// The names of the file's materials (those that have one).
    pub fn material_names(&self) -> Vec<&str> {
        self.styles
            .materials
            .iter()
            .filter_map(|m| m.name.as_deref())
            .collect()
    }
}

impl From<gltf::GltfScene> for LoadedModel {
    fn from(scene: gltf::GltfScene) -> Self {
        Self {
            mesh: scene.mesh,
            parts: scene.parts,
            cameras: scene.cameras,
            lights: scene.lights,
            styles: scene.styles,
        }
    }
}

impl From<Mesh> for LoadedModel {
    /// One object over the whole mesh, no cameras.
    fn from(mesh: Mesh) -> Self {
        Self {
            parts: std::iter::once(0..mesh.indices.len()).collect(),
            mesh,
            cameras: Vec::new(),
            lights: Vec::new(),
            styles: ModelStyles::default(),
        }
    }
}
pub use normals::{smooth_normals, wind_with_normals};

use glam::{Vec2, Vec3, Vec4};

use material::{AlbedoTexture, MaterialData};

use crate::pod::Vertex;

/// An indexed triangle mesh as loaded or generated.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Per-vertex normals; empty when the source had none.
    pub normals: Vec<Vec3>,
    /// Per-vertex texture coordinates, v running down the image (glTF's convention; an OBJ
    /// with textures has its v flipped on load); empty when the source had none.
    pub uvs: Vec<Vec2>,
    /// Three indices per triangle.
    pub indices: Vec<u32>,
    /// Per-vertex albedo multiplier (RGB display-referred, alpha unused: a material's base
    /// colour times its vertex colour); empty when the source had none.
    pub colors: Vec<Vec4>,
    /// Per-vertex tangents from the file (xyz, w the bitangent's handedness): stroke
    /// directions with confidence 1 where non-zero; empty when the source had none.
    pub tangents: Vec<Vec4>,
    /// Base-colour textures.
    pub textures: Vec<AlbedoTexture>,
    /// Per-vertex index into `textures` ([`crate::pod::NO_TEXTURE`]: untextured);
    /// empty when `textures` is.
    pub texture_of: Vec<u32>,
    /// Per-vertex palette indices of the joints that move it (animated and skinned files);
    /// empty for a static mesh.
    pub joints: Vec<[u32; 4]>,
    /// Their weights (non-negative, summing to 1), one set per vertex with `joints`.
    pub weights: Vec<[f32; 4]>,
    /// The hierarchy, animations and joint palette the joints index; `None` for a static mesh.
    pub rig: Option<rig::Rig>,
    /// Named attributes a style's maps and flow may read (glTF `COLOR_n` past the first and
    /// `_NAME` attributes); empty when the source had none.
    pub attributes: Vec<painted::VertexAttribute>,
    /// What a style painted onto the mesh from its attributes ([`Mesh::paint`]).
    pub painted: painted::Painted,
    /// Per vertex, an index into `node_linear`: the linear part of the glTF node transform
    /// baked into its position, which a flow attribute (a direction in the mesh's own space)
    /// is carried by too; empty where nothing was baked (identity).
    pub node_of: Vec<u32>,
    /// The baked transforms' linear parts `node_of` indexes.
    pub node_linear: Vec<glam::Mat3>,
    /// The names of the mesh's materials (a glTF material's or an OBJ `usemtl`'s, or
    /// [`DEFAULT_MATERIAL`]), which `material_of` indexes: what Cryptomatte's `CryptoMaterial`
    /// names. Empty: the whole mesh is one unnamed material.
    pub materials: Vec<String>,
    /// Per vertex, its material's index in `materials`; empty where `materials` is.
    pub material_of: Vec<u32>,
    /// Morph target sets (a glTF mesh node's targets each), which `morph` indexes.
    pub morph_sets: Vec<morph::MorphSet>,
    /// Per vertex, its morph offsets; empty for a mesh without morph targets.
    pub morph: Vec<morph::MorphVertex>,
}

/// How a mesh names the material of its triangles that no file material covers.
pub const DEFAULT_MATERIAL: &str = "default material";

/// A mesh's materials as the GPU draws them apart: their names and the runs of triangles of
/// each ([`Mesh::materials`], made by [`Mesh::prepare_with`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MaterialRuns {
    /// The materials' names (never empty: a mesh without any has [`DEFAULT_MATERIAL`]).
    pub names: Vec<String>,
    /// Each run of consecutive triangles of one material: its first index, its index count
    /// and its material's index in `names`, in index order, covering every index.
    pub runs: Vec<[u32; 3]>,
}

impl MaterialRuns {
    /// The runs of `indices` (three a triangle) whose triangles take their first corner's
    /// material in `material_of` (empty: every triangle is `names`' first).
    pub fn of(names: &[String], material_of: &[u32], indices: &[u32]) -> Self {
        let names = if names.is_empty() {
            vec![DEFAULT_MATERIAL.to_string()]
        } else {
            names.to_vec()
        };
        let mut runs: Vec<[u32; 3]> = Vec::new();
        for (t, tri) in indices.chunks_exact(3).enumerate() {
            let m = material_of.get(tri[0] as usize).copied().unwrap_or(0);
            match runs.last_mut() {
                Some(run) if run[2] == m => run[1] += 3,
                _ => runs.push([3 * t as u32, 3, m]),
            }
        }
        Self { names, runs }
    }
}

impl Mesh {
    /// The triangles of `indices[range]` as a mesh of their own: the vertices they use (in
    /// first-use order) with every per-vertex attribute the mesh has, its textures and rig.
    pub fn part(&self, range: std::ops::Range<usize>) -> Mesh {
        self.part_of(self.indices[range].iter().copied())
    }

    /// The triangles whose corners are `corners` (vertex indices, three per triangle) as a
    /// mesh of their own, as [`Mesh::part`] makes it.
    pub fn part_of(&self, corners: impl Iterator<Item = u32>) -> Mesh {
        let mut map = std::collections::HashMap::new();
        let mut used = Vec::new();
        let indices = corners
            .map(|i| {
                *map.entry(i).or_insert_with(|| {
                    used.push(i as usize);
                    used.len() as u32 - 1
                })
            })
            .collect();
        fn pick<T: Copy>(all: &[T], used: &[usize]) -> Vec<T> {
            if all.is_empty() {
                Vec::new()
            } else {
                used.iter().map(|&i| all[i]).collect()
            }
        }
        Mesh {
            positions: pick(&self.positions, &used),
            normals: pick(&self.normals, &used),
            uvs: pick(&self.uvs, &used),
            indices,
            colors: pick(&self.colors, &used),
            tangents: pick(&self.tangents, &used),
            textures: self.textures.clone(),
            texture_of: pick(&self.texture_of, &used),
            joints: pick(&self.joints, &used),
            weights: pick(&self.weights, &used),
            rig: self.rig.clone(),
            attributes: self
                .attributes
                .iter()
                .map(|a| painted::VertexAttribute {
                    name: a.name.clone(),
                    values: pick(&a.values, &used),
                })
                .collect(),
            painted: painted::Painted {
                maps: self.painted.maps.as_ref().map(|m| pick(m, &used)),
                flow: self.painted.flow.as_ref().map(|f| pick(f, &used)),
                texture: self.painted.texture.clone(),
                flow_texture: self.painted.flow_texture.clone(),
            },
            node_of: pick(&self.node_of, &used),
            node_linear: self.node_linear.clone(),
            materials: self.materials.clone(),
            material_of: pick(&self.material_of, &used),
            morph_sets: self.morph_sets.clone(),
            morph: pick(&self.morph, &used),
        }
    }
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
    /// The smallest box holding both.
    pub fn union(&self, other: &Bounds) -> Bounds {
        Bounds {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }
    /// The box's centre.
    pub fn center(&self) -> Vec3 {
        0.5 * (self.min + self.max)
    }
    /// The box's diagonal length.
    pub fn diagonal(&self) -> f32 {
        (self.max - self.min).length()
    }
    /// Its eight corners: corner `i` takes the maximum on x where bit 0 of `i` is set, on y
    /// for bit 1, on z for bit 2.
    pub fn corners(&self) -> [Vec3; 8] {
        let pick = |i: usize, bit: usize, lo: f32, hi: f32| if i & bit == 0 { lo } else { hi };
        std::array::from_fn(|i| {
            Vec3::new(
                pick(i, 1, self.min.x, self.max.x),
                pick(i, 2, self.min.y, self.max.y),
                pick(i, 4, self.min.z, self.max.z),
            )
        })
    }
    /// The box around this one carried by `m` (object to world, say).
    pub fn transformed(&self, m: &glam::Mat4) -> Bounds {
        Bounds::of(&self.corners().map(|c| m.transform_point3(c)))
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
    /// Triangles that wound clockwise around the source's normals and were rewound
    /// ([`wind_with_normals`]).
    pub rewound: usize,
    /// Vertex colours and textures; `None` when the mesh has neither.
    pub material: Option<MaterialData>,
    /// Joints, weights and the rig that poses the vertices; `None` for a static mesh. The
    /// vertices are then in their rest (bind) space, and `bounds` holds every pose of the
    /// rig's first animation.
    pub skin: Option<SkinData>,
    /// The painted density, size, opacity and colour-variance scales per vertex, and the
    /// texture maps with their UVs ([`painted::Painted`]); `None` without maps.
    pub maps: Option<painted::PreparedMaps>,
    /// The flow texture and one UV a vertex, where a style's flow reads a texture
    /// ([`painted::Painted::flow_texture`]).
    pub flow_texture: Option<(painted::MapImage, Vec<[f32; 2]>)>,
    /// Its materials' names and the runs of triangles of each (what Cryptomatte's
    /// `CryptoMaterial` layer tells apart).
    pub materials: MaterialRuns,
    /// Its morph targets and their weights; `None` without.
    pub morph: Option<morph::MorphData>,
}

/// A posed mesh's skinning data, ready for the GPU.
#[derive(Clone, Debug, PartialEq)]
pub struct SkinData {
    /// One record per vertex.
    pub vertices: Vec<crate::pod::SkinVertex>,
    /// The hierarchy, animation and palette.
    pub rig: rig::Rig,
}

/// Poses sampled across an animation for the bounds of a skinned mesh.
const BOUNDS_POSES: usize = 33;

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
        // A point (size 0) is a degenerate mesh, refused where it matters; a size outside the
        // range is a unit f32 cannot carry through the frame's products.
        let (lo, hi) = self.positions.iter().fold(
            (glam::DVec3::INFINITY, glam::DVec3::NEG_INFINITY),
            |(lo, hi), p| (lo.min(p.as_dvec3()), hi.max(p.as_dvec3())),
        );
        let size = (hi - lo).length();
        if size > 0.0 && !(load::MIN_MODEL_SIZE..=load::MAX_MODEL_SIZE).contains(&size) {
            return Err(MeshError::Scale { size });
        }
        let n = self.positions.len();
        if let Some(&i) = self.indices.iter().find(|&&i| i as usize >= n) {
            return Err(MeshError::IndexOutOfRange {
                index: i as usize,
                vertices: n,
            });
        }
        let attribute = |name: &'static str, len: usize, finite: Option<usize>| {
            if len != 0 && len != n {
                return Err(MeshError::Attribute {
                    name,
                    problem: format!("{len} values for {n} vertices"),
                });
            }
            match finite {
                Some(v) => Err(MeshError::Attribute {
                    name,
                    problem: format!("vertex {v} has a non-finite value"),
                }),
                None => Ok(()),
            }
        };
        attribute(
            "uv",
            self.uvs.len(),
            self.uvs.iter().position(|t| !t.is_finite()),
        )?;
        attribute(
            "colour",
            self.colors.len(),
            self.colors.iter().position(|c| !c.is_finite()),
        )?;
        attribute(
            "tangent",
            self.tangents.len(),
            self.tangents.iter().position(|t| !t.is_finite()),
        )?;
        attribute("texture", self.texture_of.len(), None)?;
        attribute("material", self.material_of.len(), None)?;
        attribute(
            "morph target",
            self.morph.len(),
            (self.morph.iter()).position(|m| m.deltas.iter().flatten().any(|d| !d.is_finite())),
        )?;
        if let Some(v) = (self.material_of.iter()).position(|&m| m as usize >= self.materials.len())
        {
            return Err(MeshError::Attribute {
                name: "material",
                problem: format!(
                    "vertex {v} names material {} of {}",
                    self.material_of[v],
                    self.materials.len()
                ),
            });
        }
        attribute(
            "weights",
            self.weights.len(),
            self.weights
                .iter()
                .position(|w| w.iter().any(|x| !x.is_finite() || *x < 0.0)),
        )?;
        if self.joints.len() != self.weights.len() {
            return Err(MeshError::Attribute {
                name: "joints",
                problem: format!(
                    "{} joint sets for {} weight sets",
                    self.joints.len(),
                    self.weights.len()
                ),
            });
        }
        if !self.joints.is_empty() {
            let palette = self.rig.as_ref().map_or(0, |r| r.palette.len()) as u32;
            if let Some(v) = self
                .joints
                .iter()
                .position(|j| j.iter().any(|&j| j >= palette))
            {
                return Err(MeshError::Attribute {
                    name: "joints",
                    problem: format!(
                        "vertex {v} names joint {:?} of a palette of {palette}",
                        self.joints[v]
                    ),
                });
            }
        }
        let textures = self.textures.len() as u32;
        if let Some(v) = self
            .texture_of
            .iter()
            .position(|&t| t != crate::pod::NO_TEXTURE && t >= textures)
        {
            return Err(MeshError::Attribute {
                name: "texture",
                problem: format!(
                    "vertex {v} names texture {} of {textures}",
                    self.texture_of[v]
                ),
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
        let rewound = if computed_normals {
            self.normals = smooth_normals(&self.positions, &self.indices);
            0
        } else {
            normals::wind_with_normals(&self.positions, &self.normals, &mut self.indices)
        };
        if rewound > 0 {
            log::warn!(
                "{rewound} of {} triangles wound clockwise around their own normals: rewound, \
                 so their lit side faces the light",
                self.indices.len() / 3
            );
        }
        let (dirs, directions) = match source {
            Some(source) => {
                let (mut dirs, stats) = stroke_directions(&self, source);
                if let Some(flow) = &self.painted.flow {
                    painted::comb(&mut dirs, &self.normals, flow);
                }
                (dirs, stats)
            }
            None => (
                vec![[0.0; 4]; self.positions.len()],
                DirectionStats::default(),
            ),
        };
        let material = MaterialData::new(
            self.positions.len(),
            &self.colors,
            &self.uvs,
            &self.texture_of,
            std::mem::take(&mut self.textures),
        );
        let vertices: Vec<Vertex> = self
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
        let skin = self
            .rig
            .take()
            .filter(|_| !self.joints.is_empty())
            .map(|rig| SkinData {
                vertices: self
                    .joints
                    .iter()
                    .zip(&self.weights)
                    .map(|(&joints, &weights)| crate::pod::SkinVertex { joints, weights })
                    .collect(),
                rig,
            });
        let morph = (!self.morph.is_empty()).then(|| morph::MorphData {
            sets: std::mem::take(&mut self.morph_sets),
            vertices: std::mem::take(&mut self.morph),
        });
        let bounds = pose_bounds(bounds, &vertices, skin.as_ref(), morph.as_ref());
        let materials = MaterialRuns::of(&self.materials, &self.material_of, &self.indices);
        Ok(PreparedMesh {
            materials,
            vertices,
            indices: self.indices,
            bounds,
            skin,
            directions,
            computed_normals,
            rewound,
            material,
            flow_texture: (self.painted.flow_texture.take())
                .map(|t| (t, self.uvs.iter().map(|uv| uv.to_array()).collect())),
            maps: self.painted.maps.map(|vertices| painted::PreparedMaps {
                vertices,
                texture: (self.painted.texture.take())
                    .map(|t| (t, self.uvs.iter().map(|uv| uv.to_array()).collect())),
            }),
            morph,
        })
    }
}

/// The bounds of every pose of a mesh of `rest` vertices: `bounds` (the rest pose's) for a
/// static one; for a morphed one also each vertex's morph extremes; for a skinned one
/// [`BOUNDS_POSES`] poses over the first animation, each morphed at its time first.
fn pose_bounds(
    bounds: Bounds,
    rest: &[Vertex],
    skin: Option<&SkinData>,
    morph: Option<&morph::MorphData>,
) -> Bounds {
    let at = |t: f32| match morph {
        Some(m) => morph::morph_vertices(rest, &m.vertices, &m.weights_at(t)),
        None => rest.to_vec(),
    };
    match (skin, morph) {
        (None, None) => bounds,
        (None, Some(m)) => bounds.union(&Bounds::of(&m.extremes(rest))),
        (Some(k), _) => {
            let d = k.rig.duration().max(morph.map_or(0.0, |m| m.duration()));
            let posed: Vec<Vec3> = (0..BOUNDS_POSES)
                .flat_map(|i| {
                    let t = d * i as f32 / (BOUNDS_POSES - 1) as f32;
                    rig::skin_vertices(&at(t), &k.vertices, &k.rig.palette(t))
                })
                .map(|v| Vec3::from(v.position))
                .collect();
            Bounds::of(&posed)
        }
    }
}

impl PreparedMesh {
    /// Its vertices in the pose at `t` seconds, as the GPU draws them: morphed, then skinned
    /// by its first animation; `None` for a static mesh without morph targets.
    pub fn posed_vertices(&self, t: f32) -> Option<Vec<Vertex>> {
        if self.skin.is_none() && self.morph.is_none() {
            return None;
        }
        let rest = match &self.morph {
            Some(m) => morph::morph_vertices(&self.vertices, &m.vertices, &m.weights_at(t)),
            None => self.vertices.clone(),
        };
        Some(match &self.skin {
            Some(k) => rig::skin_vertices(&rest, &k.vertices, &k.rig.palette(t)),
            None => rest,
        })
    }
}
