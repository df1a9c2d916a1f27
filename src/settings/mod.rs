//! How a frame is drawn: every parameter of a frame, the effects it simulates and the scene
//! files that set them.

pub mod effects;
pub mod params;
pub mod scene_file;
pub mod style;

use glam::Vec3;

use crate::scene::brush::BrushKind;
use crate::settings::effects::{Accuracy, Effects};

/// Gooch et al. 1998 warm-cool palette and the highlight.
#[derive(Clone, Debug, PartialEq)]
pub struct Gooch {
    /// Strength of the blue in the cool colour (`k_blue = (0, 0, b)`).
    pub k_blue: f32,
    /// Strength of the yellow in the warm colour (`k_yellow = (y, y, 0)`).
    pub k_yellow: f32,
    /// Share of the object colour in the cool colour.
    pub alpha: f32,
    /// Share of the object colour in the warm colour.
    pub beta: f32,
    /// The object's diffuse colour `kd`.
    pub object_color: Vec3,
    /// Highlight strength (0 turns it off) and Blinn-Phong exponent.
    pub highlight: f32,
    /// Blinn-Phong exponent of the highlight.
    pub shininess: f32,
}

impl Default for Gooch {
    /// The scalar values of [`params::PARAMS`] (b, y, alpha, beta as in the Gooch paper's
    /// figures) and a muted brick-red object.
    fn default() -> Self {
        RenderSettings::default().gooch
    }
}

impl Gooch {
    /// The cool colour `k_blue + alpha * kd`.
    pub fn cool(&self) -> Vec3 {
        Vec3::new(0.0, 0.0, self.k_blue) + self.alpha * self.object_color
    }
    /// The warm colour `k_yellow + beta * kd`.
    pub fn warm(&self) -> Vec3 {
        Vec3::new(self.k_yellow, self.k_yellow, 0.0) + self.beta * self.object_color
    }
}

/// How strokes are sized, oriented and coloured.
#[derive(Clone, Debug, PartialEq)]
pub struct StrokeStyle {
    /// Stroke length in grid cells at the reference depth.
    pub length: f32,
    /// Stroke width as a fraction of its length.
    pub width_ratio: f32,
    /// Relative size variance (the seed's ±delta/3 is 1/3).
    pub size_variance: f32,
    /// Angle variance in degrees (seed: 15).
    pub angle_variance_deg: f32,
    /// Per-channel colour variance (seed: 0.05).
    pub color_variance: f32,
    /// Angle where the direction is not trusted, degrees, counter-clockwise (seed: -30).
    pub fallback_angle_deg: f32,
    /// Confidence below which the fallback angle is used.
    pub confidence_min: f32,
    /// Depth scale `clamp((depth_ref / z)^gamma, min, max)`.
    pub depth_gamma: f32,
    /// Smallest depth scale.
    pub depth_scale_min: f32,
    /// Largest depth scale.
    pub depth_scale_max: f32,
    /// Strokes per unit area over the default (0: no stroke is born; up to 4 on the surface
    /// anchor; the screen anchor's grid holds one candidate per cell, so above 1 it paints
    /// every cell).
    pub density: f32,
    /// Each stroke's opacity (1: as the brush is).
    pub opacity: f32,
    /// How far strokes paint past their object's silhouette: 0 clipped to its coverage in the
    /// paint pass, 1 free (no clip code at all), between a soft falloff over `bleed / (1 -
    /// bleed)` stroke half-widths. Objects whose styles differ in it take the paint pass's
    /// per-object clip ([`RenderSettings::frame_bleed`]).
    pub bleed: f32,
    /// Impasto: how strongly the brush's relief is lit (with the impasto effect on). Objects
    /// whose styles differ in it scale their strokes' heights by their own, and the relief
    /// pass lights them at 1 ([`RenderSettings::frame_relief`]).
    pub relief: f32,
    /// The brush of an object's or material's style (`brush.kind` in a style); `None` paints
    /// with the frame's, [`RenderSettings::brush`]. A frame whose objects' brushes differ
    /// binds them as one texture array (the paint pass's BRUSHES variant).
    pub brush: Option<BrushKind>,
    /// The coarse-to-fine layers of an object's or material's style (`strokes.layers` in a
    /// style); `None` paints the frame's, [`RenderSettings::layers`]. An object of fewer layers
    /// than the frame's keeps to the coarsest ones ([`RenderSettings::frame_layers`]).
    pub layers: Option<u32>,
}

impl Default for StrokeStyle {
    /// The values of [`params::PARAMS`].
    fn default() -> Self {
        RenderSettings::default().style
    }
}

/// A stroke's shape.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[cfg_attr(feature = "app", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum StrokeShape {
    /// A straight brush quad.
    #[default]
    Dab,
    /// A ribbon of `brush.max_segments` segments traced from the stroke's centre along the
    /// direction field both ways (Hertzmann's spline strokes), until the colour departs from
    /// the stroke's, the length reaches `brush.curve_length` strokes, or the trace leaves the
    /// object or the trusted field.
    Curve,
}

/// How strokes are made.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "app", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum Pipeline {
    /// Generated, culled, aligned and compacted by compute shaders; one indirect instanced draw.
    Compute,
    /// The seed project's approach: a CPU-built grid of quads coloured in the vertex shader.
    Vertex,
}

/// Every parameter of one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderSettings {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Seed of every random stroke attribute.
    pub seed: u32,
    /// Grid cell edge in pixels: one candidate stroke per cell.
    pub cell: u32,
    /// Stroke size, orientation and colour (and how far strokes bleed past their object).
    pub style: StrokeStyle,
    /// Dab or curve.
    pub shape: StrokeShape,
    /// Curve: segments of a ribbon.
    pub max_segments: u32,
    /// Curve: how far, in pixels, a ribbon may depart from its trace: a point of the trace
    /// within this of the chord between the points drawn around it is not drawn (0: every
    /// point), so a nearly straight trace is a ribbon of few segments.
    pub curve_tolerance: f32,
    /// Curve: a trace stops where the image differs from the stroke's colour by more than this
    /// (largest channel).
    pub curve_threshold: f32,
    /// Curve: a trace's longest length, in stroke lengths.
    pub curve_length: f32,
    /// Coarse-to-fine layers (1: a single layer).
    pub layers: u32,
    /// A finer layer's cell is painted where the colour mips at its stroke scale and the
    /// coarser layer's differ by at least this (largest channel difference).
    pub layer_threshold: f32,
    /// Each layer's stroke size and cell over the coarser layer's.
    pub layer_scale: f32,
    /// Canvas: side of the weave texture in pixels (the frame repeats it).
    pub canvas_size: u32,
    /// Canvas: how much the weave thins and darkens the paint.
    pub canvas_strength: f32,
    /// The Gooch palette.
    pub gooch: Gooch,
    /// Direction towards the light in view space (x right, y up, z towards the viewer).
    pub light_dir: Vec3,
    /// Background colour (0..1 per channel).
    pub background: Vec3,
    /// The brush mask.
    pub brush: BrushKind,
    /// Cap on the instance buffer below the device's limit.
    pub max_strokes: Option<u32>,
    /// Compute or vertex pipeline.
    pub pipeline: Pipeline,
    /// Screen-grid or surface-seed stroke candidates (compute pipeline).
    pub anchor: effects::Anchor,
    /// Surface anchor: seeds per mesh (the densest view a frame can ask for needs this many).
    pub seeds: u32,
    /// Surface anchor: share of the rank threshold over which a stroke fades in.
    pub fade_band: f32,
    /// Surface anchor: relative depth difference under which a seed counts as on the visible
    /// surface (plus the surface's depth slope over a pixel).
    pub depth_tolerance: f32,
    /// Which effects the frame simulates; an effect that is off costs nothing.
    pub effects: Effects,
    /// The accuracy knobs.
    pub accuracy: Accuracy,
}

impl Default for RenderSettings {
    /// Every scalar from its row in [`params::PARAMS`]; the colours, light, brush and
    /// pipeline as written here.
    fn default() -> Self {
        let mut s = Self {
            width: 0,
            height: 0,
            seed: 0,
            cell: 0,
            shape: StrokeShape::Dab,
            max_segments: 0,
            curve_tolerance: 0.0,
            curve_threshold: 0.0,
            curve_length: 0.0,
            layers: 0,
            layer_threshold: 0.0,
            layer_scale: 0.0,
            canvas_size: 0,
            canvas_strength: 0.0,
            style: StrokeStyle {
                length: 0.0,
                width_ratio: 0.0,
                size_variance: 0.0,
                angle_variance_deg: 0.0,
                color_variance: 0.0,
                fallback_angle_deg: 0.0,
                confidence_min: 0.0,
                depth_gamma: 0.0,
                depth_scale_min: 0.0,
                depth_scale_max: 0.0,
                density: 0.0,
                opacity: 0.0,
                bleed: 0.0,
                relief: 0.0,
                brush: None,
                layers: None,
            },
            gooch: Gooch {
                k_blue: 0.0,
                k_yellow: 0.0,
                alpha: 0.0,
                beta: 0.0,
                object_color: Vec3::new(0.75, 0.3, 0.2),
                highlight: 0.0,
                shininess: 0.0,
            },
            light_dir: Vec3::new(-0.4, 0.7, 0.6),
            background: Vec3::new(0.93, 0.91, 0.86),
            brush: BrushKind::Bristle,
            max_strokes: None,
            pipeline: Pipeline::Compute,
            anchor: effects::Anchor::Surface,
            seeds: 0,
            fade_band: 0.0,
            depth_tolerance: 0.0,
            effects: Effects::default(),
            accuracy: Accuracy::default(),
        };
        for p in params::PARAMS {
            p.set(&mut s, p.default)
                .expect("every default lies in its range (a unit test checks)");
        }
        s
    }
}

impl RenderSettings {
    /// The style a frame's own uniform carries, for a frame whose objects have `objects` as
    /// their own styles (`None`: these settings'): a lone object's, else these settings'. (A
    /// frame of several objects reads each one's from the styles buffer.)
    pub fn frame_style<'a>(&'a self, objects: &[Option<&'a StrokeStyle>]) -> &'a StrokeStyle {
        match objects {
            [Some(own)] => own,
            _ => &self.style,
        }
    }

    /// The bleed every object of a frame whose own styles are `objects` shares (a frame of
    /// none: the settings'), or `None` where the objects' bleeds differ (the paint pass then
    /// reads each object's from the styles buffer).
    pub fn frame_bleed(&self, objects: &[Option<&StrokeStyle>]) -> Option<f32> {
        let bleed = |o: &Option<&StrokeStyle>| o.unwrap_or(&self.style).bleed;
        let first = objects.first().map_or(self.style.bleed, bleed);
        objects.iter().all(|o| bleed(o) == first).then_some(first)
    }

    /// The relief every object of a frame whose own styles are `objects` shares (a frame of
    /// none: the settings'), or `None` where the objects' reliefs differ (the paint pass then
    /// scales each stroke's height by its object's, from the styles buffer).
    pub fn frame_relief(&self, objects: &[Option<&StrokeStyle>]) -> Option<f32> {
        let relief = |o: &Option<&StrokeStyle>| o.unwrap_or(&self.style).relief;
        let first = objects.first().map_or(self.style.relief, relief);
        objects.iter().all(|o| relief(o) == first).then_some(first)
    }

    /// The coarse-to-fine layers of a frame whose objects' own styles are `objects`: the
    /// most any of them paints (its style's, else the settings'; the settings' for a frame of
    /// none). Layer `k`'s grid and stroke size do not depend on how many layers there are, so
    /// an object of `n` layers paints the first `n` as a frame of `n` would.
    pub fn frame_layers(&self, objects: &[Option<&StrokeStyle>]) -> u32 {
        let own = |o: &Option<&StrokeStyle>| o.and_then(|o| o.layers).unwrap_or(self.layers);
        objects.iter().map(own).max().unwrap_or(self.layers)
    }

    /// The brushes a frame of objects whose own styles are `objects` paints with, each once
    /// in the order the objects first use them (the frame's [`RenderSettings::brush`] for an
    /// object whose style names none, and for a frame of no objects), and each object's
    /// index into them: the paint pass's texture layers ([`crate::frame::types::ObjectStyle`]'s
    /// `brush`).
    pub fn frame_brushes(&self, objects: &[Option<&StrokeStyle>]) -> (Vec<BrushKind>, Vec<u32>) {
        let mut brushes: Vec<BrushKind> = Vec::new();
        let layers = objects
            .iter()
            .map(|o| {
                let b = o.and_then(|o| o.brush.as_ref()).unwrap_or(&self.brush);
                match brushes.iter().position(|k| k == b) {
                    Some(i) => i as u32,
                    None => {
                        brushes.push(b.clone());
                        brushes.len() as u32 - 1
                    }
                }
            })
            .collect();
        if brushes.is_empty() {
            brushes.push(self.brush.clone());
        }
        (brushes, layers)
    }

    /// Range checks of every value, naming its scene-file key and command-line option.
    pub fn check(&self) -> anyhow::Result<()> {
        use anyhow::bail;
        let within = |key: &str, v: f32, lo: f32, hi: f32| -> anyhow::Result<()> {
            if !(v.is_finite() && v >= lo && v <= hi) {
                bail!("{key} must be within {lo}..={hi} (got {v})");
            }
            Ok(())
        };
        for p in params::PARAMS {
            p.check(self)?;
        }
        let st = &self.style;
        within(
            "strokes.depth_scale_max",
            st.depth_scale_max,
            st.depth_scale_min,
            100.0,
        )?;
        let g = &self.gooch;
        for (key, v) in [
            ("gooch.object_color (--object-color)", g.object_color),
            ("image.background (--background)", self.background),
        ] {
            if !(v.is_finite() && v.min_element() >= 0.0 && v.max_element() <= 1.0) {
                bail!("{key} must be three numbers within 0..=1 (got {v})");
            }
        }
        if !self.light_dir.is_finite() || self.light_dir.length_squared() == 0.0 {
            bail!(
                "light.direction (--light) must be a finite, non-zero vector (got {})",
                self.light_dir
            );
        }
        let a = &self.accuracy;
        if a.tensor_radius > crate::settings::effects::MAX_TENSOR_RADIUS {
            bail!(
                "accuracy.tensor_radius (--tensor-radius) must be within 0..={} (got {})",
                crate::settings::effects::MAX_TENSOR_RADIUS,
                a.tensor_radius
            );
        }
        if a.color_samples == 0 || a.color_samples > crate::settings::effects::MAX_COLOR_SAMPLES {
            bail!(
                "accuracy.color_samples (--color-samples) must be within 1..={} (got {})",
                crate::settings::effects::MAX_COLOR_SAMPLES,
                a.color_samples
            );
        }
        Ok(())
    }
}
