//! One triangle primitive of a glTF file into the merged mesh: its positions, normals,
//! tangents, UVs, colours (times the base-colour factor) and base-colour texture.

use std::collections::HashMap;
use std::path::Path;

use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};

use super::super::Mesh;
use super::super::material::{AlbedoTexture, Wrap, linear_to_srgb};
use super::super::normals::smooth_normals;
use super::FileCamera;
use super::skins::{Placement, skin_weights};
use crate::pod::NO_TEXTURE;
use crate::scene::mesh::morph::{MAX_TARGETS, MorphVertex};

/// The merged mesh as the primitives are read, with what the file adds beside it.
#[derive(Default)]
pub(super) struct Builder {
    pub(super) mesh: Mesh,
    pub(super) textures: Vec<AlbedoTexture>,
    /// (image, wrap u, wrap v, nearest) to its index in `textures`.
    pub(super) texture_index: HashMap<(usize, [Wrap; 2], bool), u32>,
    pub(super) cameras: Vec<FileCamera>,
    pub(super) lights: Vec<super::FileLight>,
    pub(super) skipped: Vec<String>,
    /// Whether any primitive had texture coordinates (else the zeros are dropped).
    pub(super) has_uv: bool,
    /// Each mesh node's index range.
    pub(super) parts: Vec<std::ops::Range<usize>>,
    /// Each part's and material's style.
    pub(super) styles: crate::scene::mesh::ModelStyles,
    /// The morph set of the node whose primitives are being read, where its mesh has
    /// targets.
    pub(super) morph_set: Option<u32>,
}

/// A primitive's morph targets as each vertex's offsets (the first
/// [`MAX_TARGETS`] targets; none without targets): positions by `world`'s linear part, normals
/// by `normal_matrix`, as its vertices are placed.
fn morph_deltas<'a, 's, F>(
    prim: &gltf::Primitive,
    reader: &gltf::mesh::Reader<'a, 's, F>,
    n: usize,
    world: Mat4,
    normal_matrix: Mat3,
) -> Result<Vec<[[f32; 6]; MAX_TARGETS]>, String>
where
    F: Clone + Fn(gltf::Buffer<'a>) -> Option<&'s [u8]>,
{
    use gltf::accessor::{DataType as T, Dimensions as D};
    let targets: Vec<_> = prim.morph_targets().collect();
    if targets.is_empty() {
        return Ok(Vec::new());
    }
    if targets.len() > MAX_TARGETS {
        log::warn!(
            "it has {} morph targets; the first {MAX_TARGETS} are drawn",
            targets.len()
        );
    }
    for (k, t) in targets.iter().enumerate().take(MAX_TARGETS) {
        for (what, a) in [("POSITION", t.positions()), ("NORMAL", t.normals())] {
            if let Some(a) = a {
                let what = format!("morph target {k}'s {what}");
                super::accessors::check_accessor(&a, &what)?;
                super::accessors::check_type(&a, &what, &[D::Vec3], &[T::F32])?;
                if a.count() != n {
                    return Err(format!("{what} has {} values for {n} positions", a.count()));
                }
            }
        }
    }
    let linear = Mat3::from_mat4(world);
    let mut out = vec![[[0.0f32; 6]; MAX_TARGETS]; n];
    for (k, (positions, normals, _)) in reader.read_morph_targets().take(MAX_TARGETS).enumerate() {
        for (v, d) in positions.into_iter().flatten().enumerate() {
            let d = linear * Vec3::from(d);
            out[v][k][..3].copy_from_slice(&d.to_array());
        }
        for (v, d) in normals.into_iter().flatten().enumerate() {
            let d = normal_matrix * Vec3::from(d);
            out[v][k][3..].copy_from_slice(&d.to_array());
        }
    }
    if out.iter().flatten().flatten().any(|d| !d.is_finite()) {
        return Err("a morph target's offset is not finite".into());
    }
    Ok(out)
}

/// Extends the merged mesh's morph offsets by a primitive's `n` vertices: `deltas` in `set`,
/// or none (the vertices of a primitive without targets; none at all until one has them).
fn extend_morph(m: &mut Mesh, n: usize, set: Option<u32>, deltas: Vec<[[f32; 6]; MAX_TARGETS]>) {
    let set = set.filter(|_| !deltas.is_empty());
    if m.morph.is_empty() && set.is_none() {
        return;
    }
    m.morph.resize(m.positions.len(), MorphVertex::default());
    match set {
        Some(set) => m
            .morph
            .extend(deltas.into_iter().map(|deltas| MorphVertex { set, deltas })),
        None => m
            .morph
            .resize(m.positions.len() + n, MorphVertex::default()),
    }
}

/// The index of `material`'s name in `names` (its name in the file, `material N` for one
/// without, [`crate::scene::mesh::DEFAULT_MATERIAL`] for glTF's default), added at first use.
fn material_slot(names: &mut Vec<String>, material: &gltf::Material) -> u32 {
    let name = match (material.name(), material.index()) {
        (Some(name), _) => name.to_string(),
        (None, Some(i)) => format!("material {i}"),
        (None, None) => crate::scene::mesh::DEFAULT_MATERIAL.to_string(),
    };
    match names.iter().position(|n| *n == name) {
        Some(at) => at as u32,
        None => {
            names.push(name);
            names.len() as u32 - 1
        }
    }
}

pub(super) fn wrap(mode: gltf::texture::WrappingMode) -> Wrap {
    match mode {
        gltf::texture::WrappingMode::Repeat => Wrap::Repeat,
        gltf::texture::WrappingMode::ClampToEdge => Wrap::Clamp,
        gltf::texture::WrappingMode::MirroredRepeat => Wrap::Mirror,
    }
}

/// An image of the file as 8-bit RGBA.
pub(super) fn rgba(data: &gltf::image::Data) -> Result<image::RgbaImage, String> {
    use gltf::image::Format;
    let (w, h) = (data.width, data.height);
    let px = &data.pixels;
    let expand = |channels: usize| -> Vec<u8> {
        px.chunks_exact(channels)
            .flat_map(|c| match channels {
                1 => [c[0], c[0], c[0], 255],
                2 => [c[0], c[0], c[0], c[1]],
                3 => [c[0], c[1], c[2], 255],
                _ => [c[0], c[1], c[2], c[3]],
            })
            .collect()
    };
    let raw = match data.format {
        Format::R8 => expand(1),
        Format::R8G8 => expand(2),
        Format::R8G8B8 => expand(3),
        Format::R8G8B8A8 => expand(4),
        other => {
            return Err(format!(
                "its image format {other:?} is not supported (8-bit images only)"
            ));
        }
    };
    image::RgbaImage::from_raw(w, h, raw)
        .ok_or_else(|| format!("its {w}x{h} image has the wrong number of pixels"))
}

impl Builder {
    #[allow(clippy::too_many_arguments)] // reason: one call site; the file's parts, read once
    pub(super) fn primitive(
        &mut self,
        prim: &gltf::Primitive,
        placement: Placement,
        buffers: &[gltf::buffer::Data],
        images: &mut Option<Vec<gltf::image::Data>>,
        document: &gltf::Document,
        base: Option<&Path>,
    ) -> Result<(), String> {
        super::accessors::check_primitive(prim)?;
        let reader = prim.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
        let positions: Vec<Vec3> = reader
            .read_positions()
            .ok_or("its POSITION accessor cannot be read as three floats")?
            .map(Vec3::from)
            .collect();
        let n = positions.len();
        let indices: Vec<u32> = match reader.read_indices() {
            Some(i) => i.into_u32().collect(),
            None => (0..n as u32).collect(),
        };
        if let Some(&i) = indices.iter().find(|&&i| i as usize >= n) {
            return Err(format!("index {i} is past its {n} vertices"));
        }
        if indices.len() % 3 != 0 {
            return Err(format!(
                "{} indices is not a whole number of triangles",
                indices.len()
            ));
        }
        // Placed vertices move by their node's world matrix now; rigged ones stay in their
        // own space, with the palette entries that move them.
        let world = match placement {
            Placement::Baked(world) => world,
            _ => Mat4::IDENTITY,
        };
        let (joints, weights) = match placement {
            Placement::Baked(_) => (Vec::new(), Vec::new()),
            Placement::Rigid(slot) => (vec![[slot, 0, 0, 0]; n], vec![[1.0, 0.0, 0.0, 0.0]; n]),
            Placement::Skinned { base, count } => skin_weights(
                reader.read_joints(0).map(|j| j.into_u16().collect()),
                reader.read_weights(0).map(|w| w.into_f32().collect()),
                n,
                base,
                count,
            )?,
        };
        let normal_matrix = {
            let m = Mat3::from_mat4(world);
            if m.determinant().abs() > f32::MIN_POSITIVE {
                m.inverse().transpose()
            } else {
                m
            }
        };
        let positions: Vec<Vec3> = positions
            .iter()
            .map(|&p| world.transform_point3(p))
            .collect();
        let normals: Vec<Vec3> = match reader.read_normals() {
            Some(it) => it
                .map(|v| (normal_matrix * Vec3::from(v)).normalize_or_zero())
                .collect(),
            None => smooth_normals(&positions, &indices),
        };
        if normals.len() != n {
            return Err(format!(
                "NORMAL has {} values for {n} positions",
                normals.len()
            ));
        }
        let tangents: Vec<Vec4> = match reader.read_tangents() {
            Some(it) => it
                .map(|t| {
                    let d = world
                        .transform_vector3(Vec3::new(t[0], t[1], t[2]))
                        .normalize_or_zero();
                    d.extend(t[3])
                })
                .collect(),
            None => vec![Vec4::ZERO; n],
        };
        let morph = morph_deltas(prim, &reader, n, world, normal_matrix)?;
        let material = prim.material();
        let pbr = material.pbr_metallic_roughness();
        let factor = Vec4::from(pbr.base_color_factor());
        let encode = |c: Vec4| {
            Vec4::new(
                linear_to_srgb(c.x),
                linear_to_srgb(c.y),
                linear_to_srgb(c.z),
                1.0,
            )
        };
        let colors: Vec<Vec4> = match reader.read_colors(0) {
            Some(it) => it
                .into_rgba_f32()
                .map(|c| encode(factor * Vec4::from(c)))
                .collect(),
            None => vec![encode(factor); n],
        };
        let mut texture = NO_TEXTURE;
        let mut uvs = vec![Vec2::ZERO; n];
        if let Some(info) = pbr.base_color_texture() {
            let set = info.tex_coord();
            if let Some(it) = reader.read_tex_coords(set) {
                uvs = it.into_f32().map(Vec2::from).collect();
                self.has_uv = true;
                texture = self.texture(&info.texture(), images, document, buffers, base)?;
            } else {
                log::warn!(
                    "its base colour texture uses TEXCOORD_{set}, which it lacks: drawn untextured"
                );
            }
        } else if let Some(it) = reader.read_tex_coords(0) {
            uvs = it.into_f32().map(Vec2::from).collect();
            self.has_uv = true;
        }
        for (what, len) in [
            ("TANGENT", tangents.len()),
            ("COLOR_0", colors.len()),
            ("TEXCOORD", uvs.len()),
        ] {
            if len != n {
                return Err(format!("{what} has {len} values for {n} positions"));
            }
        }
        let named = named_attributes(prim, &reader, buffers, n)?;
        // Attributes line up one per vertex, so each extends the merged mesh's own.
        let m = &mut self.mesh;
        let base_index = m.positions.len() as u32;
        extend_attributes(&mut m.attributes, named, m.positions.len(), n);
        record_node(m, Mat3::from_mat4(world), n);
        extend_morph(m, n, self.morph_set, morph);
        m.joints.extend(joints);
        m.weights.extend(weights);
        m.positions.extend(positions);
        m.normals.extend(normals);
        m.uvs.extend(uvs);
        m.colors.extend(colors);
        m.tangents.extend(tangents);
        m.texture_of.extend(std::iter::repeat_n(texture, n));
        let material = material_slot(&mut m.materials, &prim.material());
        m.material_of.extend(std::iter::repeat_n(material, n));
        m.indices.extend(indices.iter().map(|&i| i + base_index));
        Ok(())
    }

    /// The index of `texture` in the mesh's textures, decoding the file's images on first use.
    fn texture(
        &mut self,
        texture: &gltf::Texture,
        images: &mut Option<Vec<gltf::image::Data>>,
        document: &gltf::Document,
        buffers: &[gltf::buffer::Data],
        base: Option<&Path>,
    ) -> Result<u32, String> {
        let sampler = texture.sampler();
        let key = (
            texture.source().index(),
            [wrap(sampler.wrap_s()), wrap(sampler.wrap_t())],
            sampler.mag_filter() == Some(gltf::texture::MagFilter::Nearest),
        );
        if let Some(&i) = self.texture_index.get(&key) {
            return Ok(i);
        }
        if images.is_none() {
            *images = Some(
                gltf::import_images(document, base, buffers)
                    .map_err(|e| format!("its images cannot be decoded: {e}"))?,
            );
        }
        let data = &images.as_ref().expect("decoded above")[key.0];
        let image = rgba(data).map_err(|e| format!("image {}: {e}", key.0))?;
        let i = self.textures.len() as u32;
        self.textures.push(AlbedoTexture {
            image,
            wrap: key.1,
            nearest: key.2,
        });
        self.texture_index.insert(key, i);
        Ok(i)
    }
}

/// Records that the next `n` vertices of `m` had the node transform of linear part `linear`
/// baked into them (`Mesh::node_of`; nothing while every node so far is untransformed).
fn record_node(m: &mut crate::scene::mesh::Mesh, linear: Mat3, n: usize) {
    if linear == Mat3::IDENTITY && m.node_of.is_empty() {
        return;
    }
    if m.node_of.is_empty() {
        // The vertices before were placed as they are.
        m.node_linear.push(Mat3::IDENTITY);
        m.node_of = vec![0; m.positions.len()];
    }
    let k = match m.node_linear.iter().position(|l| *l == linear) {
        Some(k) => k,
        None => {
            m.node_linear.push(linear);
            m.node_linear.len() - 1
        }
    };
    m.node_of.extend(std::iter::repeat_n(k as u32, n));
}

/// A named attribute's values, four floats a vertex.
type Named = (String, Vec<[f32; 4]>);

/// A primitive's attributes that styles may read by name: `COLOR_n` past the first (linear,
/// as stored) and application attributes (`_NAME`), each as four floats per vertex.
fn named_attributes<'a, 's, F>(
    prim: &gltf::Primitive,
    reader: &gltf::mesh::Reader<'a, 's, F>,
    buffers: &[gltf::buffer::Data],
    n: usize,
) -> Result<Vec<Named>, String>
where
    F: Clone + Fn(gltf::Buffer<'a>) -> Option<&'s [u8]>,
{
    let mut out = Vec::new();
    for (semantic, accessor) in prim.attributes() {
        let (name, values) = match semantic {
            gltf::Semantic::Colors(k) if k > 0 => (
                format!("COLOR_{k}"),
                reader
                    .read_colors(k)
                    .ok_or(format!("COLOR_{k} cannot be read"))?
                    .into_rgba_f32()
                    .collect::<Vec<_>>(),
            ),
            gltf::Semantic::Extras(name) => (
                format!("_{name}"),
                super::accessors::read_any(&accessor, buffers)
                    .map_err(|e| format!("_{name}: {e}"))?,
            ),
            _ => continue,
        };
        if values.len() != n {
            return Err(format!(
                "{name} has {} values for {n} positions",
                values.len()
            ));
        }
        out.push((name, values));
    }
    Ok(out)
}

/// Appends a primitive's `named` attributes of its `n` vertices to the merged mesh's, whose
/// `before` vertices came first: an attribute new to the mesh starts with `None` for those,
/// and one this primitive lacks gets `None` for its vertices.
fn extend_attributes(
    all: &mut Vec<crate::scene::mesh::painted::VertexAttribute>,
    named: Vec<Named>,
    before: usize,
    n: usize,
) {
    for (name, _) in &named {
        if !all.iter().any(|a| a.name == *name) {
            all.push(crate::scene::mesh::painted::VertexAttribute {
                name: name.clone(),
                values: vec![None; before],
            });
        }
    }
    for a in all.iter_mut() {
        match named.iter().find(|(name, _)| *name == a.name) {
            Some((_, values)) => a.values.extend(values.iter().copied().map(Some)),
            None => a.values.extend(std::iter::repeat_n(None, n)),
        }
    }
}
