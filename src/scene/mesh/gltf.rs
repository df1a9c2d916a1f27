//! glTF 2.0 loading (`.gltf` with embedded or external buffers, and `.glb`) through the `gltf`
//! crate: every triangle primitive of the default scene, placed by the node hierarchy, merged
//! into one [`Mesh`] with its normals, tangents, UVs, vertex colours and base-colour textures,
//! and the file's cameras.
//!
//! A file is checked before anything is read from it: the binary header against the file's
//! length, every buffer against its declared length, every accessor against its buffer view and
//! every view against its buffer, the node graph for cycles, so a broken file is an error that
//! names the file and the element, never a panic or a read past the end.

use std::collections::HashMap;
use std::path::Path;

use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};

use super::material::{AlbedoTexture, Wrap, linear_to_srgb};
use super::normals::smooth_normals;
use super::{Mesh, MeshError};
use crate::frame::types::NO_TEXTURE;

/// How a file camera projects.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FileProjection {
    /// A perspective camera: vertical field of view (radians), the file's aspect ratio (width
    /// / height, `None`: the frame's), near plane and far plane (`None`: infinite).
    Perspective {
        /// Vertical field of view, radians.
        yfov: f32,
        /// Width over height, when the file gives it.
        aspect: Option<f32>,
        /// Near plane.
        znear: f32,
        /// Far plane; `None` in the file means infinite.
        zfar: Option<f32>,
    },
    /// An orthographic camera: half-width and half-height of the view volume, near and far.
    Orthographic {
        /// Half the view's width.
        xmag: f32,
        /// Half the view's height.
        ymag: f32,
        /// Near plane.
        znear: f32,
        /// Far plane.
        zfar: f32,
    },
}

/// A camera placed in the file's default scene.
#[derive(Clone, Debug, PartialEq)]
pub struct FileCamera {
    /// The camera's name in the file, or `camera N`.
    pub name: String,
    /// World to view: the inverse of the camera node's world transform.
    pub view: Mat4,
    /// Its projection.
    pub projection: FileProjection,
}

/// What a glTF file's default scene holds.
#[derive(Clone, Debug)]
pub struct GltfScene {
    /// Every triangle primitive, in world space, as one mesh.
    pub mesh: Mesh,
    /// The cameras of the scene, in node order.
    pub cameras: Vec<FileCamera>,
    /// Primitives that were not loaded, and why (already logged as warnings).
    pub skipped: Vec<String>,
}

/// Loads a `.gltf` or `.glb` file; external buffers and images are read relative to it.
pub fn load_gltf(path: &Path) -> Result<GltfScene, MeshError> {
    let shown = path.display().to_string();
    if path.is_dir() {
        return Err(MeshError::IsDirectory { path: shown });
    }
    if !path.exists() {
        return Err(MeshError::NotFound { path: shown });
    }
    let bytes = std::fs::read(path).map_err(|e| MeshError::Gltf {
        path: shown.clone(),
        reason: e.to_string(),
    })?;
    parse_gltf(&bytes, &shown, path.parent())
}

/// Parses glTF JSON or GLB bytes; `name` labels errors, `base` is where external buffers and
/// images are looked for (`None`: only embedded data can be used).
pub fn parse_gltf(bytes: &[u8], name: &str, base: Option<&Path>) -> Result<GltfScene, MeshError> {
    let fail = |reason: String| MeshError::Gltf {
        path: name.to_string(),
        reason,
    };
    check_glb_header(bytes).map_err(fail)?;
    let gltf::Gltf { document, mut blob } = gltf::Gltf::from_slice_without_validation(bytes)
        .map_err(|e| fail(format!("not a valid glTF file: {e}")))?;
    let json = document.into_json();
    check_position_accessors(&json).map_err(fail)?;
    let document =
        gltf::Document::from_json(json).map_err(|e| fail(format!("not a valid glTF file: {e}")))?;
    let mut buffers = Vec::new();
    for b in document.buffers() {
        if let (gltf::buffer::Source::Uri(uri), None) = (b.source(), base) {
            if !uri.starts_with("data:") {
                return Err(fail(format!(
                    "buffer {} refers to the external file '{uri}', and no folder was given to read it from",
                    b.index()
                )));
            }
        }
        let data =
            gltf::buffer::Data::from_source_and_blob(b.source(), base, &mut blob).map_err(|e| {
                let what = match b.source() {
                    gltf::buffer::Source::Uri(uri) if !uri.starts_with("data:") => {
                        format!("its external file '{uri}'")
                    }
                    gltf::buffer::Source::Uri(_) => "its embedded data".to_string(),
                    gltf::buffer::Source::Bin => "the .glb's binary chunk".to_string(),
                };
                fail(format!(
                    "buffer {} cannot be read from {what}: {e}",
                    b.index()
                ))
            })?;
        if data.len() < b.length() {
            return Err(fail(format!(
                "buffer {} declares {} bytes but holds {}",
                b.index(),
                b.length(),
                data.len()
            )));
        }
        buffers.push(data);
    }
    for v in document.views() {
        let end = v.offset() as u64 + v.length() as u64;
        let len = buffers[v.buffer().index()].len() as u64;
        if end > len {
            return Err(fail(format!(
                "buffer view {} reaches byte {end} of buffer {}, which has {len}",
                v.index(),
                v.buffer().index()
            )));
        }
    }
    let scene = document
        .default_scene()
        .or_else(|| document.scenes().next())
        .ok_or_else(|| fail("the file has no scene to draw".into()))?;

    let mut out = Builder::default();
    let mut images: Option<Vec<gltf::image::Data>> = None;
    let mut visited = vec![false; document.nodes().count()];
    let mut stack: Vec<(gltf::Node, Mat4)> = scene.nodes().map(|n| (n, Mat4::IDENTITY)).collect();
    stack.reverse();
    while let Some((node, parent)) = stack.pop() {
        if std::mem::replace(&mut visited[node.index()], true) {
            return Err(fail(format!(
                "node {} is reached twice from the scene's roots (a node cycle, or a node with two parents)",
                node.index()
            )));
        }
        let local = Mat4::from_cols_array_2d(&node.transform().matrix());
        let world = parent * local;
        if !world.is_finite() {
            return Err(fail(format!(
                "node {}'s transform is not finite",
                node.index()
            )));
        }
        if let Some(camera) = node.camera() {
            out.cameras.push(FileCamera {
                name: camera
                    .name()
                    .map_or_else(|| format!("camera {}", camera.index()), str::to_string),
                view: world.inverse(),
                projection: match camera.projection() {
                    gltf::camera::Projection::Perspective(p) => FileProjection::Perspective {
                        yfov: p.yfov(),
                        aspect: p.aspect_ratio(),
                        znear: p.znear(),
                        zfar: p.zfar(),
                    },
                    gltf::camera::Projection::Orthographic(o) => FileProjection::Orthographic {
                        xmag: o.xmag(),
                        ymag: o.ymag(),
                        znear: o.znear(),
                        zfar: o.zfar(),
                    },
                },
            });
        }
        if let Some(mesh) = node.mesh() {
            for prim in mesh.primitives() {
                let at = format!("mesh {} primitive {}", mesh.index(), prim.index());
                if prim.mode() != gltf::mesh::Mode::Triangles {
                    let why = format!(
                        "{name}: {at} skipped: its mode is {:?}; only triangles are drawn",
                        prim.mode()
                    );
                    log::warn!("{why}");
                    out.skipped.push(why);
                    continue;
                }
                out.primitive(&prim, world, &buffers, &mut images, &document, base)
                    .map_err(|e| fail(format!("{at}: {e}")))?;
            }
        }
        for child in node.children().collect::<Vec<_>>().into_iter().rev() {
            stack.push((child, world));
        }
    }
    if out.mesh.indices.is_empty() {
        return Err(fail(format!(
            "no triangles in its default scene{}",
            if out.skipped.is_empty() {
                String::new()
            } else {
                format!(" ({} non-triangle primitive(s) skipped)", out.skipped.len())
            }
        )));
    }
    let Builder {
        mut mesh,
        textures,
        cameras,
        skipped,
        has_uv,
        ..
    } = out;
    if !has_uv {
        mesh.uvs.clear();
    }
    mesh.textures = textures;
    if mesh.textures.is_empty() {
        mesh.texture_of.clear();
    }
    if mesh.colors.iter().all(|c| c.truncate() == Vec3::ONE) {
        mesh.colors.clear();
    }
    if mesh.tangents.iter().all(|t| t.truncate() == Vec3::ZERO) {
        mesh.tangents.clear();
    }
    Ok(GltfScene {
        mesh,
        cameras,
        skipped,
    })
}

/// Every primitive's `POSITION` accessor exists: gltf-json 1.4.1's validation indexes the
/// accessors with it unchecked (and panics on a bad index), so this runs first.
fn check_position_accessors(json: &gltf::json::Root) -> Result<(), String> {
    for (m, mesh) in json.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            for (semantic, index) in &prim.attributes {
                let semantic = match semantic {
                    gltf::json::validation::Checked::Valid(s) => format!("{s:?}"),
                    gltf::json::validation::Checked::Invalid => "(unknown)".into(),
                };
                if index.value() >= json.accessors.len() {
                    return Err(format!(
                        "not a valid glTF file: mesh {m} primitive {p}: attribute {semantic:?} names accessor {}, but the file has {}",
                        index.value(),
                        json.accessors.len()
                    ));
                }
            }
        }
    }
    Ok(())
}

/// A `.glb` whose header claims more bytes than the file has, or fewer than a header, is
/// refused before the `gltf` crate reads its chunks.
fn check_glb_header(bytes: &[u8]) -> Result<(), String> {
    if !bytes.starts_with(b"glTF") {
        return Ok(());
    }
    if bytes.len() < 20 {
        return Err(format!(
            "truncated .glb: {} bytes, less than its 12-byte header and first chunk header",
            bytes.len()
        ));
    }
    let word = |i: usize| u32::from_le_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    let (version, length, json) = (word(4), word(8) as usize, word(12) as usize);
    if version != 2 {
        return Err(format!(
            ".glb version {version}: only glTF 2.0 is supported"
        ));
    }
    if length > bytes.len() || length < 20 {
        return Err(format!(
            "truncated .glb: its header declares {length} bytes, the file has {}",
            bytes.len()
        ));
    }
    if json.checked_add(20).is_none_or(|end| end > length) {
        return Err(format!(
            "truncated .glb: its JSON chunk declares {json} bytes, past the file's {length}"
        ));
    }
    Ok(())
}

#[derive(Default)]
struct Builder {
    mesh: Mesh,
    textures: Vec<AlbedoTexture>,
    /// (image, wrap u, wrap v, nearest) to its index in `textures`.
    texture_index: HashMap<(usize, [Wrap; 2], bool), u32>,
    cameras: Vec<FileCamera>,
    skipped: Vec<String>,
    /// Whether any primitive had texture coordinates (else the zeros are dropped).
    has_uv: bool,
}

/// Checks that `accessor`'s elements all lie inside its buffer view.
fn check_accessor(a: &gltf::Accessor, what: &str) -> Result<(), String> {
    if a.sparse().is_some() {
        return Err(format!(
            "{what} (accessor {}) is sparse, which is not supported",
            a.index()
        ));
    }
    let view = a
        .view()
        .ok_or_else(|| format!("{what} (accessor {}) has no buffer view", a.index()))?;
    let elem = a.size() as u64;
    let stride = view.stride().map_or(elem, |s| s as u64);
    let count = a.count() as u64;
    let end = match count {
        0 => Some(0),
        c => (c - 1)
            .checked_mul(stride)
            .and_then(|b| b.checked_add(a.offset() as u64))
            .and_then(|b| b.checked_add(elem)),
    };
    match end {
        Some(end) if end <= view.length() as u64 => Ok(()),
        _ => Err(format!(
            "{what} (accessor {}) declares {count} elements of {elem} bytes, past the {} bytes of buffer view {}",
            a.index(),
            view.length(),
            view.index()
        )),
    }
}

fn wrap(mode: gltf::texture::WrappingMode) -> Wrap {
    match mode {
        gltf::texture::WrappingMode::Repeat => Wrap::Repeat,
        gltf::texture::WrappingMode::ClampToEdge => Wrap::Clamp,
        gltf::texture::WrappingMode::MirroredRepeat => Wrap::Mirror,
    }
}

/// An image of the file as 8-bit RGBA.
fn rgba(data: &gltf::image::Data) -> Result<image::RgbaImage, String> {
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
    fn primitive(
        &mut self,
        prim: &gltf::Primitive,
        world: Mat4,
        buffers: &[gltf::buffer::Data],
        images: &mut Option<Vec<gltf::image::Data>>,
        document: &gltf::Document,
        base: Option<&Path>,
    ) -> Result<(), String> {
        let position = prim
            .get(&gltf::Semantic::Positions)
            .ok_or("it has no POSITION attribute")?;
        check_accessor(&position, "POSITION")?;
        for (semantic, a) in prim.attributes() {
            check_accessor(&a, &format!("{semantic:?}"))?;
        }
        if let Some(a) = prim.indices() {
            check_accessor(&a, "indices")?;
        }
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
        let part = Mesh {
            positions,
            normals,
            uvs,
            indices,
            colors,
            tangents,
            textures: Vec::new(),
            texture_of: vec![texture; n],
        };
        // Attributes line up one per vertex on both sides, so a plain append keeps them.
        let m = &mut self.mesh;
        let base_index = m.positions.len() as u32;
        m.positions.extend(part.positions);
        m.normals.extend(part.normals);
        m.uvs.extend(part.uvs);
        m.colors.extend(part.colors);
        m.tangents.extend(part.tangents);
        m.texture_of.extend(part.texture_of);
        m.indices
            .extend(part.indices.iter().map(|&i| i + base_index));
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
