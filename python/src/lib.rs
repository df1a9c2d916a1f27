//! painterly from Python: `painterly.Renderer().render(painterly.builtin("knot"))` is the
//! default scene as a NumPy array (H, W, 4) of uint8, the picture `painterly render` writes.
//! Every parameter of the table (`painterly.params()`, the rows `painterly params --json`
//! prints) is a keyword of `render`; the EXR layers come back as float arrays and the strokes
//! as the export's records. The GIL is released while the GPU renders.

mod frame;
mod motion;
mod style;

use std::path::PathBuf;
use std::sync::Arc;

use numpy::{PyArray1, PyArrayMethods};
use painterly_rs::aov::AovLayer;
use painterly_rs::cryptomatte::MatteKind;
use painterly_rs::motion::FrameData;
use painterly_rs::settings::params::PARAMS;
use painterly_rs::settings::scene_file::{CameraSpec, FileLightChoice, ModelSource, SceneSpec};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};

pyo3::create_exception!(
    painterly,
    Error,
    PyValueError,
    "A bad model, scene, keyword or value, or no GPU: the message says which and what to do."
);

/// An error of the library as `painterly.Error`, with its causes.
fn err(e: impl std::fmt::Display) -> PyErr {
    Error::new_err(e.to_string())
}

fn anyhow_err(e: anyhow::Error) -> PyErr {
    Error::new_err(format!("{e:#}"))
}

/// Something to render: a model (a file or a built-in) with a scene's camera, light and
/// parameters, which `render`'s keywords override.
#[pyclass(frozen, module = "painterly")]
struct Model {
    spec: SceneSpec,
    name: String,
}

#[pymethods]
impl Model {
    /// The model's name (its file, or the built-in's name).
    #[getter]
    fn name(&self) -> &str {
        &self.name
    }

    fn __repr__(&self) -> String {
        format!("painterly.Model({:?})", self.name)
    }
}

/// A model of `source` in the default scene (the knot scene's parameters), fitted from its own
/// view.
fn model_of(source: ModelSource, name: String) -> PyResult<Model> {
    let mut spec = SceneSpec::builtin("knot").map_err(anyhow_err)?;
    spec.camera = CameraSpec {
        fov: spec.camera.fov,
        ..Default::default()
    };
    spec.model = source;
    Ok(Model { spec, name })
}

/// A built-in model: `sphere`, `torus`, `knot` or `plane`.
#[pyfunction]
fn builtin(name: &str) -> PyResult<Model> {
    let b = painterly_rs::settings::scene_file::parse_builtin(name).map_err(anyhow_err)?;
    let mut m = model_of(ModelSource::Builtin(b), name.to_string())?;
    if name == "knot" {
        // The default scene itself, its view included.
        m.spec = SceneSpec::builtin("knot").map_err(anyhow_err)?;
    }
    Ok(m)
}

/// A scene file (TOML, as `painterly render --scene` reads) or a built-in scene's name.
#[pyfunction]
fn scene(path_or_name: PathBuf) -> PyResult<Model> {
    let shown = path_or_name.display().to_string();
    let spec = SceneSpec::load(&shown).map_err(anyhow_err)?;
    Ok(Model { spec, name: shown })
}

/// Every parameter of the table: name (the keyword), key (the scene file's), flag, default,
/// min, max, integer, doc.
#[pyfunction]
fn params(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let rows = PyList::empty(py);
    for p in PARAMS {
        let d = PyDict::new(py);
        d.set_item("name", p.ident())?;
        d.set_item("key", p.key)?;
        d.set_item("flag", p.flag.map(|f| format!("--{f}")))?;
        d.set_item("default", p.default)?;
        d.set_item("min", p.min)?;
        d.set_item("max", p.max)?;
        d.set_item("integer", p.integer)?;
        d.set_item("doc", p.doc)?;
        rows.append(d)?;
    }
    Ok(rows)
}

/// The parameters a style may set per material or object (their names as `params()` gives
/// them), in table order: what a style's dict and Blender's Material and Object panels take.
#[pyfunction]
fn style_keys() -> Vec<String> {
    painterly_rs::settings::style::STYLE_KEYS
        .iter()
        .map(|k| painterly_rs::settings::params::Param::by_key(k).ident())
        .collect()
}

/// The effects `effects=` switches, each with its default: {name: on}.
#[pyfunction]
fn effects() -> Vec<(&'static str, bool)> {
    let d = painterly_rs::settings::effects::Effects::default();
    painterly_rs::settings::effects::Effect::ALL
        .iter()
        .map(|&e| (e.name(), d.get(e)))
        .collect()
}

/// The names `aov=` takes, in file order (a frame's own: the motion layer is a sequence's).
/// `aov=True` is all but `cryptomatte`, which draws the frame again at 16 samples a pixel.
#[pyfunction]
fn aov_layers() -> Vec<&'static str> {
    (AovLayer::ALL.iter())
        .filter(|l| **l != AovLayer::Motion)
        .map(|l| l.name())
        .collect()
}

/// Cryptomatte's id of `name`: its MurmurHash3_32 with the specification's exponent rule,
/// as a 32-bit unsigned int (the manifest's hex; its float is the channels' id). A layer's
/// header key is the first seven hex digits of its name's.
#[pyfunction]
fn cryptomatte_hash(name: &str) -> u32 {
    painterly_rs::cryptomatte::hash(name)
}

/// painterly's renderer on a GPU of its own.
#[pyclass(frozen, module = "painterly")]
struct Renderer {
    inner: painterly_rs::Renderer,
}

/// A backend by name.
fn backends(name: &str) -> PyResult<wgpu::Backends> {
    Ok(match name {
        "vulkan" => wgpu::Backends::VULKAN,
        "gl" => wgpu::Backends::GL,
        "metal" => wgpu::Backends::METAL,
        "dx12" => wgpu::Backends::DX12,
        other => {
            return Err(Error::new_err(format!(
                "no backend '{other}': use vulkan, gl, metal or dx12 (or none for the default)"
            )));
        }
    })
}

/// The keywords of `render` that are parameters of the table, applied to `s`; an unknown
/// keyword or a value out of range is an error naming it.
fn apply_params(
    s: &mut painterly_rs::RenderSettings,
    params: Option<&Bound<'_, PyDict>>,
) -> PyResult<()> {
    let Some(params) = params else { return Ok(()) };
    for (k, v) in params.iter() {
        let key: String = k.extract()?;
        if key == "brush" {
            // The frame's brush (a style's brush.kind overrides it per material or object).
            let name: String = v.extract().map_err(|_| {
                Error::new_err("brush must name a brush: bristle, flat, splatter or a .png file")
            })?;
            s.brush = name.parse().map_err(Error::new_err)?;
            continue;
        }
        let Some(p) = PARAMS.iter().find(|p| p.ident() == key) else {
            let names: Vec<String> = PARAMS.iter().map(|p| p.ident()).collect();
            return Err(Error::new_err(format!(
                "render() has no keyword '{key}': the parameters are brush, {} \
                 (painterly.params() documents each)",
                names.join(", ")
            )));
        };
        let value: f64 = v.extract().map_err(|_| {
            Error::new_err(format!(
                "{key} must be a number (got {})",
                v.repr().map_or_else(|_| "?".into(), |r| r.to_string())
            ))
        })?;
        p.set(s, value).map_err(err)?;
    }
    Ok(())
}

/// `camera=`: None (the scene's), a file camera's index, or a dict of yaw, pitch, fov,
/// distance and target.
fn apply_camera(c: &mut CameraSpec, camera: Option<&Bound<'_, PyAny>>) -> PyResult<()> {
    let Some(camera) = camera.filter(|c| !c.is_none()) else {
        return Ok(());
    };
    if let Ok(i) = camera.extract::<usize>() {
        c.file = Some(i);
        return Ok(());
    }
    let d = camera.cast::<PyDict>().map_err(|_| {
        Error::new_err("camera must be None, a file camera's index, or a dict of yaw, pitch, fov, distance and target")
    })?;
    for (k, v) in d.iter() {
        let key: String = k.extract()?;
        let number = || -> PyResult<f32> {
            v.extract()
                .map_err(|_| Error::new_err(format!("camera['{key}'] must be a number")))
        };
        match key.as_str() {
            "yaw" => c.yaw = Some(number()?),
            "pitch" => c.pitch = Some(number()?),
            "fov" => c.fov = number()?,
            "distance" => c.distance = Some(number()?),
            "target" => {
                let t: [f32; 3] = v
                    .extract()
                    .map_err(|_| Error::new_err("camera['target'] must be three numbers"))?;
                c.target = Some(t.into());
            }
            other => {
                return Err(Error::new_err(format!(
                    "camera has no key '{other}': use yaw, pitch, fov, distance and target"
                )));
            }
        }
    }
    Ok(())
}

/// `aov=`: None, True (every layer of a frame's own) or a list of layer names; the motion
/// layer only where `motion` (`render_objects`, whose `previous=` gives the earlier frame).
fn aov_list(aov: Option<&Bound<'_, PyAny>>, motion: bool) -> PyResult<Option<Vec<AovLayer>>> {
    let Some(aov) = aov.filter(|a| !a.is_none()) else {
        return Ok(None);
    };
    if let Ok(all) = aov.extract::<bool>() {
        return Ok(all.then(|| AovLayer::FRAME.to_vec()));
    }
    let names: Vec<String> = aov.extract().map_err(|_| {
        Error::new_err("aov must be True or a list of layer names (painterly.aov_layers())")
    })?;
    let layers = AovLayer::parse_list(&names.join(",")).map_err(anyhow_err)?;
    if layers.contains(&AovLayer::Motion) && !motion {
        return Err(Error::new_err(
            "the motion layer compares a frame with a sequence's previous one: \
             Renderer.render_objects(..., aov=[\"motion\"], previous=) makes it, and painterly \
             animate --aov --aov-layers motion writes it",
        ));
    }
    Ok(Some(layers))
}

/// The EXR channels of `frame` as (H, W) float32 arrays, by channel name.
fn aov_arrays<'py>(
    py: Python<'py>,
    frame: &painterly_rs::FrameOutput,
    layers: &[AovLayer],
    ranked: Option<&[painterly_rs::cryptomatte::Matte; 2]>,
) -> PyResult<Bound<'py, PyDict>> {
    use exr::prelude::FlatSamples;
    let (w, h) = frame.image.dimensions();
    let out = PyDict::new(py);
    for c in painterly_rs::aov::channels_with(frame, layers, ranked).map_err(anyhow_err)? {
        let v: Vec<f32> = match c.sample_data {
            FlatSamples::F16(v) => v.into_iter().map(half::f16::to_f32).collect(),
            FlatSamples::F32(v) => v,
            FlatSamples::U32(v) => v.into_iter().map(|x| x as f32).collect(),
        };
        let a = PyArray1::from_vec(py, v).reshape([h as usize, w as usize])?;
        out.set_item(c.name.to_string(), a)?;
    }
    Ok(out)
}

#[pymethods]
impl Renderer {
    /// A renderer on its own GPU: the adapter painterly prefers (Vulkan, Metal or DX12 first;
    /// WGPU_BACKEND honoured), or `backend` ("vulkan", "gl", "metal", "dx12"). `seed_cache`:
    /// where the surface seeds of meshes are kept between runs (True: the user's cache
    /// folder, or $PAINTERLY_CACHE; a path: that folder; False: made every time).
    #[new]
    #[pyo3(signature = (backend=None, seed_cache=None))]
    fn new(
        py: Python<'_>,
        backend: Option<&str>,
        seed_cache: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        use painterly_rs::scene::mesh::seed_cache::SeedCache;
        let chosen = backend.map(backends).transpose()?;
        let cache = match seed_cache.filter(|c| !c.is_none()) {
            None => SeedCache::user(),
            Some(c) => match c.extract::<bool>() {
                Ok(true) => SeedCache::user(),
                Ok(false) => None,
                Err(_) => Some(SeedCache::new(c.extract::<PathBuf>().map_err(|_| {
                    Error::new_err("seed_cache must be True, False or a folder's path")
                })?)),
            },
        };
        let gpu = py
            .detach(|| match chosen {
                Some(b) => painterly_rs::gpu::Gpu::with_backends(b),
                None => painterly_rs::gpu::Gpu::new(),
            })
            .map_err(err)?;
        Ok(Self {
            inner: painterly_rs::Renderer::from_gpu(gpu).with_seed_cache(cache),
        })
    }

    /// The adapter, as `painterly render` prints it.
    #[getter]
    fn adapter(&self) -> String {
        self.inner.gpu().describe()
    }

    /// A model from a file's path (OBJ, .gltf, .glb) or its bytes (`name`'s extension says
    /// which; without one, a .glb's magic or JSON's brace decide): checked now, so a broken
    /// file is a `painterly.Error` here and not at the render.
    #[pyo3(signature = (path_or_bytes, name=None))]
    fn load(&self, path_or_bytes: &Bound<'_, PyAny>, name: Option<String>) -> PyResult<Model> {
        let source = if let Ok(b) = path_or_bytes.cast::<PyBytes>() {
            let bytes = b.as_bytes();
            let name = name.unwrap_or_else(|| {
                if bytes.starts_with(b"glTF") {
                    "model.glb".into()
                } else if bytes.trim_ascii_start().starts_with(b"{") {
                    "model.gltf".into()
                } else {
                    "model.obj".into()
                }
            });
            ModelSource::Bytes {
                name,
                bytes: Arc::from(bytes),
            }
        } else {
            let path: PathBuf = path_or_bytes.extract().map_err(|_| {
                Error::new_err("load() takes a path (str or os.PathLike) or the file's bytes")
            })?;
            ModelSource::File(path)
        };
        let shown = match &source {
            ModelSource::File(p) => p.display().to_string(),
            ModelSource::Bytes { name, .. } => name.clone(),
            ModelSource::Builtin(b) => b.name().to_string(),
        };
        let m = model_of(source, shown)?;
        // Load it once: its errors belong to this call.
        m.spec.build().map_err(anyhow_err)?;
        Ok(m)
    }

    /// Renders `model` (a `Model` from `load`, `builtin` or `scene`) and returns the picture as
    /// a (height, width, 4) uint8 array, the bytes `painterly render` writes to its PNG.
    ///
    /// `camera`: None (the scene's: fitted to the model), a file camera's index, or a dict of
    /// yaw, pitch, fov (degrees), distance and target. `time`: seconds into an animated
    /// model's animation. `light`: the direction towards the light in view space (x right, y
    /// up, z towards the viewer), overriding a glTF file's own light. `effects`: a dict of
    /// effect names (`effects()`) to True or False, over the scene's. `aov`: True or a list of
    /// layer names (`aov_layers()`) to get the EXR's layers too; `strokes`: True to get every
    /// drawn stroke too (docs/STROKES.md's records). With either, the result is a dict:
    /// `image`, `aov` (channel name to a (height, width) float32 array), `strokes` (a list).
    /// `materials`: a dict of the model's material names to styles (dicts of the table's
    /// dotted per-stroke keys, `{"brush.size": 2.0, "strokes.density": 0}`), over the file's
    /// own (`extras.painterly`), as a scene file's `[[material]]` entries. `brush`: the
    /// frame's brush (`bristle`, `flat`, `splatter` or a .png file), as `--brush`. `ora`: a
    /// path to write the painting's layers to as an OpenRaster file too, as `--ora`.
    /// Every other keyword is a parameter of the table (`params()`), its default the scene's.
    #[pyo3(signature = (model, *, width=None, height=None, camera=None, time=0.0, light=None, effects=None, aov=None, strokes=false, materials=None, ora=None, **params))]
    #[allow(clippy::too_many_arguments)] // reason: the keywords of one Python call
    fn render<'py>(
        &self,
        py: Python<'py>,
        model: &Model,
        width: Option<u32>,
        height: Option<u32>,
        camera: Option<&Bound<'py, PyAny>>,
        time: f32,
        light: Option<[f32; 3]>,
        effects: Option<&Bound<'py, PyDict>>,
        aov: Option<&Bound<'py, PyAny>>,
        strokes: bool,
        materials: Option<&Bound<'py, PyDict>>,
        ora: Option<PathBuf>,
        params: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let mut spec = model.spec.clone();
        for (name, st) in materials.into_iter().flat_map(|d| d.iter()) {
            let name: String = name
                .extract()
                .map_err(|_| Error::new_err("materials must map material names (str) to styles"))?;
            let style = style::style(&st, &format!("materials['{name}']"))?;
            spec.materials
                .push(painterly_rs::settings::style::MaterialSpec { name, style });
        }
        let s = &mut spec.settings;
        apply_size(s, width, height)?;
        apply_params(s, params)?;
        frame::apply_effects(&mut s.effects, effects)?;
        if let Some(l) = light {
            s.light_dir = l.into();
            spec.file_light = FileLightChoice::Off;
        }
        apply_camera(&mut spec.camera, camera)?;
        spec.check().map_err(anyhow_err)?;
        let layers = aov_list(aov, false)?;
        check_strokes(strokes, &spec.settings)?;
        check_ora(ora.as_deref(), &spec.settings)?;
        let (mut scene, _) = spec.build().map_err(anyhow_err)?;
        scene.time = time;
        scene.camera = scene.camera_at(time);
        let readback = readback_for(layers.as_deref(), strokes, !scene.others.is_empty());
        let readback = with_ora(readback, ora.is_some());
        let settings = &spec.settings;
        let frame = py
            .detach(|| self.inner.render(&scene, settings, readback))
            .map_err(anyhow_err)?;
        write_ora(ora.as_deref(), &frame, settings, &scene.object_names())?;
        frame_result(py, &frame, layers.as_deref(), strokes, settings.background)
    }

    /// Uploads a mesh made of arrays (anything `numpy.asarray` takes) once, for
    /// `render_objects` to draw as often as wanted: `positions` (n, 3), `indices` (t, 3) into
    /// them, counter-clockwise seen from outside; optional per-vertex `normals` (n, 3; computed
    /// where absent), `uvs` (n, 2; v running down the image, as glTF's), `colors` (n, 3 or 4;
    /// display-referred sRGB 0..1, multiplying the albedo), `textures` (a list of (h, w, 4)
    /// uint8 base-colour images, display-referred as stored) with `texture_of` (n; each
    /// vertex's texture, -1 none; default all the first). Stroke directions and surface seeds
    /// come from the mesh as for a file's. `attributes`: named per-vertex arrays ((n,) or
    /// (n, 1..4) float32) that `maps` (a dict of a style key to `"NAME.r"`: strokes.density,
    /// brush.size, brush.opacity or strokes.color_variance scaled by that channel, 0..1; or to
    /// `{"texture": "file.png", "channel": "r"}`, a texture's channel at the `uvs`) and `flow`
    /// (a vector attribute's name: the strokes' direction in the mesh's space, its length up to
    /// 1 the weight; or `{"texture": "flow.png"}`, red and green the direction along u and v)
    /// paint from.
    #[pyo3(signature = (positions, indices, *, normals=None, uvs=None, colors=None, textures=None, texture_of=None, name=None, attributes=None, maps=None, flow=None, materials=None, material_of=None))]
    #[allow(clippy::too_many_arguments)] // reason: the keywords of one Python call
    fn mesh<'py>(
        &self,
        py: Python<'py>,
        positions: &Bound<'py, PyAny>,
        indices: &Bound<'py, PyAny>,
        normals: Option<&Bound<'py, PyAny>>,
        uvs: Option<&Bound<'py, PyAny>>,
        colors: Option<&Bound<'py, PyAny>>,
        textures: Option<Vec<Bound<'py, PyAny>>>,
        texture_of: Option<&Bound<'py, PyAny>>,
        name: Option<String>,
        attributes: Option<&Bound<'py, PyDict>>,
        maps: Option<&Bound<'py, PyDict>>,
        flow: Option<&Bound<'py, PyAny>>,
        materials: Option<Vec<String>>,
        material_of: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<frame::GpuMesh> {
        let mesh = frame::MeshArrays {
            positions,
            indices,
            normals,
            uvs,
            colors,
            textures,
            texture_of,
            materials,
            material_of,
        }
        .mesh()?;
        let mut mesh = mesh;
        mesh.attributes = style::attributes(attributes, mesh.positions.len())?;
        let paint = PyDict::new(py);
        if let Some(m) = maps {
            paint.set_item("maps", m)?;
        }
        if let Some(f) = &flow {
            paint.set_item("flow", f)?;
        }
        let label = name.clone().unwrap_or_else(|| "mesh".into());
        style::style(paint.as_any(), &format!("{label}'s maps and flow"))?
            .paint(&mut mesh, &label)
            .map_err(anyhow_err)?;
        let shape = frame::GpuMesh::shape_of(&mesh);
        let handle = py
            .detach(|| -> anyhow::Result<_> {
                let prepared = mesh.prepare()?;
                Ok(self.inner.upload_mesh(&prepared)?)
            })
            .map_err(anyhow_err)?;
        Ok(frame::GpuMesh::new(
            handle,
            name.unwrap_or_else(|| "mesh".into()),
            shape,
        ))
    }

    /// Renders `objects` (a list of (mesh, transform), (mesh, transform, (r, g, b)), and with
    /// a style dict and a name after them: a `Mesh` from `mesh()`, its 4x4 object-to-world
    /// matrix given row by row, its albedo, display-referred, default the Gooch object colour;
    /// its style keys; its name, Cryptomatte's, default `object N`) through `view` (4x4 world to view,
    /// right-handed, the camera looking down -z) and `projection` (4x4 view to clip: a
    /// perspective one with depth 0 at the near plane and 1 at the far, as wgpu's and
    /// Direct3D's). `reference_depth`: the view depth at which strokes have their nominal
    /// size (default: the centre of the objects' bounds). The other keywords are
    /// `render()`'s, and so is the result; the parameters' defaults are the default scene's.
    /// `aov` may also name `motion`: the layer's `motion.X`, `motion.Y` (this frame's position
    /// minus where the same surface point was in `previous`, in pixels, x right, y down: from
    /// the cameras, the transforms and meshes moved by `Mesh.update`) and `motion.valid` (1
    /// where that point was the visible surface in `previous`), against `previous`, the
    /// `motion_frame` of the earlier frame's result (none: every pixel 0 and not valid, as a
    /// sequence's first); the result then has this frame's `motion_frame` for the next.
    #[pyo3(signature = (objects, *, view, projection, width=None, height=None, reference_depth=None, time=0.0, light=None, effects=None, aov=None, strokes=false, ora=None, previous=None, **params))]
    #[allow(clippy::too_many_arguments)] // reason: the keywords of one Python call
    fn render_objects<'py>(
        &self,
        py: Python<'py>,
        objects: &Bound<'py, PyAny>,
        view: &Bound<'py, PyAny>,
        projection: &Bound<'py, PyAny>,
        width: Option<u32>,
        height: Option<u32>,
        reference_depth: Option<f32>,
        time: f32,
        light: Option<[f32; 3]>,
        effects: Option<&Bound<'py, PyDict>>,
        aov: Option<&Bound<'py, PyAny>>,
        strokes: bool,
        ora: Option<PathBuf>,
        previous: Option<PyRef<'py, motion::MotionFrame>>,
        params: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let mut s = SceneSpec::builtin("knot").map_err(anyhow_err)?.settings;
        apply_size(&mut s, width, height)?;
        apply_params(&mut s, params)?;
        frame::apply_effects(&mut s.effects, effects)?;
        if let Some(l) = light {
            s.light_dir = l.into();
        }
        s.check().map_err(anyhow_err)?;
        let placed = frame::Placed::list(objects)?;
        let mut camera = painterly_rs::scene::camera::Camera {
            view: frame::matrix(view, "view")?,
            projection: frame::matrix(projection, "projection")?,
            reference_depth: 0.0,
        };
        let near = camera.depth_range().map_err(err)?.near;
        camera.reference_depth = match reference_depth {
            Some(d) if d.is_finite() && d > 0.0 => d,
            Some(d) => {
                return Err(Error::new_err(format!(
                    "reference_depth must be a positive view depth (got {d})"
                )));
            }
            None => frame::Placed::reference_depth(&placed, camera.view, near),
        };
        let layers = aov_list(aov, true)?;
        let moving = layers
            .as_ref()
            .is_some_and(|l| l.contains(&AovLayer::Motion));
        if previous.is_some() && !moving {
            return Err(Error::new_err(
                "previous= is the earlier frame of the motion layer: add \"motion\" to aov=",
            ));
        }
        check_strokes(strokes, &s)?;
        check_ora(ora.as_deref(), &s)?;
        let readback = readback_for(layers.as_deref(), strokes, placed.len() > 1);
        let readback = with_ora(readback, ora.is_some());
        let objects = frame::Placed::objects(&placed, time, &s.style);
        let f = painterly_rs::render::Frame {
            camera,
            objects: &objects,
            settings: &s,
        };
        let out = py
            .detach(|| self.inner.render_frame(&f, readback))
            .map_err(anyhow_err)?;
        let names: Vec<String> = (placed.iter().enumerate())
            .map(|(i, p)| {
                p.name
                    .clone()
                    .unwrap_or_else(|| format!("object {}", i + 1))
            })
            .collect();
        write_ora(ora.as_deref(), &out, &s, &names)?;
        let result = frame_result(py, &out, layers.as_deref(), strokes, s.background)?;
        if moving {
            let now = FrameData::of_objects(&out, &f.camera, &objects).map_err(anyhow_err)?;
            let aov = result.get_item("aov")?.cast_into::<PyDict>()?;
            motion::add_layer(py, &aov, &now, previous.as_ref().map(|p| &p.data))?;
            result.set_item("motion_frame", motion::MotionFrame { data: now })?;
        }
        Ok(result)
    }
}

/// `width=` and `height=`, through their rows of the table.
fn apply_size(
    s: &mut painterly_rs::RenderSettings,
    width: Option<u32>,
    height: Option<u32>,
) -> PyResult<()> {
    for (key, v) in [("width", width), ("height", height)] {
        if let Some(v) = v {
            let p = PARAMS
                .iter()
                .find(|p| p.ident() == key)
                .expect("a row of the table");
            p.set(s, v as f64).map_err(err)?;
        }
    }
    Ok(())
}

/// `ora=`: a frame an OpenRaster file can hold ([`painterly_rs::ora::check`]).
fn check_ora(ora: Option<&std::path::Path>, s: &painterly_rs::RenderSettings) -> PyResult<()> {
    match ora {
        Some(_) => painterly_rs::ora::check(s).map_err(anyhow_err),
        None => Ok(()),
    }
}

/// `readback` with what `ora=` reads too: the stroke layer and the G-buffer.
fn with_ora(readback: painterly_rs::Readback, ora: bool) -> painterly_rs::Readback {
    painterly_rs::Readback {
        stroke_layer: ora,
        gbuffer: readback.gbuffer || ora,
        ..readback
    }
}

/// Writes `frame`'s OpenRaster file to `ora=`'s path, if given.
fn write_ora(
    ora: Option<&std::path::Path>,
    frame: &painterly_rs::FrameOutput,
    s: &painterly_rs::RenderSettings,
    names: &[String],
) -> PyResult<()> {
    if let Some(path) = ora {
        painterly_rs::ora::write_frame(frame, s, names, path).map_err(anyhow_err)?;
    }
    Ok(())
}

/// `strokes=True` needs the compute pipeline, which stores its strokes.
fn check_strokes(strokes: bool, s: &painterly_rs::RenderSettings) -> PyResult<()> {
    if strokes && s.pipeline == painterly_rs::Pipeline::Vertex {
        return Err(Error::new_err(
            "strokes=True exports the compute pipeline's strokes; the vertex pipeline draws \
             a grid of quads it never stores",
        ));
    }
    Ok(())
}

/// What a frame reads back for `aov=` and `strokes=`: a frame of several objects exports its
/// strokes' objects from the G-buffer.
fn readback_for(
    layers: Option<&[AovLayer]>,
    strokes: bool,
    several: bool,
) -> painterly_rs::Readback {
    let outputs = layers.map_or(painterly_rs::Readback::default(), AovLayer::readback);
    painterly_rs::Readback {
        strokes,
        gbuffer: outputs.gbuffer || (strokes && several),
        ..outputs
    }
}

/// The picture as a (height, width, 4) uint8 array or, with `aov=` or `strokes=True`, the
/// dict of `image`, `aov` and `strokes`.
fn frame_result<'py>(
    py: Python<'py>,
    frame: &painterly_rs::FrameOutput,
    layers: Option<&[AovLayer]>,
    strokes: bool,
    background: glam::Vec3,
) -> PyResult<Bound<'py, PyAny>> {
    let (w, h) = frame.image.dimensions();
    let image = PyArray1::from_vec(py, frame.image.as_raw().clone())
        .reshape([h as usize, w as usize, 4])?
        .into_any();
    if layers.is_none() && !strokes {
        return Ok(image);
    }
    let out = PyDict::new(py);
    out.set_item("image", image)?;
    if let Some(layers) = layers {
        // The mattes ranked once, for the channels and the manifests.
        let ranked = (layers.contains(&AovLayer::Cryptomatte))
            .then(|| painterly_rs::aov::mattes(frame))
            .transpose()
            .map_err(anyhow_err)?;
        out.set_item("aov", aov_arrays(py, frame, layers, ranked.as_ref())?)?;
        if let Some(ranked) = &ranked {
            // Each layer's manifest (JSON of each name's id in hex), by its type name.
            let manifests = PyDict::new(py);
            for (kind, m) in [MatteKind::Object, MatteKind::Material].iter().zip(ranked) {
                manifests.set_item(
                    kind.type_name(),
                    painterly_rs::cryptomatte::manifest(&m.names),
                )?;
            }
            out.set_item("cryptomatte", manifests)?;
        }
    }
    if strokes {
        let export =
            painterly_rs::export::StrokeExport::of_frame(frame, background).map_err(anyhow_err)?;
        let doc = py
            .import("json")?
            .call_method1("loads", (export.to_json(),))?;
        out.set_item("strokes", doc.get_item("strokes")?)?;
    }
    Ok(out.into_any())
}

/// painterly: a real-time painterly renderer (Gooch shading repainted by GPU-generated brush
/// strokes), from Python.
/// What a USD probe runs in a child interpreter: its address space capped at 8 GiB plus 64
/// times the file's size, then `_probe_usd`; the exit status is its result.
const USD_PROBE: &str = "import os, resource, sys
cap = (8 << 30) + 64 * os.path.getsize(sys.argv[1])
resource.setrlimit(resource.RLIMIT_AS, (cap, cap))
import painterly
sys.exit(painterly._probe_usd(sys.argv[1]))
";

/// Reads the USD file at `path` in this process (a probe's child): 0 read, 1 refused.
#[pyfunction]
fn _probe_usd(path: PathBuf) -> i32 {
    match painterly_rs::scene::mesh::usd::read_usd(&path) {
        Ok(_) => 0,
        Err(_) => 1,
    }
}

/// Has every USD file read first in a child interpreter (this one's executable and path): the
/// `openusd` crate aborts the process on some broken files, which would end the caller's
/// (Blender's) too (the library's checks refuse those the fuzzer found; this is the second
/// line). A child that read the file or refused it is fine (this process reads it
/// again and says what it found); one that died is the error. Nothing where the interpreter
/// names no executable (an embedded one).
fn set_usd_probe(py: Python<'_>) -> PyResult<()> {
    let sys = py.import("sys")?;
    let exe: String = sys.getattr("executable")?.extract()?;
    let path: Vec<String> = sys.getattr("path")?.extract()?;
    if exe.is_empty() {
        return Ok(());
    }
    let path = std::env::join_paths(path).unwrap_or_default();
    painterly_rs::scene::mesh::usd::set_probe(move |file| {
        let mut probe = std::process::Command::new(&exe);
        probe
            .args(["-c", USD_PROBE])
            .arg(file)
            .env("PYTHONPATH", &path);
        painterly_rs::scene::mesh::usd::run_probe(probe)
    });
    Ok(())
}

#[pymodule]
fn painterly(m: &Bound<'_, PyModule>) -> PyResult<()> {
    set_usd_probe(m.py())?;
    m.add_function(wrap_pyfunction!(_probe_usd, m)?)?;
    m.add_class::<Renderer>()?;
    m.add_class::<Model>()?;
    m.add_class::<frame::GpuMesh>()?;
    m.add_class::<motion::MotionFrame>()?;
    m.add_function(wrap_pyfunction!(effects, m)?)?;
    m.add_function(wrap_pyfunction!(style_keys, m)?)?;
    m.add_function(wrap_pyfunction!(builtin, m)?)?;
    m.add_function(wrap_pyfunction!(scene, m)?)?;
    m.add_function(wrap_pyfunction!(params, m)?)?;
    m.add_function(wrap_pyfunction!(aov_layers, m)?)?;
    m.add_function(wrap_pyfunction!(cryptomatte_hash, m)?)?;
    m.add("Error", m.py().get_type::<Error>())?;
    Ok(())
}
