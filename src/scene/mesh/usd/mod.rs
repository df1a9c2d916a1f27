//! USD scenes (`.usda`, `.usdc`, `.usdz`) through the pure-Rust `openusd` crate (0.6, the
//! newest that builds on this toolchain), which composes the stage: sublayers, references,
//! payloads, variants, inherits and instancing as its composition engine does.
//!
//! What painterly takes from the composed stage, as Pixar's library composes it (checked
//! against `pxr` by `tests/usd.rs`):
//!
//! - every visible `Mesh`, instance proxies included, placed by its prims' `xformOp` stacks
//!   (`!resetXformStack!` honoured), and each instance of a `PointInstancer`'s prototypes;
//! - faces fan-triangulated, holes left out, `leftHanded` rewound; normals, `st` and
//!   `displayColor` by their interpolations and indices;
//! - the bound `UsdPreviewSurface`'s diffuse colour or its texture;
//! - cameras (focal length, apertures, clipping) and `UsdLux` distant, sphere, rect and disk
//!   lights as the file's cameras and lights;
//! - `upAxis` and `metersPerUnit`: painterly's world is y up, in metres;
//! - time samples: transforms (each animated mesh a node of a rig, sampled at its samples) and
//!   points of unchanged count (morph targets between samples).
//!
//! What it does not read is a warning naming the prim and its type; a file it cannot read is
//! an error naming the file.

pub mod crate_check;
mod geometry;
mod looks;
mod values;

use std::path::Path;

use glam::{DMat4, DQuat, DVec3, Mat4, Quat, Vec3, Vec4};
use openusd::schemas::geom::{Imageable, Xformable};
use openusd::sdf;
use openusd::usd::{self, SchemaBase, SchemaKind};

use super::rig::{Channel, Clip, Interpolation, Local, PaletteEntry, Property, Rig};
use super::{FileMaterial, LoadedModel, Mesh, MeshError, ModelStyles, PartStyle};
use crate::pod::NO_TEXTURE;
use geometry::{encode, read_mesh, scalar};
use looks::Surface;
use values::{ints, quats, token, vec3s};

/// Any prim, seen as transformable (its `xformOp` stack, its visibility).
struct AnyXform(usd::Prim);

impl SchemaBase for AnyXform {
    const KIND: SchemaKind = SchemaKind::ConcreteTyped;
    fn prim(&self) -> &usd::Prim {
        &self.0
    }
}
impl Imageable for AnyXform {}
impl Xformable for AnyXform {}

/// Prim types that hold nothing to draw and are passed over quietly.
const QUIET: &[&str] = &[
    "",
    "Xform",
    "Scope",
    "Material",
    "Shader",
    "NodeGraph",
    "GeomSubset",
    "SkelRoot",
];

/// Loads a USD file; what it references is read relative to it.
pub fn load_usd(path: &Path) -> Result<LoadedModel, MeshError> {
    let shown = path.display().to_string();
    if path.is_dir() {
        return Err(MeshError::IsDirectory { path: shown });
    }
    if !path.exists() {
        return Err(MeshError::NotFound { path: shown });
    }
    let fail = |reason: String| MeshError::Usd {
        path: shown.clone(),
        reason,
    };
    if let Some(probe) = PROBE.get() {
        // Once per file as it is: a caller that loads a scene again each frame (Python's
        // render) starts no process each time.
        let stamp = std::fs::metadata(path)
            .map(|m| (m.len(), m.modified().ok()))
            .ok();
        let key = (path.to_path_buf(), stamp);
        let mut probed = PROBED.lock().unwrap_or_else(|e| e.into_inner());
        if !probed.contains(&key) {
            probe(path).map_err(&fail)?;
            probed.push(key);
        }
    }
    read_usd(path)
}

/// The files the probe read, each with its length and modification time then.
type Stamped = (
    std::path::PathBuf,
    Option<(u64, Option<std::time::SystemTime>)>,
);
static PROBED: std::sync::Mutex<Vec<Stamped>> = std::sync::Mutex::new(Vec::new());

/// [`load_usd`] without the probe: what a probing process runs.
pub fn read_usd(path: &Path) -> Result<LoadedModel, MeshError> {
    let shown = path.display().to_string();
    let fail = |reason: String| MeshError::Usd {
        path: shown.clone(),
        reason,
    };
    let name = path.to_string_lossy().into_owned();
    caught(|| {
        let stage = (usd::Stage::builder())
            .resolver(crate_check::resolver())
            .open(&name)
            .map_err(|e| format!("cannot be read as USD: {}", one_line(&e)))?;
        for e in stage.composition_errors() {
            log::warn!("{shown}: {e}");
        }
        Reader::new(&stage, &shown, path).read()
    })
    .map_err(fail)
}

/// How [`load_usd`] first tries a file where the program set one ([`set_probe`]).
type Probe = Box<dyn Fn(&Path) -> Result<(), String> + Send + Sync>;

static PROBE: std::sync::OnceLock<Probe> = std::sync::OnceLock::new();

/// Has [`load_usd`] run `probe` on each file before reading it, once per process (a later
/// call is ignored): the `painterly` program reads the file in a child process of its own
/// first. Every file is checked before the `openusd` crate reads it ([`crate_check`]: the sizes
/// it would allocate, how deep its values nest, its paths), since openusd aborts the process
/// on the broken files those checks refuse, which no panic handler can catch; the probe is the
/// second line, for what the checks do not know of. `probe` returns an error to refuse the
/// file.
pub fn set_probe(probe: impl Fn(&Path) -> Result<(), String> + Send + Sync + 'static) {
    let _ = PROBE.set(Box::new(probe));
}

/// Runs `probe`, a child process set to read one USD file (for [`set_probe`]): a child that
/// read the file or refused it (any exit status) is fine, since the caller reads it again and
/// says what it found; one that died (a signal: openusd's abort) is the error, with the first
/// line the child wrote to its standard error.
pub fn run_probe(mut probe: std::process::Command) -> Result<(), String> {
    let out = probe
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .output()
        .map_err(|e| format!("cannot start a probe of it: {e}"))?;
    if out.status.code().is_some() {
        return Ok(());
    }
    let said = String::from_utf8_lossy(&out.stderr);
    let why = (said.lines())
        .find(|l| !l.trim().is_empty())
        .unwrap_or("no message");
    Err(format!(
        "cannot be read as USD: the USD reader crashed on it ({why}; {}); the file is broken",
        out.status
    ))
}

std::thread_local! {
    /// Whether this thread is inside [`caught`]: the panic hook stays quiet there.
    static READING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs `f` (the USD crate's parsing and composition, and the reading of what it composed),
/// a panic in it an error: the `openusd` crate panics on some broken files (a binary file's
/// section size past what can be allocated, found by `fuzz/fuzz_targets/usd_load.rs`). The
/// process's panic hook is wrapped once so that it says nothing of a panic caught here, and
/// reports any other as before.
fn caught<T>(f: impl FnOnce() -> Result<T, String>) -> Result<T, String> {
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        let before = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !READING.with(|r| r.get()) {
                before(info);
            }
        }));
    });
    let was = READING.with(|r| r.replace(true));
    let out = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
    READING.with(|r| r.set(was));
    out.unwrap_or_else(|panic| {
        let why = (panic.downcast_ref::<&str>().map(|s| s.to_string()))
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "no reason given".into());
        Err(format!(
            "cannot be read as USD: the USD reader gave up on it ({why}); the file is broken"
        ))
    })
}

/// An error and its causes on one line.
fn one_line(e: &anyhow::Error) -> String {
    e.chain()
        .map(|c| c.to_string())
        .collect::<Vec<_>>()
        .join(": ")
}

/// A drawn mesh: its prim, and where a point instancer places it (file space).
struct Drawn {
    prim: sdf::Path,
    /// Its name: the prim path, `#i` after it for instance `i` of a point instancer.
    name: String,
    /// Instance to file space, for a point instancer's instance (its placement replaces the
    /// prototype root's parents'); `None`: the prim's own.
    instanced: Option<(DMat4, sdf::Path)>,
}

struct Reader<'s> {
    stage: &'s usd::Stage,
    file: &'s str,
    dir: Option<&'s Path>,
    /// The scene's own file where it is a `.usdz` package (its textures are inside).
    archive: Option<&'s Path>,
    /// File space (its up axis and units) to painterly's world (y up, metres).
    to_world: DMat4,
    /// The time code a still is read at, and time codes a second.
    start: f64,
    tcps: f64,
}

impl<'s> Reader<'s> {
    fn new(stage: &'s usd::Stage, file: &'s str, path: &'s Path) -> Self {
        let dir = path.parent();
        let usdz = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let archive = (usdz.as_deref() == Some("usdz")).then_some(path);
        let meta = |k: &str| stage.stage_metadata(k).ok().flatten();
        let z_up = meta("upAxis").and_then(|v| token(&v)).as_deref() == Some("Z");
        // USD's fallback unit is the centimetre.
        let mpu = (meta("metersPerUnit").and_then(|v| scalar(&v)))
            .filter(|m| m.is_finite() && *m > 0.0)
            .unwrap_or(0.01);
        let up = if z_up {
            DMat4::from_rotation_x(-std::f64::consts::FRAC_PI_2)
        } else {
            DMat4::IDENTITY
        };
        let tcps = stage.time_codes_per_second();
        Self {
            stage,
            file,
            dir,
            archive,
            to_world: DMat4::from_scale(DVec3::splat(mpu)) * up,
            start: if stage.has_authored_time_code_range() {
                stage.start_time_code()
            } else {
                0.0
            },
            tcps: if tcps.is_finite() && tcps > 0.0 {
                tcps
            } else {
                24.0
            },
        }
    }

    fn time(&self) -> usd::TimeCode {
        usd::TimeCode::new(self.start)
    }

    fn seconds(&self, tc: f64) -> f32 {
        ((tc - self.start) / self.tcps) as f32
    }

    fn warn(&self, what: String) {
        log::warn!("{}: {what}", self.file);
    }

    /// The prim's own transform at `t` (whether it resets its parents' is [`Reader::chain`]'s).
    fn local(&self, path: &sdf::Path, t: f64) -> Result<DMat4, String> {
        let x = AnyXform(self.stage.prim(path.clone()));
        // Each op names an attribute: a name openusd would misread as a path (the fuzzer's
        // `xf), (0, 1`) makes it walk that path's parents without end.
        let order = x.xform_op_order().ok().flatten().unwrap_or_default();
        if let Some(bad) = order.iter().find(|op| {
            let name = op.strip_prefix("!invert!").unwrap_or(op);
            *op != "!resetXformStack!" && !sdf::Path::is_valid_namespace_identifier(name)
        }) {
            let shown: String = bad.chars().take(40).collect();
            return Err(format!(
                "{path}: its xformOpOrder names \"{}\", which is not an attribute's name",
                shown.escape_debug()
            ));
        }
        let m = x
            .local_to_parent_transform(usd::TimeCode::new(t))
            .map_err(|e| format!("{path}: its transform: {}", one_line(&e)))?;
        Ok(DMat4::from_cols_array(&m.0))
    }

    /// The prims whose transforms place `path`: itself, then its parents up to the root or
    /// the first that resets the stack.
    fn chain(&self, path: &sdf::Path) -> Vec<sdf::Path> {
        let mut out = Vec::new();
        let mut at = Some(path.clone());
        while let Some(p) = at.filter(|p| *p != sdf::Path::abs_root()) {
            out.push(p.clone());
            let x = AnyXform(self.stage.prim(p.clone()));
            if x.resets_xform_stack().unwrap_or(false) {
                break;
            }
            at = p.parent();
        }
        out
    }

    /// `path`'s local-to-file-space transform at `t`.
    fn file_world(&self, path: &sdf::Path, t: f64) -> Result<DMat4, String> {
        let mut m = DMat4::IDENTITY;
        for p in self.chain(path) {
            m = self.local(&p, t)? * m;
        }
        if !m.is_finite() {
            return Err(format!("{path}: its transform is not finite"));
        }
        Ok(m)
    }

    /// The time samples of every transform that places `path`.
    fn xform_times(&self, path: &sdf::Path) -> Vec<f64> {
        let mut times: Vec<f64> = Vec::new();
        for p in self.chain(path) {
            let x = AnyXform(self.stage.prim(p.clone()));
            for op in x.xform_op_order().ok().flatten().unwrap_or_default() {
                let name = op.strip_prefix("!invert!").unwrap_or(&op);
                if name.starts_with("xformOp:") {
                    let attr = x.0.attribute(name);
                    times.extend(attr.time_sample_times().unwrap_or_default());
                }
            }
        }
        times.sort_by(f64::total_cmp);
        times.dedup();
        times.retain(|t| t.is_finite());
        times
    }

    fn read(&self) -> Result<LoadedModel, String> {
        let mut paths = Vec::new();
        (self.stage)
            .traverse(usd::PrimPredicate::DEFAULT_PROXIES, |p| {
                paths.push(p.clone())
            })
            .map_err(|e| format!("cannot be traversed: {}", one_line(&e)))?;
        let mut drawn = Vec::new();
        let mut cameras = Vec::new();
        let mut lights = Vec::new();
        let mut instancers: Vec<sdf::Path> = Vec::new();
        let mut hidden: Vec<sdf::Path> = Vec::new();
        for path in &paths {
            if (instancers.iter().chain(&hidden)).any(|i| path.has_prefix(i)) {
                continue;
            }
            let prim = self.stage.prim(path.clone());
            let invisible = matches!(
                prim.attribute("visibility").get_at::<sdf::Value>(self.time()),
                Ok(Some(v)) if token(&v).as_deref() == Some("invisible")
            );
            if invisible {
                hidden.push(path.clone());
                continue;
            }
            let kind = prim
                .type_name()
                .ok()
                .flatten()
                .map(|t| t.as_str().to_string())
                .unwrap_or_default();
            match kind.as_str() {
                "Mesh" => drawn.push(Drawn {
                    prim: path.clone(),
                    name: path.as_str().to_string(),
                    instanced: None,
                }),
                "PointInstancer" => {
                    instancers.push(path.clone());
                    drawn.extend(self.instances(path, &paths)?);
                }
                "Camera" => cameras.push(self.camera(path)?),
                "DistantLight" | "SphereLight" | "RectLight" | "DiskLight" => {
                    lights.push(self.light(path, &kind)?)
                }
                k if QUIET.contains(&k) => {}
                k => self.warn(format!(
                    "{path}: a {k} prim, which painterly does not read (it reads Mesh, \
                     PointInstancer, Camera and distant, sphere, rect and disk lights)"
                )),
            }
        }
        let mut out = self.meshes(&drawn)?;
        out.cameras = cameras;
        out.lights = lights;
        Ok(out)
    }

    /// Each instance of point instancer `path`'s prototypes: every mesh under the prototype
    /// (among the stage's `paths`), placed by the instance.
    fn instances(&self, path: &sdf::Path, paths: &[sdf::Path]) -> Result<Vec<Drawn>, String> {
        let prim = self.stage.prim(path.clone());
        let t = self.time();
        let get = |n: &str| prim.attribute(n).get_at::<sdf::Value>(t).ok().flatten();
        let protos = prim
            .relationship("prototypes")
            .targets()
            .map_err(|e| format!("{path}: its prototypes: {}", one_line(&e)))?;
        let index = get("protoIndices")
            .and_then(|v| ints(&v))
            .unwrap_or_default();
        let positions = get("positions").and_then(|v| vec3s(&v)).unwrap_or_default();
        let orient = (get("orientations").or_else(|| get("orientationsf")))
            .and_then(|v| quats(&v))
            .unwrap_or_default();
        let scales = get("scales").and_then(|v| vec3s(&v)).unwrap_or_default();
        if positions.len() < index.len() {
            return Err(format!(
                "{path}: {} protoIndices and {} positions",
                index.len(),
                positions.len()
            ));
        }
        if ["positions", "orientations", "scales", "protoIndices"]
            .iter()
            .any(|n| prim.attribute(*n).num_time_samples().unwrap_or(0) > 1)
        {
            self.warn(format!(
                "{path}: its instances' time samples are not played; they stay where they start"
            ));
        }
        let mut out = Vec::new();
        for (i, &k) in index.iter().enumerate() {
            let Some(root) = usize::try_from(k).ok().and_then(|k| protos.get(k)) else {
                return Err(format!(
                    "{path}: instance {i}'s prototype {k} is not one of its {}",
                    protos.len()
                ));
            };
            let s = scales.get(i).copied().unwrap_or([1.0; 3]);
            let q = orient.get(i).copied().unwrap_or([1.0, 0.0, 0.0, 0.0]);
            // As pxr does, the authored quaternion as it is (a `quath`'s is unit to its
            // precision only), unless it is no rotation at all.
            let q = DQuat::from_xyzw(q[1], q[2], q[3], q[0]);
            let q = if q.length() > 0.5 { q } else { DQuat::IDENTITY };
            let at = DMat4::from_scale_rotation_translation(
                DVec3::from(s),
                if q.is_finite() { q } else { DQuat::IDENTITY },
                DVec3::from(positions[i]),
            );
            for p in paths.iter().filter(|p| p.has_prefix(root)) {
                let kind = self.stage.prim(p.clone()).type_name().ok().flatten();
                if kind.as_ref().map(|k| k.as_str()) == Some("Mesh") {
                    out.push(Drawn {
                        prim: p.clone(),
                        name: format!("{p}#{i}"),
                        instanced: Some((at, root.clone())),
                    });
                }
            }
        }
        Ok(out)
    }

    /// A drawn mesh's transform to file space at `t`.
    fn placement(&self, d: &Drawn, t: f64) -> Result<DMat4, String> {
        let own = self.file_world(&d.prim, t)?;
        Ok(match &d.instanced {
            None => own,
            Some((at, root)) => {
                // Its transform below the prototype root's parent, then the instance's, then
                // the instancer's own.
                let parent = root.parent().unwrap_or_else(sdf::Path::abs_root);
                let base = self.file_world(&parent, t)?;
                let instancer = root.parent().and_then(|p| self.instancer_of(&p));
                let pi = match instancer {
                    Some(p) => self.file_world(&p, t)?,
                    None => DMat4::IDENTITY,
                };
                pi * *at * base.inverse() * own
            }
        })
    }

    /// The point instancer at or above `path`.
    fn instancer_of(&self, path: &sdf::Path) -> Option<sdf::Path> {
        let mut at = Some(path.clone());
        while let Some(p) = at.filter(|p| *p != sdf::Path::abs_root()) {
            let kind = self.stage.prim(p.clone()).type_name().ok().flatten();
            if kind.as_ref().map(|k| k.as_str()) == Some("PointInstancer") {
                return Some(p);
            }
            at = p.parent();
        }
        None
    }

    /// The merged mesh of every drawn mesh, its parts and materials; a rig where any moves.
    fn meshes(&self, drawn: &[Drawn]) -> Result<LoadedModel, String> {
        let animated: Vec<Vec<f64>> = drawn
            .iter()
            .map(|d| match d.instanced {
                Some(_) => Vec::new(),
                None => self.xform_times(&d.prim),
            })
            .collect();
        let mut rig = animated.iter().any(|t| t.len() > 1).then(|| Rig {
            // Node 0 holds the meshes that stay put (placed once, in world space).
            parents: vec![None],
            nodes: vec![Local::Matrix(Mat4::IDENTITY)],
            order: vec![0],
            palette: vec![PaletteEntry {
                node: 0,
                inverse_bind: Mat4::IDENTITY,
            }],
            clips: vec![Clip {
                name: "time samples".into(),
                channels: Vec::new(),
                duration: 0.0,
            }],
        });
        let mut m = Mesh::default();
        let mut parts = Vec::new();
        let mut styles = ModelStyles::default();
        let mut textures: Vec<(String, u32)> = Vec::new();
        let mut has_uv = false;
        let mut warn = |w: String| self.warn(w);
        for (d, times) in drawn.iter().zip(&animated) {
            let prim = self.stage.prim(d.prim.clone());
            let mp =
                read_mesh(&prim, self.time(), &mut warn).map_err(|e| format!("{}: {e}", d.prim))?;
            // A moving mesh rests where it starts, in world space (so its surface seeds are
            // as dense as a still one's); its node moves it from there.
            let place = self.to_world * self.placement(d, self.start)?;
            let slot = match rig.as_mut() {
                Some(r) if times.len() > 1 => self.animate(r, d, times, place)?,
                _ => 0,
            };
            let first = m.positions.len();
            let n = mp.positions.len();
            has_uv |= geometry::place(&mut m, &mp, place);
            let (surface, material) = self.surface(&d.prim);
            let texture = match &surface {
                Some(Surface::Texture(file)) => self.texture(file, &mut textures, &mut m.textures),
                _ => NO_TEXTURE,
            };
            match (&surface, &mp.colors) {
                (Some(Surface::Color(c)), _) => m.colors.extend(std::iter::repeat_n(encode(*c), n)),
                (Some(Surface::Texture(_)), _) => {
                    m.colors.extend(std::iter::repeat_n(Vec4::ONE, n))
                }
                (None, Some(cs)) => m.colors.extend(cs.iter().map(|&c| encode(c))),
                (None, None) => m.colors.extend(std::iter::repeat_n(Vec4::ONE, n)),
            }
            m.tangents.extend(std::iter::repeat_n(Vec4::ZERO, n));
            m.texture_of.extend(std::iter::repeat_n(texture, n));
            if rig.is_some() {
                m.joints.extend(std::iter::repeat_n([slot, 0, 0, 0], n));
                m.weights
                    .extend(std::iter::repeat_n([1.0, 0.0, 0.0, 0.0], n));
            }
            let mat_name = material
                .clone()
                .unwrap_or_else(|| super::DEFAULT_MATERIAL.into());
            let mat_slot = match m.materials.iter().position(|x| *x == mat_name) {
                Some(i) => i,
                None => {
                    m.materials.push(mat_name.clone());
                    styles.materials.push(FileMaterial {
                        name: material.clone(),
                        style: Default::default(),
                    });
                    m.materials.len() - 1
                }
            };
            m.material_of
                .extend(std::iter::repeat_n(mat_slot as u32, n));
            let start = m.indices.len();
            m.indices
                .extend(mp.indices.iter().map(|&i| i + first as u32));
            if d.instanced.is_none() {
                geometry::point_samples(
                    &prim,
                    &mp,
                    place,
                    &|t| self.seconds(t),
                    &mut m,
                    first,
                    &mut warn,
                );
            }
            parts.push(start..m.indices.len());
            styles.parts.push(PartStyle {
                name: d.name.clone(),
                label: format!("prim '{}'", d.name),
                style: Default::default(),
                primitives: vec![(start..m.indices.len(), Some(mat_slot))],
            });
        }
        if m.indices.is_empty() {
            return Err("it has no mesh painterly can draw (it draws Mesh prims and point instancers' meshes)".into());
        }
        if !m.morph.is_empty() {
            m.morph.resize(m.positions.len(), Default::default());
        }
        if !has_uv {
            m.uvs.clear();
        }
        if m.textures.is_empty() {
            m.texture_of.clear();
        }
        if m.colors.iter().all(|c| c.truncate() == Vec3::ONE) {
            m.colors.clear();
        }
        m.tangents.clear();
        if let Some(r) = rig.as_mut() {
            let clip = &mut r.clips[0];
            clip.duration = (clip.channels.iter())
                .filter_map(|c| c.times.last().copied())
                .fold(0.0, f32::max);
        }
        m.rig = rig;
        Ok(LoadedModel {
            mesh: m,
            parts,
            cameras: Vec::new(),
            lights: Vec::new(),
            styles,
        })
    }

    /// Adds a node for moving mesh `d` to the rig, its world transform sampled at `times`
    /// (translation, rotation and scale, linear between samples), and returns its palette slot,
    /// which moves the mesh from where it rests (`rest`, its world transform at the start).
    fn animate(&self, rig: &mut Rig, d: &Drawn, times: &[f64], rest: DMat4) -> Result<u32, String> {
        let node = rig.nodes.len();
        let mut keys = [Vec::new(), Vec::new(), Vec::new()];
        let mut first = None;
        for &t in times {
            let w = (self.to_world * self.placement(d, t)?).as_mat4();
            let (s, r, tr) = w.to_scale_rotation_translation();
            first.get_or_insert((tr, r, s));
            keys[0].extend(tr.to_array());
            keys[1].extend(r.to_array());
            keys[2].extend(s.to_array());
        }
        let (tr, r, s): (Vec3, Quat, Vec3) =
            first.unwrap_or((Vec3::ZERO, Quat::IDENTITY, Vec3::ONE));
        rig.nodes.push(Local::Trs(tr, r, s));
        rig.parents.push(None);
        rig.order.push(node);
        let seconds: Vec<f32> = times.iter().map(|&t| self.seconds(t)).collect();
        for (path, values) in [Property::Translation, Property::Rotation, Property::Scale]
            .into_iter()
            .zip(keys)
        {
            rig.clips[0].channels.push(Channel {
                node,
                path,
                interpolation: Interpolation::Linear,
                times: seconds.clone(),
                values,
            });
        }
        rig.palette.push(PaletteEntry {
            node,
            inverse_bind: rest.inverse().as_mat4(),
        });
        Ok(rig.palette.len() as u32 - 1)
    }
}
