//! What a surface is made of beyond its shape: per-vertex colours and base-colour textures, as
//! glTF materials and OBJ `.mtl` files give them, and their GPU form ([`MaterialData`]).
//!
//! painterly's colours are display-referred (the Gooch constants, the background and the 8-bit
//! output are all such values), so a texture is sampled as stored and a file's linear colours
//! (glTF base colour factors and `COLOR_0`) are encoded to sRGB on load. The albedo is the
//! product of the three in that space: sRGB encoding is close to a power law, so the product of
//! encoded values is close to the encoding of the linear product.

use glam::Vec4;

use crate::pod::{MaterialVertex, NO_TEXTURE};

/// How a texture coordinate outside 0..1 is brought back (glTF's sampler wrap modes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Wrap {
    /// The texture tiles.
    #[default]
    Repeat,
    /// The edge texel continues.
    Clamp,
    /// The texture tiles, every other copy mirrored.
    Mirror,
}

impl Wrap {
    fn bits(self) -> u32 {
        match self {
            Wrap::Repeat => 0,
            Wrap::Clamp => 1,
            Wrap::Mirror => 2,
        }
    }

    /// `t` brought into 0..=1, as the G-buffer shader does it.
    pub fn apply(self, t: f32) -> f32 {
        match self {
            Wrap::Repeat => t - t.floor(),
            Wrap::Clamp => t.clamp(0.0, 1.0),
            Wrap::Mirror => 1.0 - ((t * 0.5 - (t * 0.5).floor()) * 2.0 - 1.0).abs(),
        }
    }
}

/// A base-colour texture and how it is sampled.
#[derive(Clone, Debug, PartialEq)]
pub struct AlbedoTexture {
    /// The texels (RGBA, 8 bits, display-referred as stored).
    pub image: image::RgbaImage,
    /// Wrap mode of u and of v.
    pub wrap: [Wrap; 2],
    /// Nearest-texel magnification (else bilinear); a mesh's textures are magnified nearest only
    /// when all of them ask for it.
    pub nearest: bool,
}

/// Side of every layer of a mesh's texture array: the largest texture's, at most this.
pub const MAX_TEXTURE_SIDE: u32 = 2048;

/// A mesh's surface colour, ready for the GPU: one [`MaterialVertex`] per vertex and the
/// textures its layers come from.
#[derive(Clone, Debug, PartialEq)]
pub struct MaterialData {
    /// One record per vertex of the mesh.
    pub vertices: Vec<MaterialVertex>,
    /// Whether the colours carry anything (else every vertex is white and the `vertex_color`
    /// effect has nothing to do).
    pub has_colors: bool,
    /// The texture array's layers, one per texture; empty: no texture.
    pub textures: Vec<AlbedoTexture>,
}

impl MaterialData {
    /// The records of `n` vertices from the mesh's optional attributes; `None` when the mesh
    /// has neither colours nor textures.
    pub(super) fn new(
        n: usize,
        colors: &[Vec4],
        uvs: &[glam::Vec2],
        texture_of: &[u32],
        textures: Vec<AlbedoTexture>,
    ) -> Option<Self> {
        let has_colors =
            colors.len() == n && colors.iter().any(|c| c.truncate() != glam::Vec3::ONE);
        let textured = !textures.is_empty() && texture_of.len() == n && uvs.len() == n;
        if !has_colors && !textured {
            return None;
        }
        let vertices = (0..n)
            .map(|i| {
                let color = if has_colors { colors[i] } else { Vec4::ONE };
                let (uv, layer, sampling) = match textured.then(|| texture_of[i]) {
                    Some(t) if t != NO_TEXTURE => {
                        let tex = &textures[t as usize];
                        let bits = MaterialVertex::sampling(tex.wrap[0].bits(), tex.wrap[1].bits());
                        (uvs[i].to_array(), t, bits)
                    }
                    _ => ([0.0; 2], NO_TEXTURE, 0),
                };
                MaterialVertex {
                    color: color.to_array(),
                    uv,
                    layer,
                    sampling,
                }
            })
            .collect();
        Some(Self {
            vertices,
            has_colors,
            textures: if textured { textures } else { Vec::new() },
        })
    }

    /// The side of the texture array's layers: the largest texture's width and height, each at
    /// most [`MAX_TEXTURE_SIDE`].
    pub fn layer_size(&self) -> (u32, u32) {
        let w = self
            .textures
            .iter()
            .map(|t| t.image.width())
            .max()
            .unwrap_or(1);
        let h = self
            .textures
            .iter()
            .map(|t| t.image.height())
            .max()
            .unwrap_or(1);
        (w.clamp(1, MAX_TEXTURE_SIDE), h.clamp(1, MAX_TEXTURE_SIDE))
    }

    /// Bytes of the texture array with its mip chains (what [`MaterialData::layer_mips`] fills).
    pub fn texture_bytes(&self) -> u64 {
        let (mut w, mut h) = self.layer_size();
        let mut texels = 0u64;
        loop {
            texels += w as u64 * h as u64;
            if w == 1 && h == 1 {
                break;
            }
            (w, h) = ((w / 2).max(1), (h / 2).max(1));
        }
        4 * texels * self.textures.len() as u64
    }

    /// Each layer's mip chain at [`MaterialData::layer_size`] (level 0 first, each half the
    /// last, box-filtered, down to 1x1), as the GPU texture array holds them.
    pub fn layer_mips(&self) -> Vec<Vec<image::RgbaImage>> {
        let (w, h) = self.layer_size();
        self.textures
            .iter()
            .map(|t| {
                let base = if t.image.dimensions() == (w, h) {
                    t.image.clone()
                } else {
                    image::imageops::resize(&t.image, w, h, image::imageops::FilterType::Triangle)
                };
                let mut chain = vec![base];
                while let Some(last) = chain.last().filter(|l| l.width() > 1 || l.height() > 1) {
                    let (lw, lh) = ((last.width() / 2).max(1), (last.height() / 2).max(1));
                    let next = image::imageops::resize(
                        last,
                        lw,
                        lh,
                        image::imageops::FilterType::Triangle,
                    );
                    chain.push(next);
                }
                chain
            })
            .collect()
    }
}

/// An sRGB encoding of a linear colour channel (IEC 61966-2-1), for a file's linear colours.
pub fn linear_to_srgb(c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// The linear light of an sRGB-encoded channel (IEC 61966-2-1): the inverse of
/// [`linear_to_srgb`].
pub fn srgb_to_linear(v: f32) -> f32 {
    if v <= 0.040_45 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_modes_match_the_gltf_meaning() {
        assert!((Wrap::Repeat.apply(1.25) - 0.25).abs() < 1e-6);
        assert!((Wrap::Repeat.apply(-0.25) - 0.75).abs() < 1e-6);
        assert_eq!(Wrap::Clamp.apply(1.7), 1.0);
        assert_eq!(Wrap::Clamp.apply(-0.2), 0.0);
        assert!((Wrap::Mirror.apply(1.25) - 0.75).abs() < 1e-6);
        assert!((Wrap::Mirror.apply(0.25) - 0.25).abs() < 1e-6);
        assert!((Wrap::Mirror.apply(-0.25) - 0.25).abs() < 1e-6);
    }

    #[test]
    fn texture_bytes_count_every_mip_of_every_layer() {
        let tex = |w, h| AlbedoTexture {
            image: image::RgbaImage::new(w, h),
            wrap: [Wrap::Repeat; 2],
            nearest: false,
        };
        let m = MaterialData {
            vertices: Vec::new(),
            has_colors: false,
            textures: vec![tex(5, 3), tex(2, 2)],
        };
        let built: u64 = m
            .layer_mips()
            .iter()
            .flatten()
            .map(|l| 4 * l.width() as u64 * l.height() as u64)
            .sum();
        assert_eq!(m.texture_bytes(), built);
    }

    #[test]
    fn srgb_encoding_hits_its_fixed_points() {
        assert_eq!(linear_to_srgb(0.0), 0.0);
        assert!((linear_to_srgb(1.0) - 1.0).abs() < 1e-6);
        assert!((linear_to_srgb(0.214_041) - 0.5).abs() < 1e-3);
        // The decode inverts it: 50 % grey in sRGB is about 21.4 % linear light.
        assert!((srgb_to_linear(0.5) - 0.2140).abs() < 1e-3);
        for v in [0.0, 0.02, 0.3, 0.7, 1.0] {
            assert!((linear_to_srgb(srgb_to_linear(v)) - v).abs() < 1e-6, "{v}");
        }
    }
}
