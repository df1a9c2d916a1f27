//! A frame as an OpenRaster file (`render --ora FILE.ora`), the layered format Krita, GIMP and
//! MyPaint open, so a painter can go on working on the painting: a zip whose first entry is
//! the uncompressed `mimetype` (`image/openraster`), then `stack.xml` (the layers, top first),
//! each layer a PNG under `data/`, the flattened picture as `mergedimage.png` and a thumbnail
//! of at most 256 pixels a side under `Thumbnails/`.
//!
//! The layers, bottom to top: `background` (the frame's background colour, opaque),
//! `underpainting` (the Gooch shading where the objects cover, its alpha their coverage; left
//! out where the underpainting effect is off) and `strokes` (the stroke-layer pass's strokes
//! over transparency, [`crate::Readback::stroke_layer`], turned from premultiplied to
//! straight alpha), or for a coarse-to-fine frame (`strokes.layers` above 1, on a device with
//! `INDIRECT_FIRST_INSTANCE`) one such layer per stroke layer, `strokes 1` (the coarsest) up. Composited with normal (source-over) blending in the PNG's own colour
//! values they give the PNG's picture, as the paint pass blends in those values too.
//!
//! Writing needs the `ora` feature (the zip container).

use std::io::Write as _;
use std::path::Path;

use anyhow::{Context, Result, bail};

use crate::render::FrameOutput;

/// Refuses a frame of `settings` whose painting an OpenRaster file cannot hold as its layers:
/// the vertex pipeline's (its quads are drawn over the underpainting only, never stored) and
/// impasto's (its relief lights the strokes and the underpainting together).
pub fn check(settings: &crate::RenderSettings) -> Result<()> {
    if settings.pipeline == crate::settings::Pipeline::Vertex {
        bail!(
            "an OpenRaster file paints the compute pipeline's strokes as a layer; the vertex \
             pipeline's quads are drawn over the underpainting only (drop --pipeline vertex)"
        );
    }
    if settings.effects.impasto {
        bail!(
            "an OpenRaster file cannot hold impasto: its relief lights the whole painting, \
             strokes and underpainting together (turn the impasto effect off)"
        );
    }
    Ok(())
}

/// The layers of `frame` (as [`layers`] makes them, in a group per object as [`by_object`]
/// splits them under `names`) written to `path` with its picture as the merged image;
/// returns the layers' names and the mean difference (8-bit levels) of their composite from
/// the picture.
pub fn write_frame(
    frame: &FrameOutput,
    settings: &crate::RenderSettings,
    names: &[String],
    path: &Path,
) -> Result<(Vec<&'static str>, f64)> {
    let layers = layers(frame, settings.background, settings.effects.underpainting)?;
    let layers = by_object(frame, layers, names);
    write(&layers, &frame.image, path)?;
    let flat = composite(&layers);
    let diff = (flat.as_raw().iter().zip(frame.image.as_raw()))
        .enumerate()
        .filter(|(i, _)| i % 4 != 3)
        .map(|(_, (a, b))| a.abs_diff(*b) as f64)
        .sum::<f64>()
        / (3 * flat.width() * flat.height()) as f64;
    let mut names: Vec<&'static str> = layers.iter().map(|l| l.name).collect();
    names.dedup();
    Ok((names, diff))
}

/// The longest side of the thumbnail the format asks for.
pub const THUMBNAIL_SIDE: u32 = 256;

/// One layer of the file: its name, its group and its straight-alpha pixels.
pub struct OraLayer {
    /// Its name in `stack.xml`.
    pub name: &'static str,
    /// The group (a nested stack, one per object) it is in, by name; `None` at the top level.
    pub group: Option<String>,
    /// Its pixels, straight alpha, rows from the top.
    pub image: image::RgbaImage,
}

impl OraLayer {
    fn new(name: &'static str, image: image::RgbaImage) -> Self {
        Self {
            name,
            group: None,
            image,
        }
    }

    /// Its file in the archive: `data/NAME.png`, or `data/GROUP/NAME.png` in a group (the
    /// group's name kept to letters, digits, `-` and `_`, numbered by its place).
    fn src(&self, group_index: usize) -> String {
        match &self.group {
            None => format!("data/{}.png", self.name.replace(' ', "-")),
            Some(g) => {
                let safe: String = (g.chars())
                    .map(|c| {
                        if c.is_ascii_alphanumeric() || c == '-' {
                            c
                        } else {
                            '_'
                        }
                    })
                    .collect();
                format!(
                    "data/{group_index:02}-{safe}/{}.png",
                    self.name.replace(' ', "-")
                )
            }
        }
    }
}

/// `layers` (as [`layers`] makes them) split by object where the frame's strokes stay on their
/// own objects (bleed 0 everywhere, more than one object): the background, then a group per
/// object (`names[i]` for object i + 1) of its underpainting and its strokes, each masked to
/// the pixels of its object (the paint pass's hard clip draws a stroke only there, so the
/// groups composite to the same picture). Otherwise `layers` as they are.
pub fn by_object(frame: &FrameOutput, layers: Vec<OraLayer>, names: &[String]) -> Vec<OraLayer> {
    let Some(g) = frame.gbuffer.as_ref().filter(|g| !g.object.is_empty()) else {
        return layers;
    };
    let clipped = frame.styles.len() > 1 && frame.styles.iter().all(|s| s.bleed <= 0.0);
    if !clipped || names.len() < frame.styles.len() {
        return layers;
    }
    let mut out = Vec::new();
    let mut rest = Vec::new();
    for l in layers {
        if l.name == "background" {
            out.push(l);
        } else {
            rest.push(l);
        }
    }
    for (k, name) in names.iter().enumerate().take(frame.styles.len()) {
        let id = k as u32 + 1;
        for l in &rest {
            let mut image = l.image.clone();
            for (p, &o) in image.pixels_mut().zip(&g.object) {
                if o != id {
                    p.0 = [0, 0, 0, 0];
                }
            }
            out.push(OraLayer {
                name: l.name,
                group: Some(name.clone()),
                image,
            });
        }
    }
    out
}

/// The layers of `frame` (read back with the G-buffer, the picture and the stroke layer),
/// bottom first, over `background` (the frame's, 0..1 display values) with its
/// underpainting where `underpainting` says the frame drew one.
pub fn layers(
    frame: &FrameOutput,
    background: glam::Vec3,
    underpainting: bool,
) -> Result<Vec<OraLayer>> {
    let (w, h) = frame.image.dimensions();
    if frame.stroke_layers.is_empty() {
        bail!("the frame's stroke layer was not read back (Readback::stroke_layer)");
    }
    let g = (frame.gbuffer.as_ref())
        .context("the frame's G-buffer was not read back (Readback::gbuffer)")?;
    let sizes = frame.stroke_layers.iter().map(|s| s.dimensions());
    if sizes.chain([(g.width, g.height)]).any(|d| d != (w, h)) {
        bail!("the frame's picture, G-buffer and stroke layers differ in size");
    }
    let byte = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    let bg = [
        byte(background.x),
        byte(background.y),
        byte(background.z),
        255,
    ];
    let mut out = vec![OraLayer::new(
        "background",
        image::RgbaImage::from_pixel(w, h, image::Rgba(bg)),
    )];
    if underpainting {
        let mut under = image::RgbaImage::new(w, h);
        for (p, c) in under.pixels_mut().zip(&g.color) {
            // The G-buffer's colour is the underpainting's; its alpha the coverage.
            *p = image::Rgba([byte(c[0]), byte(c[1]), byte(c[2]), byte(c[3])]);
        }
        out.push(OraLayer::new("underpainting", under));
    }
    let several = frame.stroke_layers.len() > 1;
    for (k, strokes) in frame.stroke_layers.iter().enumerate() {
        let name = if several {
            STROKE_LAYER_NAMES[k.min(STROKE_LAYER_NAMES.len() - 1)]
        } else {
            "strokes"
        };
        out.push(OraLayer::new(name, straight_alpha(strokes)));
    }
    Ok(out)
}

/// The names of a layered frame's stroke layers, coarsest first (`strokes.layers` paints at
/// most [`crate::settings::params::MAX_LAYERS`]).
pub const STROKE_LAYER_NAMES: [&str; crate::settings::params::MAX_LAYERS as usize] =
    ["strokes 1", "strokes 2", "strokes 3", "strokes 4"];

/// A canvas premultiplied by its cover, in straight alpha (as the format stores it).
fn straight_alpha(premultiplied: &image::RgbaImage) -> image::RgbaImage {
    let mut straight = premultiplied.clone();
    for p in straight.pixels_mut() {
        let a = p.0[3];
        if a == 0 {
            p.0 = [0, 0, 0, 0];
            continue;
        }
        for c in &mut p.0[..3] {
            *c = ((*c as u32 * 255 + a as u32 / 2) / a as u32).min(255) as u8;
        }
    }
    straight
}

/// `layers` composited bottom to top with source-over blending of straight alpha, in their
/// 8-bit values: what a painting program shows of the file.
pub fn composite(layers: &[OraLayer]) -> image::RgbaImage {
    let (w, h) = layers[0].image.dimensions();
    let mut acc = vec![[0.0f32; 4]; (w * h) as usize];
    for l in layers {
        for (d, s) in acc.iter_mut().zip(l.image.pixels()) {
            let sa = s.0[3] as f32 / 255.0;
            let da = d[3];
            let oa = sa + da * (1.0 - sa);
            for (dc, &sc) in d[..3].iter_mut().zip(&s.0[..3]) {
                let sc = sc as f32 / 255.0;
                *dc = if oa > 0.0 {
                    (sc * sa + *dc * da * (1.0 - sa)) / oa
                } else {
                    0.0
                };
            }
            d[3] = oa;
        }
    }
    let px: Vec<u8> = acc
        .iter()
        .flat_map(|c| c.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8))
        .collect();
    image::RgbaImage::from_raw(w, h, px).expect("the layers' size")
}

/// Each layer's group number (its place among the groups, from 0) beside it.
fn group_indices(layers: &[OraLayer]) -> Vec<usize> {
    let mut seen: Vec<&str> = Vec::new();
    (layers.iter())
        .map(|l| match &l.group {
            Some(g) => match seen.iter().position(|s| s == g) {
                Some(i) => i,
                None => {
                    seen.push(g);
                    seen.len() - 1
                }
            },
            None => 0,
        })
        .collect()
}

/// `stack.xml` of `layers` (bottom first) at `w` x `h`: the top layer first, as the format
/// orders them, a group's layers in a nested stack of its name.
pub fn stack_xml(layers: &[OraLayer], w: u32, h: u32) -> String {
    let escape = |s: &str| {
        s.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
            .replace('"', "&quot;")
    };
    let mut xml = format!(
        "<?xml version='1.0' encoding='UTF-8'?>\n<image version=\"0.0.3\" w=\"{w}\" h=\"{h}\">\n <stack>\n"
    );
    let groups = group_indices(layers);
    let mut open: Option<&str> = None;
    for (l, &gi) in layers.iter().zip(&groups).rev() {
        if open != l.group.as_deref() {
            if open.is_some() {
                xml += "  </stack>\n";
            }
            if let Some(g) = &l.group {
                xml += &format!("  <stack name=\"{}\">\n", escape(g));
            }
            open = l.group.as_deref();
        }
        let indent = if l.group.is_some() { "   " } else { "  " };
        xml += &format!(
            "{indent}<layer name=\"{}\" src=\"{}\" x=\"0\" y=\"0\" opacity=\"1.0\" visibility=\"visible\" composite-op=\"svg:src-over\"/>\n",
            l.name,
            l.src(gi)
        );
    }
    if open.is_some() {
        xml += "  </stack>\n";
    }
    xml + " </stack>\n</image>\n"
}

fn png(img: &image::RgbaImage) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    img.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )
    .context("cannot encode a PNG layer")?;
    Ok(bytes)
}

/// Writes `layers` (bottom first) and `merged` (the flattened picture) to `path` as an
/// OpenRaster file, written beside it and renamed into place, so no half-written file is left
/// under its name.
pub fn write(layers: &[OraLayer], merged: &image::RgbaImage, path: &Path) -> Result<()> {
    let (w, h) = merged.dimensions();
    let scale = THUMBNAIL_SIDE as f32 / w.max(h) as f32;
    let thumbnail = if scale < 1.0 {
        image::imageops::thumbnail(
            merged,
            ((w as f32 * scale).round() as u32).max(1),
            ((h as f32 * scale).round() as u32).max(1),
        )
    } else {
        merged.clone()
    };
    let mut entries: Vec<(String, Vec<u8>)> = vec![
        ("mimetype".into(), b"image/openraster".to_vec()),
        ("stack.xml".into(), stack_xml(layers, w, h).into_bytes()),
    ];
    for (l, gi) in layers.iter().zip(group_indices(layers)) {
        entries.push((l.src(gi), png(&l.image)?));
    }
    entries.push(("mergedimage.png".into(), png(merged)?));
    entries.push(("Thumbnails/thumbnail.png".into(), png(&thumbnail)?));
    let partial = path.with_extension("ora.partial");
    let file = std::fs::File::create(&partial)
        .with_context(|| format!("cannot write {}", partial.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    // Every entry stored: the PNGs are compressed already, and `mimetype` must be stored.
    let stored =
        zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    for (name, bytes) in &entries {
        let what = || format!("cannot write {name} into {}", partial.display());
        zip.start_file(name.as_str(), stored).with_context(what)?;
        zip.write_all(bytes).with_context(what)?;
    }
    zip.finish()
        .with_context(|| format!("cannot finish {}", partial.display()))?;
    std::fs::rename(&partial, path)
        .with_context(|| format!("cannot move {} to {}", partial.display(), path.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_layers_composite_as_the_paint_blend_does() {
        // A stroke of colour 200 at half cover over an underpainting of 100: the paint blend
        // gives 200 * 0.5 + 100 * 0.5 = 150; its layer over transparency holds 100
        // premultiplied, 200 straight.
        let one = |c: [u8; 4]| image::RgbaImage::from_pixel(1, 1, image::Rgba(c));
        let layers = [
            OraLayer::new("background", one([10, 10, 10, 255])),
            OraLayer::new("underpainting", one([100, 100, 100, 255])),
            OraLayer::new("strokes", one([200, 200, 200, 128])),
        ];
        let c = composite(&layers);
        assert_eq!(c.get_pixel(0, 0).0, [150, 150, 150, 255]);
        let xml = stack_xml(&layers, 1, 1);
        let strokes = xml.find("name=\"strokes\"").unwrap();
        assert!(strokes < xml.find("name=\"background\"").unwrap(), "{xml}");
    }
}
