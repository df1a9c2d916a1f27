//! A glTF skin's joints into the rig's palette, each vertex's joints and weights, and the
//! file's animation clips.

use glam::Mat4;

use super::super::morph::WeightTrack;
use super::super::rig::{Channel, Clip, Interpolation, PaletteEntry, Property, Rig};
use super::accessors::{check_accessor, check_type};

/// Where a primitive's vertices go.
#[derive(Clone, Copy)]
pub(super) enum Placement {
    /// Moved by this matrix once, on load (a file without animation or skins).
    Baked(Mat4),
    /// Moved each frame by one palette entry (its node's world matrix).
    Rigid(u32),
    /// Skinned by the palette entries `base..base + count` (its skin's joints).
    Skinned {
        /// The skin's first palette entry.
        base: u32,
        /// Its joints.
        count: u32,
    },
}

/// Adds a skin's joints to the palette: (first entry, joint count).
pub(super) fn add_skin(
    r: &mut Rig,
    skin: &gltf::Skin,
    buffers: &[gltf::buffer::Data],
) -> Result<(u32, u32), String> {
    let joints: Vec<usize> = skin.joints().map(|j| j.index()).collect();
    let ibm: Vec<Mat4> = match skin.inverse_bind_matrices() {
        Some(a) => {
            check_accessor(&a, "inverseBindMatrices")?;
            check_type(
                &a,
                "inverseBindMatrices",
                &[gltf::accessor::Dimensions::Mat4],
                &[gltf::accessor::DataType::F32],
            )?;
            let reader = skin.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
            let m: Vec<Mat4> = reader
                .read_inverse_bind_matrices()
                .ok_or("its inverse bind matrices cannot be read")?
                .map(|m| Mat4::from_cols_array_2d(&m))
                .collect();
            if m.len() < joints.len() {
                return Err(format!(
                    "{} inverse bind matrices for {} joints",
                    m.len(),
                    joints.len()
                ));
            }
            if m.iter().any(|m| !m.is_finite()) {
                return Err("an inverse bind matrix is not finite".into());
            }
            m
        }
        None => vec![Mat4::IDENTITY; joints.len()],
    };
    let base = r.palette.len() as u32;
    for (&node, &inverse_bind) in joints.iter().zip(&ibm) {
        r.palette.push(PaletteEntry { node, inverse_bind });
    }
    Ok((base, joints.len() as u32))
}

/// Per-vertex palette indices and their weights.
type JointsAndWeights = (Vec<[u32; 4]>, Vec<[f32; 4]>);

/// A skinned primitive's JOINTS_0 and WEIGHTS_0 as palette indices and normalised weights.
pub(super) fn skin_weights(
    joints: Option<Vec<[u16; 4]>>,
    weights: Option<Vec<[f32; 4]>>,
    n: usize,
    base: u32,
    count: u32,
) -> Result<JointsAndWeights, String> {
    let joints = joints.ok_or("it is skinned but has no JOINTS_0")?;
    let weights = weights.ok_or("it is skinned but has no WEIGHTS_0")?;
    if joints.len() != n || weights.len() != n {
        return Err(format!(
            "JOINTS_0 / WEIGHTS_0 have {} / {} values for {n} positions",
            joints.len(),
            weights.len()
        ));
    }
    let mut out_j = Vec::with_capacity(n);
    let mut out_w = Vec::with_capacity(n);
    for (v, (j, w)) in joints.iter().zip(&weights).enumerate() {
        if let Some(k) = (0..4).find(|&k| !w[k].is_finite() || w[k] < 0.0) {
            return Err(format!(
                "vertex {v} has weight {} (weights must be finite and not negative)",
                w[k]
            ));
        }
        let sum: f32 = w.iter().sum();
        if sum <= 0.0 {
            return Err(format!("vertex {v}'s weights sum to 0"));
        }
        let mut pj = [0u32; 4];
        for k in 0..4 {
            if w[k] > 0.0 && j[k] as u32 >= count {
                return Err(format!(
                    "vertex {v} names joint {} of a skin with {count} joints",
                    j[k]
                ));
            }
            pj[k] = base + (j[k] as u32).min(count.saturating_sub(1));
        }
        out_j.push(pj);
        out_w.push(w.map(|x| x / sum));
    }
    Ok((out_j, out_w))
}

/// An animation's translation, rotation and scale channels, and its morph weight channels by
/// node (their values' count is checked against the node's targets by the caller).
pub(super) fn clip(
    a: &gltf::Animation,
    buffers: &[gltf::buffer::Data],
) -> Result<(Clip, Vec<(usize, WeightTrack)>), String> {
    let mut channels = Vec::new();
    let mut weights = Vec::new();
    for (i, c) in a.channels().enumerate() {
        let sampler = c.sampler();
        check_accessor(&sampler.input(), "its key times")?;
        check_accessor(&sampler.output(), "its key values")?;
        {
            use gltf::accessor::{DataType as T, Dimensions as D};
            use gltf::animation::Property as P;
            check_type(&sampler.input(), "its key times", &[D::Scalar], &[T::F32])?;
            let (dims, types): (&[D], &[T]) = match c.target().property() {
                P::Translation | P::Scale => (&[D::Vec3], &[T::F32]),
                P::Rotation => (&[D::Vec4], &[T::F32, T::I8, T::U8, T::I16, T::U16]),
                P::MorphTargetWeights => (&[D::Scalar], &[T::F32, T::I8, T::U8, T::I16, T::U16]),
            };
            check_type(&sampler.output(), "its key values", dims, types)?;
        }
        let reader = c.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
        let times: Vec<f32> = reader
            .read_inputs()
            .ok_or("its key times cannot be read")?
            .collect();
        if times.iter().any(|t| !t.is_finite()) || times.windows(2).any(|w| w[1] < w[0]) {
            return Err(format!(
                "channel {i}: key times must be finite and increasing"
            ));
        }
        use gltf::animation::util::ReadOutputs;
        let (path, values): (Property, Vec<f32>) = match reader
            .read_outputs()
            .ok_or("its key values cannot be read")?
        {
            ReadOutputs::Translations(v) => (Property::Translation, v.flatten().collect()),
            ReadOutputs::Rotations(v) => (Property::Rotation, v.into_f32().flatten().collect()),
            ReadOutputs::Scales(v) => (Property::Scale, v.flatten().collect()),
            ReadOutputs::MorphTargetWeights(v) => {
                let values: Vec<f32> = v.into_f32().collect();
                if values.iter().any(|v| !v.is_finite()) {
                    return Err(format!("channel {i}: a key weight is not finite"));
                }
                let interpolation = interpolation_of(sampler.interpolation());
                let track = WeightTrack {
                    times,
                    values,
                    interpolation,
                };
                weights.push((c.target().node().index(), track));
                continue;
            }
        };
        let interpolation = interpolation_of(sampler.interpolation());
        let width = if path == Property::Rotation { 4 } else { 3 };
        let per_key = if interpolation == Interpolation::CubicSpline {
            3 * width
        } else {
            width
        };
        if values.len() != times.len() * per_key {
            return Err(format!(
                "channel {i}: {} values for {} keys ({per_key} a key)",
                values.len(),
                times.len()
            ));
        }
        if values.iter().any(|v| !v.is_finite()) {
            return Err(format!("channel {i}: a key value is not finite"));
        }
        channels.push(Channel {
            node: c.target().node().index(),
            path,
            interpolation,
            times,
            values,
        });
    }
    let duration = channels
        .iter()
        .filter_map(|c| c.times.last())
        .fold(0.0f32, |a, &b| a.max(b));
    let clip = Clip {
        name: a
            .name()
            .map_or_else(|| format!("animation {}", a.index()), str::to_string),
        channels,
        duration,
    };
    Ok((clip, weights))
}

fn interpolation_of(i: gltf::animation::Interpolation) -> Interpolation {
    match i {
        gltf::animation::Interpolation::Step => Interpolation::Step,
        gltf::animation::Interpolation::Linear => Interpolation::Linear,
        gltf::animation::Interpolation::CubicSpline => Interpolation::CubicSpline,
    }
}
