//! The options every command shares: the scene, its frame parameters (one option per row of
//! [`PARAMS`]) and the value parsers.

use anyhow::{Result, bail};
use clap::Args;
use glam::Vec3;

use crate::scene::brush::BrushKind;
use crate::scene::mesh::shapes::Builtin;
use crate::settings::Pipeline;
use crate::settings::effects::{
    Anchor, BrushFilter, ColorSampling, DirectionSampling, DirectionSource, Effect, Precision,
};
use crate::settings::params::{PARAMS, Param};
use crate::settings::scene_file::{ModelSource, SceneSpec};
use std::path::PathBuf;

pub(super) fn parse_size(s: &str) -> Result<(u32, u32), String> {
    s.split_once('x')
        .and_then(|(w, h)| Some((w.trim().parse().ok()?, h.trim().parse().ok()?)))
        .ok_or_else(|| format!("'{s}' is not a size like 640x360"))
}

pub(super) fn parse_time_range(s: &str) -> Result<(f32, f32), String> {
    let bad = || format!("'{s}' is not a time range in seconds like 0..1.25");
    let (a, b) = s.split_once("..").ok_or_else(bad)?;
    let (a, b): (f32, f32) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if !(a.is_finite() && b.is_finite() && a >= 0.0 && b >= a) {
        return Err(format!(
            "'{s}': times must be finite, from 0, and the end not before the start"
        ));
    }
    Ok((a, b))
}

pub(super) fn parse_range(s: &str) -> Result<std::ops::Range<u32>, String> {
    let bad = || format!("'{s}' is not a frame range like 0..120 (start included, end excluded)");
    let (a, b) = s.split_once("..").ok_or_else(bad)?;
    let (a, b): (u32, u32) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if b <= a {
        return Err(format!(
            "the frame range {s} is empty: END must be greater than START"
        ));
    }
    Ok(a..b)
}

/// The scene and every frame parameter, shared by render, view and animate.
#[derive(Args, Debug)]
pub(super) struct SceneArgs {
    /// Scene file (TOML), or a built-in scene: knot (the default), torus, sphere, plane. The
    /// options below override it; scenes/knot.toml documents every key and its default.
    #[arg(long)]
    scene: Option<String>,
    /// The scalar parameters (settings/params.rs: one row each).
    #[command(flatten)]
    params: ParamArgs,
    /// Model to render instead of the scene's: OBJ, glTF (.gltf, .glb) or USD (.usda, .usdc, .usdz)
    /// (the camera is fitted to its bounds).
    #[arg(long, conflicts_with = "builtin")]
    model: Option<PathBuf>,
    /// Built-in procedural model instead of the scene's.
    #[arg(long, value_enum)]
    builtin: Option<Builtin>,
    /// Brush: bristle, flat, splatter, or a PNG file (its alpha, or its luminance if opaque) [bristle].
    #[arg(long)]
    brush: Option<BrushKind>,
    /// Direction towards the light in view space, "x,y,z" (x right, y up, z towards the viewer) [-0.4,0.7,0.6].
    /// Overrides a glTF model's own light.
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    light: Option<Vec3>,
    /// Which of a glTF model's own lights (KHR_lights_punctual) shades the scene: its name,
    /// `first` (the default: the file's first light, where it has one) or `none` (the view's
    /// light, --light).
    #[arg(long, value_name = "NAME")]
    file_light: Option<crate::settings::scene_file::FileLightChoice>,
    /// Object colour "r,g,b" in 0..1 [0.75,0.3,0.2].
    #[arg(long, value_parser = parse_vec3)]
    object_color: Option<Vec3>,
    /// Background colour "r,g,b" in 0..1 [0.93,0.91,0.86].
    #[arg(long, value_parser = parse_vec3)]
    background: Option<Vec3>,
    /// Camera yaw around the model in degrees [the model's own view].
    #[arg(long)]
    yaw: Option<f32>,
    /// Camera pitch in degrees [the model's own view].
    #[arg(long)]
    pitch: Option<f32>,
    /// Camera vertical field of view in degrees [35].
    #[arg(long)]
    fov: Option<f32>,
    /// Camera distance from its target [fitted to the model].
    #[arg(long)]
    distance: Option<f32>,
    /// Look through the model file's camera N (glTF or USD, from 0); --yaw and --pitch then turn from it.
    #[arg(long, value_name = "N")]
    camera: Option<usize>,
    /// Cap on the stroke buffer below the device's limit (extra strokes are dropped with a warning).
    #[arg(long)]
    max_strokes: Option<u32>,
    /// compute: strokes generated on the GPU; vertex: the seed project's vertex-shader grid, for comparison [compute].
    #[arg(long, value_enum)]
    pipeline: Option<Pipeline>,
    /// Where stroke candidates come from: screen (a jittered grid, dealt anew each frame) or surface (seeds on the mesh, carried with it) [surface].
    #[arg(long, value_enum)]
    anchor: Option<Anchor>,
    /// Stroke shape: dab (a brush quad) or curve (a ribbon traced along the direction field) [dab].
    #[arg(long = "stroke", value_enum)]
    shape: Option<crate::settings::StrokeShape>,
    /// Switch an effect on (repeatable): tangent_align, depth_scale, color_variance, highlight, underpainting, ...
    #[arg(long = "on", value_enum, value_name = "EFFECT")]
    effects_on: Vec<Effect>,
    /// Switch an effect off (repeatable); an effect that is off is not built at all.
    #[arg(long = "off", value_enum, value_name = "EFFECT")]
    effects_off: Vec<Effect>,
    /// The field strokes align to [auto: UV tangents where the mesh has UVs, else the surface].
    #[arg(long, value_enum)]
    direction: Option<DirectionSource>,
    /// How the direction is read at a stroke's centre [nearest].
    #[arg(long, value_enum)]
    direction_sampling: Option<DirectionSampling>,
    /// Disc radius in texels of tensor direction sampling [2].
    #[arg(long)]
    tensor_radius: Option<u32>,
    /// A stroke's colour: the texel under its centre, or the mean over its footprint [center].
    #[arg(long, value_enum)]
    color_sampling: Option<ColorSampling>,
    /// Samples of footprint colour sampling, the centre included [8].
    #[arg(long)]
    color_samples: Option<u32>,
    /// G-buffer precision: u8 (Rgba8Unorm colour, Rg16Float direction), f16, f32 [u8].
    #[arg(long, value_enum)]
    precision: Option<Precision>,
    /// Brush mask sampling: bilinear (no mipmaps), trilinear or anisotropic [trilinear].
    #[arg(long, value_enum)]
    brush_filter: Option<BrushFilter>,
}

/// The command-line options of [`PARAMS`], built from its rows: flag, help (doc, default,
/// range) and value; the values given, in table order.
#[derive(Debug, Default)]
struct ParamArgs(Vec<(&'static Param, f64)>);

impl clap::FromArgMatches for ParamArgs {
    fn from_arg_matches(m: &clap::ArgMatches) -> Result<Self, clap::Error> {
        let mut a = Self::default();
        a.update_from_arg_matches(m)?;
        Ok(a)
    }

    fn update_from_arg_matches(&mut self, m: &clap::ArgMatches) -> Result<(), clap::Error> {
        for p in PARAMS {
            if let Some(flag) = p.flag
                && let Some(&v) = m.get_one::<f64>(flag)
            {
                self.0.retain(|(q, _)| q.key != p.key);
                self.0.push((p, v));
            }
        }
        Ok(())
    }
}

impl clap::Args for ParamArgs {
    fn augment_args(mut cmd: clap::Command) -> clap::Command {
        for p in PARAMS {
            if let Some(flag) = p.flag {
                cmd = cmd.arg(
                    clap::Arg::new(flag)
                        .long(flag)
                        .value_name(if p.integer { "N" } else { "X" })
                        .value_parser(clap::value_parser!(f64))
                        .allow_negative_numbers(true)
                        .help(p.help()),
                );
            }
        }
        cmd
    }

    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        Self::augment_args(cmd)
    }
}

fn parse_vec3(s: &str) -> Result<Vec3, String> {
    let parts: Vec<&str> = s.split(',').collect();
    let values: Vec<f32> = parts
        .iter()
        .filter_map(|p| p.trim().parse::<f32>().ok())
        .collect();
    match values[..] {
        [x, y, z] if parts.len() == 3 && values.iter().all(|v| v.is_finite()) => {
            Ok(Vec3::new(x, y, z))
        }
        _ => Err(format!(
            "'{s}' is not three finite numbers separated by commas, like 0.5,0.2,1"
        )),
    }
}

fn put<T: Clone>(slot: &mut T, value: &Option<T>) {
    if let Some(v) = value {
        *slot = v.clone();
    }
}

impl SceneArgs {
    /// The scene file (or the default scene) with the command line's options applied.
    pub(super) fn spec(&self) -> Result<SceneSpec> {
        let mut spec = match &self.scene {
            Some(name) => SceneSpec::load(name)?,
            None => SceneSpec::builtin("knot")?,
        };
        if let Some(path) = &self.model {
            spec.model = ModelSource::File(path.clone());
        }
        if let Some(b) = self.builtin {
            spec.model = ModelSource::Builtin(b);
        }
        if self.model.is_some() || self.builtin.is_some() {
            // The scene's view was chosen for its own model: fit the new one from its own view.
            spec.camera = crate::settings::scene_file::CameraSpec {
                fov: spec.camera.fov,
                ..Default::default()
            };
        }
        let c = &mut spec.camera;
        if self.yaw.is_some() {
            c.yaw = self.yaw;
        }
        if self.pitch.is_some() {
            c.pitch = self.pitch;
        }
        put(&mut c.fov, &self.fov);
        if self.distance.is_some() {
            c.distance = self.distance;
        }
        if self.camera.is_some() {
            c.file = self.camera;
        }
        let s = &mut spec.settings;
        for &(p, v) in &self.params.0 {
            p.set(s, v)?;
        }
        put(&mut s.brush, &self.brush);
        put(&mut s.light_dir, &self.light);
        if let Some(f) = &self.file_light {
            spec.file_light = f.clone();
        }
        if self.light.is_some() {
            spec.file_light = crate::settings::scene_file::FileLightChoice::Off;
        }
        put(&mut s.gooch.object_color, &self.object_color);
        put(&mut s.background, &self.background);
        if self.max_strokes.is_some() {
            s.max_strokes = self.max_strokes;
        }
        put(&mut s.pipeline, &self.pipeline);
        put(&mut s.anchor, &self.anchor);
        put(&mut s.shape, &self.shape);
        if let Some(e) = self
            .effects_on
            .iter()
            .find(|e| self.effects_off.contains(e))
        {
            bail!("--on {e:?} and --off {e:?} contradict each other");
        }
        for &e in &self.effects_on {
            s.effects.set(e, true);
        }
        for &e in &self.effects_off {
            s.effects.set(e, false);
        }
        put(&mut s.effects.direction, &self.direction);
        let a = &mut s.accuracy;
        put(&mut a.direction_sampling, &self.direction_sampling);
        put(&mut a.tensor_radius, &self.tensor_radius);
        put(&mut a.color_sampling, &self.color_sampling);
        put(&mut a.color_samples, &self.color_samples);
        put(&mut a.precision, &self.precision);
        put(&mut a.brush_filter, &self.brush_filter);
        spec.check()?;
        Ok(spec)
    }
}
