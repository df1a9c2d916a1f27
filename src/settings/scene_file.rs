//! Scene files (TOML): the model, camera, light, Gooch palette, brush, strokes, effects and
//! accuracy of a frame. Every table and key is optional and falls back to the defaults that
//! `scenes/knot.toml` spells out; an unknown key or a bad value is an error that names it.
//! The built-in scenes are the files in `scenes/`, compiled in.

use names::{part_name, unique_names};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use glam::Vec3;
use serde::Deserialize;

use crate::scene::Scene;
use crate::scene::brush::BrushKind;
use crate::scene::camera::OrbitCamera;
use crate::scene::mesh::{load_model, shapes::Builtin};
use crate::settings::RenderSettings;
use crate::settings::effects::{Accuracy, Effects};
use crate::settings::params::{BrushTable, CanvasTable, GoochTable, ImageTable, StrokesTable};

/// The built-in scenes, by name, as their files read.
pub const BUILTIN_SCENES: &[(&str, &str)] = &[
    ("knot", include_str!("../../scenes/knot.toml")),
    ("torus", include_str!("../../scenes/torus.toml")),
    ("sphere", include_str!("../../scenes/sphere.toml")),
    ("plane", include_str!("../../scenes/plane.toml")),
];

/// Where the mesh comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelSource {
    /// A built-in procedural mesh.
    Builtin(Builtin),
    /// An OBJ file (a relative path in a scene file is relative to that file).
    File(PathBuf),
    /// A model file's bytes, called `name` (its extension says OBJ or glTF): what
    /// [`crate::scene::mesh::parse_model`] reads, with nothing beside it (a glTF file's buffers
    /// embedded). A program's, never a scene file's.
    Bytes {
        /// The file's name, for its extension and for errors.
        name: String,
        /// Its contents.
        bytes: std::sync::Arc<[u8]>,
    },
}

impl ModelSource {
    /// The model it names, loaded, and its name for messages.
    fn load(&self) -> Result<(crate::scene::mesh::LoadedModel, String)> {
        Ok(match self {
            ModelSource::Builtin(b) => (b.mesh().into(), format!("built-in {b:?}").to_lowercase()),
            ModelSource::File(path) => (load_model(path)?, path.display().to_string()),
            ModelSource::Bytes { name, bytes } => {
                (crate::scene::mesh::parse_model(bytes, name)?, name.clone())
            }
        })
    }

    /// How Cryptomatte names the model's objects where its file names no node: a built-in's
    /// name, a file's stem.
    fn stem(&self) -> String {
        match self {
            ModelSource::Builtin(b) => format!("{b:?}").to_lowercase(),
            ModelSource::File(path) => path.file_stem().map_or_else(
                || path.display().to_string(),
                |s| s.to_string_lossy().into_owned(),
            ),
            ModelSource::Bytes { name, .. } => Path::new(name)
                .file_stem()
                .map_or_else(|| name.clone(), |s| s.to_string_lossy().into_owned()),
        }
    }

    /// The view a model is seen from when the scene gives none (yaw, pitch in degrees): a
    /// built-in's own, a file's from the front left.
    fn view(&self) -> (f32, f32) {
        match self {
            ModelSource::Builtin(b) => b.view(),
            _ => (-50.0, 15.0),
        }
    }
}

/// The orbit camera as a scene asks for it; what is not given is fitted to the model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraSpec {
    /// Degrees around the vertical axis (default: the model's own view).
    pub yaw: Option<f32>,
    /// Degrees above the horizon (default: the model's own view).
    pub pitch: Option<f32>,
    /// Vertical field of view in degrees.
    pub fov: f32,
    /// Point looked at (default: the centre of the model's bounds).
    pub target: Option<Vec3>,
    /// Distance from the target (default: the nearest at which the model fills 90 % of the frame).
    pub distance: Option<f32>,
    /// A camera of the model file (glTF), by its index among the scene's cameras: its place,
    /// direction and field of view replace the fitted ones (yaw, pitch and distance then add
    /// to it: the turntable orbits from the file's view).
    pub file: Option<usize>,
}

impl Default for CameraSpec {
    fn default() -> Self {
        Self {
            yaw: None,
            pitch: None,
            fov: 35.0,
            target: None,
            distance: None,
            file: None,
        }
    }
}

/// A sequence: a turntable around the vertical axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnimationSpec {
    /// Camera yaw added per frame, degrees.
    pub degrees_per_frame: f32,
    /// Frames of the whole sequence (`animate` renders 0..frames unless told a range).
    pub frames: u32,
}

impl Default for AnimationSpec {
    fn default() -> Self {
        Self {
            degrees_per_frame: 3.0,
            frames: 120,
        }
    }
}

/// A resolved scene: what to load, how to look at it, and every frame parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneSpec {
    /// What to load.
    pub model: ModelSource,
    /// How to look at it.
    pub camera: CameraSpec,
    /// Every frame parameter.
    pub settings: RenderSettings,
    /// The turntable.
    pub animation: AnimationSpec,
    /// Further objects beside the model (`[[object]]` entries), each placed and coloured.
    pub objects: Vec<ObjectSpec>,
    /// What else a render writes (`[output]`); the command line's flags override it.
    pub output: OutputSpec,
    /// Which of the model file's lights shades the scene (`[light] file`, `--file-light`).
    pub file_light: FileLightChoice,
    /// The model files' materials' styles, by name (`[[material]]` entries).
    pub materials: Vec<crate::settings::style::MaterialSpec>,
}

/// Which of a glTF model's own lights (`KHR_lights_punctual`) shades the scene.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum FileLightChoice {
    /// The first light of the file's scene, if it has one (the default).
    #[default]
    First,
    /// The light of this name (an error if the file has none of it).
    Named(String),
    /// None: the settings' `light_dir` (what `--light` gives).
    Off,
}

impl std::str::FromStr for FileLightChoice {
    type Err = std::convert::Infallible;
    /// `first`, `none`, or a light's name.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Ok(match s {
            "first" => Self::First,
            "none" => Self::Off,
            name => Self::Named(name.to_string()),
        })
    }
}

/// The `[output]` table: outputs beside the picture.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OutputSpec {
    /// `aov = "FILE.exr"`: the frame's layers as one multichannel EXR (`render --aov`;
    /// `animate` writes one per frame beside its PNG). Relative to the scene file.
    pub aov: Option<PathBuf>,
    /// `aov_layers = ["color", "depth", ...]`: the layers it holds (`--aov-layers`; all when
    /// not given).
    pub aov_layers: Option<Vec<crate::aov::AovLayer>>,
}

/// One `[[object]]` entry: a model placed in the scene beside the `[model]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectSpec {
    /// What to load.
    pub model: ModelSource,
    /// Where: translation.
    pub translation: Vec3,
    /// Rotation, degrees about x, then y, then z.
    pub rotation: Vec3,
    /// Scale per axis.
    pub scale: Vec3,
    /// Its diffuse colour `kd` (default: its own material, else the scene's object colour).
    pub color: Option<Vec3>,
    /// Its own stroke style (the entry's `[object.brush]` and `[object.strokes]` keys over the
    /// scene's style; default: the scene's style).
    pub style: Option<crate::settings::StrokeStyle>,
    /// The style keys its tables set (against the file's style, so that a flag changing the
    /// scene's style reaches the rest), with its painted maps and flow (`maps = {
    /// "strokes.density" = "COLOR_1.r" }`, `flow = "_FLOW"`), read from its model's
    /// attributes.
    pub paint: crate::settings::style::Style,
}

impl ObjectSpec {
    /// Object to world.
    pub fn transform(&self) -> glam::Mat4 {
        let r = self.rotation.map(f32::to_radians);
        glam::Mat4::from_scale_rotation_translation(
            self.scale,
            glam::Quat::from_euler(glam::EulerRot::ZYX, r.z, r.y, r.x),
            self.translation,
        )
    }
}

// The file's shape. Every field optional: a file says only what differs from the defaults.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct FileDoc {
    model: Option<ModelTable>,
    camera: Option<CameraTable>,
    light: Option<LightTable>,
    gooch: Option<GoochTable>,
    image: Option<ImageTable>,
    brush: Option<BrushTable>,
    strokes: Option<StrokesTable>,
    canvas: Option<CanvasTable>,
    effects: Option<Effects>,
    accuracy: Option<Accuracy>,
    animation: Option<AnimationTable>,
    object: Option<Vec<ObjectTable>>,
    material: Option<Vec<toml::Table>>,
    output: Option<OutputTable>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct OutputTable {
    aov: Option<PathBuf>,
    aov_layers: Option<Vec<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectTable {
    builtin: Option<String>,
    file: Option<PathBuf>,
    translation: Option<[f32; 3]>,
    rotation: Option<[f32; 3]>,
    scale: Option<[f32; 3]>,
    color: Option<[f32; 3]>,
    brush: Option<BrushTable>,
    strokes: Option<StrokesTable>,
    maps: Option<toml::Table>,
    flow: Option<toml::Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AnimationTable {
    degrees_per_frame: Option<f32>,
    frames: Option<u32>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelTable {
    builtin: Option<String>,
    file: Option<PathBuf>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraTable {
    yaw: Option<f32>,
    pitch: Option<f32>,
    fov: Option<f32>,
    target: Option<[f32; 3]>,
    distance: Option<f32>,
    file: Option<usize>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LightTable {
    direction: Option<[f32; 3]>,
    file: Option<String>,
}

fn set<T>(slot: &mut T, value: Option<T>) {
    if let Some(v) = value {
        *slot = v;
    }
}

/// An `[[object]]`'s style: its `brush` and `strokes` keys over `scene`'s style (`None` when it
/// gives none). Only the per-stroke keys may differ per object; a frame-wide key (the grid
/// cell, the seeds, the brush shape) is an error that says so. A brush file's path is relative
/// to `base`, the scene file's folder.
fn object_style(
    scene: &RenderSettings,
    brush: Option<BrushTable>,
    strokes: Option<StrokesTable>,
    base: &std::path::Path,
) -> Result<Option<crate::settings::StrokeStyle>> {
    if brush.is_none() && strokes.is_none() {
        return Ok(None);
    }
    let mut s = scene.clone();
    let mut kind = None;
    if let Some(b) = brush {
        if let Some(k) = &b.kind {
            kind = Some(brush_kind(k, base).context("brush.kind")?);
        }
        b.apply(&mut s);
    }
    if let Some(t) = strokes {
        if t.max_strokes.is_some() || t.pipeline.is_some() || t.anchor.is_some() {
            bail!(
                "strokes.max_strokes, pipeline and anchor apply to the whole frame, not to one object"
            );
        }
        t.apply(&mut s);
    }
    // Its layers are its own: the frame's stay the scene's.
    if s.layers != scene.layers {
        s.style.layers = Some(s.layers);
        s.layers = scene.layers;
    }
    let style = s.style.clone();
    // The depth scale's keys stay the frame's (Generate reads them from StrokeParams).
    s.style = crate::settings::StrokeStyle {
        depth_gamma: style.depth_gamma,
        depth_scale_min: style.depth_scale_min,
        depth_scale_max: style.depth_scale_max,
        ..scene.style.clone()
    };
    if s != *scene {
        let frame_wide: Vec<&str> = crate::settings::params::PARAMS
            .iter()
            .filter(|p| p.get(&s) != p.get(scene))
            .map(|p| p.key)
            .collect();
        bail!(
            "{} applies to the whole frame; per object only the stroke style can differ ({}, \
             brush.kind)",
            frame_wide.join(", "),
            crate::settings::style::STYLE_KEYS.join(", ")
        );
    }
    s.style = crate::settings::StrokeStyle {
        brush: kind,
        ..style
    };
    s.check()?;
    Ok(Some(s.style))
}

/// The brush `name` names, a file's path relative to `base`.
fn brush_kind(name: &str, base: &std::path::Path) -> Result<BrushKind> {
    let kind: BrushKind = name.parse().map_err(anyhow::Error::msg)?;
    Ok(match kind {
        BrushKind::File(p) => BrushKind::File(base.join(p)),
        k => k,
    })
}

/// A built-in model by name (case-insensitive).
pub fn parse_builtin(name: &str) -> Result<Builtin> {
    Builtin::ALL
        .into_iter()
        .find(|b| b.name().eq_ignore_ascii_case(name))
        .ok_or_else(|| {
            anyhow::anyhow!("unknown built-in model '{name}': use sphere, torus, knot or plane")
        })
}

impl SceneSpec {
    /// A built-in scene by name (`knot`, `torus`, `sphere`, `plane`).
    pub fn builtin(name: &str) -> Result<Self> {
        let (_, text) = BUILTIN_SCENES
            .iter()
            .find(|(n, _)| *n == name)
            .with_context(|| {
                let names: Vec<&str> = BUILTIN_SCENES.iter().map(|(n, _)| *n).collect();
                format!(
                    "no built-in scene '{name}': the built-in scenes are {}",
                    names.join(", ")
                )
            })?;
        Self::parse(text, &format!("scenes/{name}.toml"), Path::new("."))
    }

    /// A scene file from disk, or a built-in scene by name when no such file exists.
    pub fn load(path_or_name: &str) -> Result<Self> {
        let path = Path::new(path_or_name);
        if !path.exists() && BUILTIN_SCENES.iter().any(|(n, _)| *n == path_or_name) {
            return Self::builtin(path_or_name);
        }
        let text = std::fs::read_to_string(path).with_context(|| {
            format!("cannot read the scene file {path_or_name} (or give a built-in scene: knot, torus, sphere, plane)")
        })?;
        Self::parse(&text, path_or_name, path.parent().unwrap_or(Path::new(".")))
    }

    /// Parses a scene file's text; relative paths in it are relative to `base`.
    pub fn parse(text: &str, name: &str, base: &Path) -> Result<Self> {
        let doc: FileDoc = toml::from_str(text).map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
        let mut spec = SceneSpec {
            model: ModelSource::Builtin(Builtin::Knot),
            camera: CameraSpec::default(),
            settings: RenderSettings::default(),
            animation: AnimationSpec::default(),
            objects: Vec::new(),
            output: OutputSpec::default(),
            file_light: FileLightChoice::First,
            materials: Vec::new(),
        };
        if let Some(m) = doc.model {
            spec.model = match (m.builtin, m.file) {
                (Some(_), Some(_)) => {
                    bail!("{name}: [model] gives both builtin and file; keep one")
                }
                (Some(b), None) => ModelSource::Builtin(
                    parse_builtin(&b).with_context(|| format!("{name}: model.builtin"))?,
                ),
                (None, Some(f)) => ModelSource::File(base.join(f)),
                (None, None) => bail!("{name}: [model] needs builtin = \"...\" or file = \"...\""),
            };
        }
        let s = &mut spec.settings;
        if let Some(c) = doc.camera {
            spec.camera = CameraSpec {
                yaw: c.yaw,
                pitch: c.pitch,
                fov: c.fov.unwrap_or(spec.camera.fov),
                target: c.target.map(Vec3::from),
                distance: c.distance,
                file: c.file,
            };
        }
        if let Some(l) = doc.light {
            set(&mut s.light_dir, l.direction.map(Vec3::from));
            if let Some(f) = l.file {
                spec.file_light = f.parse().unwrap_or_default();
            }
        }
        if let Some(g) = doc.gooch {
            g.apply(s);
            set(&mut s.gooch.object_color, g.object_color.map(Vec3::from));
        }
        if let Some(i) = doc.image {
            i.apply(s);
            set(&mut s.background, i.background.map(Vec3::from));
        }
        if let Some(b) = doc.brush {
            b.apply(s);
            set(&mut s.shape, b.shape);
            if let Some(kind) = b.kind {
                s.brush = brush_kind(&kind, base).with_context(|| format!("{name}: brush.kind"))?;
            }
        }
        if let Some(t) = doc.strokes {
            t.apply(s);
            if t.max_strokes.is_some() {
                s.max_strokes = t.max_strokes;
            }
            set(&mut s.pipeline, t.pipeline);
            set(&mut s.anchor, t.anchor);
        }
        if let Some(c) = doc.canvas {
            c.apply(&mut spec.settings);
        }
        if let Some(a) = doc.animation {
            set(&mut spec.animation.degrees_per_frame, a.degrees_per_frame);
            set(&mut spec.animation.frames, a.frames);
        }
        if let Some(o) = doc.output {
            if o.aov_layers.is_some() && o.aov.is_none() {
                bail!("{name}: output.aov_layers needs output.aov = \"FILE.exr\"");
            }
            spec.output = OutputSpec {
                aov: o.aov.map(|p| base.join(p)),
                aov_layers: o
                    .aov_layers
                    .map(|l| crate::aov::AovLayer::parse_list(&l.join(",")))
                    .transpose()
                    .with_context(|| format!("{name}: output.aov_layers"))?,
            };
        }
        let s = &mut spec.settings;
        set(&mut s.effects, doc.effects);
        set(&mut s.accuracy, doc.accuracy);
        // After the scene's own style: an object's keys override it.
        for (i, o) in doc.object.into_iter().flatten().enumerate() {
            let at = format!("{name}: [[object]] {}", i + 1);
            let model = match (o.builtin, o.file) {
                (Some(_), Some(_)) => bail!("{at} gives both builtin and file; keep one"),
                (Some(b), None) => {
                    ModelSource::Builtin(parse_builtin(&b).with_context(|| at.clone())?)
                }
                (None, Some(f)) => ModelSource::File(base.join(f)),
                (None, None) => bail!("{at} needs builtin = \"...\" or file = \"...\""),
            };
            let v = |x: Option<[f32; 3]>, d: f32| x.map_or(Vec3::splat(d), Vec3::from);
            let mut paint = toml::Table::new();
            if let Some(m) = o.maps {
                paint.insert("maps".into(), toml::Value::Table(m));
            }
            if let Some(f) = o.flow {
                paint.insert("flow".into(), f);
            }
            let paint = crate::settings::style::Style::from_toml(&paint, &[], &at)?.in_folder(base);
            let style = object_style(&spec.settings, o.brush, o.strokes, base)
                .with_context(|| at.clone())?;
            // The keys its tables set, against the file's own style: flags that change the
            // scene's style later (`--bleed 0`) reach every key the object does not set.
            let keys = style.as_ref().map_or_else(Default::default, |st| {
                let from = format!("scene file [[object]] {}", i + 1);
                crate::settings::style::difference(st, &spec.settings.style, &from)
            });
            let object = ObjectSpec {
                model,
                translation: v(o.translation, 0.0),
                rotation: v(o.rotation, 0.0),
                scale: v(o.scale, 1.0),
                color: o.color.map(Vec3::from),
                style,
                paint: paint.over(&keys),
            };
            let finite = [object.translation, object.rotation, object.scale]
                .iter()
                .chain(object.color.as_ref())
                .all(|v| v.is_finite());
            if !finite || object.scale.min_element() <= 0.0 {
                bail!(
                    "{at}: translation, rotation, scale and colour must be finite, the scale above 0"
                );
            }
            spec.objects.push(object);
        }
        for (i, t) in doc.material.iter().flatten().enumerate() {
            let at = format!("{name} [[material]] {}", i + 1);
            let mut m = crate::settings::style::MaterialSpec::from_toml(t, &at)?;
            m.style = m.style.in_folder(base);
            spec.materials.push(m);
        }
        spec.check()
            .with_context(|| format!("{name} has a bad value"))?;
        Ok(spec)
    }

    /// Range checks of every value, naming the key (and the command-line option that sets it).
    pub fn check(&self) -> Result<()> {
        self.settings.check()?;
        let c = &self.camera;
        let finite_in = |key: &str, v: f32, lo: f32, hi: f32| -> Result<()> {
            if !(v.is_finite() && v >= lo && v <= hi) {
                bail!("{key} must be within {lo}..={hi} (got {v})");
            }
            Ok(())
        };
        finite_in("camera.fov (--fov)", c.fov, 0.01, 179.0)?;
        if let Some(y) = c.yaw {
            finite_in("camera.yaw (--yaw)", y, -3600.0, 3600.0)?;
        }
        if let Some(p) = c.pitch {
            finite_in("camera.pitch (--pitch)", p, -90.0, 90.0)?;
        }
        if let Some(d) = c.distance {
            finite_in("camera.distance (--distance)", d, 1e-6, 1e12)?;
        }
        if let Some(t) = c.target
            && !t.is_finite()
        {
            bail!("camera.target must be three finite numbers (got {t})");
        }
        finite_in(
            "animation.degrees_per_frame (--step)",
            self.animation.degrees_per_frame,
            -360.0,
            360.0,
        )?;
        if self.animation.frames == 0 {
            bail!("animation.frames must be at least 1");
        }
        Ok(())
    }

    /// The scene's camera, fitted to `fitted` (seen from `view` where the scene gives no yaw
    /// or pitch) or the model file's (`cameras`, of the file `name`), with the scene's turns
    /// and overrides; and where that file camera moves, the camera at each of its times.
    fn cameras(
        &self,
        cameras: &[crate::scene::mesh::gltf::FileCamera],
        fitted: &crate::scene::mesh::Bounds,
        view: (f32, f32),
        name: &str,
    ) -> Result<(OrbitCamera, Vec<(f32, OrbitCamera)>)> {
        let s = &self.settings;
        let aspect = s.width as f32 / s.height as f32;
        let c = &self.camera;
        let file_camera = match c.file {
            Some(i) => Some(cameras.get(i).with_context(|| {
                format!(
                    "{name} has {} camera(s); --camera {i} names none (cameras count from 0)",
                    cameras.len()
                )
            })?),
            None => None,
        };
        // The scene's camera: fitted, or the file's, with the scene's turns and overrides.
        let orbit = |file: Option<&crate::scene::mesh::gltf::FileCamera>| {
            let mut camera = match file {
                None => OrbitCamera::fit(
                    fitted,
                    c.yaw.unwrap_or(view.0),
                    c.pitch.unwrap_or(view.1),
                    c.fov,
                    aspect,
                ),
                Some(fc) => {
                    let mut camera = OrbitCamera::from_file(fc, fitted);
                    if let Some(y) = c.yaw {
                        camera.yaw_deg += y;
                    }
                    if let Some(p) = c.pitch {
                        camera.pitch_deg = (camera.pitch_deg + p).clamp(-90.0, 90.0);
                    }
                    camera
                }
            };
            if let Some(t) = c.target {
                // The clip planes must still bracket the whole model.
                camera.radius += (t - camera.target).length();
                camera.target = t;
            }
            if let Some(d) = c.distance {
                camera.distance = d;
            }
            camera
        };
        let camera = orbit(file_camera);
        let camera_moves = file_camera.map_or_else(Vec::new, |fc| {
            (fc.moves.iter())
                .map(|&(t, view)| {
                    let at = crate::scene::mesh::gltf::FileCamera { view, ..fc.clone() };
                    (t, orbit(Some(&at)))
                })
                .collect()
        });
        Ok((camera, camera_moves))
    }

    /// Loads the mesh (computing only the directions the effects need) and places the camera.
    pub fn build(&self) -> Result<(Scene, String)> {
        let s = &self.settings;
        let mut others = Vec::new();
        let prepare = |mesh: crate::scene::mesh::Mesh, label: &str| {
            mesh.prepare_with(s.effects.mesh_directions())
                .with_context(|| format!("{label} cannot be rendered"))
        };
        let material = |name: &str| super::style::material_style(&self.materials, name);
        let mut names = Vec::new();
        // Each other object's entry (0 the model, i + 1 `[[object]]` i), for its name.
        let mut entry_of = Vec::new();
        for (i, o) in self.objects.iter().enumerate() {
            // A static glTF file's mesh nodes are objects of their own, placed together.
            let (model, label) = o.model.load()?;
            names.extend(model.material_names().into_iter().map(str::to_string));
            let at = format!("[[object]] {}", i + 1);
            let keys = o.paint.clone();
            for mut part in model.styled_objects(&material) {
                let own = crate::scene::OwnStyle {
                    label: format!("{at} {}", part.label).trim_end().to_string(),
                    keys: keys.over(&part.style),
                    name: part_name(&part.name, &o.model),
                };
                own.keys.paint(&mut part.mesh, &own.label)?;
                entry_of.push(i + 1);
                others.push(crate::scene::SceneObject {
                    mesh: prepare(part.mesh, &format!("{at} {label}"))?,
                    transform: o.transform(),
                    color: o.color,
                    style: own.style(&s.style),
                    own,
                });
            }
        }
        let (model, name) = self.model.load()?;
        let view = self.model.view();
        names.extend(model.material_names().into_iter().map(str::to_string));
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        super::style::check_named(&self.materials, &names)?;
        let mut meshes = model.styled_objects(&material);
        let (cameras, lights) = (model.cameras, model.lights);
        // The model's first node is the scene's mesh; its other nodes come first among the
        // other objects.
        let rest = meshes.split_off(1);
        let mut first = meshes.remove(0);
        let own_of = |label: String, keys, name: &str| crate::scene::OwnStyle {
            label,
            keys,
            name: part_name(name, &self.model),
        };
        let model_own = own_of(first.label, first.style, &first.name);
        model_own.keys.paint(&mut first.mesh, &name)?;
        let mesh = prepare(first.mesh, &name)?;
        let mut parts = Vec::with_capacity(rest.len());
        for mut m in rest {
            let own = own_of(m.label, m.style, &m.name);
            own.keys
                .paint(&mut m.mesh, &format!("{name} {}", own.label))?;
            parts.push(crate::scene::SceneObject {
                mesh: prepare(m.mesh, &name)?,
                transform: glam::Mat4::IDENTITY,
                color: None,
                style: own.style(&s.style),
                own,
            });
        }
        entry_of.splice(0..0, std::iter::repeat_n(0, parts.len()));
        others.splice(0..0, parts);
        let mut model_own = model_own;
        unique_names(&mut model_own, &mut others, &entry_of);
        let mut fitted = mesh.bounds;
        for o in &others {
            fitted = fitted.union(&o.world_bounds());
        }
        let (camera, camera_moves) = self.cameras(&cameras, &fitted, view, &name)?;
        let light = match &self.file_light {
            FileLightChoice::Off => None,
            FileLightChoice::First => lights.first(),
            FileLightChoice::Named(n) => {
                Some(lights.iter().find(|l| l.name == *n).with_context(|| {
                    let names: Vec<&str> = lights.iter().map(|l| l.name.as_str()).collect();
                    format!(
                        "{name} has no light named '{n}' (its lights: {})",
                        if names.is_empty() {
                            "none".to_string()
                        } else {
                            names.join(", ")
                        }
                    )
                })?)
            }
        }
        .map(|l| crate::scene::SceneLight {
            name: l.name.clone(),
            towards: l.towards(fitted.center()),
        });
        Ok((
            Scene {
                mesh,
                camera,
                camera_moves,
                time: 0.0,
                others,
                light,
                style: model_own.style(&s.style),
                own: model_own,
            },
            name,
        ))
    }
}

mod names;
#[cfg(test)]
mod tests;
