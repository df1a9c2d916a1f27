//! One `UsdGeomMesh` into the merged mesh: its faces fan-triangulated (holes left out, the
//! winding reversed for `leftHanded`), its corners welded where every primvar agrees, its
//! normals, `st` and `displayColor` by their interpolations (and indices), and its points'
//! time samples as morph targets.

use std::collections::HashMap;

use glam::{DMat4, Vec2, Vec3, Vec4};
use openusd::{sdf, usd};

use super::values::{floats, ints, token_metadata, vec2s, vec3s};
use crate::scene::mesh::Mesh;
use crate::scene::mesh::material::linear_to_srgb;
use crate::scene::mesh::morph::{MAX_TARGETS, MorphSet, MorphVertex, WeightTrack};
use crate::scene::mesh::normals::smooth_normals;
use crate::scene::mesh::rig::Interpolation;

/// How a primvar's values map onto a mesh's faces and corners (UsdGeom's interpolations).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Interp {
    Constant,
    Uniform,
    Vertex,
    FaceVarying,
}

/// A primvar's values with their interpolation and indices.
struct Primvar<T> {
    values: Vec<T>,
    interp: Interp,
    indices: Option<Vec<i32>>,
}

impl<T: Copy> Primvar<T> {
    /// The slot a corner reads: by its face, its point or itself, through the indices.
    fn slot(&self, face: usize, corner: usize, point: usize) -> usize {
        let k = match self.interp {
            Interp::Constant => 0,
            Interp::Uniform => face,
            Interp::Vertex => point,
            Interp::FaceVarying => corner,
        };
        match &self.indices {
            Some(i) => i[k] as usize,
            None => k,
        }
    }

    /// Whether every slot a mesh of `faces`, `corners` and `points` reads is there (else the
    /// primvar is dropped with a warning, as pxr's validity check drops it).
    fn fits(&self, (faces, corners, points): (usize, usize, usize)) -> bool {
        let need = match self.interp {
            Interp::Constant => 1,
            Interp::Uniform => faces,
            Interp::Vertex => points,
            Interp::FaceVarying => corners,
        };
        match &self.indices {
            Some(i) => {
                i.len() >= need
                    && i.iter()
                        .all(|&k| k >= 0 && (k as usize) < self.values.len())
            }
            None => self.values.len() >= need,
        }
    }
}

/// What one mesh prim adds, before it is placed.
pub(super) struct MeshPrim {
    /// Its prim path, for messages.
    pub path: String,
    /// Welded vertices: positions, normals (authored, else smooth), uvs (v down), colours
    /// (display-referred, `None` without displayColor).
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub authored_normals: bool,
    pub uvs: Option<Vec<Vec2>>,
    pub colors: Option<Vec<Vec3>>,
    pub indices: Vec<u32>,
    /// Each welded vertex's point.
    pub point_of: Vec<u32>,
}

fn interp_of(attr: &usd::Attribute, default: Interp) -> Interp {
    match token_metadata(attr, "interpolation").as_deref() {
        Some("constant") => Interp::Constant,
        Some("uniform") => Interp::Uniform,
        Some("vertex" | "varying") => Interp::Vertex,
        Some("faceVarying") => Interp::FaceVarying,
        _ => default,
    }
}

fn primvar<T>(
    prim: &usd::Prim,
    name: &str,
    time: usd::TimeCode,
    read: impl Fn(&sdf::Value) -> Option<Vec<T>>,
    default: Interp,
) -> Option<Primvar<T>> {
    let attr = prim.attribute(name);
    let values = read(&attr.get_at::<sdf::Value>(time).ok()??)?;
    let indices = prim
        .attribute(format!("{name}:indices").as_str())
        .get_at::<sdf::Value>(time)
        .ok()
        .flatten()
        .and_then(|v| ints(&v));
    Some(Primvar {
        values,
        interp: interp_of(&attr, default),
        indices: indices.filter(|i| !i.is_empty()),
    })
}

/// The slot of `pv` a corner reads, `u32::MAX` without it.
fn slot<T: Copy>(pv: &Option<Primvar<T>>, face: usize, corner: usize, point: usize) -> u32 {
    pv.as_ref()
        .map_or(u32::MAX, |pv| pv.slot(face, corner, point) as u32)
}

/// Reads mesh `prim` at `time` (its own space; `warn` gets what is dropped).
pub(super) fn read_mesh(
    prim: &usd::Prim,
    time: usd::TimeCode,
    warn: &mut dyn FnMut(String),
) -> Result<MeshPrim, String> {
    let path = prim.path().as_str().to_string();
    let get = |name: &str| {
        prim.attribute(name)
            .get_at::<sdf::Value>(time)
            .ok()
            .flatten()
    };
    let points = get("points")
        .and_then(|v| vec3s(&v))
        .ok_or("it has no points")?;
    let counts = get("faceVertexCounts")
        .and_then(|v| ints(&v))
        .ok_or("it has no faceVertexCounts")?;
    let indices = get("faceVertexIndices")
        .and_then(|v| ints(&v))
        .ok_or("it has no faceVertexIndices")?;
    let holes: std::collections::HashSet<i32> = get("holeIndices")
        .and_then(|v| ints(&v))
        .unwrap_or_default()
        .into_iter()
        .collect();
    let left =
        matches!(get("orientation"), Some(sdf::Value::Token(t)) if t.as_str() == "leftHanded");
    let total: i64 = counts.iter().map(|&c| c.max(0) as i64).sum();
    if counts.iter().any(|&c| c < 0) || total != indices.len() as i64 {
        return Err(format!(
            "its faceVertexCounts add up to {total} corners, and it has {} faceVertexIndices",
            indices.len()
        ));
    }
    if let Some(&i) = indices
        .iter()
        .find(|&&i| i < 0 || i as usize >= points.len())
    {
        return Err(format!(
            "faceVertexIndices has {i}, and it has {} points",
            points.len()
        ));
    }
    let (faces, corners, npoints) = (counts.len(), indices.len(), points.len());
    let sizes = (faces, corners, npoints);
    let mut checked = |what: &str, ok: bool| {
        if !ok {
            warn(format!(
                "{path}: its {what} has too few values for its interpolation; left out"
            ));
        }
        ok
    };
    let normals = primvar(prim, "primvars:normals", time, vec3s, Interp::Vertex)
        .or_else(|| primvar(prim, "normals", time, vec3s, Interp::Vertex))
        .filter(|p| checked("normals", p.fits(sizes)));
    let st = ["primvars:st", "primvars:st0", "primvars:UVMap"]
        .iter()
        .find_map(|n| primvar(prim, n, time, vec2s, Interp::FaceVarying))
        .filter(|p| checked("st", p.fits(sizes)));
    let color = primvar(prim, "primvars:displayColor", time, vec3s, Interp::Constant)
        .filter(|p| checked("displayColor", p.fits(sizes)));
    // Corners weld into one vertex where the point and every primvar's slot agree.
    let mut weld: HashMap<[u32; 4], u32> = HashMap::new();
    let mut out = MeshPrim {
        path: path.clone(),
        positions: Vec::new(),
        normals: Vec::new(),
        authored_normals: normals.is_some(),
        uvs: st.as_ref().map(|_| Vec::new()),
        colors: color.as_ref().map(|_| Vec::new()),
        indices: Vec::new(),
        point_of: Vec::new(),
    };
    let mut corner = 0usize;
    let mut skipped = 0;
    for (f, &n) in counts.iter().enumerate() {
        let n = n as usize;
        if n < 3 {
            skipped += 1;
        } else if !holes.contains(&(f as i32)) {
            let mut ids = Vec::with_capacity(n);
            for (c, &p) in indices.iter().enumerate().skip(corner).take(n) {
                let p = p as usize;
                let key = [
                    p as u32,
                    slot(&normals, f, c, p),
                    slot(&st, f, c, p),
                    slot(&color, f, c, p),
                ];
                let next = out.positions.len() as u32;
                let id = *weld.entry(key).or_insert_with(|| {
                    let q = points[p];
                    out.positions
                        .push(Vec3::new(q[0] as f32, q[1] as f32, q[2] as f32));
                    out.point_of.push(p as u32);
                    if let Some(pv) = &normals {
                        let v = pv.values[key[1] as usize];
                        out.normals
                            .push(Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32));
                    }
                    if let (Some(pv), Some(uvs)) = (&st, out.uvs.as_mut()) {
                        let v = pv.values[key[2] as usize];
                        uvs.push(Vec2::new(v[0] as f32, 1.0 - v[1] as f32));
                    }
                    if let (Some(pv), Some(cs)) = (&color, out.colors.as_mut()) {
                        let v = pv.values[key[3] as usize];
                        cs.push(Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32));
                    }
                    next
                });
                ids.push(id);
            }
            for i in 1..n - 1 {
                let tri = if left {
                    [ids[0], ids[i + 1], ids[i]]
                } else {
                    [ids[0], ids[i], ids[i + 1]]
                };
                out.indices.extend(tri);
            }
        }
        corner += n;
    }
    if skipped > 0 {
        warn(format!(
            "{path}: {skipped} face(s) of fewer than three corners left out"
        ));
    }
    if out.indices.is_empty() {
        return Err("it has no faces of three or more corners".into());
    }
    if normals.is_none() {
        out.normals = smooth_normals(&out.positions, &out.indices);
    }
    Ok(out)
}

/// The points of `prim` at each of its time samples (those of unchanged count), as morph
/// targets of `m`'s vertices from `first` (its welded vertices' points `point_of`, placed by
/// `place`): `None` where its points have one sample or fewer. More samples than
/// [`MAX_TARGETS`] + 1 are thinned to that many, evenly spaced, with a warning.
#[allow(clippy::too_many_arguments)] // reason: one call site; the prim as the reader placed it
pub(super) fn point_samples(
    prim: &usd::Prim,
    mesh: &MeshPrim,
    place: DMat4,
    to_seconds: &dyn Fn(f64) -> f32,
    m: &mut Mesh,
    first: usize,
    warn: &mut dyn FnMut(String),
) -> Option<()> {
    let attr = prim.attribute("points");
    let mut times = attr.time_sample_times().ok()?;
    if times.len() < 2 {
        return None;
    }
    if times.len() > MAX_TARGETS + 1 {
        warn(format!(
            "{}: its points have {} time samples; painterly plays {} of them, evenly spaced",
            mesh.path,
            times.len(),
            MAX_TARGETS + 1
        ));
        let n = times.len() - 1;
        times = (0..=MAX_TARGETS)
            .map(|k| times[k * n / MAX_TARGETS])
            .collect();
    }
    let npoints = mesh.point_of.iter().max().map_or(0, |&p| p as usize + 1);
    let mut samples: Vec<(Vec<Vec3>, Vec<Vec3>)> = Vec::new();
    for &t in &times {
        let pts = attr
            .get_at::<sdf::Value>(usd::TimeCode::new(t))
            .ok()
            .flatten()
            .and_then(|v| vec3s(&v))
            .filter(|p| p.len() >= npoints);
        let Some(pts) = pts else {
            warn(format!(
                "{}: its points change their count over time; the first sample is drawn",
                mesh.path
            ));
            return None;
        };
        let pos: Vec<Vec3> = (mesh.point_of.iter())
            .map(|&p| {
                let q = pts[p as usize];
                place
                    .transform_point3(glam::DVec3::new(q[0], q[1], q[2]))
                    .as_vec3()
            })
            .collect();
        // Authored normals stay as they are (their offsets are 0): no smooth ones to make.
        let nor = match mesh.authored_normals {
            true => Vec::new(),
            false => smooth_normals(&pos, &mesh.indices),
        };
        samples.push((pos, nor));
    }
    let targets = samples.len() - 1;
    let (rest_p, rest_n) = (&samples[0].0, &samples[0].1);
    let set = m.morph_sets.len() as u32;
    m.morph.resize(first, MorphVertex::default());
    for v in 0..mesh.positions.len() {
        let mut deltas = [[0.0f32; 6]; MAX_TARGETS];
        for (k, (p, n)) in samples[1..].iter().enumerate() {
            let dp = p[v] - rest_p[v];
            let dn = if mesh.authored_normals {
                Vec3::ZERO
            } else {
                n[v] - rest_n[v]
            };
            deltas[k] = [dp.x, dp.y, dp.z, dn.x, dn.y, dn.z];
        }
        m.morph.push(MorphVertex { set, deltas });
    }
    // Key k: target k - 1 at weight 1 (the first key, the rest pose, none), linear between.
    let values = (0..samples.len())
        .flat_map(|k| (0..targets).map(move |j| if j + 1 == k { 1.0 } else { 0.0 }))
        .collect();
    m.morph_sets.push(MorphSet {
        name: mesh.path.clone(),
        weights: vec![0.0; targets],
        track: Some(WeightTrack {
            times: times.iter().map(|&t| to_seconds(t)).collect(),
            values,
            interpolation: Interpolation::Linear,
        }),
    });
    Some(())
}

/// Appends `mp`'s positions, normals and uvs (zeros without) to `m`, placed by `place`; whether
/// it had uvs.
pub(super) fn place(m: &mut Mesh, mp: &MeshPrim, place: DMat4) -> bool {
    let linear = glam::Mat3::from_mat4(place.as_mat4());
    let normal = if linear.determinant().abs() > f32::MIN_POSITIVE {
        linear.inverse().transpose()
    } else {
        linear
    };
    (m.positions)
        .extend((mp.positions.iter()).map(|&p| place.transform_point3(p.as_dvec3()).as_vec3()));
    (m.normals).extend(
        mp.normals
            .iter()
            .map(|&v| (normal * v).normalize_or(Vec3::Z)),
    );
    match &mp.uvs {
        Some(uv) => m.uvs.extend(uv),
        None => (m.uvs).extend(std::iter::repeat_n(Vec2::ZERO, mp.positions.len())),
    }
    mp.uvs.is_some()
}

/// The display-referred colour of a linear one.
pub(super) fn encode(c: Vec3) -> Vec4 {
    Vec4::new(
        linear_to_srgb(c.x),
        linear_to_srgb(c.y),
        linear_to_srgb(c.z),
        1.0,
    )
}

/// The floats of an attribute value (for scalar attributes read as one).
pub(super) fn scalar(v: &sdf::Value) -> Option<f64> {
    floats(v).and_then(|f| f.first().copied())
}
