//! OBJ loading through tobj: polygons triangulated, all models of a file merged into one mesh;
//! each material's diffuse colour (`Kd`, taken as display-referred like every painterly colour)
//! becomes its vertices' colour and its `map_Kd` a texture.

use std::path::Path;

use glam::{Vec2, Vec3, Vec4};

use super::Mesh;
use super::material::{AlbedoTexture, Wrap};
use crate::pod::NO_TEXTURE;

/// The smallest model painterly paints, as its bounding box's diagonal in its own units.
pub const MIN_MODEL_SIZE: f64 = 1e-16;
/// The largest model painterly paints, as its bounding box's diagonal in its own units.
pub const MAX_MODEL_SIZE: f64 = 1e18;

/// Everything that makes a mesh unusable, with what to do about it where that is not obvious.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    #[error("{path}: no such file")]
    /// No such file.
    NotFound {
        /// The file.
        path: String,
    },
    #[error(
        "{path}: painterly does not read {format} files; it reads OBJ (.obj), glTF 2.0 (.gltf, \
         .glb), USD (.usd, .usda, .usdc, .usdz; built with the `usd` feature, as the program is) \
         and scene files (--scene FILE.toml): export or convert the model to one of them"
    )]
    /// A file of a format painterly knows of but does not read.
    Unsupported {
        /// The file.
        path: String,
        /// The format, by name.
        format: &'static str,
    },
    #[error("{path}: is a directory, not an OBJ file")]
    /// A folder, not a file.
    IsDirectory {
        /// The file.
        path: String,
    },
    #[error("{path}: cannot be read as OBJ: {reason}")]
    /// Not valid OBJ.
    Parse {
        /// The file.
        path: String,
        /// What went wrong.
        reason: String,
    },
    #[error("{path}: {what}; an OBJ file needs 'v x y z' lines and at least one 'f a b c' face")]
    /// Nothing to draw or read.
    Empty {
        /// The file.
        path: String,
        /// What is missing.
        what: &'static str,
    },
    /// A bad face line.
    #[error("{path}:{line}: {problem}")]
    Face {
        /// The file.
        path: String,
        /// Line number (from 1).
        line: usize,
        /// What is wrong with the face.
        problem: String,
    },
    /// No vertices.
    #[error("the mesh has no vertices")]
    NoVertices,
    /// No faces.
    #[error("the mesh has vertices but no faces (need at least one triangle)")]
    NoFaces,
    #[error("vertex {vertex} has a non-finite coordinate {value:?}")]
    /// A NaN or infinite coordinate.
    NonFinite {
        /// Vertex index.
        vertex: usize,
        /// Its coordinates.
        value: [f32; 3],
    },
    #[error(
        "the model is {size:.1e} units across: painterly paints models from {MIN_MODEL_SIZE:.0e} \
         to {MAX_MODEL_SIZE:.0e} units across (beyond, products of their coordinates leave f32's \
         range); export it in other units"
    )]
    /// A model too small or too large for f32 arithmetic.
    Scale {
        /// The diagonal of its bounding box.
        size: f64,
    },
    #[error("vertex attribute {name}: {problem}")]
    /// A per-vertex attribute of the wrong length or with a non-finite value.
    Attribute {
        /// Which attribute.
        name: &'static str,
        /// What is wrong.
        problem: String,
    },
    #[error("{path}: {reason}")]
    /// A glTF file that cannot be used.
    Gltf {
        /// The file.
        path: String,
        /// What is wrong, and where in the file.
        reason: String,
    },
    #[error("{path}: {reason}")]
    /// A USD file that cannot be used.
    Usd {
        /// The file.
        path: String,
        /// What is wrong, and where in the file.
        reason: String,
    },
    #[error("face index {index} is out of range: the mesh has {vertices} vertices")]
    /// A face index past the vertices.
    IndexOutOfRange {
        /// The index.
        index: usize,
        /// Vertices in the mesh.
        vertices: usize,
    },
}

/// Loads an OBJ file. A missing material library or texture is only a warning: the mesh is drawn
/// in the scene's object colour instead.
pub fn load_obj(path: &Path) -> Result<Mesh, MeshError> {
    let (bytes, shown) = read_model_file(path, |path, reason| MeshError::Parse { path, reason })?;
    parse_obj(&bytes, &shown, path.parent())
}

/// A model file's bytes and its name for messages: a folder or a missing file is its own error,
/// any other read failure the loader's (`read_error(path, reason)`).
pub(super) fn read_model_file(
    path: &Path,
    read_error: impl FnOnce(String, String) -> MeshError,
) -> Result<(Vec<u8>, String), MeshError> {
    let shown = path.display().to_string();
    if path.is_dir() {
        return Err(MeshError::IsDirectory { path: shown });
    }
    if !path.exists() {
        return Err(MeshError::NotFound { path: shown });
    }
    match std::fs::read(path) {
        Ok(bytes) => Ok((bytes, shown)),
        Err(e) => Err(read_error(shown, e.to_string())),
    }
}

/// Parses OBJ text; `name` labels errors, `material_dir` is where `mtllib` files are looked for
/// (`None`: materials are skipped).
pub fn parse_obj(bytes: &[u8], name: &str, material_dir: Option<&Path>) -> Result<Mesh, MeshError> {
    let shown = name.to_string();
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
    };
    check_faces(bytes, &shown)?;
    let load_material = |p: &Path| match material_dir {
        Some(dir) => tobj::load_mtl(dir.join(p)),
        None => Err(tobj::LoadError::OpenFileFailed),
    };
    let (models, materials) =
        tobj::load_obj_buf(&mut std::io::Cursor::new(bytes), &options, load_material).map_err(
            |e| MeshError::Parse {
                path: shown.clone(),
                reason: e.to_string(),
            },
        )?;
    let materials = materials.unwrap_or_else(|e| {
        log::warn!("{shown}: material library not loaded ({e}); rendering without it");
        Vec::new()
    });
    // Each material's Kd, and its map_Kd decoded (a texture that cannot be read is a warning).
    let mut textures: Vec<AlbedoTexture> = Vec::new();
    let mut texture_of_material = Vec::with_capacity(materials.len());
    for m in &materials {
        let texture = m.diffuse_texture.as_ref().and_then(|file| {
            let path = material_dir?.join(file.trim());
            match image::open(&path) {
                Ok(img) => {
                    textures.push(AlbedoTexture {
                        image: img.to_rgba8(),
                        wrap: [Wrap::Repeat; 2],
                        nearest: false,
                    });
                    Some(textures.len() as u32 - 1)
                }
                Err(e) => {
                    log::warn!(
                        "{shown}: material '{}': map_Kd {} not loaded ({e}); drawn untextured",
                        m.name,
                        path.display()
                    );
                    None
                }
            }
        });
        texture_of_material.push(texture.unwrap_or(NO_TEXTURE));
    }
    let has_kd = materials.iter().any(|m| m.diffuse.is_some());
    let mut mesh = Mesh::default();
    let mut all_normals = true;
    let mut all_uvs = true;
    for model in &models {
        let m = &model.mesh;
        let base = mesh.positions.len() as u32;
        let count = m.positions.len() / 3;
        mesh.positions.extend(
            m.positions
                .chunks_exact(3)
                .map(|p| Vec3::new(p[0], p[1], p[2])),
        );
        all_normals &= m.normals.len() == count * 3;
        all_uvs &= m.texcoords.len() == count * 2;
        if all_normals {
            mesh.normals.extend(
                m.normals
                    .chunks_exact(3)
                    .map(|n| Vec3::new(n[0], n[1], n[2])),
            );
        }
        if all_uvs {
            mesh.uvs
                .extend(m.texcoords.chunks_exact(2).map(|t| Vec2::new(t[0], t[1])));
        }
        mesh.indices
            .extend(m.indices.iter().map(|&i| base.saturating_add(i)));
        let material = m.material_id.and_then(|id| materials.get(id));
        let name = material.map_or(super::DEFAULT_MATERIAL, |m| m.name.as_str());
        let slot = match mesh.materials.iter().position(|n| n == name) {
            Some(slot) => slot,
            None => {
                mesh.materials.push(name.to_string());
                mesh.materials.len() - 1
            }
        };
        mesh.material_of
            .extend(std::iter::repeat_n(slot as u32, count));
        if has_kd {
            let kd = material.and_then(|m| m.diffuse).map_or(Vec4::ONE, |d| {
                Vec4::new(d[0], d[1], d[2], 1.0).clamp(Vec4::ZERO, Vec4::ONE)
            });
            mesh.colors.extend(std::iter::repeat_n(kd, count));
        }
        if !textures.is_empty() {
            let t = m
                .material_id
                .and_then(|id| texture_of_material.get(id).copied())
                .unwrap_or(NO_TEXTURE);
            mesh.texture_of.extend(std::iter::repeat_n(t, count));
        }
    }
    if mesh.indices.is_empty() {
        // tobj drops vertices that no face uses: tell the two cases apart from the text.
        let has_vertices = bytes
            .split(|&b| b == b'\n')
            .any(|line| line.trim_ascii_start().starts_with(b"v "));
        let what = if has_vertices {
            "vertices but no faces"
        } else {
            "no vertices and no faces"
        };
        return Err(MeshError::Empty { path: shown, what });
    }
    if !all_normals {
        mesh.normals.clear();
    }
    if !all_uvs {
        mesh.uvs.clear();
    }
    if !textures.is_empty() {
        if mesh.uvs.is_empty() {
            log::warn!(
                "{shown}: its materials have map_Kd textures but it has no UVs; drawn untextured"
            );
            mesh.texture_of.clear();
        } else {
            // OBJ's v runs up the image; painterly's (glTF's) runs down.
            for t in &mut mesh.uvs {
                t.y = 1.0 - t.y;
            }
            mesh.textures = textures;
        }
    }
    Ok(mesh)
}

/// Checks every face before tobj sees it: at least three corners, and each position, texture
/// and normal index (1-based, or negative relative to the elements defined so far) refers to an
/// element that exists. tobj's own checks overflow on far out-of-range relative indices.
fn check_faces(bytes: &[u8], path: &str) -> Result<(), MeshError> {
    let lines = || {
        bytes.split(|&b| b == b'\n').map(|line| {
            line.split(|b| b.is_ascii_whitespace())
                .filter(|w| !w.is_empty())
        })
    };
    // Positive indices may name elements defined later in the file; negative ones count back
    // from the elements defined so far.
    let mut total = [0i64; 3];
    for mut words in lines() {
        match words.next() {
            Some(b"v") => total[0] += 1,
            Some(b"vt") => total[1] += 1,
            Some(b"vn") => total[2] += 1,
            _ => {}
        }
    }
    let (mut v, mut vt, mut vn) = (0i64, 0i64, 0i64);
    for (number, mut words) in lines().enumerate() {
        match words.next() {
            Some(b"v") => v += 1,
            Some(b"vt") => vt += 1,
            Some(b"vn") => vn += 1,
            Some(b"f") => {
                let bad = |problem: String| MeshError::Face {
                    path: path.to_string(),
                    line: number + 1,
                    problem,
                };
                let corners: Vec<&[u8]> = words.collect();
                if corners.len() < 3 {
                    return Err(bad(format!(
                        "a face needs at least 3 vertices, this one has {}",
                        corners.len()
                    )));
                }
                for corner in corners {
                    let kinds = [
                        ("vertex", v, total[0]),
                        ("texture", vt, total[1]),
                        ("normal", vn, total[2]),
                    ];
                    for (part, (kind, so_far, count)) in corner.split(|&b| b == b'/').zip(kinds) {
                        if part.is_empty() {
                            continue;
                        }
                        let text = String::from_utf8_lossy(part);
                        let index: i64 = text
                            .parse()
                            .map_err(|_| bad(format!("'{text}' is not a {kind} index")))?;
                        let resolved = if index < 0 { so_far + index + 1 } else { index };
                        if index == 0 || resolved < 1 || resolved > count {
                            return Err(bad(format!(
                                "{kind} index {index} is out of range: the file defines {count} {kind} element(s), {so_far} before this line (indices start at 1, negative ones count back)"
                            )));
                        }
                    }
                }
            }
            _ => {}
        }
    }
    Ok(())
}

/// Loads an OBJ, `.gltf`, `.glb` or (with the `usd` feature) USD file, by its extension (a
/// format painterly knows and does not read, as FBX, is an error that names it; anything else
/// is read as OBJ).
pub fn load_model(path: &std::path::Path) -> Result<super::LoadedModel, MeshError> {
    match model_kind(&path.to_string_lossy()) {
        ModelKind::Gltf => Ok(super::gltf::load_gltf(path)?.into()),
        #[cfg(feature = "usd")]
        ModelKind::Usd => super::usd::load_usd(path),
        ModelKind::Obj => Ok(load_obj(path)?.into()),
        ModelKind::Unsupported(format) => Err(MeshError::Unsupported {
            path: path.display().to_string(),
            format,
        }),
    }
}

/// Parses the bytes of an OBJ, `.gltf` or `.glb` file called `name` (its extension decides;
/// USD, FBX, .blend, Alembic, STL, PLY, COLLADA and 3DS files are refused by name, anything
/// else is read as OBJ), with nothing else to read: a glTF file's buffers and images
/// must be embedded (a `.glb`, or data URIs) and an OBJ's materials are left out. For a
/// program without a file system, as in a browser.
pub fn parse_model(bytes: &[u8], name: &str) -> Result<super::LoadedModel, MeshError> {
    match model_kind(name) {
        ModelKind::Gltf => Ok(super::gltf::parse_gltf(bytes, name, None)?.into()),
        ModelKind::Obj => Ok(parse_obj(bytes, name, None)?.into()),
        #[cfg(feature = "usd")]
        ModelKind::Usd => Err(MeshError::Usd {
            path: name.to_string(),
            reason: "a USD scene is read from its file, beside the layers and textures it \
                     refers to: load it by its path"
                .into(),
        }),
        ModelKind::Unsupported(format) => Err(MeshError::Unsupported {
            path: name.to_string(),
            format,
        }),
    }
}

enum ModelKind {
    Obj,
    Gltf,
    /// USD, read where the `usd` feature is on.
    #[cfg(feature = "usd")]
    Usd,
    /// A format painterly knows by its extension and does not read, by name.
    Unsupported(&'static str),
}

fn model_kind(name: &str) -> ModelKind {
    let ext = std::path::Path::new(name)
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("gltf" | "glb") => ModelKind::Gltf,
        #[cfg(feature = "usd")]
        Some("usd" | "usda" | "usdc" | "usdz") => ModelKind::Usd,
        #[cfg(not(feature = "usd"))]
        Some("usd" | "usda" | "usdc" | "usdz") => ModelKind::Unsupported("USD"),
        Some("fbx") => ModelKind::Unsupported("FBX"),
        Some("blend") => ModelKind::Unsupported("Blender (.blend)"),
        Some("abc") => ModelKind::Unsupported("Alembic"),
        Some("stl") => ModelKind::Unsupported("STL"),
        Some("ply") => ModelKind::Unsupported("PLY"),
        Some("dae") => ModelKind::Unsupported("COLLADA"),
        Some("3ds") => ModelKind::Unsupported("3DS"),
        _ => ModelKind::Obj,
    }
}
