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

use glam::{Mat3, Mat4, Quat, Vec2, Vec3, Vec4};

use super::material::{AlbedoTexture, Wrap, linear_to_srgb};
use super::normals::smooth_normals;
use super::rig::{Channel, Clip, Interpolation, Local, PaletteEntry, Property, Rig};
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
    /// The index ranges of `mesh` that are objects of their own: one per mesh node, in node
    /// order (an animated file's parts each keep the whole rig, which poses them together).
    pub parts: Vec<std::ops::Range<usize>>,
    /// The cameras of the scene, in node order.
    pub cameras: Vec<FileCamera>,
    /// Primitives that were not loaded, and why (already logged as warnings).
    pub skipped: Vec<String>,
}

/// Loads a `.gltf` or `.glb` file; external buffers and images are read relative to it.
pub fn load_gltf(path: &Path) -> Result<GltfScene, MeshError> {
    let (bytes, shown) =
        super::load::read_model_file(path, |path, reason| MeshError::Gltf { path, reason })?;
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

    // A file with animations or skins keeps its vertices in their own space with the joints
    // that move them (the skinning pass poses them each frame); any other is placed once.
    let node_count = document.nodes().count();
    let rigged = document.animations().next().is_some() || document.skins().next().is_some();
    let mut rig = rigged.then(|| Rig {
        parents: vec![None; node_count],
        nodes: document
            .nodes()
            .map(|n| match n.transform() {
                gltf::scene::Transform::Matrix { matrix } => {
                    Local::Matrix(Mat4::from_cols_array_2d(&matrix))
                }
                gltf::scene::Transform::Decomposed {
                    translation,
                    rotation,
                    scale,
                } => Local::Trs(
                    Vec3::from(translation),
                    Quat::from_array(rotation),
                    Vec3::from(scale),
                ),
            })
            .collect(),
        order: Vec::new(),
        palette: Vec::new(),
        clips: Vec::new(),
    });
    let mut rigid_slot: HashMap<usize, u32> = HashMap::new();
    let mut skin_base: HashMap<usize, (u32, u32)> = HashMap::new();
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
        if let Some(r) = rig.as_mut() {
            r.order.push(node.index());
            for child in node.children() {
                r.parents[child.index()] = Some(node.index());
            }
        }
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
            let first = out.mesh.indices.len();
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
                let placement = match (rig.as_mut(), node.skin()) {
                    (None, _) => Placement::Baked(world),
                    (Some(r), None) => {
                        let slot = *rigid_slot.entry(node.index()).or_insert_with(|| {
                            r.palette.push(PaletteEntry {
                                node: node.index(),
                                inverse_bind: Mat4::IDENTITY,
                            });
                            r.palette.len() as u32 - 1
                        });
                        Placement::Rigid(slot)
                    }
                    (Some(r), Some(skin)) => {
                        let (base, count) = match skin_base.get(&skin.index()) {
                            Some(&b) => b,
                            None => {
                                let b = add_skin(r, &skin, &buffers)
                                    .map_err(|e| fail(format!("skin {}: {e}", skin.index())))?;
                                skin_base.insert(skin.index(), b);
                                b
                            }
                        };
                        Placement::Skinned { base, count }
                    }
                };
                out.primitive(&prim, placement, &buffers, &mut images, &document, base)
                    .map_err(|e| fail(format!("{at}: {e}")))?;
            }
            if out.mesh.indices.len() > first {
                out.parts.push(first..out.mesh.indices.len());
            }
        }
        for child in node.children().collect::<Vec<_>>().into_iter().rev() {
            stack.push((child, world));
        }
    }
    if let Some(r) = rig.as_mut() {
        for a in document.animations() {
            r.clips.push(
                clip(&a, &buffers).map_err(|e| fail(format!("animation {}: {e}", a.index())))?,
            );
        }
    }
    out.mesh.rig = rig;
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
        parts,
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
        parts,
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

/// Where a primitive's vertices go.
#[derive(Clone, Copy)]
enum Placement {
    /// Moved by this matrix once, on load (a file without animation or skins).
    Baked(Mat4),
    /// Moved each frame by one palette entry (its node's world matrix).
    Rigid(u32),
    /// Skinned by the palette entries `base..base + count` (its skin's joints).
    Skinned {
        /// The skin's first palette entry.
        base: u32,
        /// Its joints.
        count: u32,
    },
}

/// Adds a skin's joints to the palette: (first entry, joint count).
fn add_skin(
    r: &mut Rig,
    skin: &gltf::Skin,
    buffers: &[gltf::buffer::Data],
) -> Result<(u32, u32), String> {
    let joints: Vec<usize> = skin.joints().map(|j| j.index()).collect();
    let ibm: Vec<Mat4> = match skin.inverse_bind_matrices() {
        Some(a) => {
            check_accessor(&a, "inverseBindMatrices")?;
            check_type(
                &a,
                "inverseBindMatrices",
                &[gltf::accessor::Dimensions::Mat4],
                &[gltf::accessor::DataType::F32],
            )?;
            let reader = skin.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
            let m: Vec<Mat4> = reader
                .read_inverse_bind_matrices()
                .ok_or("its inverse bind matrices cannot be read")?
                .map(|m| Mat4::from_cols_array_2d(&m))
                .collect();
            if m.len() < joints.len() {
                return Err(format!(
                    "{} inverse bind matrices for {} joints",
                    m.len(),
                    joints.len()
                ));
            }
            if m.iter().any(|m| !m.is_finite()) {
                return Err("an inverse bind matrix is not finite".into());
            }
            m
        }
        None => vec![Mat4::IDENTITY; joints.len()],
    };
    let base = r.palette.len() as u32;
    for (&node, &inverse_bind) in joints.iter().zip(&ibm) {
        r.palette.push(PaletteEntry { node, inverse_bind });
    }
    Ok((base, joints.len() as u32))
}

/// Per-vertex palette indices and their weights.
type JointsAndWeights = (Vec<[u32; 4]>, Vec<[f32; 4]>);

/// A skinned primitive's JOINTS_0 and WEIGHTS_0 as palette indices and normalised weights.
fn skin_weights(
    joints: Option<Vec<[u16; 4]>>,
    weights: Option<Vec<[f32; 4]>>,
    n: usize,
    base: u32,
    count: u32,
) -> Result<JointsAndWeights, String> {
    let joints = joints.ok_or("it is skinned but has no JOINTS_0")?;
    let weights = weights.ok_or("it is skinned but has no WEIGHTS_0")?;
    if joints.len() != n || weights.len() != n {
        return Err(format!(
            "JOINTS_0 / WEIGHTS_0 have {} / {} values for {n} positions",
            joints.len(),
            weights.len()
        ));
    }
    let mut out_j = Vec::with_capacity(n);
    let mut out_w = Vec::with_capacity(n);
    for (v, (j, w)) in joints.iter().zip(&weights).enumerate() {
        if let Some(k) = (0..4).find(|&k| !w[k].is_finite() || w[k] < 0.0) {
            return Err(format!(
                "vertex {v} has weight {} (weights must be finite and not negative)",
                w[k]
            ));
        }
        let sum: f32 = w.iter().sum();
        if sum <= 0.0 {
            return Err(format!("vertex {v}'s weights sum to 0"));
        }
        let mut pj = [0u32; 4];
        for k in 0..4 {
            if w[k] > 0.0 && j[k] as u32 >= count {
                return Err(format!(
                    "vertex {v} names joint {} of a skin with {count} joints",
                    j[k]
                ));
            }
            pj[k] = base + (j[k] as u32).min(count.saturating_sub(1));
        }
        out_j.push(pj);
        out_w.push(w.map(|x| x / sum));
    }
    Ok((out_j, out_w))
}

/// An animation's translation, rotation and scale channels (morph weights are skipped with a
/// warning).
fn clip(a: &gltf::Animation, buffers: &[gltf::buffer::Data]) -> Result<Clip, String> {
    let mut channels = Vec::new();
    for (i, c) in a.channels().enumerate() {
        let sampler = c.sampler();
        check_accessor(&sampler.input(), "its key times")?;
        check_accessor(&sampler.output(), "its key values")?;
        {
            use gltf::accessor::{DataType as T, Dimensions as D};
            use gltf::animation::Property as P;
            check_type(&sampler.input(), "its key times", &[D::Scalar], &[T::F32])?;
            let (dims, types): (&[D], &[T]) = match c.target().property() {
                P::Translation | P::Scale => (&[D::Vec3], &[T::F32]),
                P::Rotation => (&[D::Vec4], &[T::F32, T::I8, T::U8, T::I16, T::U16]),
                P::MorphTargetWeights => (&[D::Scalar], &[T::F32, T::I8, T::U8, T::I16, T::U16]),
            };
            check_type(&sampler.output(), "its key values", dims, types)?;
        }
        let reader = c.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
        let times: Vec<f32> = reader
            .read_inputs()
            .ok_or("its key times cannot be read")?
            .collect();
        if times.iter().any(|t| !t.is_finite()) || times.windows(2).any(|w| w[1] < w[0]) {
            return Err(format!(
                "channel {i}: key times must be finite and increasing"
            ));
        }
        use gltf::animation::util::ReadOutputs;
        let (path, values): (Property, Vec<f32>) = match reader
            .read_outputs()
            .ok_or("its key values cannot be read")?
        {
            ReadOutputs::Translations(v) => (Property::Translation, v.flatten().collect()),
            ReadOutputs::Rotations(v) => (Property::Rotation, v.into_f32().flatten().collect()),
            ReadOutputs::Scales(v) => (Property::Scale, v.flatten().collect()),
            ReadOutputs::MorphTargetWeights(_) => {
                log::warn!(
                    "animation {}: channel {i} animates morph target weights, which are not drawn",
                    a.index()
                );
                continue;
            }
        };
        let interpolation = match sampler.interpolation() {
            gltf::animation::Interpolation::Step => Interpolation::Step,
            gltf::animation::Interpolation::Linear => Interpolation::Linear,
            gltf::animation::Interpolation::CubicSpline => Interpolation::CubicSpline,
        };
        let width = if path == Property::Rotation { 4 } else { 3 };
        let per_key = if interpolation == Interpolation::CubicSpline {
            3 * width
        } else {
            width
        };
        if values.len() != times.len() * per_key {
            return Err(format!(
                "channel {i}: {} values for {} keys ({per_key} a key)",
                values.len(),
                times.len()
            ));
        }
        if values.iter().any(|v| !v.is_finite()) {
            return Err(format!("channel {i}: a key value is not finite"));
        }
        channels.push(Channel {
            node: c.target().node().index(),
            path,
            interpolation,
            times,
            values,
        });
    }
    let duration = channels
        .iter()
        .filter_map(|c| c.times.last())
        .fold(0.0f32, |a, &b| a.max(b));
    Ok(Clip {
        name: a
            .name()
            .map_or_else(|| format!("animation {}", a.index()), str::to_string),
        channels,
        duration,
    })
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
    /// Each mesh node's index range.
    parts: Vec<std::ops::Range<usize>>,
}

/// Checks that an accessor has one of the shapes the reader of `what` expects (the `gltf`
/// crate's readers assume it, and read garbage or assert otherwise).
fn check_type(
    a: &gltf::Accessor,
    what: &str,
    dims: &[gltf::accessor::Dimensions],
    types: &[gltf::accessor::DataType],
) -> Result<(), String> {
    if dims.contains(&a.dimensions()) && types.contains(&a.data_type()) {
        Ok(())
    } else {
        Err(format!(
            "{what} (accessor {}) is {:?} of {:?}, which glTF does not allow there",
            a.index(),
            a.dimensions(),
            a.data_type()
        ))
    }
}

/// The shapes glTF 2.0 allows for a vertex attribute.
type Shape = (
    &'static [gltf::accessor::Dimensions],
    &'static [gltf::accessor::DataType],
);

/// The shapes glTF 2.0 allows for a vertex attribute.
fn attribute_shape(semantic: &gltf::Semantic) -> Shape {
    use gltf::Semantic as S;
    use gltf::accessor::{DataType as T, Dimensions as D};
    match semantic {
        S::Positions | S::Normals => (&[D::Vec3], &[T::F32]),
        S::Tangents => (&[D::Vec4], &[T::F32]),
        S::TexCoords(_) => (&[D::Vec2], &[T::F32, T::U8, T::U16]),
        S::Colors(_) => (&[D::Vec3, D::Vec4], &[T::F32, T::U8, T::U16]),
        S::Joints(_) => (&[D::Vec4], &[T::U8, T::U16]),
        S::Weights(_) => (&[D::Vec4], &[T::F32, T::U8, T::U16]),
    }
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
    if count == 0 {
        return Err(format!(
            "{what} (accessor {}) declares no elements",
            a.index()
        ));
    }
    if stride < elem {
        return Err(format!(
            "{what} (accessor {}): buffer view {} has a {stride}-byte stride, less than its {elem}-byte elements",
            a.index(),
            view.index()
        ));
    }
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
        placement: Placement,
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
            let what = format!("{semantic:?}");
            check_accessor(&a, &what)?;
            let (dims, types) = attribute_shape(&semantic);
            check_type(&a, &what, dims, types)?;
        }
        if let Some(a) = prim.indices() {
            check_accessor(&a, "indices")?;
            use gltf::accessor::DataType as T;
            check_type(
                &a,
                "indices",
                &[gltf::accessor::Dimensions::Scalar],
                &[T::U8, T::U16, T::U32],
            )?;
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
        // Attributes line up one per vertex, so each extends the merged mesh's own.
        let m = &mut self.mesh;
        let base_index = m.positions.len() as u32;
        m.joints.extend(joints);
        m.weights.extend(weights);
        m.positions.extend(positions);
        m.normals.extend(normals);
        m.uvs.extend(uvs);
        m.colors.extend(colors);
        m.tangents.extend(tangents);
        m.texture_of.extend(std::iter::repeat_n(texture, n));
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
