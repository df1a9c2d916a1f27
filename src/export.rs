//! Stroke export: every stroke a frame drew, in paint order, as data ([`StrokeExport::to_json`],
//! schema in docs/STROKES.md) or as vectors ([`StrokeExport::to_svg`]) for a vector program or a
//! pen plotter. Read off the frame's own instance buffer ([`crate::Readback::strokes`]), so the
//! export is what the GPU painted: the same strokes, order, sizes and colours.

use anyhow::{Result, bail};
use serde::Serialize;

use crate::render::FrameOutput;

/// The schema name and version written into every JSON export.
pub const SCHEMA: &str = "painterly.strokes/1";

/// One drawn stroke, as exported.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ExportedStroke {
    /// Paint order: 0 is painted first, under every later stroke.
    pub order: u32,
    /// The stroke's id: its grid cell (screen anchor) or its seed (surface anchor; stable from
    /// frame to frame while the seed stays on screen). Every random attribute derives from it.
    pub id: u32,
    /// The object it paints (1-based, the frame's object order), 0 where unknown.
    pub object: u32,
    /// Its layer (0 the coarsest; always 0 in a frame of one layer).
    pub layer: u32,
    /// Centre in pixels of the frame, x right, y down.
    pub center: [f32; 2],
    /// Angle of its long axis in degrees, counter-clockwise from +x with y up (on the page:
    /// clockwise with y down).
    pub angle_deg: f32,
    /// Full length in pixels.
    pub length: f32,
    /// Full width in pixels.
    pub width: f32,
    /// Colour, 0..1 per channel, display-referred as the PNG's bytes are.
    pub color: [f32; 3],
    /// Opacity, 0..1 (the brush mask scales it across the stroke).
    pub opacity: f32,
    /// Linear view depth of the surface under its centre (0 when the depth scale is off).
    pub depth: f32,
    /// The brush it was painted with (its object's style's: `bristle`, `flat`, `splatter` or
    /// a file's path).
    pub brush: String,
    /// A curve stroke's control points in pixels, in order along it (absent for a dab).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub points: Option<Vec<[f32; 2]>>,
}

/// The style an object's strokes were made with, as Generate and paint read it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ExportedStyle {
    /// The object (1-based, as [`ExportedStroke::object`]).
    pub object: u32,
    /// Its brush.
    pub brush: String,
    /// Stroke length in pixels at the reference depth (`brush.size` cells).
    pub length_px: f32,
    /// Width over length (`brush.width`).
    pub width_ratio: f32,
    /// Strokes per unit area over the default (`strokes.density`).
    pub density: f32,
    /// Opacity (`brush.opacity`).
    pub opacity: f32,
    /// Relative size variance.
    pub size_variance: f32,
    /// Angle variance in degrees.
    pub angle_variance_deg: f32,
    /// Per-channel colour variance.
    pub color_variance: f32,
}

/// Every stroke of one frame.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StrokeExport {
    /// [`SCHEMA`].
    pub schema: &'static str,
    /// Frame width in pixels.
    pub width: u32,
    /// Frame height in pixels.
    pub height: u32,
    /// The background colour, 0..1, display-referred.
    pub background: [f32; 3],
    /// Each object's style, in object order: a stroke's is `styles[object - 1]`.
    pub styles: Vec<ExportedStyle>,
    /// Strokes drawn (the length of `strokes`).
    pub count: usize,
    /// The strokes in paint order.
    pub strokes: Vec<ExportedStroke>,
}

/// Id ranges, each `(first id, owner)`.
type Ranges = Vec<(u32, u32)>;

/// The id ranges' owners: `(first id, value)` sorted by first id; an id belongs to the last
/// range that starts at or before it.
fn owner(ranges: &[(u32, u32)], id: u32) -> Option<u32> {
    let i = ranges.partition_point(|(first, _)| *first <= id);
    i.checked_sub(1).map(|i| ranges[i].1)
}

impl StrokeExport {
    /// The strokes of a frame rendered with [`crate::Readback::strokes`] (and, for the screen
    /// anchor with several objects, [`crate::Readback::gbuffer`], whose object ids name each
    /// stroke's object at its centre).
    pub fn of_frame(frame: &FrameOutput, background: glam::Vec3) -> Result<Self> {
        let Some(strokes) = &frame.strokes else {
            bail!(
                "the frame's strokes were not read back (Readback::strokes), or it was drawn by the vertex pipeline"
            );
        };
        let l = &frame.layout;
        let per_curve = l.curve_points as usize;
        let objects = frame.styles.len().max(1);
        // Surface anchor: each dispatch (layer-major over the objects) owns the ids from its
        // base; the screen anchor's layers own theirs.
        let (objects_of, layers_of): (Ranges, Ranges) = if frame.surface.is_empty() {
            let layers = frame.layers.iter().map(|p| (p.id_base, p.index)).collect();
            (Vec::new(), layers)
        } else {
            let mut by_id: Vec<(u32, usize)> = (frame.surface.iter().enumerate())
                .map(|(d, p)| (p.id_base, d))
                .collect();
            by_id.sort();
            let o = by_id
                .iter()
                .map(|&(b, d)| (b, frame.surface[d].object))
                .collect();
            let k = by_id
                .iter()
                .map(|&(b, d)| (b, (d / objects) as u32))
                .collect();
            (o, k)
        };
        let gbuffer_object = |c: [f32; 2]| -> Option<u32> {
            let g = frame.gbuffer.as_ref().filter(|g| !g.object.is_empty())?;
            let (x, y) = (c[0].floor() as i64, c[1].floor() as i64);
            let inside = (0..g.width as i64).contains(&x) && (0..g.height as i64).contains(&y);
            inside.then(|| g.object[(y as u64 * g.width as u64 + x as u64) as usize])
        };
        let brush_of = |object: u32| {
            let layer = frame.styles.get(object.wrapping_sub(1) as usize);
            let b = layer.map_or(0, |st| st.brush as usize);
            frame.brushes.get(b).map_or_else(String::new, |k| k.name())
        };
        let styles = (frame.styles.iter().enumerate())
            .map(|(i, st)| ExportedStyle {
                object: i as u32 + 1,
                brush: brush_of(i as u32 + 1),
                length_px: st.length_px,
                width_ratio: st.width_ratio,
                density: st.density,
                opacity: st.opacity,
                size_variance: st.size_var,
                angle_variance_deg: st.angle_var.to_degrees(),
                color_variance: st.color_var,
            })
            .collect();
        let strokes = strokes
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let [r, g, b, a] = s.color.to_le_bytes().map(|v| v as f32 / 255.0);
                let object = match owner(&objects_of, s.id) {
                    Some(o) => o,
                    None if objects == 1 => 1,
                    None => gbuffer_object(s.center).unwrap_or(0),
                };
                let points = frame
                    .curves
                    .as_ref()
                    .filter(|_| per_curve > 0)
                    .map(|c| c[i * per_curve..(i + 1) * per_curve].to_vec());
                ExportedStroke {
                    order: i as u32,
                    id: s.id,
                    object,
                    layer: owner(&layers_of, s.id).unwrap_or(0),
                    center: s.center,
                    angle_deg: s.angle.to_degrees(),
                    length: 2.0 * s.half_size[0],
                    width: 2.0 * s.half_size[1],
                    color: [r, g, b],
                    opacity: a,
                    depth: s.depth,
                    brush: brush_of(object),
                    points,
                }
            })
            .collect::<Vec<_>>();
        Ok(Self {
            schema: SCHEMA,
            width: frame.layout.width,
            height: frame.layout.height,
            background: background.to_array(),
            styles,
            count: strokes.len(),
            strokes,
        })
    }

    /// The export as JSON (docs/STROKES.md): the frame's fields, then one stroke per line.
    pub fn to_json(&self) -> String {
        let mut t = format!(
            "{{\n  \"schema\": {},\n  \"width\": {},\n  \"height\": {},\n  \"background\": {},\n  \"styles\": [",
            compact(self.schema),
            self.width,
            self.height,
            compact(&self.background),
        );
        for (i, s) in self.styles.iter().enumerate() {
            t += if i == 0 { "\n    " } else { ",\n    " };
            t += &compact(s);
        }
        t += &format!("\n  ],\n  \"count\": {},\n  \"strokes\": [", self.count);
        for (i, s) in self.strokes.iter().enumerate() {
            t += if i == 0 { "\n    " } else { ",\n    " };
            t += &compact(s);
        }
        t + "\n  ]\n}\n"
    }

    /// The export as SVG, sized in pixels of the frame: the background, then each stroke in
    /// paint order in its colour and opacity, a dab as the ellipse inscribed in its quad
    /// (rotated to its angle), a curve as a round-capped path of its width through its
    /// control points.
    pub fn to_svg(&self) -> String {
        use std::fmt::Write as _;
        let rgb = |c: [f32; 3]| {
            let [r, g, b] = c.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8);
            format!("#{r:02x}{g:02x}{b:02x}")
        };
        let (w, h) = (self.width, self.height);
        let mut svg = format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
             viewBox=\"0 0 {w} {h}\">\n<!-- {} strokes by painterly, {SCHEMA} -->\n\
             <rect width=\"{w}\" height=\"{h}\" fill=\"{}\"/>\n",
            self.count,
            rgb(self.background)
        );
        for s in &self.strokes {
            let (fill, opacity) = (rgb(s.color), s.opacity);
            match &s.points {
                Some(points) => {
                    let mut d = String::new();
                    for (k, [x, y]) in points.iter().enumerate() {
                        let _ = write!(d, "{}{x:.2} {y:.2}", if k == 0 { "M" } else { " L" });
                    }
                    let _ = writeln!(
                        svg,
                        "<path d=\"{d}\" fill=\"none\" stroke=\"{fill}\" stroke-opacity=\"{opacity:.3}\" \
                         stroke-width=\"{:.2}\" stroke-linecap=\"round\" stroke-linejoin=\"round\"/>",
                        s.width
                    );
                }
                None => {
                    let [x, y] = s.center;
                    let _ = writeln!(
                        svg,
                        "<ellipse cx=\"{x:.2}\" cy=\"{y:.2}\" rx=\"{:.2}\" ry=\"{:.2}\" \
                         transform=\"rotate({:.2} {x:.2} {y:.2})\" fill=\"{fill}\" fill-opacity=\"{opacity:.3}\"/>",
                        0.5 * s.length,
                        0.5 * s.width,
                        -s.angle_deg
                    );
                }
            }
        }
        svg + "</svg>\n"
    }
}

/// One value as compact JSON, for the line-per-stroke layout.
fn compact<T: Serialize + ?Sized>(v: &T) -> String {
    serde_json::to_string(v).expect("plain data serialises")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_id_belongs_to_the_range_that_starts_at_or_before_it() {
        let r = [(0, 1), (100, 2), (250, 3)];
        assert_eq!(owner(&r, 0), Some(1));
        assert_eq!(owner(&r, 99), Some(1));
        assert_eq!(owner(&r, 100), Some(2));
        assert_eq!(owner(&r, 9999), Some(3));
        assert_eq!(owner(&[], 5), None);
        assert_eq!(owner(&[(10, 7)], 5), None);
    }
}
