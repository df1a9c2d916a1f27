//! Painted maps and flow: what a style's `maps` and `flow` read from a mesh's named vertex
//! attributes (glTF `COLOR_n` past the first, and application attributes `_NAME`).
//!
//! - **Maps** scale four per-stroke values by a channel of an attribute (0..1): the density
//!   (0: no stroke is born there), the size, the opacity and the colour variance. The mesh
//!   carries them per vertex ([`Mesh::painted`]); the surface anchor's Generate interpolates
//!   them at each seed (its `MAPS` variant, bound only for a frame with maps).
//! - A map may read a **texture** instead (a channel of an image in UV space, as Texture Paint
//!   paints it): the mesh then carries one image of the four scales ([`Painted::texture`]), read
//!   bilinearly at each surface seed on the CPU ([`seed_maps`]) and at each fragment by the
//!   G-buffer on the screen anchor (its `MAP_TEXTURE` variant).
//! - **Flow** is a vector attribute in the mesh's space: projected onto each vertex's tangent
//!   plane it replaces the UV or surface direction where its length (up to 1, the weight) is
//!   above 0, blended by the weight. It is baked into the vertices' directions once, so both
//!   anchors follow it with no shader code, and surface seeds keep it frame to frame.

use std::path::PathBuf;
use std::sync::Arc;

use glam::{Vec2, Vec3, Vec4};

use super::Mesh;
use super::material::Wrap;
use super::seeds::Seed;

/// A named per-vertex attribute: four floats per vertex (fewer components padded with 0),
/// `None` for the vertices of primitives that lack it.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexAttribute {
    /// Its name in the file: `COLOR_1`, `_PAINTERLY_DENSITY`.
    pub name: String,
    /// One value per vertex of the mesh.
    pub values: Vec<Option<[f32; 4]>>,
}

/// The keys a map may scale, in the order of a vertex's four map values.
pub const MAP_KEYS: [&str; 4] = [
    "strokes.density",
    "brush.size",
    "brush.opacity",
    "strokes.color_variance",
];

/// Where a map reads: a channel of a named attribute (`COLOR_1.r`, `_WEIGHT.x`) or of a
/// texture.
#[derive(Clone, Debug, PartialEq)]
pub enum MapSource {
    /// A channel of a named vertex attribute.
    Attribute {
        /// The attribute's name.
        attribute: String,
        /// Its channel, 0..4 (`r`/`x` to `a`/`w`).
        channel: usize,
    },
    /// A channel of a texture, read at the surface's UVs.
    Texture {
        /// The image.
        texture: TextureRef,
        /// Its channel, 0..4.
        channel: usize,
        /// How it wraps outside 0..1, over the image's own (a glTF sampler's; an image
        /// file's repeats).
        wrap: Option<Wrap>,
    },
}

/// Where a style's painted flow comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum FlowSource {
    /// A vector attribute in the mesh's space (its length, up to 1, the weight).
    Attribute(String),
    /// A flow texture in UV space: red and green the direction along the texture's u and v
    /// (v down the image), 128 none, 255 one, 1 minus one; its length (up to 1) the weight.
    Texture {
        /// The image.
        texture: TextureRef,
        /// How it wraps outside 0..1, over the image's own.
        wrap: Option<Wrap>,
    },
}

impl std::fmt::Display for FlowSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FlowSource::Attribute(name) => write!(f, "{name}"),
            FlowSource::Texture { texture, .. } => match texture {
                TextureRef::Index(n) => write!(f, "texture {n}"),
                TextureRef::File(p) => write!(f, "texture {}", p.display()),
                TextureRef::Image(i) => {
                    let (w, h) = i.image.dimensions();
                    write!(f, "a {w}x{h} flow texture")
                }
            },
        }
    }
}

/// The image a texture map reads.
#[derive(Clone, Debug, PartialEq)]
pub enum TextureRef {
    /// Texture `N` of the glTF file whose extras hold the style (read with the file).
    Index(usize),
    /// An image file (8-bit channels as stored: a map is data, not colour).
    File(PathBuf),
    /// The image, read.
    Image(Arc<MapImage>),
}

/// An image a map reads, and how it wraps outside 0..1.
#[derive(Clone, Debug, PartialEq)]
pub struct MapImage {
    /// The texels, 8 bits a channel, read as value / 255.
    pub image: image::RgbaImage,
    /// Wrap mode of u and of v.
    pub wrap: [Wrap; 2],
}

impl MapImage {
    /// The four channels at `uv` (v down the image), 0..1: bilinear between the four texel
    /// centres around it, each texel's index wrapped by its axis's mode, as a GPU sampler of
    /// linear filtering with that address mode reads it.
    pub fn sample(&self, uv: Vec2) -> Vec4 {
        let (w, h) = self.image.dimensions();
        let x = uv.x * w as f32 - 0.5;
        let y = uv.y * h as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let texel = |i: f32, j: f32| {
            let i = wrap_index(i, w, self.wrap[0]);
            let j = wrap_index(j, h, self.wrap[1]);
            Vec4::from(self.image.get_pixel(i, j).0.map(|c| c as f32 / 255.0))
        };
        let top = texel(x0, y0).lerp(texel(x0 + 1.0, y0), fx);
        let bottom = texel(x0, y0 + 1.0).lerp(texel(x0 + 1.0, y0 + 1.0), fx);
        let v = top.lerp(bottom, fy);
        if v.is_finite() { v } else { Vec4::ONE }
    }
}

/// Texel index `i` (any whole number, as a float) of an axis of `n` texels, wrapped by `mode`.
fn wrap_index(i: f32, n: u32, mode: Wrap) -> u32 {
    let n = n.max(1) as i64;
    let i = if i.is_finite() { i as i64 } else { 0 };
    let k = match mode {
        Wrap::Repeat => i.rem_euclid(n),
        Wrap::Clamp => i.clamp(0, n - 1),
        Wrap::Mirror => {
            let m = i.rem_euclid(2 * n);
            if m < n { m } else { 2 * n - 1 - m }
        }
    };
    k as u32
}

impl TextureRef {
    /// The image: read from its file, or as already read; `Index` only where the glTF file
    /// that named it has read it.
    pub fn image(&self) -> Result<Arc<MapImage>, String> {
        match self {
            TextureRef::Image(i) => Ok(i.clone()),
            TextureRef::File(p) => {
                let image = image::open(p)
                    .map_err(|e| format!("the texture map {} cannot be read: {e}", p.display()))?
                    .to_rgba8();
                Ok(Arc::new(MapImage {
                    image,
                    wrap: [Wrap::Repeat; 2],
                }))
            }
            TextureRef::Index(n) => Err(format!(
                "a texture map by index ({{\"texture\": {n}}}) names a texture of the glTF file \
                 whose extras hold the style; elsewhere name an image file, as \
                 {{\"texture\": \"density.png\", \"channel\": \"r\"}}"
            )),
        }
    }
}

impl std::fmt::Display for MapSource {
    /// `COLOR_1.r`, `texture 2.g`, `texture density.png.r`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let c = |k: usize| ["r", "g", "b", "a"][k.min(3)];
        match self {
            MapSource::Attribute { attribute, channel } => write!(f, "{attribute}.{}", c(*channel)),
            MapSource::Texture {
                texture, channel, ..
            } => match texture {
                TextureRef::Index(n) => write!(f, "texture {n}.{}", c(*channel)),
                TextureRef::File(p) => write!(f, "texture {}.{}", p.display(), c(*channel)),
                TextureRef::Image(i) => {
                    let (w, h) = i.image.dimensions();
                    write!(f, "a {w}x{h} texture's {}", c(*channel))
                }
            },
        }
    }
}

/// The channel named `c`: one of r g b a or x y z w.
pub fn channel(c: &str) -> Option<usize> {
    match c {
        "r" | "x" => Some(0),
        "g" | "y" => Some(1),
        "b" | "z" => Some(2),
        "a" | "w" => Some(3),
        _ => None,
    }
}

impl std::str::FromStr for MapSource {
    type Err = String;
    /// `NAME.c` with `c` one of r g b a or x y z w: an attribute's channel.
    fn from_str(s: &str) -> Result<Self, String> {
        let (attribute, c) = s.rsplit_once('.').ok_or_else(|| {
            format!("'{s}' names no channel: write the attribute and its channel, as COLOR_1.r")
        })?;
        let channel = channel(c)
            .ok_or_else(|| format!("'{s}': the channel must be one of r g b a (or x y z w)"))?;
        Ok(Self::Attribute {
            attribute: attribute.to_string(),
            channel,
        })
    }
}

/// What a style paints onto its mesh: per-vertex map values and a flow attribute.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Painted {
    /// Per vertex: the density, size, opacity and colour-variance scales (1 where no map
    /// reads); `None` where the style has no maps.
    pub maps: Option<Vec<[f32; 4]>>,
    /// Per vertex: the flow vector (mesh space; its length, up to 1, the weight); `None`
    /// where the style has no flow.
    pub flow: Option<Vec<Vec3>>,
    /// The texture maps, where a style's maps read textures: channel k is map slot k's scale
    /// (255, no scaling, for a slot read per vertex or not at all), read at the mesh's UVs.
    /// The vertices' `maps` are then 1 in those slots.
    pub texture: Option<MapImage>,
    /// The flow texture, where a style's flow reads one ([`FlowSource::Texture`]): read at
    /// the mesh's UVs by the G-buffer, over the vertices' directions.
    pub flow_texture: Option<MapImage>,
}

impl Mesh {
    /// The attribute called `name`, or an error that lists the mesh's attributes.
    pub fn attribute(&self, name: &str) -> Result<&VertexAttribute, String> {
        self.attributes
            .iter()
            .find(|a| a.name == name)
            .ok_or_else(|| {
                let names: Vec<&str> = self.attributes.iter().map(|a| a.name.as_str()).collect();
                format!(
                    "the mesh has no vertex attribute {name} (its attributes: {})",
                    if names.is_empty() {
                        "none past POSITION, NORMAL, TEXCOORD and COLOR_0".to_string()
                    } else {
                        names.join(", ")
                    }
                )
            })
    }

    /// Reads `maps` (a key of [`MAP_KEYS`] by index, and its source) and `flow` (an
    /// attribute's name) from the mesh's attributes into [`Mesh::painted`]. A map value is
    /// clamped to 0..1; a vertex without the attribute keeps 1 (its map has no effect there)
    /// and no flow.
    pub fn paint(&mut self, maps: &[(usize, MapSource)], flow: Option<&str>) -> Result<(), String> {
        self.paint_maps(maps)?;
        if let Some(name) = flow {
            self.paint_flow(name)?;
        }
        Ok(())
    }

    /// Reads a flow texture onto the mesh ([`Painted::flow_texture`]), wrapped by `wrap`
    /// where given; the mesh needs UVs.
    pub fn paint_flow_texture(
        &mut self,
        texture: &TextureRef,
        wrap: Option<Wrap>,
    ) -> Result<(), String> {
        if self.uvs.len() != self.positions.len() {
            return Err(
                "a flow texture is read at the mesh's UVs, and the mesh has none \
                        (glTF TEXCOORD_0, OBJ vt)"
                    .into(),
            );
        }
        let mut image = (*texture.image()?).clone();
        if let Some(w) = wrap {
            image.wrap = [w; 2];
        }
        self.painted.flow_texture = Some(image);
        Ok(())
    }

    fn paint_maps(&mut self, maps: &[(usize, MapSource)]) -> Result<(), String> {
        let n = self.positions.len();
        if !maps.is_empty() {
            let mut values = vec![[1.0f32; 4]; n];
            let mut textures: Vec<(usize, Arc<MapImage>, usize)> = Vec::new();
            for (slot, source) in maps {
                match source {
                    MapSource::Attribute { attribute, channel } => {
                        let a = self.attribute(attribute)?;
                        for (v, x) in values.iter_mut().zip(&a.values) {
                            if let Some(x) = x {
                                let c = x[*channel];
                                v[*slot] = if c.is_finite() {
                                    c.clamp(0.0, 1.0)
                                } else {
                                    1.0
                                };
                            }
                        }
                    }
                    MapSource::Texture {
                        texture,
                        channel,
                        wrap,
                    } => {
                        let mut image = texture.image()?;
                        if let Some(w) = wrap.filter(|w| image.wrap != [*w; 2]) {
                            Arc::make_mut(&mut image).wrap = [w; 2];
                        }
                        textures.push((*slot, image, *channel));
                    }
                }
            }
            if !textures.is_empty() {
                if self.uvs.len() != n {
                    return Err(
                        "a texture map is read at the mesh's UVs, and the mesh has none \
                                (glTF TEXCOORD_0, OBJ vt)"
                            .into(),
                    );
                }
                self.painted.texture = Some(combine(&textures));
            }
            self.painted.maps = Some(values);
        }
        Ok(())
    }

    fn paint_flow(&mut self, name: &str) -> Result<(), String> {
        let a = self.attribute(name)?;
        // A colour attribute (glTF `COLOR_n`) holds a direction as a colour: 0.5 none, 1 one,
        // 0 minus one; any other attribute holds it as it is.
        let colour = name.starts_with("COLOR_");
        // In the mesh's own space: turned by the node transform baked into the vertex
        // (its weight, the length, kept).
        let baked = |i: usize, v: Vec3| match self.node_of.get(i) {
            Some(&k) => (self.node_linear[k as usize] * v).normalize_or_zero() * v.length(),
            None => v,
        };
        let flow = (a.values.iter().enumerate())
            .map(|(i, x)| {
                let v = x.map_or(Vec3::ZERO, |x| Vec3::new(x[0], x[1], x[2]));
                let v = if colour && x.is_some() {
                    v * 2.0 - Vec3::ONE
                } else {
                    v
                };
                baked(i, v.clamp_length_max(1.0))
            })
            .map(|v| if v.is_finite() { v } else { Vec3::ZERO })
            .collect();
        self.painted.flow = Some(flow);
        Ok(())
    }
}

/// One image of the four map slots from the texture maps `textures` (slot, image, channel):
/// at the largest one's size, each resampled bilinearly at the texel centres; 255 in the
/// slots no texture reads. It wraps as the first does.
fn combine(textures: &[(usize, Arc<MapImage>, usize)]) -> MapImage {
    let w = textures
        .iter()
        .map(|t| t.1.image.width())
        .max()
        .unwrap_or(1);
    let h = textures
        .iter()
        .map(|t| t.1.image.height())
        .max()
        .unwrap_or(1);
    let mut image = image::RgbaImage::from_pixel(w, h, image::Rgba([255; 4]));
    for (x, y, px) in image.enumerate_pixels_mut() {
        let uv = Vec2::new((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
        for (slot, source, channel) in textures {
            let same = source.image.dimensions() == (w, h);
            px.0[*slot] = if same {
                source.image.get_pixel(x, y).0[*channel]
            } else {
                (source.sample(uv)[*channel] * 255.0).round() as u8
            };
        }
    }
    MapImage {
        image,
        wrap: textures[0].1.wrap,
    }
}

/// A mesh's painted maps ready for the GPU: per vertex, and the texture maps with the UVs
/// they are read at.
#[derive(Clone, Debug, PartialEq)]
pub struct PreparedMaps {
    /// Per vertex: the four scales (1 in the slots a texture reads).
    pub vertices: Vec<[f32; 4]>,
    /// The texture maps and one UV a vertex, where a map reads a texture.
    pub texture: Option<(MapImage, Vec<[f32; 2]>)>,
}

/// The painted maps at each seed (what the surface anchor's Generate reads, binding 18): the
/// vertices' interpolated over the seed's triangle, times the texture maps at its
/// interpolated UV.
pub fn seed_maps(maps: &PreparedMaps, indices: &[u32], seeds: &[Seed]) -> Vec<[f32; 4]> {
    seeds
        .iter()
        .map(|seed| {
            let t = seed.triangle as usize * 3;
            let (bx, by) = (seed.bary[0], seed.bary[1]);
            let at = |k: usize| Vec4::from(maps.vertices[indices[t + k] as usize]);
            let (a, b, d) = (at(0), at(1), at(2));
            let mut m = a + (b - a) * bx + (d - a) * by;
            if let Some((image, uvs)) = &maps.texture {
                let uv = |k: usize| Vec2::from(uvs[indices[t + k] as usize]);
                let (ua, ub, ud) = (uv(0), uv(1), uv(2));
                m *= image.sample(ua + (ub - ua) * bx + (ud - ua) * by);
            }
            m.to_array()
        })
        .collect()
}

/// `directions` (a vertex's unit direction and confidence, [`super::stroke_directions`]) with
/// the flow painted over them: where a vertex's flow has a weight above 0, its direction
/// turns towards the flow projected onto the tangent plane (a line field: the flow's sign is
/// matched to the direction's first) by the weight, and its confidence rises to 1 by it.
pub fn comb(directions: &mut [[f32; 4]], normals: &[Vec3], flow: &[Vec3]) {
    for ((d, n), f) in directions.iter_mut().zip(normals).zip(flow) {
        let w = f.length().min(1.0);
        let along = (*f - *n * n.dot(*f)).normalize_or_zero();
        if w.is_nan() || w <= 0.0 || along == Vec3::ZERO {
            continue;
        }
        let old = Vec4::from(*d);
        let before = old.truncate();
        let along = if before.dot(along) < 0.0 {
            -along
        } else {
            along
        };
        let dir = (before * (1.0 - w) + along * w).normalize_or(along);
        *d = dir.extend(old.w + (1.0 - old.w) * w).to_array();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_sources_parse_and_say_what_is_wrong() {
        let attr = |a: &str, channel| MapSource::Attribute {
            attribute: a.into(),
            channel,
        };
        assert_eq!("COLOR_1.r".parse::<MapSource>(), Ok(attr("COLOR_1", 0)));
        assert_eq!(
            "_PAINTERLY.MAPS.w".parse::<MapSource>(),
            Ok(attr("_PAINTERLY.MAPS", 3))
        );
        assert!(
            "COLOR_1"
                .parse::<MapSource>()
                .unwrap_err()
                .contains("no channel")
        );
        assert!(
            "COLOR_1.q"
                .parse::<MapSource>()
                .unwrap_err()
                .contains("one of r g b a")
        );
    }

    fn ramp(w: u32, wrap: Wrap) -> MapImage {
        MapImage {
            image: image::RgbaImage::from_fn(w, 1, |x, _| {
                image::Rgba([(x * 255 / (w - 1)) as u8, 0, 128, 255])
            }),
            wrap: [wrap; 2],
        }
    }

    #[test]
    fn a_map_image_is_read_bilinearly_between_texel_centres_and_wrapped() {
        let r = ramp(5, Wrap::Clamp);
        // Texel centres are at (i + 0.5) / 5: values 0, 63, 127, 191, 255.
        let at = |u: f32| r.sample(Vec2::new(u, 0.5)).x * 255.0;
        assert!((at(0.1) - 0.0).abs() < 1e-3);
        assert!((at(0.5) - 127.0).abs() < 1e-3);
        assert!((at(0.4) - 95.0).abs() < 1e-3, "{}", at(0.4));
        // Clamped past the ends; repeated, the first half texel blends with the last.
        assert!((at(-3.0) - 0.0).abs() < 1e-3 && (at(7.0) - 255.0).abs() < 1e-3);
        let rep = ramp(5, Wrap::Repeat);
        assert!((rep.sample(Vec2::new(0.0, 0.5)).x * 255.0 - 127.5).abs() < 1e-3);
        assert!(
            (rep.sample(Vec2::new(1.1, 0.5)).x - rep.sample(Vec2::new(0.1, 0.5)).x).abs() < 1e-6
        );
        let mir = ramp(5, Wrap::Mirror);
        assert!(
            (mir.sample(Vec2::new(-0.1, 0.5)).x - mir.sample(Vec2::new(0.1, 0.5)).x).abs() < 1e-6
        );
        assert_eq!(wrap_index(f32::NAN, 5, Wrap::Repeat), 0);
    }

    #[test]
    fn texture_maps_combine_into_their_slots_and_scale_each_seed() {
        let wide = Arc::new(ramp(8, Wrap::Clamp));
        let narrow = Arc::new(ramp(2, Wrap::Clamp));
        let c = combine(&[(0, wide.clone(), 0), (2, narrow, 2)]);
        assert_eq!(c.image.dimensions(), (8, 1));
        let px: Vec<[u8; 4]> = c.image.pixels().map(|p| p.0).collect();
        assert_eq!(
            px.iter().map(|p| p[0]).collect::<Vec<_>>(),
            wide.image.pixels().map(|p| p.0[0]).collect::<Vec<_>>()
        );
        assert!(px.iter().all(|p| p[1] == 255 && p[2] == 128 && p[3] == 255));
        // A triangle whose u runs 0..1 along its second vertex: a seed there reads the ramp's
        // end, times its vertices' own maps.
        let maps = PreparedMaps {
            vertices: vec![[0.5, 1.0, 1.0, 1.0]; 3],
            texture: Some((c, vec![[0.0, 0.5], [1.0, 0.5], [0.0, 0.5]])),
        };
        let seeds = [
            Seed {
                bary: [1.0, 0.0],
                triangle: 0,
                rank: 0.0,
            },
            Seed {
                bary: [0.0, 0.0],
                triangle: 0,
                rank: 0.0,
            },
        ];
        let m = seed_maps(&maps, &[0, 1, 2], &seeds);
        assert!((m[0][0] - 0.5).abs() < 1e-6 && m[1][0] == 0.0, "{m:?}");
        assert!((m[0][2] - 128.0 / 255.0).abs() < 1e-6);
    }

    #[test]
    fn a_colour_attribute_holds_its_flow_as_a_colour() {
        let mut m = Mesh {
            positions: vec![Vec3::ZERO; 2],
            ..Default::default()
        };
        let values = vec![Some([1.0, 0.5, 0.5, 1.0]), Some([0.5, 0.0, 0.5, 1.0])];
        for name in ["COLOR_1", "_FLOW"] {
            m.attributes = vec![VertexAttribute {
                name: name.into(),
                values: values.clone(),
            }];
            m.paint(&[], Some(name)).unwrap();
            let f = m.painted.flow.clone().unwrap();
            if name == "COLOR_1" {
                assert_eq!(f, [Vec3::X, -Vec3::Y]);
            } else {
                assert_eq!(f[0], Vec3::new(1.0, 0.5, 0.5).clamp_length_max(1.0));
            }
        }
    }

    #[test]
    fn flow_turns_directions_by_its_weight_in_the_tangent_plane() {
        let n = [Vec3::Z; 4];
        let mut d = [
            [1.0, 0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0, 0.2],
            [1.0, 0.0, 0.0, 1.0],
            [0.0; 4],
        ];
        // Full weight along y (with a normal part that the projection drops); half weight;
        // none; a vertex with no direction of its own.
        let flow = [
            Vec3::new(0.0, 2.0, 5.0),
            Vec3::new(0.0, -0.5, 0.0),
            Vec3::ZERO,
            Vec3::new(0.0, 1.0, 0.0),
        ];
        comb(&mut d, &n, &flow);
        let close = |a: [f32; 4], b: [f32; 4]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-5);
        assert!(close(d[0], [0.0, 1.0, 0.0, 1.0]), "{:?}", d[0]);
        let h = std::f32::consts::FRAC_1_SQRT_2;
        // -y matched to +x's side: halfway between x and -y, confidence 0.2 + 0.8 * 0.5.
        assert!(close(d[1], [h, -h, 0.0, 0.6]), "{:?}", d[1]);
        assert_eq!(d[2], [1.0, 0.0, 0.0, 1.0]);
        assert!(close(d[3], [0.0, 1.0, 0.0, 1.0]), "{:?}", d[3]);
    }
}
