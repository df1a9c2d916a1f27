//! Every scalar parameter of a frame, one row each: its scene-file key, its command-line flag,
//! its default, its valid range and one line of doc. The rows are the only place these are
//! written: [`crate::settings::RenderSettings::default`], [`crate::settings::RenderSettings::check`], the scene
//! file's tables (`scene_file.rs`), the command line's options and help, and the viewer's
//! sliders all read them. (Colours, vectors, names and the accuracy knobs have types of their
//! own and stay with them.)

use crate::settings::RenderSettings;

/// One scalar parameter.
#[derive(Clone, Copy, Debug)]
pub struct Param {
    /// The scene-file key, `table.key`.
    pub key: &'static str,
    /// The command-line option (without the leading `--`), if there is one.
    pub flag: Option<&'static str>,
    /// The default value.
    pub default: f64,
    /// Smallest valid value.
    pub min: f64,
    /// Largest valid value.
    pub max: f64,
    /// Whether only whole numbers are valid.
    pub integer: bool,
    /// One line of documentation.
    pub doc: &'static str,
    get: fn(&RenderSettings) -> f64,
    put: fn(&mut RenderSettings, f64),
}

/// A value outside its parameter's range (or not a whole number where one is needed).
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("{name} must be {what} within {min}..={max} (got {value})")]
pub struct ParamError {
    /// The key, with the flag in brackets where there is one.
    pub name: String,
    /// "a number" or "a whole number".
    pub what: &'static str,
    /// Smallest valid value.
    pub min: f64,
    /// Largest valid value.
    pub max: f64,
    /// The value given.
    pub value: f64,
}

impl Param {
    /// The value in `s`.
    pub fn get(&self, s: &RenderSettings) -> f64 {
        (self.get)(s)
    }

    /// The key and the flag, as error messages name a parameter: `brush.size (--brush-size)`.
    pub fn name(&self) -> String {
        match self.flag {
            Some(f) => format!("{} (--{f})", self.key),
            None => self.key.to_string(),
        }
    }

    /// Whether `v` is a valid value.
    pub fn valid(&self, v: f64) -> bool {
        v.is_finite() && v >= self.min && v <= self.max && (!self.integer || v.fract() == 0.0)
    }

    /// Checks `v` and stores it in `s`.
    pub fn set(&self, s: &mut RenderSettings, v: f64) -> Result<(), ParamError> {
        self.check_value(v)?;
        (self.put)(s, v);
        Ok(())
    }

    /// Checks the value `s` holds.
    pub fn check(&self, s: &RenderSettings) -> Result<(), ParamError> {
        self.check_value(self.get(s))
    }

    fn check_value(&self, v: f64) -> Result<(), ParamError> {
        if self.valid(v) {
            return Ok(());
        }
        Err(ParamError {
            name: self.name(),
            what: if self.integer {
                "a whole number"
            } else {
                "a number"
            },
            min: self.min,
            max: self.max,
            value: v,
        })
    }

    /// The parameter with scene-file key `key`.
    ///
    /// # Panics
    /// If there is none: keys are written in code, so a wrong one is a bug.
    pub fn by_key(key: &str) -> &'static Param {
        PARAMS
            .iter()
            .find(|p| p.key == key)
            .unwrap_or_else(|| panic!("no parameter {key}"))
    }

    /// The parameter's one-word name, as a keyword argument (Python) or a form field names it:
    /// the flag with `_` for `-` (`brush_size`), or the key's last part where there is no flag
    /// (`confidence_min`). Unique over [`PARAMS`].
    pub fn ident(&self) -> String {
        match self.flag {
            Some(f) => f.replace('-', "_"),
            None => self.key.rsplit('.').next().unwrap_or(self.key).to_string(),
        }
    }

    /// The nearest valid value to `v` (NaN gives the default): what a front end with a slider
    /// or a text field sets when its input is out of range.
    pub fn clamp(&self, v: f64) -> f64 {
        if v.is_nan() {
            return self.default;
        }
        let v = v.clamp(self.min, self.max);
        if self.integer { v.round() } else { v }
    }

    /// The command-line help: the doc line, the default and the range.
    pub fn help(&self) -> String {
        format!(
            "{} [{}; {}..={}]",
            self.doc,
            fmt_value(self.default),
            fmt_value(self.min),
            fmt_value(self.max)
        )
    }
}

/// The rows as a Markdown table (docs/PARAMETERS.md is this, checked by a test).
pub fn markdown_table() -> String {
    let mut t = String::from(
        "| scene key | option | default | range | what it is |\n|---|---|---|---|---|\n",
    );
    for p in PARAMS {
        let flag = p.flag.map(|f| format!("`--{f}`")).unwrap_or_default();
        t += &format!(
            "| `{}` | {flag} | {} | {}..={}{} | {} |\n",
            p.key,
            fmt_value(p.default),
            fmt_value(p.min),
            fmt_value(p.max),
            if p.integer { ", whole" } else { "" },
            p.doc
        );
    }
    t
}

/// One row of [`PARAMS`] as `painterly params --json` writes it.
#[derive(serde::Serialize)]
struct JsonRow<'a> {
    name: String,
    key: &'a str,
    flag: Option<String>,
    default: f64,
    min: f64,
    max: f64,
    integer: bool,
    doc: &'a str,
}

/// The table as JSON: `{"params": [{"name", "key", "flag", "default", "min", "max", "integer",
/// "doc"}, ...]}` in table order, the flag with its leading `--` (or null). What
/// `painterly params --json` prints and every front end that is not Rust reads (docs/PARAMETERS.md).
pub fn json() -> String {
    let rows: Vec<JsonRow> = PARAMS
        .iter()
        .map(|p| JsonRow {
            name: p.ident(),
            key: p.key,
            flag: p.flag.map(|f| format!("--{f}")),
            default: p.default,
            min: p.min,
            max: p.max,
            integer: p.integer,
            doc: p.doc,
        })
        .collect();
    #[derive(serde::Serialize)]
    struct Table<'a> {
        params: Vec<JsonRow<'a>>,
    }
    let mut out =
        serde_json::to_string_pretty(&Table { params: rows }).expect("plain data serialises");
    out.push('\n');
    out
}

/// The table as aligned text columns (name, flag, scene key, default, range, doc), as
/// `painterly params` prints it.
pub fn text_table() -> String {
    let rows: Vec<[String; 6]> = PARAMS
        .iter()
        .map(|p| {
            [
                p.ident(),
                p.flag
                    .map(|f| format!("--{f}"))
                    .unwrap_or_else(|| "-".into()),
                p.key.to_string(),
                fmt_value(p.default),
                format!(
                    "{}..={}{}",
                    fmt_value(p.min),
                    fmt_value(p.max),
                    if p.integer { " whole" } else { "" }
                ),
                p.doc.to_string(),
            ]
        })
        .collect();
    let head = ["name", "flag", "scene key", "default", "range", "doc"].map(String::from);
    let mut widths = [0usize; 5];
    for r in std::iter::once(&head).chain(&rows) {
        for (w, c) in widths.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let mut out = String::new();
    for r in std::iter::once(&head).chain(&rows) {
        for (w, c) in widths.iter().zip(r) {
            out += &format!("{c:<w$}  ");
        }
        out += &r[5];
        out.push('\n');
    }
    out
}

/// A value as the help prints it (no trailing zeros; 3 decimals at most).
pub fn fmt_value(v: f64) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The most coarse-to-fine layers a frame paints (`strokes.layers`' range; the frame layout's
/// per-layer tables are this long).
pub const MAX_LAYERS: u32 = 4;

/// Whether a parameter type holds only whole numbers.
trait Scalar {
    const INTEGER: bool;
}
impl Scalar for f32 {
    const INTEGER: bool = false;
}
impl Scalar for u32 {
    const INTEGER: bool = true;
}

/// Rows grouped by scene-file table. Each table becomes the serde struct of that table (its
/// scalar keys from the rows, its other keys listed after the table's name) with `apply`,
/// which copies the keys a file gives into the settings.
macro_rules! params {
    ($(
        [$table:ident] $Table:ident { $($extra:ident : $xty:ty),* $(,)? }
        $( $key:ident : $ty:ty = $default:expr, $lo:expr => $hi:expr, $flag:expr,
           $($path:ident).+ ; $doc:literal )*
    )*) => {
        /// Every scalar parameter, grouped by scene-file table.
        pub const PARAMS: &[Param] = &[$($(Param {
            key: concat!(stringify!($table), ".", stringify!($key)),
            flag: $flag,
            default: $default as f64,
            min: $lo as f64,
            max: $hi as f64,
            integer: <$ty as Scalar>::INTEGER,
            doc: $doc,
            get: |s| s.$($path).+ as f64,
            put: |s, v| s.$($path).+ = v as $ty,
        },)*)*];

        $(
            #[derive(serde::Deserialize, Default)]
            #[serde(deny_unknown_fields)]
            pub(crate) struct $Table {
                $(pub $extra: $xty,)*
                $(pub $key: Option<$ty>,)*
            }

            impl $Table {
                /// Copies the scalar keys the file gives into `s` (checked later, with the rest).
                pub(crate) fn apply(&self, s: &mut RenderSettings) {
                    $(if let Some(v) = self.$key {
                        s.$($path).+ = v;
                    })*
                }
            }
        )*
    };
}

params! {
    [image] ImageTable { background: Option<[f32; 3]> }
    width: u32 = 1280, 1 => 65536, Some("width"), width;
        "Image width in pixels (the GPU's texture limit may be lower)"
    height: u32 = 720, 1 => 65536, Some("height"), height;
        "Image height in pixels (the GPU's texture limit may be lower)"
    seed: u32 = 1, 0 => u32::MAX, Some("seed"), seed;
        "Seed of every random stroke attribute: the same seed gives the same picture"

    [brush] BrushTable { kind: Option<String>, shape: Option<crate::settings::StrokeShape> }
    size: f32 = 3.0, 0.1 => 20.0, Some("brush-size"), style.length;
        "Stroke length in grid cells at the model's centre depth"
    width: f32 = 0.45, 0.05 => 4.0, Some("brush-width"), style.width_ratio;
        "Stroke width as a fraction of its length"
    bleed: f32 = 1.0, 0.0 => 1.0, Some("bleed"), style.bleed;
        "How far strokes paint past their object's silhouette: 0 clipped to it, 1 free, between a soft falloff"
    max_segments: u32 = 8, 1 => 16, Some("max-segments"), max_segments;
        "Curve strokes: segments of each ribbon"
    curve_tolerance: f32 = 0.25, 0.0 => 8.0, Some("curve-tolerance"), curve_tolerance;
        "Curve strokes: how far in pixels a ribbon may depart from its trace (points that near the chord around them are not drawn; 0 draws every point)"
    curve_threshold: f32 = 0.12, 0.0 => 1.0, Some("curve-threshold"), curve_threshold;
        "Curve strokes: a trace stops where the image departs from the stroke's colour by more than this"
    curve_length: f32 = 1.5, 0.0 => 4.0, Some("curve-length"), curve_length;
        "Curve strokes: the longest trace, in stroke lengths"
    relief: f32 = 0.5, 0.0 => 1.0, Some("relief"), style.relief;
        "Impasto: how strongly the brush's relief is lit (with the impasto effect on)"
    opacity: f32 = 1.0, 0.0 => 1.0, Some("opacity"), style.opacity;
        "Each stroke's opacity over the brush's own"

    [strokes] StrokesTable {
        max_strokes: Option<u32>,
        pipeline: Option<crate::settings::Pipeline>,
        anchor: Option<crate::settings::effects::Anchor>,
    }
    cell: u32 = 5, 1 => 256, Some("cell"), cell;
        "Stroke density: edge of a grid cell in pixels, one candidate stroke per cell; smaller is denser"
    density: f32 = 1.0, 0.0 => 4.0, Some("density"), style.density;
        "Strokes per unit area over the cell's (0: none); the screen anchor paints at most one per cell"
    size_variance: f32 = 1.0 / 3.0, 0.0 => 0.9, Some("size-variance"), style.size_variance;
        "Relative size variance: each stroke is scaled by 1 +- this"
    angle_variance: f32 = 15.0, 0.0 => 180.0, Some("angle-variance"), style.angle_variance_deg;
        "Angle variance in degrees, full where the surface direction is not trusted"
    color_variance: f32 = 0.05, 0.0 => 1.0, Some("color-variance"), style.color_variance;
        "Per-channel colour variance (with the color_variance effect on)"
    fallback_angle: f32 = -30.0, -360.0 => 360.0, Some("fallback-angle"), style.fallback_angle_deg;
        "Stroke angle in degrees (counter-clockwise) where there is no trusted direction"
    confidence_min: f32 = 0.3, 0.0 => 1.0, None, style.confidence_min;
        "Direction confidence below which the fallback angle is used"
    depth_gamma: f32 = 1.0, 0.0 => 8.0, None, style.depth_gamma;
        "Exponent of the depth scale (reference depth / depth)^gamma"
    depth_scale_min: f32 = 0.5, 0.01 => 100.0, None, style.depth_scale_min;
        "Smallest depth scale"
    depth_scale_max: f32 = 2.0, 0.01 => 100.0, None, style.depth_scale_max;
        "Largest depth scale (at least depth_scale_min)"
    layers: u32 = 1, 1 => MAX_LAYERS, Some("layers"), layers;
        "Coarse-to-fine layers: the first covers the object, each finer one paints only where detail needs it"
    layer_threshold: f32 = 0.04, 0.0 => 1.0, Some("layer-threshold"), layer_threshold;
        "A finer layer's cell is painted where the colour at its scale and the coarser layer's differ by at least this"
    layer_scale: f32 = 0.5, 0.1 => 0.9, Some("layer-scale"), layer_scale;
        "Each layer's stroke size (and cell) over the coarser layer's"
    seeds: u32 = 500_000, 1 => 16_777_216, Some("seeds"), seeds;
        "Surface anchor: seeds per mesh; a view denser than they allow thins out, with a warning"
    fade_band: f32 = 0.3, 0.01 => 1.0, Some("fade-band"), fade_band;
        "Surface anchor: share of the rank threshold over which a stroke fades in (with lod_fade)"
    depth_tolerance: f32 = 0.01, 0.0 => 0.5, Some("depth-tolerance"), depth_tolerance;
        "Surface anchor: relative depth under which a seed is on the visible surface (plus its slope)"

    [canvas] CanvasTable {}
    size: u32 = 256, 1 => 4096, Some("canvas-size"), canvas_size;
        "Canvas: side of the weave texture in pixels, tiled over the frame (with the canvas effect on)"
    strength: f32 = 0.35, 0.0 => 1.0, Some("canvas-strength"), canvas_strength;
        "Canvas: how much the weave thins and darkens the paint (with the canvas effect on)"

    [gooch] GoochTable { object_color: Option<[f32; 3]> }
    k_blue: f32 = 0.4, 0.0 => 1.0, Some("k-blue"), gooch.k_blue;
        "Gooch: blue in the cool colour"
    k_yellow: f32 = 0.4, 0.0 => 1.0, Some("k-yellow"), gooch.k_yellow;
        "Gooch: yellow in the warm colour"
    alpha: f32 = 0.2, 0.0 => 1.0, Some("alpha"), gooch.alpha;
        "Gooch: share of the object colour in the cool colour"
    beta: f32 = 0.6, 0.0 => 1.0, Some("beta"), gooch.beta;
        "Gooch: share of the object colour in the warm colour"
    highlight: f32 = 0.6, 0.0 => 1.0, Some("highlight"), gooch.highlight;
        "Highlight strength (with the highlight effect on)"
    shininess: f32 = 40.0, 1.0 => 1000.0, None, gooch.shininess;
        "Blinn-Phong exponent of the highlight"
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_row_is_well_formed() {
        let mut keys = std::collections::HashSet::new();
        let mut flags = std::collections::HashSet::new();
        for p in PARAMS {
            assert!(keys.insert(p.key), "{} twice", p.key);
            if let Some(f) = p.flag {
                assert!(flags.insert(f), "--{f} twice");
            }
            assert!(p.min < p.max, "{}: empty range", p.key);
            assert!(p.valid(p.default), "{}: default outside its range", p.key);
            assert!(
                !p.doc.is_empty() && !p.doc.ends_with('.'),
                "{}: doc line",
                p.key
            );
            // get and set address the same field.
            let mut s = RenderSettings::default();
            let v = if p.integer {
                p.min + 1.0
            } else {
                0.5 * (p.min + p.max)
            };
            p.set(&mut s, v).unwrap();
            assert_eq!(p.get(&s), (v as f32) as f64, "{}", p.key);
        }
    }

    /// docs/PARAMETERS.md is the table's own Markdown; `PAINTERLY_BLESS=1` rewrites it.
    #[test]
    fn the_docs_table_is_the_rows() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/PARAMETERS.md");
        let want = format!(
            "# Scalar parameters\n\nOne row each in `src/settings/params.rs`, which the defaults, the range \
             checks, the scene file, the command line and the viewer's sliders read; this file is \
             that table (`PAINTERLY_BLESS=1 cargo test --release --lib the_docs_table` rewrites \
             it).\n\n{}",
            markdown_table()
        );
        if std::env::var_os("PAINTERLY_BLESS").is_some() {
            std::fs::write(path, &want).unwrap();
        }
        let have = std::fs::read_to_string(path).unwrap_or_default();
        assert_eq!(
            have, want,
            "docs/PARAMETERS.md is stale: rerun with PAINTERLY_BLESS=1"
        );
    }

    #[test]
    fn names_are_unique_and_the_json_is_the_rows() {
        let names: std::collections::HashSet<String> = PARAMS.iter().map(Param::ident).collect();
        assert_eq!(names.len(), PARAMS.len(), "two parameters share a name");
        let v: serde_json::Value = serde_json::from_str(&json()).unwrap();
        let rows = v["params"].as_array().unwrap();
        assert_eq!(rows.len(), PARAMS.len());
        for (r, p) in rows.iter().zip(PARAMS) {
            assert_eq!(r["key"], p.key);
            assert_eq!(r["name"], p.ident());
            assert_eq!(r["default"].as_f64(), Some(p.default), "{}", p.key);
            assert_eq!(r["min"].as_f64(), Some(p.min), "{}", p.key);
            assert_eq!(r["max"].as_f64(), Some(p.max), "{}", p.key);
            assert_eq!(r["integer"], p.integer);
        }
        assert_eq!(Param::by_key("brush.size").ident(), "brush_size");
        assert_eq!(
            Param::by_key("strokes.confidence_min").ident(),
            "confidence_min"
        );
        assert_eq!(text_table().lines().count(), PARAMS.len() + 1);
    }

    #[test]
    fn clamp_gives_the_nearest_valid_value() {
        let cell = Param::by_key("strokes.cell");
        assert_eq!(cell.clamp(0.0), 1.0);
        assert_eq!(cell.clamp(1e9), 256.0);
        assert_eq!(cell.clamp(7.6), 8.0);
        assert_eq!(cell.clamp(f64::NAN), cell.default);
        for p in PARAMS {
            for v in [
                f64::NEG_INFINITY,
                -1e30,
                p.min,
                p.default,
                p.max,
                1e30,
                f64::INFINITY,
            ] {
                assert!(p.valid(p.clamp(v)), "{}: {v}", p.key);
            }
        }
    }

    #[test]
    fn bad_values_name_the_key_and_the_flag() {
        let mut s = RenderSettings::default();
        let size = Param::by_key("brush.size");
        let e = size.set(&mut s, 1000.0).unwrap_err().to_string();
        assert_eq!(
            e,
            "brush.size (--brush-size) must be a number within 0.1..=20 (got 1000)"
        );
        assert!(size.set(&mut s, f64::NAN).is_err());
        let e = Param::by_key("strokes.cell")
            .set(&mut s, 2.5)
            .unwrap_err()
            .to_string();
        assert!(e.contains("whole number"), "{e}");
        assert_eq!(
            s,
            RenderSettings::default(),
            "a refused value changed nothing"
        );
    }
}
