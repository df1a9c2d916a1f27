//! Cryptomatte (Psyop's specification 1.1.0): per pixel, the objects and materials that cover
//! it, each as a hash of its name and the fraction of the pixel it covers, ranked by that
//! fraction, so that a compositor isolates any of them with soft edges from one file.
//!
//! The GPU's part is the Cryptomatte pass ([`crate::render::passes::cryptomatte`]): the frame's
//! objects drawn again into a target [`CryptoSamples::per_side`] times the frame's size each
//! way, every sample holding its object and material. The ranking is here, on the CPU:
//! [`CryptoSamples::matte`] counts each pixel's samples by name. The EXR writer
//! ([`crate::aov`]) writes each [`Matte`] as the specification's layers
//! (`CryptoObject00.R`, ...) with the manifest in the header.
//!
//! What a matte covers is the surface, as a path tracer's Cryptomatte does: a stroke that
//! bleeds past its object's edge belongs to the `style` layer's object, not to its matte.

/// The hash the specification names, in the header's `hash` attribute.
pub const HASH: &str = "MurmurHash3_32";
/// How an id's bits become a channel's float, in the header's `conversion` attribute.
pub const CONVERSION: &str = "uint32_to_float32";
/// Ranks written per pixel unless a caller asks for another count (two EXR layers of two
/// ranks each, the fourth rank left zero).
pub const DEFAULT_RANKS: usize = 3;
/// Samples per pixel side unless a caller asks for another count: 16 samples a pixel, so
/// coverage comes in sixteenths.
pub const DEFAULT_PER_SIDE: u32 = 4;
/// The object layer's type name.
pub const OBJECT: &str = "CryptoObject";
/// The material layer's type name.
pub const MATERIAL: &str = "CryptoMaterial";

/// The Cryptomatte pass's output: its samples and the names they stand for.
#[derive(Clone, Debug, PartialEq)]
pub struct CryptoSamples {
    /// The frame's width in pixels.
    pub width: u32,
    /// The frame's height in pixels.
    pub height: u32,
    /// Samples per pixel side (the target is this many times the frame's size each way).
    pub per_side: u32,
    /// Row-major from the top, `width * per_side` by `height * per_side`: each sample's
    /// object (its place in the frame + 1, 0 the background) in the low 16 bits and its
    /// material (its index in that object's `materials` + 1) in the high 16 bits.
    pub samples: Vec<u32>,
    /// Each object's name, in frame order.
    pub objects: Vec<String>,
    /// Each object's materials' names, as its samples' material indices name them.
    pub materials: Vec<Vec<String>>,
}

/// Which of the two mattes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MatteKind {
    /// `CryptoObject`: by object name.
    Object,
    /// `CryptoMaterial`: by material name.
    Material,
}

impl MatteKind {
    /// The layer's type name (the EXR's layer prefix and the header's `name`).
    pub fn type_name(self) -> &'static str {
        match self {
            Self::Object => OBJECT,
            Self::Material => MATERIAL,
        }
    }
}

/// One Cryptomatte layer of a frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Matte {
    /// Which matte.
    pub kind: MatteKind,
    /// Its names, each once, in first-use order (the manifest's).
    pub names: Vec<String>,
    /// Ranks per pixel.
    pub ranks: usize,
    /// Per pixel, row-major from the top, `ranks` pairs of (an index into `names` + 1, its
    /// coverage), by coverage from the largest; (0, 0) past the names that cover the pixel.
    pub pixels: Vec<(u32, f32)>,
}

/// A name's id bits: MurmurHash3_32 of its UTF-8 bytes (seed 0), with the exponent's lowest
/// bit flipped where the exponent is all zeros or all ones, so that the float of these bits is
/// never a denormal, an infinity or a NaN (the specification's rule). The manifest writes
/// these bits in hex; a channel holds their float ([`id`]).
pub fn hash(name: &str) -> u32 {
    // Reading from a byte slice cannot fail.
    let h = murmur3::murmur3_32(&mut name.as_bytes(), 0).unwrap_or_default();
    let exponent = (h >> 23) & 0xff;
    if exponent == 0 || exponent == 0xff {
        h ^ (1 << 23)
    } else {
        h
    }
}

/// A name's id as a channel holds it: the float of [`hash`]'s bits.
pub fn id(name: &str) -> f32 {
    f32::from_bits(hash(name))
}

/// The header's key of a layer: the first seven hex digits of its type name's hash.
pub fn key(type_name: &str) -> String {
    format!("{:08x}", hash(type_name))[..7].to_string()
}

/// The manifest: a JSON object of each name and its id bits in eight hex digits.
pub fn manifest(names: &[String]) -> String {
    let map: serde_json::Map<String, serde_json::Value> = names
        .iter()
        .map(|n| (n.clone(), format!("{:08x}", hash(n)).into()))
        .collect();
    serde_json::Value::Object(map).to_string()
}

impl CryptoSamples {
    /// The matte of `kind` with `ranks` ranks per pixel: each pixel's samples counted by
    /// name (objects or materials of one name are one), the background's left out, so that a
    /// pixel's coverages sum to the part of it the objects cover.
    pub fn matte(&self, kind: MatteKind, ranks: usize) -> Matte {
        // Each (object, material) sample value's name index + 1, by object and material.
        let mut names: Vec<String> = Vec::new();
        let mut index_of = |name: &str| match names.iter().position(|n| n == name) {
            Some(i) => i as u32 + 1,
            None => {
                names.push(name.to_string());
                names.len() as u32
            }
        };
        let table: Vec<Vec<u32>> = (self.objects.iter().zip(&self.materials))
            .map(|(object, materials)| match kind {
                MatteKind::Object => vec![index_of(object)],
                MatteKind::Material => materials.iter().map(|m| index_of(m)).collect(),
            })
            .collect();
        let name_of = |sample: u32| -> u32 {
            let (object, material) = (sample & 0xffff, sample >> 16);
            let Some(row) = object.checked_sub(1).and_then(|o| table.get(o as usize)) else {
                return 0;
            };
            match kind {
                MatteKind::Object => row[0],
                MatteKind::Material => material
                    .checked_sub(1)
                    .and_then(|m| row.get(m as usize).copied())
                    .unwrap_or(0),
            }
        };
        let s = self.per_side as usize;
        let (w, h) = (self.width as usize, self.height as usize);
        let per_pixel = (s * s) as f32;
        let mut pixels = Vec::with_capacity(w * h * ranks);
        let mut counts: Vec<(u32, u32)> = Vec::with_capacity(s * s);
        for y in 0..h {
            for x in 0..w {
                counts.clear();
                for sy in 0..s {
                    let row = (y * s + sy) * w * s + x * s;
                    for &sample in &self.samples[row..row + s] {
                        let name = name_of(sample);
                        if name == 0 {
                            continue;
                        }
                        match counts.iter_mut().find(|c| c.0 == name) {
                            Some(c) => c.1 += 1,
                            None => counts.push((name, 1)),
                        }
                    }
                }
                // By coverage, then by name for a fixed order between equals.
                counts.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
                for r in 0..ranks {
                    pixels.push(
                        counts
                            .get(r)
                            .map_or((0, 0.0), |&(n, c)| (n, c as f32 / per_pixel)),
                    );
                }
            }
        }
        Matte {
            kind,
            names,
            ranks,
            pixels,
        }
    }
}

impl Matte {
    /// Its EXR layers' channels, each as its name (`CryptoObject00.R`) and its samples:
    /// layer `k` holds ranks `2k` and `2k + 1` as (id, coverage, id, coverage), a rank past
    /// `ranks` zero.
    pub fn channels(&self) -> Vec<(String, Vec<f32>)> {
        let ids: Vec<f32> = self.names.iter().map(|n| id(n)).collect();
        let n = self.pixels.len() / self.ranks.max(1);
        let mut out = Vec::new();
        for layer in 0..self.ranks.div_ceil(2) {
            for (c, channel) in ["R", "G", "B", "A"].into_iter().enumerate() {
                let rank = 2 * layer + c / 2;
                let values = (0..n).map(|p| {
                    if rank >= self.ranks {
                        return 0.0;
                    }
                    let (name, coverage) = self.pixels[p * self.ranks + rank];
                    match (c % 2, name.checked_sub(1)) {
                        (_, None) => 0.0,
                        (0, Some(i)) => ids[i as usize],
                        (_, Some(_)) => coverage,
                    }
                });
                let name = format!("{}{layer:02}.{channel}", self.kind.type_name());
                out.push((name, values.collect()));
            }
        }
        out
    }

    /// The header's attributes of this layer: `cryptomatte/<key>/name`, `hash`, `conversion`
    /// and `manifest`.
    pub fn header(&self) -> Vec<(String, String)> {
        let name = self.kind.type_name();
        let at = |what: &str| format!("cryptomatte/{}/{what}", key(name));
        vec![
            (at("name"), name.to_string()),
            (at("hash"), HASH.to_string()),
            (at("conversion"), CONVERSION.to_string()),
            (at("manifest"), manifest(&self.names)),
        ]
    }

    /// Each pixel's coverage by the name at `names[i]` (0 where it is not among the pixel's
    /// ranks): the matte a compositor's Cryptomatte node pulls for it.
    pub fn coverage_of(&self, i: usize) -> Vec<f32> {
        let want = i as u32 + 1;
        self.pixels
            .chunks_exact(self.ranks.max(1))
            .map(|ranks| ranks.iter().filter(|r| r.0 == want).map(|r| r.1).sum())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_murmur3_with_the_exponent_rule() {
        // MurmurHash3_32 (x86, seed 0) of "bunny" is 0x1385_1f36 (Python's mmh3 gives
        // 327490166): a normal float's exponent, so its bits stay.
        assert_eq!(hash("bunny"), 327_490_166);
        assert!(id("bunny").is_normal());
        // No name's id is a denormal, an infinity or a NaN.
        for i in 0..20_000 {
            let name = format!("object {i}");
            let f = id(&name);
            assert!(f.is_normal(), "{name}: {f:e}");
            assert_eq!(f.to_bits() ^ hash(&name), 0);
        }
        assert_eq!(key(OBJECT).len(), 7);
    }

    #[test]
    fn ranks_count_samples_by_name_and_leave_the_background_out() {
        // One pixel of 2x2 samples: object 1 three times, the background once; a second
        // pixel all object 2, whose name is object 1's (one name, one id).
        let samples = vec![
            1 | 1 << 16,
            1 | 1 << 16,
            2 | 1 << 16,
            2 | 1 << 16,
            1 | 1 << 16,
            0,
            2 | 2 << 16,
            2 | 2 << 16,
        ];
        let crypto = CryptoSamples {
            width: 2,
            height: 1,
            per_side: 2,
            samples,
            objects: vec!["a".into(), "b".into()],
            materials: vec![vec!["red".into()], vec!["red".into(), "blue".into()]],
        };
        let objects = crypto.matte(MatteKind::Object, 2);
        assert_eq!(objects.names, ["a", "b"]);
        assert_eq!(objects.pixels, [(1, 0.75), (0, 0.0), (2, 1.0), (0, 0.0)]);
        let materials = crypto.matte(MatteKind::Material, 2);
        assert_eq!(materials.names, ["red", "blue"]);
        // Object b's first material is red, as a's is: the second pixel is half red.
        assert_eq!(materials.pixels[2..], [(1, 0.5), (2, 0.5)]);
        let channels = objects.channels();
        let names: Vec<&str> = channels.iter().map(|c| c.0.as_str()).collect();
        assert_eq!(
            names,
            [
                "CryptoObject00.R",
                "CryptoObject00.G",
                "CryptoObject00.B",
                "CryptoObject00.A"
            ]
        );
        assert_eq!(channels[0].1, [id("a"), id("b")]);
        assert_eq!(channels[1].1, [0.75, 1.0]);
        assert_eq!(objects.coverage_of(0), [0.75, 0.0]);
    }
}
