//! Meshes made from arrays and frames of them seen through the caller's own camera: what a
//! host application (Blender's add-on, `blender/painterly_render`) hands painterly instead of
//! a file. `Renderer.mesh` uploads a mesh once; `Renderer.render_objects` draws placed copies
//! of such meshes through a view and a projection matrix.

use glam::{Mat4, Vec2, Vec3, Vec4};
use numpy::{PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use painterly_rs::render::MeshHandle;
use painterly_rs::render::Object;
use painterly_rs::scene::mesh::Mesh;
use painterly_rs::scene::mesh::material::{AlbedoTexture, Wrap};
use painterly_rs::settings::effects::Effect;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::Error;

/// `obj` (anything `numpy.asarray` takes) as a C-contiguous array of `dtype`, with its shape.
pub(crate) fn array<'py, T: numpy::Element + Copy>(
    obj: &Bound<'py, PyAny>,
    dtype: &str,
    what: &str,
) -> PyResult<(Vec<usize>, Vec<T>)> {
    let np = obj.py().import("numpy")?;
    let a = np
        .call_method1("ascontiguousarray", (obj, dtype))
        .map_err(|e| Error::new_err(format!("{what} must be an array of numbers ({e})")))?;
    let a = a
        .cast_into::<PyArrayDyn<T>>()
        .map_err(|_| Error::new_err(format!("{what} must be an array of {dtype}")))?;
    let shape = a.shape().to_vec();
    let data = a.readonly().as_slice()?.to_vec();
    Ok((shape, data))
}

/// `obj` as rows of `C` values: shape (n, C), or flat with a length that `C` divides.
fn rows<T: numpy::Element + Copy, const C: usize>(
    obj: &Bound<'_, PyAny>,
    dtype: &str,
    what: &str,
) -> PyResult<Vec<[T; C]>> {
    let (shape, data) = array::<T>(obj, dtype, what)?;
    let fits = match shape.as_slice() {
        [_, c] => *c == C,
        [n] => n % C == 0,
        _ => false,
    };
    if !fits {
        return Err(Error::new_err(format!(
            "{what} must have shape (n, {C}) (got {shape:?})"
        )));
    }
    Ok(data
        .chunks_exact(C)
        .map(|c| c.try_into().expect("chunks of C"))
        .collect())
}

/// A 4x4 matrix given row by row (NumPy's and Blender's `m[row][col]`), as glam's.
pub fn matrix(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Mat4> {
    let (shape, v) = array::<f32>(obj, "float32", what)?;
    if shape != [4, 4] {
        return Err(Error::new_err(format!(
            "{what} must be a 4x4 matrix (got shape {shape:?})"
        )));
    }
    let m = Mat4::from_cols_slice(&v).transpose();
    if !m.is_finite() {
        return Err(Error::new_err(format!("{what} has a non-finite element")));
    }
    Ok(m)
}

/// One per-vertex attribute: absent, or exactly one row per vertex.
fn per_vertex<T: numpy::Element + Copy, const C: usize>(
    obj: Option<&Bound<'_, PyAny>>,
    dtype: &str,
    what: &str,
    vertices: usize,
) -> PyResult<Vec<[T; C]>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(Vec::new());
    };
    let r = rows::<T, C>(obj, dtype, what)?;
    if r.len() != vertices {
        return Err(Error::new_err(format!(
            "{what} has {} rows; the mesh has {vertices} positions (one row each)",
            r.len()
        )));
    }
    Ok(r)
}

/// The arrays of `Renderer.mesh`.
pub struct MeshArrays<'a, 'py> {
    pub positions: &'a Bound<'py, PyAny>,
    pub indices: &'a Bound<'py, PyAny>,
    pub normals: Option<&'a Bound<'py, PyAny>>,
    pub uvs: Option<&'a Bound<'py, PyAny>>,
    pub colors: Option<&'a Bound<'py, PyAny>>,
    pub textures: Option<Vec<Bound<'py, PyAny>>>,
    pub texture_of: Option<&'a Bound<'py, PyAny>>,
    /// The materials' names (Cryptomatte's `CryptoMaterial`).
    pub materials: Option<Vec<String>>,
    /// Each vertex's index into `materials`.
    pub material_of: Option<&'a Bound<'py, PyAny>>,
}

/// A texture: an (H, W, 4) uint8 array, display-referred as stored.
fn texture(obj: &Bound<'_, PyAny>, i: usize) -> PyResult<AlbedoTexture> {
    let what = format!("textures[{i}]");
    let (shape, data) = array::<u8>(obj, "uint8", &what)?;
    let [h, w, 4] = shape.as_slice() else {
        return Err(Error::new_err(format!(
            "{what} must have shape (height, width, 4) (got {shape:?})"
        )));
    };
    let image = image::RgbaImage::from_raw(*w as u32, *h as u32, data)
        .filter(|_| *w > 0 && *h > 0)
        .ok_or_else(|| Error::new_err(format!("{what} is empty")))?;
    Ok(AlbedoTexture {
        image,
        wrap: [Wrap::Repeat; 2],
        nearest: false,
    })
}

impl MeshArrays<'_, '_> {
    /// The mesh, its attributes checked against each other (the library checks the rest).
    pub fn mesh(&self) -> PyResult<Mesh> {
        let positions: Vec<Vec3> = rows::<f32, 3>(self.positions, "float32", "positions")?
            .into_iter()
            .map(Vec3::from)
            .collect();
        let n = positions.len();
        let indices: Vec<u32> = rows::<i64, 3>(self.indices, "int64", "indices")?
            .into_iter()
            .flatten()
            .map(|i| {
                u32::try_from(i)
                    .ok()
                    .filter(|&i| (i as usize) < n)
                    .ok_or_else(|| {
                        Error::new_err(format!(
                            "indices has {i}, outside the {n} positions (0..{n})"
                        ))
                    })
            })
            .collect::<PyResult<_>>()?;
        let colors = match self.colors.filter(|c| !c.is_none()) {
            None => Vec::new(),
            Some(c) => {
                let (shape, v) = array::<f32>(c, "float32", "colors")?;
                match shape.as_slice() {
                    [m, k @ (3 | 4)] if *m == n => v
                        .chunks_exact(*k)
                        .map(|c| Vec4::new(c[0], c[1], c[2], c.get(3).copied().unwrap_or(1.0)))
                        .collect(),
                    _ => {
                        return Err(Error::new_err(format!(
                            "colors must have shape (n, 3) or (n, 4), a row per position (got \
                             {shape:?}; the mesh has {n} positions)"
                        )));
                    }
                }
            }
        };
        let textures = self
            .textures
            .iter()
            .flatten()
            .enumerate()
            .map(|(i, t)| texture(t, i))
            .collect::<PyResult<Vec<_>>>()?;
        let uvs: Vec<Vec2> = per_vertex::<f32, 2>(self.uvs, "float32", "uvs", n)?
            .into_iter()
            .map(Vec2::from)
            .collect();
        let texture_of = self.texture_of(n, textures.len(), !uvs.is_empty())?;
        let (materials, material_of) = self.materials(n)?;
        Ok(Mesh {
            materials,
            material_of,
            normals: per_vertex::<f32, 3>(self.normals, "float32", "normals", n)?
                .into_iter()
                .map(Vec3::from)
                .collect(),
            positions,
            indices,
            uvs,
            colors,
            textures,
            texture_of,
            ..Default::default()
        })
    }

    /// The materials' names and each vertex's (none without `materials`; every vertex the
    /// first's without `material_of`).
    fn materials(&self, n: usize) -> PyResult<(Vec<String>, Vec<u32>)> {
        let names = self.materials.clone().unwrap_or_default();
        let of = per_vertex::<i64, 1>(self.material_of, "int64", "material_of", n)?;
        if of.is_empty() {
            return Ok((names, Vec::new()));
        }
        if let Some(&[m]) = of.iter().find(|&&[m]| m < 0 || m as usize >= names.len()) {
            return Err(Error::new_err(format!(
                "material_of has {m}: materials names {} (give materials=[...] and indices \
                 into it)",
                names.len()
            )));
        }
        Ok((names, of.into_iter().map(|[m]| m as u32).collect()))
    }

    /// Per-vertex texture indices (-1 untextured); every vertex the first texture's where
    /// there is one texture and no `texture_of`.
    fn texture_of(&self, n: usize, textures: usize, uvs: bool) -> PyResult<Vec<u32>> {
        use painterly_rs::pod::NO_TEXTURE;
        if textures == 0 {
            if self.texture_of.is_some_and(|t| !t.is_none()) {
                return Err(Error::new_err(
                    "texture_of names textures, but textures is empty",
                ));
            }
            return Ok(Vec::new());
        }
        if !uvs {
            return Err(Error::new_err(
                "a textured mesh needs uvs (one (u, v) per position, v down the image)",
            ));
        }
        let of = per_vertex::<i64, 1>(self.texture_of, "int64", "texture_of", n)?;
        if of.is_empty() {
            if textures > 1 {
                return Err(Error::new_err(
                    "with more than one texture, texture_of must say each vertex's (-1: none)",
                ));
            }
            return Ok(vec![0; n]);
        }
        of.into_iter()
            .map(|[t]| match t {
                -1 => Ok(NO_TEXTURE),
                t if (0..textures as i64).contains(&t) => Ok(t as u32),
                t => Err(Error::new_err(format!(
                    "texture_of has {t}: there are {textures} textures (-1 for none)"
                ))),
            })
            .collect()
    }
}

/// A mesh on a renderer's GPU, made from arrays by `Renderer.mesh`: placed and drawn by
/// `Renderer.render_objects` as often as wanted without another upload.
#[pyclass(frozen, module = "painterly", name = "Mesh")]
pub struct GpuMesh {
    pub handle: MeshHandle,
    pub name: String,
    pub vertices: usize,
    pub triangles: usize,
    /// The mesh as uploaded but its textures (which an update leaves on the GPU as they are):
    /// what `update` moves to new positions.
    pub shape: Mesh,
}

impl GpuMesh {
    /// What an update keeps of `mesh`: all but its textures.
    pub fn shape_of(mesh: &Mesh) -> Mesh {
        Mesh {
            textures: Vec::new(),
            texture_of: Vec::new(),
            ..mesh.clone()
        }
    }

    /// The Python object of `handle`, uploaded from a mesh whose [`GpuMesh::shape_of`] is
    /// `shape`.
    pub fn new(handle: MeshHandle, name: String, shape: Mesh) -> Self {
        Self {
            handle,
            name,
            vertices: shape.positions.len(),
            triangles: shape.indices.len() / 3,
            shape,
        }
    }
}

#[pymethods]
impl GpuMesh {
    /// The name given to `Renderer.mesh`.
    #[getter]
    fn name(&self) -> &str {
        &self.name
    }

    /// Vertices uploaded.
    #[getter]
    fn vertices(&self) -> usize {
        self.vertices
    }

    /// Triangles uploaded.
    #[getter]
    fn triangles(&self) -> usize {
        self.triangles
    }

    /// Moves the mesh to new `positions` (n, 3 float32, as many as it has), with `normals`
    /// (n, 3; computed from the positions where absent), in place on the GPU: its triangles,
    /// uvs, colours, textures, attributes and painted maps stay, and so do its surface seeds,
    /// so its strokes keep their ids and ride the surface from frame to frame (a deforming
    /// character's strokes do not boil). The stroke directions follow the new surface.
    #[pyo3(signature = (positions, *, normals=None))]
    fn update(
        &self,
        py: Python<'_>,
        positions: &Bound<'_, PyAny>,
        normals: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let n = self.vertices;
        let points = rows::<f32, 3>(positions, "float32", "positions")?;
        if points.len() != n {
            return Err(Error::new_err(format!(
                "positions has {} rows; an update keeps the mesh's {n} vertices (make a new mesh \
                 with Renderer.mesh for another shape)",
                points.len()
            )));
        }
        let mut mesh = self.shape.clone();
        mesh.positions = points.into_iter().map(Vec3::from).collect();
        mesh.normals = per_vertex::<f32, 3>(normals, "float32", "normals", n)?
            .into_iter()
            .map(Vec3::from)
            .collect();
        py.detach(|| -> anyhow::Result<()> {
            let prepared = mesh.prepare()?;
            Ok(self.handle.update(&prepared)?)
        })
        .map_err(|e| Error::new_err(format!("{}: {e:#}", self.name)))
    }

    /// Object-space bounds: ((min x, y, z), (max x, y, z)), as last updated.
    #[getter]
    fn bounds(&self) -> ((f32, f32, f32), (f32, f32, f32)) {
        let b = self.handle.bounds();
        (b.min.into(), b.max.into())
    }

    fn __repr__(&self) -> String {
        format!(
            "painterly.Mesh({:?}, {} vertices, {} triangles)",
            self.name, self.vertices, self.triangles
        )
    }
}

/// One entry of `objects=`: (mesh, transform), (mesh, transform, colour) or (mesh,
/// transform, colour, style).
pub struct Placed {
    pub mesh: MeshHandle,
    pub transform: Mat4,
    pub color: Option<Vec3>,
    pub style: Option<painterly_rs::settings::style::Style>,
    /// Its name (Cryptomatte's), if given.
    pub name: Option<String>,
}

impl Placed {
    /// The entries of `objects=`, checked.
    pub fn list(objects: &Bound<'_, PyAny>) -> PyResult<Vec<Placed>> {
        let bad = |i: usize| {
            Error::new_err(format!(
                "objects[{i}] must be (mesh, transform), (mesh, transform, (r, g, b)) or (mesh, \
                 transform, (r, g, b) or None, style or None, name): a painterly.Mesh from \
                 Renderer.mesh, a 4x4 object-to-world matrix, a colour, a dict of style keys, \
                 its name (Cryptomatte's)"
            ))
        };
        let mut out = Vec::new();
        for (i, item) in objects.try_iter()?.enumerate() {
            let item = item?;
            let parts: Vec<Bound<'_, PyAny>> = item.extract().map_err(|_| bad(i))?;
            if !(2..=5).contains(&parts.len()) {
                return Err(bad(i));
            }
            let mesh = parts[0]
                .cast::<GpuMesh>()
                .map_err(|_| bad(i))?
                .get()
                .handle
                .clone();
            let transform = matrix(&parts[1], &format!("objects[{i}]'s transform"))?;
            let color = match parts.get(2).filter(|c| !c.is_none()) {
                None => None,
                Some(c) => Some(Vec3::from(c.extract::<[f32; 3]>().map_err(|_| bad(i))?)),
            };
            let style = match parts.get(3).filter(|s| !s.is_none()) {
                None => None,
                Some(s) => Some(crate::style::placed_style(
                    s,
                    &format!("objects[{i}]'s style"),
                )?),
            };
            let name = match parts.get(4).filter(|s| !s.is_none()) {
                None => None,
                Some(n) => Some(n.extract::<String>().map_err(|_| bad(i))?),
            };
            out.push(Placed {
                mesh,
                transform,
                color,
                style,
                name,
            });
        }
        if out.is_empty() {
            return Err(Error::new_err(
                "objects is empty: give at least one (mesh, transform)",
            ));
        }
        Ok(out)
    }

    /// The frame's objects, each in its own style over `scene`'s.
    pub fn objects<'a>(
        list: &'a [Placed],
        time: f32,
        scene: &painterly_rs::StrokeStyle,
    ) -> Vec<Object<'a>> {
        list.iter()
            .map(|p| Object {
                color: p.color,
                style: p.style.as_ref().map(|s| s.apply(scene)),
                name: p.name.clone(),
                ..Object::new(&p.mesh)
                    .with_transform(p.transform)
                    .at_time(time)
            })
            .collect()
    }

    /// The view depth of the centre of every object's world bounds: where strokes have their
    /// nominal size, as a fitted camera has it at the model's centre. At least `near`.
    pub fn reference_depth(list: &[Placed], view: Mat4, near: f32) -> f32 {
        let world = list
            .iter()
            .map(|p| p.mesh.bounds().transformed(&p.transform))
            .reduce(|a, b| a.union(&b))
            .expect("objects is never empty");
        let depth = -view.transform_point3(world.center()).z;
        if depth.is_finite() {
            depth.max(near)
        } else {
            near
        }
    }
}

/// `effects=`: a dict of effect names to on/off, applied over the scene's.
pub fn apply_effects(
    e: &mut painterly_rs::settings::effects::Effects,
    effects: Option<&Bound<'_, PyDict>>,
) -> PyResult<()> {
    let Some(effects) = effects else {
        return Ok(());
    };
    for (k, v) in effects.iter() {
        let name: String = k.extract()?;
        let effect = Effect::from_name(&name).ok_or_else(|| {
            let names: Vec<&str> = Effect::ALL.iter().map(|e| e.name()).collect();
            Error::new_err(format!(
                "no effect '{name}': the effects are {}",
                names.join(", ")
            ))
        })?;
        let on: bool = v
            .extract()
            .map_err(|_| Error::new_err(format!("effects['{name}'] must be True or False")))?;
        e.set(effect, on);
    }
    Ok(())
}
