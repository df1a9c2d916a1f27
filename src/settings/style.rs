//! Styles per material and per object: the file form and the levels.
//!
//! A style is an object of the parameter table's dotted per-stroke keys,
//! `{"brush.size": 2.0, "strokes.density": 0}` (nested tables, as TOML writes `brush.size = 2`,
//! are the same keys). glTF files carry it as `extras.painterly` of a material or a node; scene
//! files as `[[material]]` (by name) and `[[object]]` entries. The levels override each other in
//! this order: the scene's settings, then a material's style (the model file's, then the scene
//! file's), then an object's (the model file's node, then the scene file's `[[object]]`).

use anyhow::{Result, bail};

use super::params::{PARAMS, Param};
use super::{RenderSettings, StrokeStyle};
use crate::scene::brush::BrushKind;
use crate::scene::mesh::painted::{self, FlowSource, MAP_KEYS, MapSource, TextureRef};

/// The keys a style may set: the parameter table's per-stroke rows (what Generate and paint
/// read per object from the styles buffer). The depth scale, the grid and every other key stay the
/// frame's.
pub const STYLE_KEYS: &[&str] = &[
    "brush.size",
    "brush.width",
    "brush.opacity",
    "brush.bleed",
    "brush.relief",
    "strokes.density",
    "strokes.layers",
    "strokes.size_variance",
    "strokes.angle_variance",
    "strokes.color_variance",
    "strokes.fallback_angle",
    "strokes.confidence_min",
];

/// A painted map of a style: one of [`MAP_KEYS`] scaled by an attribute's channel.
#[derive(Clone, Debug, PartialEq)]
pub struct StyleMap {
    /// Which key: an index into [`MAP_KEYS`].
    pub slot: usize,
    /// What it reads.
    pub source: MapSource,
    /// Where it was set.
    pub from: String,
}

/// One key a style sets, and where it was set.
#[derive(Clone, Debug)]
pub struct StyleKey {
    /// Its row of the parameter table.
    pub param: &'static Param,
    /// Its value (within the row's range).
    pub value: f64,
    /// Where it was set: `glTF material 'Skin'`, `scene file [[object]] 2`, ...
    pub from: String,
}

impl PartialEq for StyleKey {
    fn eq(&self, other: &Self) -> bool {
        self.param.key == other.param.key && self.value == other.value && self.from == other.from
    }
}

/// The keys a level of styles sets over the level below, in the order they were given (a
/// later key of the same name wins).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Style {
    /// The keys.
    pub keys: Vec<StyleKey>,
    /// Its painted maps (`"maps": {"strokes.density": "COLOR_1.r"}`), a later one of a key
    /// winning.
    pub maps: Vec<StyleMap>,
    /// Its painted flow (`"flow": "_NAME"`, or `{"texture": ...}`): the attribute or flow
    /// texture, and where it was set.
    pub flow: Option<(FlowSource, String)>,
    /// Its brush (`"brush.kind": "flat"`, or a PNG file relative to the file that names it):
    /// the brush, and where it was set.
    pub brush: Option<(BrushKind, String)>,
}

impl Style {
    /// A style from its file form, a JSON object; `from` names where it is (the file and the
    /// material or node), as its keys' source and in every error: an unknown key, a value
    /// that is not a number or out of its range.
    pub fn from_json(v: &serde_json::Value, from: &str) -> Result<Self> {
        let serde_json::Value::Object(map) = v else {
            bail!(
                "{from}: a style must be an object of keys such as {{\"brush.size\": 2}} (got {v})"
            );
        };
        let mut style = Style::default();
        let mut rest = map.clone();
        if let Some(maps) = rest.remove("maps") {
            style.maps = read_maps(&maps, from)?;
        }
        if let Some(flow) = rest.remove("flow") {
            let source = match &flow {
                serde_json::Value::String(name) => FlowSource::Attribute(name.clone()),
                serde_json::Value::Object(o) if o.contains_key("texture") => {
                    if o.contains_key("channel") {
                        bail!(
                            "{from}: a flow texture reads red and green (the direction) and takes no channel"
                        );
                    }
                    let MapSource::Texture { texture, wrap, .. } =
                        texture_map(o, &format!("{from}: flow"))?
                    else {
                        unreachable!("a texture map reads a texture");
                    };
                    FlowSource::Texture { texture, wrap }
                }
                _ => bail!(
                    "{from}: 'flow' must name a vector attribute, as \"_FLOW\", or a flow \
                     texture, as {{\"texture\": \"flow.png\"}} (got {flow})"
                ),
            };
            style.flow = Some((source, from.to_string()));
        }
        flatten(&rest, "", from, &mut style)?;
        Ok(style)
    }

    /// This style with a brush file's relative path taken from `dir` (the folder of the file
    /// that named it).
    pub fn in_folder(mut self, dir: &std::path::Path) -> Self {
        if let Some((BrushKind::File(p), _)) = &mut self.brush
            && p.is_relative()
        {
            *p = dir.join(&*p);
        }
        let flow = self.flow.as_mut().and_then(|(f, _)| match f {
            FlowSource::Texture { texture, .. } => Some(texture),
            FlowSource::Attribute(_) => None,
        });
        let maps = self.maps.iter_mut().filter_map(|m| match &mut m.source {
            MapSource::Texture { texture, .. } => Some(texture),
            MapSource::Attribute { .. } => None,
        });
        for t in maps.chain(flow) {
            if let TextureRef::File(p) = t
                && p.is_relative()
            {
                *p = dir.join(&*p);
            }
        }
        self
    }

    /// This style with its maps' glTF texture indices read by `read` (the file's texture of
    /// that index, or why not), where any map names one.
    pub fn with_textures(
        mut self,
        read: &mut dyn FnMut(usize) -> Result<std::sync::Arc<painted::MapImage>, String>,
    ) -> Result<Self> {
        let flow = self.flow.as_mut().and_then(|(f, from)| match f {
            FlowSource::Texture { texture, .. } => Some((texture, from.as_str())),
            FlowSource::Attribute(_) => None,
        });
        let maps = self.maps.iter_mut().filter_map(|m| match &mut m.source {
            MapSource::Texture { texture, .. } => Some((texture, &*m.from)),
            MapSource::Attribute { .. } => None,
        });
        for (texture, from) in maps.chain(flow) {
            if let TextureRef::Index(n) = *texture {
                let image = read(n).map_err(|e| anyhow::anyhow!("{from}: texture {n}: {e}"))?;
                *texture = TextureRef::Image(image);
            }
        }
        Ok(self)
    }

    /// Paints this style's maps and flow onto `mesh` from its attributes
    /// ([`crate::scene::mesh::Mesh::paint`]); `label` names the object in errors.
    pub fn paint(&self, mesh: &mut crate::scene::mesh::Mesh, label: &str) -> Result<()> {
        if self.maps.is_empty() && self.flow.is_none() {
            return Ok(());
        }
        let mut maps: Vec<(usize, MapSource)> = Vec::new();
        for m in &self.maps {
            maps.retain(|(slot, _)| *slot != m.slot);
            maps.push((m.slot, m.source.clone()));
        }
        let (flow, flow_texture) = match self.flow.as_ref().map(|f| &f.0) {
            Some(FlowSource::Attribute(name)) => (Some(name.as_str()), None),
            Some(FlowSource::Texture { texture, wrap }) => (None, Some((texture, *wrap))),
            None => (None, None),
        };
        let painted = mesh.paint(&maps, flow).and_then(|()| match flow_texture {
            Some((t, wrap)) => mesh.paint_flow_texture(t, wrap),
            None => Ok(()),
        });
        painted.map_err(|e| {
            let from: Vec<&str> = self
                .maps
                .iter()
                .map(|m| m.from.as_str())
                .chain(self.flow.as_ref().map(|f| f.1.as_str()))
                .collect();
            anyhow::anyhow!(
                "{label}: {e}; the maps or flow of {} read it",
                from.join(", ")
            )
        })
    }

    /// A style from its file form as JSON text (what a front end without serde hands over).
    pub fn from_json_text(text: &str, from: &str) -> Result<Self> {
        let v: serde_json::Value =
            serde_json::from_str(text).map_err(|e| anyhow::anyhow!("{from}: {e}"))?;
        Self::from_json(&v, from)
    }

    /// A style from a TOML table (a scene file's entry), leaving out the entry's own keys
    /// `skip` (its name, its model, its place).
    pub fn from_toml(t: &toml::Table, skip: &[&str], from: &str) -> Result<Self> {
        let mut rest = t.clone();
        rest.retain(|k, _| !skip.contains(&k));
        let v = serde_json::to_value(&rest)?;
        Self::from_json(&v, from)
    }

    /// Whether it sets no key.
    pub fn is_empty(&self) -> bool {
        self.keys.is_empty() && self.maps.is_empty() && self.flow.is_none() && self.brush.is_none()
    }

    /// This style's keys over `base`'s: `base`'s, then these (which win).
    pub fn over(&self, base: &Style) -> Style {
        let mut keys = base.keys.clone();
        keys.extend(self.keys.iter().cloned());
        let mut maps = base.maps.clone();
        maps.extend(self.maps.iter().cloned());
        Style {
            keys,
            maps,
            flow: self.flow.clone().or_else(|| base.flow.clone()),
            brush: self.brush.clone().or_else(|| base.brush.clone()),
        }
    }

    /// `base` with these keys set.
    pub fn apply(&self, base: &StrokeStyle) -> StrokeStyle {
        let mut s = RenderSettings {
            style: base.clone(),
            ..RenderSettings::default()
        };
        for k in &self.keys {
            k.param
                .set(&mut s, k.value)
                .expect("a style's values were checked when it was read");
            // The frame's key, the style's own layers.
            if k.param.key == "strokes.layers" {
                s.style.layers = Some(s.layers);
            }
        }
        if let Some((b, _)) = &self.brush {
            s.style.brush = Some(b.clone());
        }
        s.style
    }

    /// The keys that decide the style, one per key (the last given), in table order, with
    /// their values and where they were set, neighbours of one source together:
    /// `brush.size 2, brush.width 0.9 (glTF material 'Skin')`.
    pub fn describe(&self) -> Vec<String> {
        let mut out: Vec<(String, &str)> = Vec::new();
        let deciding = STYLE_KEYS
            .iter()
            .filter_map(|key| self.keys.iter().rev().find(|k| k.param.key == *key));
        for k in deciding {
            let kv = format!("{} {}", k.param.key, super::params::fmt_value(k.value));
            match out.last_mut() {
                Some((text, from)) if *from == k.from => *text = format!("{text}, {kv}"),
                _ => out.push((kv, &k.from)),
            }
        }
        let mut lines: Vec<String> = out
            .into_iter()
            .map(|(text, from)| format!("{text} ({from})"))
            .collect();
        for (slot, key) in MAP_KEYS.iter().enumerate() {
            if let Some(m) = self.maps.iter().rev().find(|m| m.slot == slot) {
                lines.push(format!("map {key} by {} ({})", m.source, m.from));
            }
        }
        if let Some((source, from)) = &self.flow {
            lines.push(format!("flow along {source} ({from})"));
        }
        if let Some((b, from)) = &self.brush {
            lines.push(format!("brush.kind {} ({from})", b.name()));
        }
        lines
    }
}

/// The keys of `style` that differ from `base`'s, each set at `from` (an entry whose keys
/// were read into a whole style, as a scene file's `[[object]]`).
pub fn difference(style: &StrokeStyle, base: &StrokeStyle, from: &str) -> Style {
    let with = |st: &StrokeStyle| RenderSettings {
        style: st.clone(),
        ..RenderSettings::default()
    };
    let (a, b) = (with(style), with(base));
    Style {
        maps: Vec::new(),
        flow: None,
        brush: (style.brush != base.brush)
            .then(|| style.brush.clone().map(|b| (b, from.to_string())))
            .flatten(),
        keys: STYLE_KEYS
            .iter()
            .map(|k| Param::by_key(k))
            .filter(|p| p.get(&a) != p.get(&b))
            .map(|p| StyleKey {
                param: p,
                value: p.get(&a),
                from: from.to_string(),
            })
            .collect(),
    }
}

/// A scene file's `[[material]]` entry: the style of the model's materials of that name
/// (over the file's own).
#[derive(Clone, Debug, PartialEq)]
pub struct MaterialSpec {
    /// The material's name in the model file.
    pub name: String,
    /// Its keys.
    pub style: Style,
}

impl MaterialSpec {
    /// Reads an entry: `name = "..."` and the style's keys; `at` names the entry in errors.
    pub fn from_toml(t: &toml::Table, at: &str) -> Result<Self> {
        let Some(toml::Value::String(name)) = t.get("name") else {
            bail!("{at} needs name = \"...\", the material's name in the model file");
        };
        let from = format!("{at} '{name}'");
        Ok(Self {
            name: name.clone(),
            style: Style::from_toml(t, &["name"], &from)?,
        })
    }
}

/// The style a scene file's `[[material]]` entries give the material `name` (a later entry's
/// keys win), if any names it.
pub fn material_style(entries: &[MaterialSpec], name: &str) -> Option<Style> {
    let mut keys = None::<Style>;
    for e in entries.iter().filter(|e| e.name == name) {
        keys = Some(e.style.over(&keys.unwrap_or_default()));
    }
    keys
}

/// An error for the first entry that names none of `names` (the scene's models' material
/// names): a style silently unused would be a typo nobody sees.
pub fn check_named(entries: &[MaterialSpec], names: &[&str]) -> Result<()> {
    if let Some(e) = entries.iter().find(|e| !names.contains(&e.name.as_str())) {
        bail!(
            "[[material]] '{}' names no material of the scene's models (theirs: {})",
            e.name,
            if names.is_empty() {
                "none; an OBJ file's materials are not named here".to_string()
            } else {
                names.join(", ")
            }
        );
    }
    Ok(())
}

fn read_maps(v: &serde_json::Value, from: &str) -> Result<Vec<StyleMap>> {
    let serde_json::Value::Object(map) = v else {
        bail!(
            "{from}: 'maps' must be an object of keys and sources, as {{\"strokes.density\": \"COLOR_1.r\"}} (got {v})"
        );
    };
    let mut out = Vec::new();
    for (key, source) in map {
        let Some(slot) = MAP_KEYS.iter().position(|k| k == key) else {
            bail!(
                "{from}: maps.'{key}' cannot be painted; a map scales {}",
                MAP_KEYS.join(", ")
            );
        };
        let source = match source {
            serde_json::Value::String(s) => s
                .parse::<MapSource>()
                .map_err(|e| anyhow::anyhow!("{from}: maps.'{key}': {e}"))?,
            serde_json::Value::Object(o) if o.contains_key("texture") => {
                texture_map(o, &format!("{from}: maps.'{key}'"))?
            }
            _ => bail!(
                "{from}: maps.'{key}' must name an attribute's channel, as \"COLOR_1.r\", or a \
                 texture's, as {{\"texture\": 0, \"channel\": \"r\"}} (got {source})"
            ),
        };
        out.push(StyleMap {
            slot,
            source,
            from: from.to_string(),
        });
    }
    Ok(out)
}

/// A texture map's source: `{"texture": N or "file.png", "channel": "r"}` (the channel red
/// where it is left out).
fn texture_map(o: &serde_json::Map<String, serde_json::Value>, at: &str) -> Result<MapSource> {
    if let Some(k) = (o.keys()).find(|k| !["texture", "channel", "wrap"].contains(&k.as_str())) {
        bail!("{at}: '{k}' is not a texture map's key; it takes texture, channel and wrap");
    }
    use crate::scene::mesh::material::Wrap;
    let wrap = match o.get("wrap") {
        None => None,
        Some(serde_json::Value::String(w)) if w == "repeat" => Some(Wrap::Repeat),
        Some(serde_json::Value::String(w)) if w == "clamp" => Some(Wrap::Clamp),
        Some(serde_json::Value::String(w)) if w == "mirror" => Some(Wrap::Mirror),
        Some(v) => bail!("{at}: 'wrap' must be \"repeat\", \"clamp\" or \"mirror\" (got {v})"),
    };
    let texture = match &o["texture"] {
        serde_json::Value::Number(n) if n.as_u64().is_some() => {
            TextureRef::Index(n.as_u64().unwrap_or_default() as usize)
        }
        serde_json::Value::String(p) if !p.is_empty() => TextureRef::File(p.into()),
        v => bail!(
            "{at}: 'texture' must be a glTF texture's index or an image file's path (got {v})"
        ),
    };
    let channel = match o.get("channel") {
        None => 0,
        Some(serde_json::Value::String(c)) => painted::channel(c).ok_or_else(|| {
            anyhow::anyhow!("{at}: the channel must be one of r g b a (got '{c}')")
        })?,
        Some(v) => bail!("{at}: 'channel' must be one of \"r\", \"g\", \"b\", \"a\" (got {v})"),
    };
    Ok(MapSource::Texture {
        texture,
        channel,
        wrap,
    })
}

fn flatten(
    map: &serde_json::Map<String, serde_json::Value>,
    prefix: &str,
    from: &str,
    style: &mut Style,
) -> Result<()> {
    for (k, v) in map {
        let key = format!("{prefix}{k}");
        match v {
            serde_json::Value::Object(inner) => flatten(inner, &format!("{key}."), from, style)?,
            _ if key == "brush.kind" => {
                let serde_json::Value::String(name) = v else {
                    bail!(
                        "{from}: 'brush.kind' must name a brush: bristle, flat, splatter or a .png file (got {v})"
                    );
                };
                let kind = name
                    .parse::<BrushKind>()
                    .map_err(|e| anyhow::anyhow!("{from}: brush.kind: {e}"))?;
                style.brush = Some((kind, from.to_string()));
            }
            _ => style.keys.push(style_key(&key, v, from)?),
        }
    }
    Ok(())
}

fn style_key(key: &str, v: &serde_json::Value, from: &str) -> Result<StyleKey> {
    if !STYLE_KEYS.contains(&key) {
        let known = PARAMS.iter().any(|p| p.key == key);
        bail!(
            "{from}: '{key}' {}; a style takes {}, brush.kind",
            if known {
                "applies to the whole frame, not to one material or object"
            } else {
                "is not a style key"
            },
            STYLE_KEYS.join(", ")
        );
    }
    let param = Param::by_key(key);
    let value = match v {
        serde_json::Value::Number(n) => n.as_f64(),
        _ => None,
    };
    let Some(value) = value.filter(|x| param.valid(*x)) else {
        bail!(
            "{from}: '{key}' must be a {} within {}..={} (got {v})",
            if param.integer {
                "whole number"
            } else {
                "number"
            },
            super::params::fmt_value(param.min),
            super::params::fmt_value(param.max)
        );
    };
    Ok(StyleKey {
        param,
        value,
        from: from.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_style_key_is_a_row_that_sets_only_the_stroke_style() {
        for key in STYLE_KEYS {
            let p = Param::by_key(key);
            if *key == "strokes.layers" {
                // The frame's row; a style's value is its own (`Style::apply`).
                let style = Style::from_json(&serde_json::json!({ *key: 2 }), "t").unwrap();
                let applied = style.apply(&RenderSettings::default().style);
                assert_eq!(applied.layers, Some(2));
                continue;
            }
            let mut s = RenderSettings::default();
            p.set(&mut s, if p.min < p.default { p.min } else { p.max })
                .unwrap();
            assert_ne!(s.style, RenderSettings::default().style, "{key}");
            let other = RenderSettings {
                style: RenderSettings::default().style,
                ..s.clone()
            };
            assert_eq!(
                other,
                RenderSettings::default(),
                "{key} sets more than the style"
            );
        }
    }

    #[test]
    fn dotted_and_nested_keys_are_the_same_and_later_levels_win() {
        let dotted = Style::from_json(
            &serde_json::json!({"brush.size": 2.0, "strokes.density": 0}),
            "a",
        )
        .unwrap();
        let nested = Style::from_json(
            &serde_json::json!({"brush": {"size": 2.0}, "strokes": {"density": 0}}),
            "a",
        )
        .unwrap();
        assert_eq!(dotted, nested);
        let base = StrokeStyle::default();
        let st = dotted.apply(&base);
        assert_eq!((st.length, st.density), (2.0, 0.0));
        assert_eq!(st.width_ratio, base.width_ratio);
        let object = Style::from_json(&serde_json::json!({"brush.size": 5.0}), "b").unwrap();
        let both = object.over(&dotted);
        assert_eq!(both.apply(&base).length, 5.0);
        assert_eq!(both.apply(&base).density, 0.0);
        assert_eq!(
            both.describe(),
            ["brush.size 5 (b)", "strokes.density 0 (a)"]
        );
    }

    #[test]
    fn errors_name_the_place_and_the_key() {
        let bad = |v: serde_json::Value| {
            Style::from_json(&v, "x.gltf material 'Skin'")
                .unwrap_err()
                .to_string()
        };
        let e = bad(serde_json::json!({"brush.sise": 2}));
        assert!(
            e.starts_with("x.gltf material 'Skin': 'brush.sise' is not a style key"),
            "{e}"
        );
        let e = bad(serde_json::json!({"strokes.density": 9}));
        assert!(
            e.contains("'strokes.density' must be a number within 0..=4 (got 9)"),
            "{e}"
        );
        let e = bad(serde_json::json!({"strokes.cell": 2}));
        assert!(e.contains("applies to the whole frame"), "{e}");
        let e = bad(serde_json::json!({"brush.size": "big"}));
        assert!(e.contains("(got \"big\")"), "{e}");
        let e = bad(serde_json::json!({"maps": {"strokes.density": {"texture": -1}}}));
        assert!(
            e.contains("a glTF texture's index or an image file's path"),
            "{e}"
        );
        let e =
            bad(serde_json::json!({"maps": {"strokes.density": {"texture": 0, "channel": "q"}}}));
        assert!(e.contains("one of r g b a (got 'q')"), "{e}");
        let e = bad(serde_json::json!({"maps": {"strokes.density": {"texture": 0, "uv": 1}}}));
        assert!(e.contains("'uv' is not a texture map's key"), "{e}");
        let e =
            bad(serde_json::json!({"maps": {"strokes.density": {"texture": 0, "wrap": "tile"}}}));
        assert!(e.contains("'wrap' must be"), "{e}");
        let ok = Style::from_json(
            &serde_json::json!({"maps": {"brush.size": {"texture": "d.png", "channel": "g"}}}),
            "s",
        )
        .unwrap()
        .in_folder(std::path::Path::new("/scenes"));
        assert_eq!(
            ok.maps[0].source,
            MapSource::Texture {
                texture: TextureRef::File("/scenes/d.png".into()),
                channel: 1,
                wrap: None,
            }
        );
        let e = bad(serde_json::json!({"maps": {"brush.width": "COLOR_1.r"}}));
        assert!(e.contains("maps.'brush.width' cannot be painted"), "{e}");
        let e = bad(serde_json::json!({"flow": 3}));
        assert!(e.contains("'flow' must name a vector attribute"), "{e}");
        let ok = Style::from_json(
            &serde_json::json!({"maps": {"strokes.density": "COLOR_1.g"}, "flow": "_FLOW"}),
            "here",
        )
        .unwrap();
        assert_eq!(
            ok.describe(),
            [
                "map strokes.density by COLOR_1.g (here)",
                "flow along _FLOW (here)"
            ]
        );
        let e = bad(serde_json::json!([1]));
        assert!(e.contains("must be an object"), "{e}");
    }
}
