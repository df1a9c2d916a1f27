//! OBJ loading through tobj: polygons triangulated, all models of a file merged into one mesh.

use std::path::Path;

use glam::{Vec2, Vec3};

use super::Mesh;

/// Everything that makes a mesh unusable, with what to do about it where that is not obvious.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    #[error("{path}: no such file")]
    /// No such file.
    NotFound {
        /// The file.
        path: String,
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
    #[error("face index {index} is out of range: the mesh has {vertices} vertices")]
    /// A face index past the vertices.
    IndexOutOfRange {
        /// The index.
        index: usize,
        /// Vertices in the mesh.
        vertices: usize,
    },
}

/// Loads an OBJ file. A missing material library is only a warning: materials are not used.
pub fn load_obj(path: &Path) -> Result<Mesh, MeshError> {
    let shown = path.display().to_string();
    if path.is_dir() {
        return Err(MeshError::IsDirectory { path: shown });
    }
    if !path.exists() {
        return Err(MeshError::NotFound { path: shown });
    }
    let bytes = std::fs::read(path).map_err(|e| MeshError::Parse {
        path: shown.clone(),
        reason: e.to_string(),
    })?;
    parse_obj(&bytes, &shown, path.parent())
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
    if let Err(e) = materials {
        log::warn!("{shown}: material library not loaded ({e}); rendering without it");
    }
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
