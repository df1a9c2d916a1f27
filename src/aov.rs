//! A frame's layers for a compositor, as one multichannel OpenEXR file (`render --aov
//! FILE.exr`): the painted frame in linear colour and the G-buffer behind it, channels named
//! as Nuke and Blender's compositor expect. Only the layers asked for are written, and only
//! those read back: a frame without `--aov` reads none of them, and the two layers no pass
//! needs (the normals' attachment and the stroke-id pass) are built only for a frame whose
//! list names them ([`AovLayer::readback`]).
//!
//! The layer list is always compiled (scene files name layers); writing the file needs the
//! `exr` feature.

use anyhow::{Context, Result};
#[cfg(feature = "exr")]
pub use write::{Pending, channels, channels_with, mattes, motion_channels, pending, write_exr};

/// One layer of the EXR, a group of channels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AovLayer {
    /// `R G B A`: the painted frame, linear (the PNG's bytes through the sRGB transfer), half
    /// float; alpha 1 (the frame is opaque).
    Color,
    /// `base.R base.G base.B`: the Gooch shading before the strokes, linear, half float.
    Base,
    /// `Z`: view-space depth along the camera's axis (positive, float); the background is
    /// +infinity.
    Depth,
    /// `direction.X direction.Y`: the screen-space stroke direction times its confidence,
    /// x right and y up, with the angle in (-90°, 90°] (the field is a line field: a stroke
    /// has no head); zero where the frame aligns no stroke to the mesh. Only in frames that
    /// read the direction attachment.
    Direction,
    /// `N.X N.Y N.Z`: the shaded normal in view space (x right, y up, z towards the camera;
    /// facing the camera where a back face shows), half float; zero on the background. The
    /// G-buffer writes it only for this layer.
    Normal,
    /// `object.id`: the object's index + 1 (the frame's object order, the model first), 0 the
    /// background, as float.
    Object,
    /// `stroke.id`: the id of the stroke on top at each pixel (the last drawn whose brush
    /// covers at least half of it) + 1, 0 where none does, as float (exact below 2^24). The
    /// id is the stroke's seed with the surface anchor (the same stroke keeps it from frame to
    /// frame) and its grid cell with the screen anchor. Drawn by the stroke-id pass only for
    /// this layer; compute pipeline only.
    Stroke,
    /// `coverage`: 1 on the objects, 0 on the background (the G-buffer's alpha).
    Coverage,
    /// `style.object style.brush`: the style and brush of the stroke on top at each pixel (the
    /// `stroke` layer's): the object whose style made it (its index + 1, its style the stroke
    /// export's `styles[object - 1]`) and its brush's index + 1 in the header's
    /// `painterly.brushes` (`1 bristle, 2 flat`); 0 where no stroke covers half of the pixel.
    /// Compute pipeline only.
    Style,
    /// Cryptomatte (Psyop's specification 1.1.0): `CryptoObject00` and `CryptoObject01`, then
    /// `CryptoMaterial00` and `CryptoMaterial01`, each `.R .G .B .A`: per pixel three ranks
    /// of (id, coverage) by coverage, the id the float of the name's MurmurHash3_32
    /// ([`crate::cryptomatte::id`]); the fourth rank is zero. The header's
    /// `cryptomatte/<key>/manifest` names every object and material. Drawn by the Cryptomatte
    /// pass only for this layer, at 16 samples a pixel ([`crate::cryptomatte`]); not in
    /// [`AovLayer::FRAME`], asked for by name.
    Cryptomatte,
    /// `motion.X motion.Y motion.valid`: per pixel, its position minus where the same surface
    /// point was in the sequence's previous frame, in pixels (x right, y down), from the two
    /// cameras and an animated mesh's two poses; `motion.valid` 1 where that point was the
    /// visible surface there, 0 where it was hidden or off the frame, on the background and in
    /// a sequence's first frame. A sequence's layer (`painterly animate`), made on the CPU
    /// from the two frames' depth and poses ([`crate::motion::FrameData::motion`]).
    Motion,
}

// FRAME leaves out ALL's last two layers: the Cryptomatte and the motion.
const _: () = assert!(matches!(
    [
        AovLayer::ALL[AovLayer::ALL.len() - 2],
        AovLayer::ALL[AovLayer::ALL.len() - 1]
    ],
    [AovLayer::Cryptomatte, AovLayer::Motion]
));

/// The Cryptomatte layer's channels at its three ranks.
const CRYPTO_CHANNELS: [&str; 16] = [
    "CryptoObject00.R",
    "CryptoObject00.G",
    "CryptoObject00.B",
    "CryptoObject00.A",
    "CryptoObject01.R",
    "CryptoObject01.G",
    "CryptoObject01.B",
    "CryptoObject01.A",
    "CryptoMaterial00.R",
    "CryptoMaterial00.G",
    "CryptoMaterial00.B",
    "CryptoMaterial00.A",
    "CryptoMaterial01.R",
    "CryptoMaterial01.G",
    "CryptoMaterial01.B",
    "CryptoMaterial01.A",
];

impl AovLayer {
    /// Every layer, in file order.
    pub const ALL: [AovLayer; 11] = [
        Self::Color,
        Self::Base,
        Self::Depth,
        Self::Normal,
        Self::Direction,
        Self::Object,
        Self::Stroke,
        Self::Style,
        Self::Coverage,
        Self::Cryptomatte,
        Self::Motion,
    ];

    /// Every layer one frame makes with no more drawing than a frame's passes (or one pass at
    /// its size): [`AovLayer::ALL`] but its last two, the Cryptomatte (a pass at 16 times the
    /// frame's pixels) and the sequence's motion (`render --aov`'s default; Python's
    /// `aov=True`).
    pub const FRAME: &[AovLayer] = Self::ALL.split_at(Self::ALL.len() - 2).0;

    /// What a frame must read back to write `layers`: the picture and the G-buffer, and
    /// the normals, stroke ids and strokes only where the list names them (the `style`
    /// layer reads the ids and the strokes).
    pub fn readback(layers: &[AovLayer]) -> crate::Readback {
        let style = layers.contains(&Self::Style);
        crate::Readback {
            image: true,
            gbuffer: true,
            normals: layers.contains(&Self::Normal),
            stroke_ids: layers.contains(&Self::Stroke) || style,
            strokes: style,
            cryptomatte: if layers.contains(&Self::Cryptomatte) {
                crate::cryptomatte::DEFAULT_PER_SIDE
            } else {
                0
            },
            stroke_layer: false,
        }
    }

    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::Color => "color",
            Self::Base => "base",
            Self::Depth => "depth",
            Self::Direction => "direction",
            Self::Normal => "normal",
            Self::Object => "object",
            Self::Stroke => "stroke",
            Self::Style => "style",
            Self::Motion => "motion",
            Self::Cryptomatte => "cryptomatte",
            Self::Coverage => "coverage",
        }
    }

    /// Its channels' names in the file.
    pub fn channels(self) -> &'static [&'static str] {
        match self {
            Self::Color => &["R", "G", "B", "A"],
            Self::Base => &["base.R", "base.G", "base.B"],
            Self::Depth => &["Z"],
            Self::Direction => &["direction.X", "direction.Y"],
            Self::Normal => &["N.X", "N.Y", "N.Z"],
            Self::Object => &["object.id"],
            Self::Stroke => &["stroke.id"],
            Self::Style => &["style.object", "style.brush"],
            Self::Motion => &["motion.X", "motion.Y", "motion.valid"],
            Self::Cryptomatte => &CRYPTO_CHANNELS,
            Self::Coverage => &["coverage"],
        }
    }

    /// The layers of a comma-separated list of names (`color,depth`), or an error naming the
    /// ones there are.
    pub fn parse_list(list: &str) -> Result<Vec<AovLayer>> {
        list.split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(|name| {
                Self::ALL
                    .into_iter()
                    .find(|l| l.name() == name)
                    .with_context(|| {
                        let names: Vec<_> = Self::ALL.iter().map(|l| l.name()).collect();
                        format!("no AOV layer '{name}': the layers are {}", names.join(", "))
                    })
            })
            .collect()
    }
}

#[cfg(feature = "exr")]
mod write {
    use std::path::Path;

    use anyhow::{Context, Result, bail};
    use exr::prelude::*;

    use super::AovLayer;
    use crate::pod::DepthRange;
    use crate::render::FrameOutput;
    use crate::scene::mesh::material::srgb_to_linear;

    /// The channels of `layers` for `frame` (rendered with [`AovLayer::readback`] of them), each
    /// as its name and its samples in row order from the top: half floats for colour and
    /// normals, floats for the rest. A layer the frame did not build (the direction without the
    /// direction attachment, the stroke ids of the vertex pipeline) is left out.
    pub fn channels(
        frame: &FrameOutput,
        layers: &[AovLayer],
    ) -> Result<Vec<AnyChannel<FlatSamples>>> {
        channels_with(frame, layers, None)
    }

    /// [`channels`], the Cryptomatte layer's mattes ranked already where `ranked` has them
    /// ([`mattes`]: a caller that wants their manifests too ranks them once).
    pub fn channels_with(
        frame: &FrameOutput,
        layers: &[AovLayer],
        ranked: Option<&[crate::cryptomatte::Matte; 2]>,
    ) -> Result<Vec<AnyChannel<FlatSamples>>> {
        let Some(g) = &frame.gbuffer else {
            bail!("the frame's G-buffer was not read back (Readback::gbuffer)");
        };
        let n = (g.width * g.height) as usize;
        let half = |name: &str, v: Vec<f32>| {
            AnyChannel::new(
                name,
                FlatSamples::F16(v.into_iter().map(f16::from_f32).collect()),
            )
        };
        let float = |name: &str, v: Vec<f32>| AnyChannel::new(name, FlatSamples::F32(v));
        let depth = DepthRange {
            near: frame.params.near,
            far: frame.params.far,
            reference: frame.params.depth_ref,
        };
        let mut out = Vec::new();
        for &layer in layers {
            let names = layer.channels();
            match layer {
                AovLayer::Color => {
                    if frame.image.dimensions() != (g.width, g.height) {
                        bail!("the frame's picture was not read back (Readback::image)");
                    }
                    let px = frame.image.as_raw();
                    for c in 0..3 {
                        let v = (0..n).map(|i| srgb_to_linear(px[4 * i + c] as f32 / 255.0));
                        out.push(half(names[c], v.collect()));
                    }
                    out.push(half(names[3], vec![1.0; n]));
                }
                AovLayer::Base => {
                    for (c, name) in names.iter().enumerate() {
                        let v = g.color.iter().map(|t| srgb_to_linear(t[c]));
                        out.push(half(name, v.collect()));
                    }
                }
                AovLayer::Depth => {
                    let z = g.depth.iter().zip(&g.color).map(|(&d, t)| {
                        if t[3] > 0.5 {
                            depth.linear(d)
                        } else {
                            f32::INFINITY
                        }
                    });
                    out.push(float(names[0], z.collect()));
                }
                AovLayer::Direction if g.direction.is_empty() => {}
                AovLayer::Direction => {
                    // The doubled angle c (cos 2a, sin 2a) halved, y flipped to point up.
                    let dir = |d: &[f32; 2]| {
                        let c = (d[0] * d[0] + d[1] * d[1]).sqrt();
                        let a = 0.5 * d[1].atan2(d[0]);
                        (c * a.cos(), -c * a.sin())
                    };
                    out.push(float(
                        names[0],
                        g.direction.iter().map(|d| dir(d).0).collect(),
                    ));
                    out.push(float(
                        names[1],
                        g.direction.iter().map(|d| dir(d).1).collect(),
                    ));
                }
                AovLayer::Object => {
                    let id: Vec<f32> = if g.object.is_empty() {
                        // One object: the coverage says it all.
                        g.color
                            .iter()
                            .map(|t| if t[3] > 0.5 { 1.0 } else { 0.0 })
                            .collect()
                    } else {
                        g.object.iter().map(|&o| o as f32).collect()
                    };
                    out.push(float(names[0], id));
                }
                AovLayer::Normal => {
                    let n = frame
                        .normals
                        .as_ref()
                        .context("the frame's normals were not read back (Readback::normals)")?;
                    for (c, name) in names.iter().enumerate() {
                        out.push(half(name, n.iter().map(|v| v[c]).collect()));
                    }
                }
                AovLayer::Stroke => {
                    if let Some(ids) = &frame.stroke_ids {
                        out.push(float(names[0], ids.iter().map(|&i| i as f32).collect()));
                    } else if frame.generate.is_some() {
                        bail!("the frame's stroke ids were not read back (Readback::stroke_ids)");
                    }
                }
                AovLayer::Coverage => {
                    out.push(float(names[0], g.color.iter().map(|t| t[3]).collect()));
                }
                AovLayer::Style => {
                    if let Some((object, brush)) = style_channels(frame)? {
                        out.push(float(names[0], object));
                        out.push(float(names[1], brush));
                    }
                }
                AovLayer::Cryptomatte => {
                    let ranked_here;
                    let ranked = match ranked {
                        Some(m) => m,
                        None => {
                            ranked_here = mattes(frame)?;
                            &ranked_here
                        }
                    };
                    for matte in ranked {
                        for (name, values) in matte.channels() {
                            out.push(float(&name, values));
                        }
                    }
                }
                // The sequence's, from two frames ([`motion_channels`]).
                AovLayer::Motion => {}
            }
        }
        Ok(out)
    }

    /// The `style` layer's channels: each pixel's top stroke's object and brush, each + 1
    /// (from the stroke export's owner of each id); `None` for the vertex pipeline.
    fn style_channels(frame: &FrameOutput) -> Result<Option<(Vec<f32>, Vec<f32>)>> {
        if frame.generate.is_none() {
            return Ok(None);
        }
        let ids = frame
            .stroke_ids
            .as_ref()
            .context("the frame's stroke ids were not read back (Readback::stroke_ids)")?;
        let export = crate::export::StrokeExport::of_frame(frame, glam::Vec3::ZERO)?;
        let by_id: std::collections::HashMap<u32, u32> =
            export.strokes.iter().map(|s| (s.id, s.object)).collect();
        let brush_of = |object: u32| match object.checked_sub(1) {
            Some(i) => frame.styles.get(i as usize).map_or(1, |s| s.brush + 1),
            None => 1,
        };
        let (mut objects, mut brushes) = (Vec::with_capacity(ids.len()), Vec::new());
        for &top in ids {
            let object = top.checked_sub(1).and_then(|id| by_id.get(&id).copied());
            objects.push(object.map_or(0.0, |o| o as f32));
            brushes.push(object.map_or(0.0, |o| brush_of(o) as f32));
        }
        Ok(Some((objects, brushes)))
    }

    /// The frame's two Cryptomatte layers, objects then materials, at the default ranks.
    pub fn mattes(frame: &FrameOutput) -> Result<[crate::cryptomatte::Matte; 2]> {
        use crate::cryptomatte::{DEFAULT_RANKS, MatteKind};
        let c = (frame.cryptomatte.as_ref()).context(
            "the frame's Cryptomatte samples were not read back (Readback::cryptomatte)",
        )?;
        Ok([
            c.matte(MatteKind::Object, DEFAULT_RANKS),
            c.matte(MatteKind::Material, DEFAULT_RANKS),
        ])
    }

    /// The header's list of the frame's brushes, numbered as the `style.brush` channel.
    fn brush_list(frame: &FrameOutput) -> String {
        let names: Vec<String> = (frame.brushes.iter().enumerate())
            .map(|(i, b)| format!("{} {}", i + 1, b.name()))
            .collect();
        names.join(", ")
    }

    /// The `motion` layer's channels of motion vectors `motion` and their validity `valid`
    /// ([`crate::motion::FrameData::motion`]).
    pub fn motion_channels(motion: &[[f32; 2]], valid: Vec<f32>) -> Vec<AnyChannel<FlatSamples>> {
        let names = AovLayer::Motion.channels();
        let axis = |k: usize| FlatSamples::F32(motion.iter().map(|m| m[k]).collect());
        vec![
            AnyChannel::new(names[0], axis(0)),
            AnyChannel::new(names[1], axis(1)),
            AnyChannel::new(names[2], FlatSamples::F32(valid)),
        ]
    }

    /// Writes `layers` of `frame` to `path` as one EXR layer of named channels (lossless ZIP
    /// compression); returns the channel names written.
    pub fn write_exr(frame: &FrameOutput, layers: &[AovLayer], path: &Path) -> Result<Vec<String>> {
        pending(frame, layers)?.write(Vec::new(), path)
    }

    /// What [`write_exr`] writes of `frame`'s `layers`, made now (the frame may then be let
    /// go), for [`Pending::write`] with more channels beside (a sequence's motion).
    pub fn pending(frame: &FrameOutput, layers: &[AovLayer]) -> Result<Pending> {
        let g = frame.gbuffer.as_ref().context("no G-buffer read back")?;
        let mut header = Vec::new();
        if layers.contains(&AovLayer::Style) {
            header.push(("painterly.brushes".to_string(), brush_list(frame)));
        }
        // Ranked once, for the header and the channels.
        let ranked = if layers.contains(&AovLayer::Cryptomatte) {
            let m = mattes(frame)?;
            header.extend(m.iter().flat_map(|m| m.header()));
            Some(m)
        } else {
            None
        };
        Ok(Pending {
            size: (g.width as usize, g.height as usize),
            channels: channels_with(frame, layers, ranked.as_ref())?,
            header,
        })
    }

    /// An EXR's channels and header, ready to write.
    pub struct Pending {
        size: (usize, usize),
        channels: Vec<AnyChannel<FlatSamples>>,
        /// The header's text attributes: `painterly.brushes` with the style layer, the
        /// Cryptomatte layers' `cryptomatte/<key>/...` with theirs.
        header: Vec<(String, String)>,
    }

    impl Pending {
        /// Writes the channels and `more` to `path` as one EXR layer (lossless ZIP
        /// compression); returns the channel names written.
        pub fn write(self, more: Vec<AnyChannel<FlatSamples>>, path: &Path) -> Result<Vec<String>> {
            let mut channels = self.channels;
            channels.extend(more);
            let names = channels.iter().map(|c| c.name.to_string()).collect();
            let mut attributes = LayerAttributes::named("painterly");
            // The bytes as they are: an object's name may be any UTF-8 (a Cryptomatte
            // manifest is UTF-8 JSON), past the Latin-1 that `Text::from` takes.
            for (name, value) in &self.header {
                attributes.other.insert(
                    Text::from_slice_unchecked(name.as_bytes()),
                    AttributeValue::Text(Text::from_slice_unchecked(value.as_bytes())),
                );
            }
            let layer = Layer::new(
                self.size,
                attributes,
                Encoding::SMALL_LOSSLESS,
                AnyChannels::sort(channels.into()),
            );
            Image::from_layer(layer)
                .write()
                .to_file(path)
                .with_context(|| format!("cannot write {}", path.display()))?;
            Ok(names)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layer_lists_parse_and_refuse_unknown_names() {
        assert_eq!(
            AovLayer::parse_list("color, depth").unwrap(),
            [AovLayer::Color, AovLayer::Depth]
        );
        let err = AovLayer::parse_list("color,normals")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("no AOV layer 'normals'") && err.contains("coverage"),
            "{err}"
        );
    }
}
