//! The shader variants the effects and accuracy knobs select: one pipeline of each pass per
//! variant, its `#if` names ([`GBufferVariant::defines`] and its kin) and the bindings and
//! attachments it has.

use super::*;

/// How Generate orients strokes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DirectionRead {
    /// Every stroke at the fallback angle: no direction binding or code.
    Fixed,
    /// The G-buffer's direction attachment, sampled so.
    Texture(DirectionSampling),
    /// The colour's luminance gradient: at the centre, or its tensor over `tensor_radius`.
    /// From the colour's luminance gradient.
    Image {
        /// The tensor over a disc (else the gradient at the centre).
        tensor: bool,
    },
}

/// The Generate shader and pipelines a frame needs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct GenerateVariant {
    /// Where the direction comes from.
    pub direction: DirectionRead,
    /// Read depth and scale strokes by it.
    pub depth_scale: bool,
    /// With colour jitter.
    pub color_jitter: bool,
    /// With footprint colour sampling.
    pub color_footprint: bool,
    /// Candidates are surface seeds (`Some`, with or without the fade) instead of grid cells.
    pub surface: Option<SurfaceVariant>,
    /// The stroke buffer holds more strokes than one storage binding: emit writes those past
    /// the first binding's through a second (`FrameLayout::split_strokes`; the frame layout
    /// derives a frame's variant: `FrameLayout::generate_variant`).
    pub split_strokes: bool,
    /// Read the depth from the G-buffer's R32Uint copy instead of the depth texture: for
    /// backends whose shader translation cannot load a depth texture (wgpu's GL backend, where
    /// naga's GLSL output lacks it). Only where the variant reads depth.
    pub depth_copy: bool,
    /// Read the G-buffer's object ids: a stroke belongs to the object under its centre (the
    /// seed's own, with the surface anchor), reads only that object's texels and takes that
    /// object's style from the styles buffer. Frames of more than one object.
    pub object_ids: bool,
    /// One dispatch per coarse-to-fine layer (`strokes.layers` above 1) over its own grid, or
    /// per layer and object over the seeds: a finer layer keeps a candidate only where the
    /// colour mips at its scale and the coarser layer's differ.
    pub layers: bool,
    /// Curve strokes: emit traces each stroke along the field into the curve buffer.
    pub curve: bool,
    /// Screen anchor: some style's `strokes.density` is not 1 (or a mesh has painted maps),
    /// and a candidate is kept with its style's density (times the painted one) as its chance (the surface anchor thins its seeds on the CPU side,
    /// with no shader code).
    pub density: bool,
    /// Some style's `brush.opacity` is not 1: emit scales each stroke's alpha by it.
    pub opacity: bool,
    /// An object has painted maps: the surface anchor interpolates them at each seed (binds
    /// the objects' map buffers), the screen anchor reads them under each cell's sample from
    /// the G-buffer's painted-maps attachment (and tests each cell's density by them).
    pub maps: bool,
    /// Screen anchor, layered, objects whose styles' layers differ: a layer keeps a cell only
    /// for an object of at least that many layers (the surface anchor dispatches no seeds of
    /// an object past its layers, with no shader code).
    pub object_layers: bool,
}

/// How the paint pass keeps strokes to their object (`bleed`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Clip {
    /// Bleed 1: strokes paint freely; no clip code.
    None,
    /// Bleed 0: a fragment off the stroke's object is discarded.
    Hard,
    /// 0 < bleed < 1: a fragment fades with its distance past the silhouette.
    Soft,
}

/// The paint shader a frame needs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PaintVariant {
    /// The silhouette clip.
    pub clip: Clip,
    /// Read the object from the G-buffer's ids (frames of several objects; only with a clip).
    pub object_ids: bool,
    /// Write the strokes' heights for the relief pass to light (the `impasto` effect).
    pub impasto: bool,
    /// Sample the canvas weave (the `canvas` effect; binds it).
    pub canvas: bool,
    /// Draw each stroke as a ribbon through its curve points (binds the curve buffer).
    pub curve: bool,
    /// The stroke-id pass's variant: each stroke writes its id where its brush covers at
    /// least half (`stroke_id_fs`), instead of its colour. Built only for a frame that reads
    /// the ids back (`Readback::stroke_ids`).
    pub stroke_id: bool,
    /// The objects paint with different brushes: the brushes are one texture array, and
    /// each stroke takes its object's layer (the object under its centre, from the G-buffer's
    /// ids, and the styles buffer's `brush`).
    pub brushes: bool,
    /// The objects' bleeds differ: the soft clip, each stroke's fade from its object's style
    /// (binds the styles; `clip` is `Soft`, with object ids).
    pub object_bleed: bool,
    /// The objects' reliefs differ (with impasto): each stroke's height is scaled by its
    /// object's relief (binds the object ids and the styles).
    pub object_relief: bool,
}

impl PaintVariant {
    /// No clip: today's strokes, and the benchmark's and baseline's shared layout.
    pub const FREE: Self = Self {
        clip: Clip::None,
        object_ids: false,
        impasto: false,
        canvas: false,
        curve: false,
        stroke_id: false,
        brushes: false,
        object_bleed: false,
        object_relief: false,
    };

    /// The variant of a frame of `s` whose G-buffer writes object ids if `object_ids` and
    /// whose objects share the bleed `bleed` (`None`: theirs differ, and each object's is
    /// read; [`crate::RenderSettings::frame_bleed`]).
    pub fn of_settings(
        s: &crate::settings::RenderSettings,
        object_ids: bool,
        bleed: Option<f32>,
    ) -> Self {
        let clip = match bleed {
            Some(b) if b >= 1.0 => Clip::None,
            Some(b) if b <= 0.0 => Clip::Hard,
            _ => Clip::Soft,
        };
        let object_bleed = bleed.is_none() && object_ids;
        Self {
            clip,
            object_bleed,
            object_ids: object_ids && clip != Clip::None,
            impasto: s.effects.impasto,
            canvas: s.effects.canvas,
            curve: s.shape == crate::settings::StrokeShape::Curve,
            stroke_id: false,
            brushes: false,
            object_relief: false,
        }
    }

    /// Whether it binds the objects' styles (a brush layer, a bleed or a relief per object).
    pub fn reads_styles(&self) -> bool {
        self.brushes || self.object_bleed || self.object_relief
    }

    /// This variant for a frame whose objects' reliefs differ if `differ`
    /// ([`crate::RenderSettings::frame_relief`] is `None`): OBJECT_RELIEF, with impasto.
    pub fn with_object_relief(self, differ: bool) -> Self {
        Self {
            object_relief: differ && self.impasto,
            ..self
        }
    }

    /// This variant for a frame that paints with `brushes` brushes (BRUSHES from two).
    pub fn with_brushes(self, brushes: usize) -> Self {
        Self {
            brushes: brushes > 1,
            ..self
        }
    }

    /// The stroke-id pass's variant of this one: the same quads, clip and canvas.
    pub fn with_stroke_id(self) -> Self {
        Self {
            stroke_id: true,
            ..self
        }
    }

    /// The `#if` names of `shaders/paint.wgsl` this variant keeps.
    pub fn defines(&self) -> Vec<&'static str> {
        let mut d = Vec::new();
        if self.clip != Clip::None {
            d.push("CLIP");
        }
        if self.clip == Clip::Soft {
            d.push("CLIP_SOFT");
        }
        if self.object_ids {
            d.push("OBJECT_ID");
        }
        if self.impasto {
            d.push("IMPASTO");
        }
        if self.canvas {
            d.push("CANVAS");
        }
        if self.curve {
            d.push("CURVE");
        }
        if self.stroke_id {
            d.push("STROKE_ID");
        }
        if self.brushes {
            d.push("BRUSHES");
        }
        if self.object_bleed {
            d.push("OBJECT_BLEED");
        }
        if self.object_relief {
            d.push("OBJECT_RELIEF");
        }
        d
    }

    /// Every variant, for validation.
    pub fn all() -> Vec<Self> {
        let mut clips = vec![Self::FREE];
        for clip in [Clip::Hard, Clip::Soft] {
            for object_ids in [false, true] {
                clips.push(Self {
                    clip,
                    object_ids,
                    ..Self::FREE
                });
            }
        }
        clips.push(Self {
            clip: Clip::Soft,
            object_ids: true,
            object_bleed: true,
            ..Self::FREE
        });
        for (clip, object_ids) in [(Clip::None, false), (Clip::Soft, true)] {
            clips.push(Self {
                clip,
                object_ids,
                object_bleed: object_ids,
                object_relief: true,
                ..Self::FREE
            });
        }
        let mut v = Vec::new();
        for c in clips {
            for (impasto, canvas) in [(false, false), (true, false), (false, true), (true, true)] {
                for curve in [false, true] {
                    for stroke_id in [false, true] {
                        for brushes in [false, true] {
                            v.push(Self {
                                impasto,
                                canvas,
                                curve,
                                stroke_id,
                                brushes,
                                ..c
                            });
                        }
                    }
                }
            }
        }
        v
    }
}

/// What the surface anchor adds to Generate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SurfaceVariant {
    /// Fade strokes over a band of rank (the `lod_fade` effect).
    pub fade: bool,
}

impl GenerateVariant {
    /// The variant a frame with these effects and knobs needs.
    pub fn of(e: &Effects, a: &Accuracy) -> Self {
        let direction = match e.direction_read() {
            DirectionSource::Fixed => DirectionRead::Fixed,
            DirectionSource::Image => DirectionRead::Image {
                tensor: a.direction_sampling == DirectionSampling::Tensor,
            },
            _ => DirectionRead::Texture(a.direction_sampling),
        };
        Self {
            direction,
            depth_scale: e.depth_scale,
            color_jitter: e.color_variance,
            color_footprint: a.color_sampling == ColorSampling::Footprint,
            surface: None,
            split_strokes: false,
            depth_copy: false,
            object_ids: false,
            layers: false,
            curve: false,
            density: false,
            opacity: false,
            maps: false,
            object_layers: false,
        }
    }

    /// The variant of a frame of `s` (its anchor and its own style included).
    pub fn of_settings(s: &crate::settings::RenderSettings) -> Self {
        Self {
            surface: (s.anchor == Anchor::Surface).then_some(SurfaceVariant {
                fade: s.effects.lod_fade,
            }),
            ..Self::of(&s.effects, &s.accuracy)
        }
        .with_styles(&[crate::frame::types::ObjectStyle::of(&s.style, s.cell)])
    }

    /// The variant of a frame of `objects` objects: object ids where there are several.
    pub fn with_objects(self, objects: usize) -> Self {
        Self {
            object_ids: objects > 1,
            ..self
        }
    }

    /// Whether it binds the G-buffer's depth (for the depth scale, or the seeds' visibility).
    pub fn reads_depth(&self) -> bool {
        self.depth_scale || self.surface.is_some()
    }

    /// The variant of the default settings, which the benchmark's extra passes are built for.
    pub fn full() -> Self {
        Self::of(&Effects::default(), &Accuracy::default())
    }

    /// The `#if` names of `shaders/generate/` this variant keeps (and the parts it includes).
    pub fn defines(&self) -> Vec<&'static str> {
        let mut d = Vec::new();
        match self.direction {
            DirectionRead::Fixed => {}
            DirectionRead::Texture(s) => {
                d.push("DIRECTION_TEXTURE");
                match s {
                    DirectionSampling::Nearest => {}
                    DirectionSampling::Bilinear => d.push("SAMPLE_BILINEAR"),
                    DirectionSampling::Tensor => d.push("SAMPLE_TENSOR"),
                }
            }
            DirectionRead::Image { tensor } => {
                d.push("DIRECTION_IMAGE");
                if tensor {
                    d.push("SAMPLE_TENSOR");
                }
            }
        }
        if self.depth_scale {
            d.push("DEPTH_SCALE");
        }
        if self.color_jitter {
            d.push("COLOR_JITTER");
        }
        if self.color_footprint {
            d.push("COLOR_FOOTPRINT");
        }
        if self.reads_depth() {
            d.push("DEPTH_TEXTURE");
        }
        if let Some(sv) = self.surface {
            d.push("SURFACE");
            if sv.fade {
                d.push("LOD_FADE");
            }
        }
        if self.split_strokes {
            d.push("SPLIT_STROKES");
        }
        if self.depth_copy && self.reads_depth() {
            d.push("DEPTH_COPY");
        }
        if self.object_ids {
            d.push("OBJECT_ID");
        }
        if self.layers {
            d.push("LAYERS");
        }
        if self.curve {
            d.push("CURVE");
        }
        if self.density {
            d.push("DENSITY");
        }
        if self.object_layers && self.layers && self.surface.is_none() {
            d.push("OBJECT_LAYERS");
        }
        if self.opacity {
            d.push("OPACITY");
        }
        if self.maps {
            d.push("MAPS");
        }
        d
    }

    /// The variant of a frame whose own style is `own` and whose objects' are `objects`
    /// (read with object ids), `painted` where a mesh of it has painted maps: density,
    /// opacity and map code only where a style or a mesh it reads asks for it.
    pub fn with_frame_styles(
        self,
        own: &crate::frame::types::ObjectStyle,
        objects: &[crate::frame::types::ObjectStyle],
        painted: bool,
    ) -> Self {
        let styles = if self.object_ids {
            objects
        } else {
            std::slice::from_ref(own)
        };
        let v = self.with_styles(styles);
        Self {
            maps: painted,
            // The screen anchor tests each cell's painted density.
            density: v.density || (painted && self.surface.is_none()),
            ..v
        }
    }

    /// The variant of a frame whose styles (the frame's own, or each object's with object
    /// ids) are `styles`: density and opacity code only where a style asks for it.
    pub fn with_styles(self, styles: &[crate::frame::types::ObjectStyle]) -> Self {
        let first = styles.first().map_or(0, |s| s.layers);
        Self {
            density: self.surface.is_none() && styles.iter().any(|s| s.density != 1.0),
            opacity: styles.iter().any(|s| s.opacity != 1.0),
            object_layers: self.layers
                && self.surface.is_none()
                && self.object_ids
                && styles.iter().any(|s| s.layers != first),
            ..self
        }
    }

    /// Every variant of both anchors, each with one and two stroke bindings, for validation.
    pub fn every() -> Vec<Self> {
        let mut v = Self::all();
        for screen in Self::all() {
            for fade in [false, true] {
                v.push(Self {
                    surface: Some(SurfaceVariant { fade }),
                    ..screen
                });
            }
        }
        let split: Vec<Self> = v
            .iter()
            .map(|x| Self {
                split_strokes: true,
                ..*x
            })
            .collect();
        let copy: Vec<Self> = v
            .iter()
            .filter(|x| x.reads_depth())
            .map(|x| Self {
                depth_copy: true,
                ..*x
            })
            .collect();
        let objects: Vec<Self> = v
            .iter()
            .map(|x| Self {
                object_ids: true,
                ..*x
            })
            .collect();
        // Layers: both anchors; objects of their own layers on the screen's.
        let mut layers: Vec<Self> = v.iter().map(|x| Self { layers: true, ..*x }).collect();
        let own_layers: Vec<Self> = (layers.iter())
            .filter(|x| x.surface.is_none() && !x.split_strokes)
            .map(|x| Self {
                object_ids: true,
                object_layers: true,
                ..*x
            })
            .collect();
        layers.extend(own_layers);
        // Styles: density (the screen anchor's) and opacity, with and without ids and layers.
        let styled: Vec<Self> = v
            .iter()
            .filter(|x| !x.split_strokes && !x.depth_copy)
            .flat_map(|x| {
                [(true, false), (false, true), (true, true)].map(|(density, opacity)| Self {
                    density: density && x.surface.is_none(),
                    opacity,
                    object_ids: opacity,
                    layers: density,
                    // Maps: with the density test (on the screen anchor, which tests each
                    // cell's painted density by it).
                    maps: density,
                    ..*x
                })
            })
            .collect();
        v.extend(split);
        v.extend(copy);
        // Curves: every direction read, both anchors (one per base variant).
        let curves: Vec<Self> = v.iter().map(|x| Self { curve: true, ..*x }).collect();
        v.extend(objects);
        v.extend(layers);
        v.extend(curves);
        v.extend(styled);
        v
    }

    /// Every screen-anchor variant, for validation and the GPU-against-CPU tests.
    pub fn all() -> Vec<Self> {
        let mut reads = vec![DirectionRead::Fixed];
        for s in [
            DirectionSampling::Nearest,
            DirectionSampling::Bilinear,
            DirectionSampling::Tensor,
        ] {
            reads.push(DirectionRead::Texture(s));
        }
        reads.push(DirectionRead::Image { tensor: false });
        reads.push(DirectionRead::Image { tensor: true });
        let mut v = Vec::new();
        for direction in reads {
            for bits in 0..8u32 {
                v.push(Self {
                    direction,
                    depth_scale: bits & 1 != 0,
                    color_jitter: bits & 2 != 0,
                    color_footprint: bits & 4 != 0,
                    surface: None,
                    split_strokes: false,
                    depth_copy: false,
                    object_ids: false,
                    layers: false,
                    curve: false,
                    density: false,
                    opacity: false,
                    maps: false,
                    object_layers: false,
                });
            }
        }
        v
    }

    /// Whether it binds the G-buffer's direction attachment.
    pub fn reads_direction_texture(&self) -> bool {
        matches!(self.direction, DirectionRead::Texture(_))
    }
}
