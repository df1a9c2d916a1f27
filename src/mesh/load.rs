//! OBJ loading through tobj: polygons triangulated, all models of a file merged into one mesh.

use std::path::Path;

use glam::{Vec2, Vec3};

use super::Mesh;

/// Everything that makes a mesh unusable, with what to do about it where that is not obvious.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    #[error("{path}: no such file")]
    NotFound { path: String },
    #[error("{path}: is a directory, not an OBJ file")]
    IsDirectory { path: String },
    #[error("{path}: cannot be read as OBJ: {reason}")]
    Parse { path: String, reason: String },
    #[error("{path}: {what}; an OBJ file needs 'v x y z' lines and at least one 'f a b c' face")]
    Empty { path: String, what: &'static str },
    #[error("the mesh has no vertices")]
    NoVertices,
    #[error("the mesh has vertices but no faces (need at least one triangle)")]
    NoFaces,
    #[error("vertex {vertex} has a non-finite coordinate {value:?}")]
    NonFinite { vertex: usize, value: [f32; 3] },
    #[error("face index {index} is out of range: the mesh has {vertices} vertices")]
    IndexOutOfRange { index: usize, vertices: usize },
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
