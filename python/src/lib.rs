//! painterly from Python: `painterly.Renderer().render(painterly.builtin("knot"))` is the
//! default scene as a NumPy array (H, W, 4) of uint8, the picture `painterly render` writes.
//! Every parameter of the table (`painterly.params()`, the rows `painterly params --json`
//! prints) is a keyword of `render`; the EXR layers come back as float arrays and the strokes
//! as the export's records. The GIL is released while the GPU renders.

use std::path::PathBuf;
use std::sync::Arc;

use numpy::{PyArray1, PyArrayMethods};
use painterly_rs::aov::AovLayer;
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

/// The names `aov=` takes, in file order.
#[pyfunction]
fn aov_layers() -> Vec<&'static str> {
    AovLayer::ALL.iter().map(|l| l.name()).collect()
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
        let Some(p) = PARAMS.iter().find(|p| p.ident() == key) else {
            let names: Vec<String> = PARAMS.iter().map(|p| p.ident()).collect();
            return Err(Error::new_err(format!(
                "render() has no keyword '{key}': the parameters are {} (painterly.params() \
                 documents each)",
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

/// `aov=`: None, True (every layer) or a list of layer names.
fn aov_list(aov: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Vec<AovLayer>>> {
    let Some(aov) = aov.filter(|a| !a.is_none()) else {
        return Ok(None);
    };
    if let Ok(all) = aov.extract::<bool>() {
        return Ok(all.then(|| AovLayer::ALL.to_vec()));
    }
    let names: Vec<String> = aov.extract().map_err(|_| {
        Error::new_err("aov must be True or a list of layer names (painterly.aov_layers())")
    })?;
    AovLayer::parse_list(&names.join(","))
        .map(Some)
        .map_err(anyhow_err)
}

/// The EXR channels of `frame` as (H, W) float32 arrays, by channel name.
fn aov_arrays<'py>(
    py: Python<'py>,
    frame: &painterly_rs::FrameOutput,
    layers: &[AovLayer],
) -> PyResult<Bound<'py, PyDict>> {
    use exr::prelude::FlatSamples;
    let (w, h) = frame.image.dimensions();
    let out = PyDict::new(py);
    for c in painterly_rs::aov::channels(frame, layers).map_err(anyhow_err)? {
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
    /// WGPU_BACKEND honoured), or `backend` ("vulkan", "gl", "metal", "dx12").
    #[new]
    #[pyo3(signature = (backend=None))]
    fn new(py: Python<'_>, backend: Option<&str>) -> PyResult<Self> {
        let chosen = backend.map(backends).transpose()?;
        let gpu = py
            .detach(|| match chosen {
                Some(b) => painterly_rs::gpu::Gpu::with_backends(b),
                None => painterly_rs::gpu::Gpu::new(),
            })
            .map_err(err)?;
        Ok(Self {
            inner: painterly_rs::Renderer::from_gpu(gpu),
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
    /// up, z towards the viewer), overriding a glTF file's own light. `aov`: True or a list of
    /// layer names (`aov_layers()`) to get the EXR's layers too; `strokes`: True to get every
    /// drawn stroke too (docs/STROKES.md's records). With either, the result is a dict:
    /// `image`, `aov` (channel name to a (height, width) float32 array), `strokes` (a list).
    /// Every other keyword is a parameter of the table (`params()`), its default the scene's.
    #[pyo3(signature = (model, *, width=None, height=None, camera=None, time=0.0, light=None, aov=None, strokes=false, **params))]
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
        aov: Option<&Bound<'py, PyAny>>,
        strokes: bool,
        params: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let mut spec = model.spec.clone();
        let s = &mut spec.settings;
        for (key, v) in [("width", width), ("height", height)] {
            if let Some(v) = v {
                let p = PARAMS
                    .iter()
                    .find(|p| p.ident() == key)
                    .expect("a row of the table");
                p.set(s, v as f64).map_err(err)?;
            }
        }
        apply_params(s, params)?;
        if let Some(l) = light {
            s.light_dir = l.into();
            spec.file_light = FileLightChoice::Off;
        }
        apply_camera(&mut spec.camera, camera)?;
        spec.check().map_err(anyhow_err)?;
        let layers = aov_list(aov)?;
        if strokes && spec.settings.pipeline == painterly_rs::Pipeline::Vertex {
            return Err(Error::new_err(
                "strokes=True exports the compute pipeline's strokes; the vertex pipeline draws \
                 a grid of quads it never stores",
            ));
        }
        let (mut scene, _) = spec.build().map_err(anyhow_err)?;
        scene.time = time;
        let outputs = layers
            .as_deref()
            .map_or(painterly_rs::Readback::default(), AovLayer::readback);
        let readback = painterly_rs::Readback {
            strokes,
            gbuffer: outputs.gbuffer || (strokes && !scene.others.is_empty()),
            ..outputs
        };
        let settings = &spec.settings;
        let frame = py
            .detach(|| self.inner.render(&scene, settings, readback))
            .map_err(anyhow_err)?;
        let (w, h) = frame.image.dimensions();
        let image = PyArray1::from_vec(py, frame.image.as_raw().clone())
            .reshape([h as usize, w as usize, 4])?
            .into_any();
        if layers.is_none() && !strokes {
            return Ok(image);
        }
        let out = PyDict::new(py);
        out.set_item("image", image)?;
        if let Some(layers) = &layers {
            out.set_item("aov", aov_arrays(py, &frame, layers)?)?;
        }
        if strokes {
            let export = painterly_rs::export::StrokeExport::of_frame(&frame, settings.background)
                .map_err(anyhow_err)?;
            let doc = py
                .import("json")?
                .call_method1("loads", (export.to_json(),))?;
            out.set_item("strokes", doc.get_item("strokes")?)?;
        }
        Ok(out.into_any())
    }
}

/// painterly: a real-time painterly renderer (Gooch shading repainted by GPU-generated brush
/// strokes), from Python.
#[pymodule]
fn painterly(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Renderer>()?;
    m.add_class::<Model>()?;
    m.add_function(wrap_pyfunction!(builtin, m)?)?;
    m.add_function(wrap_pyfunction!(scene, m)?)?;
    m.add_function(wrap_pyfunction!(params, m)?)?;
    m.add_function(wrap_pyfunction!(aov_layers, m)?)?;
    m.add("Error", m.py().get_type::<Error>())?;
    Ok(())
}
