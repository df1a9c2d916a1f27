//! glTF 2.0 loading (`.gltf` with embedded or external buffers, and `.glb`) through the `gltf`
//! crate: every triangle primitive of the default scene, placed by the node hierarchy, merged
//! into one [`Mesh`] with its normals, tangents, UVs, vertex colours and base-colour textures,
//! and the file's cameras and lights (`KHR_lights_punctual`).
//!
//! A file is checked before anything is read from it: the binary header against the file's
//! length, every buffer against its declared length, every accessor against its buffer view and
//! every view against its buffer, the node graph for cycles, so a broken file is an error that
//! names the file and the element, never a panic or a read past the end.//!
//! The file's parts: `accessors` checks what the `gltf` crate would trust, `primitives`
//! reads each triangle primitive into the merged mesh, `skins` reads joints, weights and
//! animation clips into the rig.

mod accessors;
mod extensions;
mod primitives;
mod skins;

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use glam::{Mat4, Quat, Vec3};

use super::morph::{MAX_TARGETS, MorphSet, WeightTrack};
use super::painted::MapImage;
use super::rig::{Interpolation, Local, PaletteEntry, Rig};
use super::{Mesh, MeshError};
use accessors::{check_glb_header, check_position_accessors};
use primitives::Builder;
use skins::{Placement, add_skin, clip};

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
    /// Its view at times (seconds, increasing) where the file moves it (a USD camera's time
    /// samples); empty: `view` throughout.
    pub moves: Vec<(f32, Mat4)>,
}

/// The kind of a file light (`KHR_lights_punctual`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileLightKind {
    /// Infinitely far, shining along its node's -z axis.
    Directional,
    /// From a point, in every direction.
    Point,
    /// From a point, in a cone along its node's -z axis.
    Spot,
}

/// A light placed in the file's default scene.
#[derive(Clone, Debug, PartialEq)]
pub struct FileLight {
    /// The light's name in the file, or `light N`.
    pub name: String,
    /// Its kind.
    pub kind: FileLightKind,
    /// Where it is, in world space (a directional light's node position, unused).
    pub position: Vec3,
    /// The way it shines, in world space (unit; a point light's is its node's -z, unused).
    pub direction: Vec3,
}

impl FileLight {
    /// The direction towards the light from `at`, in world space (unit): against a
    /// directional light's direction, towards a point or spot light's position (+z where `at`
    /// is the light's own position).
    pub fn towards(&self, at: Vec3) -> Vec3 {
        match self.kind {
            FileLightKind::Directional => -self.direction,
            FileLightKind::Point | FileLightKind::Spot => {
                (self.position - at).try_normalize().unwrap_or(Vec3::Z)
            }
        }
    }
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
    /// The lights of the scene (`KHR_lights_punctual`), in node order.
    pub lights: Vec<FileLight>,
    /// Primitives that were not loaded, and why (already logged as warnings).
    pub skipped: Vec<String>,
    /// What the file says of its parts' styles (`extras.painterly` of nodes and materials).
    pub styles: super::ModelStyles,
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
    extensions::check_extensions(&json, name).map_err(fail)?;
    check_position_accessors(&json).map_err(fail)?;
    accessors::check_animation_targets(&json).map_err(fail)?;
    let document =
        gltf::Document::from_json(json).map_err(|e| fail(format!("not a valid glTF file: {e}")))?;
    let buffers = read_buffers(&document, base, &mut blob).map_err(fail)?;
    let scene = document
        .default_scene()
        .or_else(|| document.scenes().next())
        .ok_or_else(|| fail("the file has no scene to draw".into()))?;

    let mut rig = new_rig(&document);
    let mut rigid_slot: HashMap<usize, u32> = HashMap::new();
    let mut skin_base: HashMap<usize, (u32, u32)> = HashMap::new();
    // Each node with morph targets' set.
    let mut morph_nodes: HashMap<usize, u32> = HashMap::new();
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
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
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
            out.cameras.push(file_camera(&camera, world));
        }
        if let Some(light) = node.light() {
            out.lights.push(file_light(&light, world));
        }
        if let Some(mesh) = node.mesh() {
            out.morph_set = morph_set(&mut out.mesh.morph_sets, &node, &mesh, &mut morph_nodes);
            let first = out.mesh.indices.len();
            let mut primitives = Vec::new();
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
                let start = out.mesh.indices.len();
                out.primitive(&prim, placement, &buffers, &mut images, &document, base)
                    .map_err(|e| fail(format!("{at}: {e}")))?;
                primitives.push((start..out.mesh.indices.len(), prim.material().index()));
            }
            if out.mesh.indices.len() > first {
                out.parts.push(first..out.mesh.indices.len());
                let label = node.name().map_or_else(
                    || format!("node {}", node.index()),
                    |n| format!("node '{n}'"),
                );
                let style = painterly_extras(node.extras(), &format!("{name} {label}"), base)
                    .map_err(|e| fail(e.to_string()))?;
                out.styles.parts.push(super::PartStyle {
                    name: node
                        .name()
                        .map_or_else(|| format!("node {}", node.index()), str::to_string),
                    label,
                    style,
                    primitives,
                });
            }
        }
        for child in node.children().collect::<Vec<_>>().into_iter().rev() {
            stack.push((child, world));
        }
    }
    if let Some(r) = rig.as_mut() {
        for a in document.animations() {
            let (clip, weights) =
                clip(&a, &buffers).map_err(|e| fail(format!("animation {}: {e}", a.index())))?;
            // The first animation plays (as its transforms do): its weights move the sets.
            if r.clips.is_empty() {
                morph_tracks(&mut out.mesh.morph_sets, &morph_nodes, weights)
                    .map_err(|e| fail(format!("animation {}: {e}", a.index())))?;
            }
            r.clips.push(clip);
        }
    }
    for m in document.materials() {
        let label = m.name().map_or_else(
            || format!("material {}", m.index().unwrap_or(0)),
            |n| format!("material '{n}'"),
        );
        let style = painterly_extras(m.extras(), &format!("{name} {label}"), base)
            .map_err(|e| fail(e.to_string()))?;
        out.styles.materials.push(super::FileMaterial {
            name: m.name().map(str::to_string),
            style,
        });
    }
    map_textures(&mut out.styles, &document, base, &buffers, &mut images).map_err(fail)?;
    finish(out, rig).map_err(fail)
}

/// The styles' maps' glTF textures read, where a map names one by index
/// ([`crate::settings::style::Style::with_textures`]), each once.
fn map_textures(
    styles: &mut super::ModelStyles,
    document: &gltf::Document,
    base: Option<&Path>,
    buffers: &[gltf::buffer::Data],
    images: &mut Option<Vec<gltf::image::Data>>,
) -> Result<(), String> {
    let mut read: HashMap<usize, Arc<MapImage>> = HashMap::new();
    let mut texture = |n: usize| -> Result<Arc<MapImage>, String> {
        if let Some(t) = read.get(&n) {
            return Ok(t.clone());
        }
        let count = document.textures().count();
        let t = (document.textures().nth(n))
            .ok_or_else(|| format!("the file has {count} textures (0 to {})", count.max(1) - 1))?;
        if images.is_none() {
            *images = Some(
                gltf::import_images(document, base, buffers)
                    .map_err(|e| format!("its images cannot be decoded: {e}"))?,
            );
        }
        let data = &images.as_ref().expect("decoded above")[t.source().index()];
        let sampler = t.sampler();
        let image = Arc::new(MapImage {
            image: primitives::rgba(data)?,
            wrap: [
                primitives::wrap(sampler.wrap_s()),
                primitives::wrap(sampler.wrap_t()),
            ],
        });
        read.insert(n, image.clone());
        Ok(image)
    };
    let all = (styles.parts.iter_mut().map(|p| &mut p.style))
        .chain(styles.materials.iter_mut().map(|m| &mut m.style));
    for style in all {
        *style = std::mem::take(style)
            .with_textures(&mut texture)
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The style of a node's or material's `extras.painterly` (none without it); `from` names
/// the file and the node or material in its keys' sources and in errors; a brush file is
/// relative to `base`, the file's folder.
fn painterly_extras(
    extras: &gltf::json::Extras,
    from: &str,
    base: Option<&Path>,
) -> anyhow::Result<crate::settings::style::Style> {
    let Some(raw) = extras else {
        return Ok(Default::default());
    };
    let v: serde_json::Value = serde_json::from_str(raw.get())?;
    match v.get("painterly") {
        Some(p) => {
            let style =
                crate::settings::style::Style::from_json(p, &format!("{from} extras.painterly"))?;
            Ok(match base {
                Some(dir) => style.in_folder(dir),
                None => style,
            })
        }
        None => Ok(Default::default()),
    }
}

/// Every buffer of the file, each checked against its declared length, and every buffer view
/// against its buffer.
fn read_buffers(
    document: &gltf::Document,
    base: Option<&Path>,
    blob: &mut Option<Vec<u8>>,
) -> Result<Vec<gltf::buffer::Data>, String> {
    let mut buffers = Vec::new();
    for b in document.buffers() {
        if let (gltf::buffer::Source::Uri(uri), None) = (b.source(), base) {
            if !uri.starts_with("data:") {
                return Err(format!(
                    "buffer {} refers to the external file '{uri}', and no folder was given to read it from",
                    b.index()
                ));
            }
        }
        let data =
            gltf::buffer::Data::from_source_and_blob(b.source(), base, blob).map_err(|e| {
                let what = match b.source() {
                    gltf::buffer::Source::Uri(uri) if !uri.starts_with("data:") => {
                        format!("its external file '{uri}'")
                    }
                    gltf::buffer::Source::Uri(_) => "its embedded data".to_string(),
                    gltf::buffer::Source::Bin => "the .glb's binary chunk".to_string(),
                };
                format!("buffer {} cannot be read from {what}: {e}", b.index())
            })?;
        if data.len() < b.length() {
            return Err(format!(
                "buffer {} declares {} bytes but holds {}",
                b.index(),
                b.length(),
                data.len()
            ));
        }
        buffers.push(data);
    }
    for v in document.views() {
        let end = v.offset() as u64 + v.length() as u64;
        let len = buffers[v.buffer().index()].len() as u64;
        if end > len {
            return Err(format!(
                "buffer view {} reaches byte {end} of buffer {}, which has {len}",
                v.index(),
                v.buffer().index()
            ));
        }
    }
    Ok(buffers)
}

/// The rig of a file with animations or skins (its vertices stay in their own space, with the
/// joints that move them: the skinning pass poses them each frame); `None` for any other file,
/// whose vertices are placed once.
fn new_rig(document: &gltf::Document) -> Option<Rig> {
    let node_count = document.nodes().count();
    let rigged = document.animations().next().is_some() || document.skins().next().is_some();
    rigged.then(|| Rig {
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
    })
}

/// A camera node's camera, at its node's world transform.
fn file_camera(camera: &gltf::Camera, world: Mat4) -> FileCamera {
    FileCamera {
        name: camera
            .name()
            .map_or_else(|| format!("camera {}", camera.index()), str::to_string),
        view: world.inverse(),
        moves: Vec::new(),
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
    }
}

/// A light node's light, at its node's world transform.
fn file_light(light: &gltf::khr_lights_punctual::Light, world: Mat4) -> FileLight {
    use gltf::khr_lights_punctual::Kind;
    FileLight {
        name: light
            .name()
            .map_or_else(|| format!("light {}", light.index()), str::to_string),
        kind: match light.kind() {
            Kind::Directional => FileLightKind::Directional,
            Kind::Point => FileLightKind::Point,
            Kind::Spot { .. } => FileLightKind::Spot,
        },
        position: world.w_axis.truncate(),
        direction: (-world.z_axis.truncate())
            .try_normalize()
            .unwrap_or(-Vec3::Z),
    }
}

/// A new morph set for `node`'s `mesh` where its primitives have targets, recorded in `nodes`
/// by node: its weights the node's, else the mesh's, else zeros (one a target, up to
/// [`MAX_TARGETS`]).
fn morph_set(
    sets: &mut Vec<MorphSet>,
    node: &gltf::Node,
    mesh: &gltf::Mesh,
    nodes: &mut HashMap<usize, u32>,
) -> Option<u32> {
    let targets = (mesh.primitives())
        .map(|p| p.morph_targets().count())
        .max()
        .filter(|&n| n > 0)?
        .min(MAX_TARGETS);
    let mut weights = (node.weights().or(mesh.weights()))
        .map(<[f32]>::to_vec)
        .unwrap_or_default();
    weights.resize(targets, 0.0);
    if weights.iter().any(|w| !w.is_finite()) {
        weights = vec![0.0; targets];
    }
    sets.push(MorphSet {
        name: node
            .name()
            .map_or_else(|| format!("node {}", node.index()), str::to_string),
        weights,
        track: None,
    });
    nodes.insert(node.index(), sets.len() as u32 - 1);
    Some(sets.len() as u32 - 1)
}

/// Gives each animated node's set its weight track, checked against its targets (the first
/// [`MAX_TARGETS`] of each key kept).
fn morph_tracks(
    sets: &mut [MorphSet],
    nodes: &HashMap<usize, u32>,
    tracks: Vec<(usize, WeightTrack)>,
) -> Result<(), String> {
    for (node, mut track) in tracks {
        let Some(&set) = nodes.get(&node) else {
            log::warn!("its morph weights animate node {node}, which has no morph targets");
            continue;
        };
        let set = &mut sets[set as usize];
        let n = set.weights.len();
        let keys = track.times.len();
        let per_key = if track.interpolation == Interpolation::CubicSpline {
            3
        } else {
            1
        };
        if keys == 0 || track.values.len() % (keys * per_key) != 0 {
            return Err(format!(
                "node {node}'s weights have {} values for {keys} keys",
                track.values.len()
            ));
        }
        let file_n = track.values.len() / (keys * per_key);
        if file_n < n {
            return Err(format!(
                "node {node}'s weights have {file_n} a key; its mesh has {n} morph targets"
            ));
        }
        if file_n > n {
            // More targets than drawn: keep each key's first n.
            track.values = (track.values.chunks_exact(file_n))
                .flat_map(|c| c[..n].to_vec())
                .collect();
        }
        set.track = Some(track);
    }
    Ok(())
}

/// The merged mesh with what its primitives lacked dropped (UVs, textures, colours, tangents
/// no primitive had), and the rig; an error if no triangle was read.
fn finish(mut out: Builder, rig: Option<Rig>) -> Result<GltfScene, String> {
    out.mesh.rig = rig;
    if out.mesh.indices.is_empty() {
        return Err(format!(
            "no triangles in its default scene{}",
            if out.skipped.is_empty() {
                String::new()
            } else {
                format!(" ({} non-triangle primitive(s) skipped)", out.skipped.len())
            }
        ));
    }
    let Builder {
        mut mesh,
        textures,
        cameras,
        lights,
        skipped,
        has_uv,
        parts,
        styles,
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
        lights,
        skipped,
        styles,
    })
}
