//! Surface seeds kept on disk, by the content of what they are made from: a mesh's seeds are
//! a pure function of its positions, its triangles, the count and the seed
//! ([`super::seeds::seeds`]), and making the knot's 500,000 takes about 2 s of CPU, so a
//! render, a farm task or a Blender frame of a mesh seen before reads them back instead (a few
//! milliseconds for the knot's 8 MB).
//!
//! A file is named by the BLAKE3 digest of the inputs and [`SEEDS_VERSION`], and holds the
//! digest of its own contents: a file that is short, altered or from another version is not
//! used (it is made again and rewritten). Files are written beside their name and renamed, so
//! a reader never sees half of one; the folder keeps the newest [`KEEP`] files.
//!
//! The library writes nothing unless asked ([`crate::Renderer::with_seed_cache`]); the
//! `painterly` program, the Python package and the Blender add-on ask for
//! [`SeedCache::user`]: `$PAINTERLY_CACHE` if set (`off` for none), else the user's cache
//! folder (`~/.cache/painterly/seeds` on Linux).

use std::path::{Path, PathBuf};

use glam::Vec3;

use super::seeds::{Cluster, RANK_BANDS, Seed, SeedError, SeedSet, seeds};

/// The version of the seed construction: part of every file's name, so seeds made by another
/// construction are never read. `seed_cache::tests::the_seeds_are_the_versions` pins a
/// digest of some seeds: a change to the construction fails it, and bumps this.
pub const SEEDS_VERSION: u32 = 1;

/// Files the folder keeps (the newest by modification time).
pub const KEEP: usize = 32;

const MAGIC: &[u8; 16] = b"painterly.seeds1";
const CLUSTER_BYTES: usize = RANK_BANDS * 8 + 32;

/// Where the seed sets of meshes are kept.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SeedCache {
    dir: PathBuf,
}

/// How a seed set was had.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CacheOutcome {
    /// Read from the folder.
    Hit,
    /// Made (and written, unless writing failed: then a warning says why).
    Made,
}

impl SeedCache {
    /// A cache in `dir` (made when first written).
    pub fn new(dir: impl Into<PathBuf>) -> Self {
        Self { dir: dir.into() }
    }

    /// The user's cache: `$PAINTERLY_CACHE` if set (`off` or empty: none), else
    /// `painterly/seeds` in the platform's cache folder; none where there is no such folder
    /// (a browser).
    pub fn user() -> Option<Self> {
        match std::env::var_os("PAINTERLY_CACHE") {
            Some(v) if v.is_empty() || v == "off" => None,
            Some(v) => Some(Self::new(PathBuf::from(v).join("seeds"))),
            None => dirs::cache_dir().map(|d| Self::new(d.join("painterly").join("seeds"))),
        }
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The file of these inputs.
    pub fn path(&self, positions: &[Vec3], indices: &[u32], n: u32, seed: u32) -> PathBuf {
        let mut h = blake3::Hasher::new();
        h.update(&SEEDS_VERSION.to_le_bytes());
        h.update(&n.to_le_bytes());
        h.update(&seed.to_le_bytes());
        h.update(&(positions.len() as u64).to_le_bytes());
        h.update(bytemuck::cast_slice(positions));
        h.update(bytemuck::cast_slice(indices));
        self.dir
            .join(format!("{}.seeds", &h.finalize().to_hex()[..32]))
    }

    /// The seeds of these inputs: read back where a good file has them, else made and
    /// written. Exactly [`seeds`]'s result either way.
    pub fn seeds(
        &self,
        positions: &[Vec3],
        indices: &[u32],
        n: u32,
        seed: u32,
    ) -> Result<(SeedSet, CacheOutcome), SeedError> {
        let path = self.path(positions, indices, n, seed);
        if let Some(set) = std::fs::read(&path).ok().and_then(|b| decode(&b)) {
            return Ok((set, CacheOutcome::Hit));
        }
        let set = seeds(positions, indices, n, seed)?;
        if let Err(e) = self.write(&path, &encode(&set)) {
            log::warn!(
                "could not keep the surface seeds in {} ({e}); they are made again next time \
                 (PAINTERLY_CACHE names another folder, or off)",
                self.dir.display()
            );
        }
        Ok((set, CacheOutcome::Made))
    }

    fn write(&self, path: &Path, bytes: &[u8]) -> std::io::Result<()> {
        std::fs::create_dir_all(&self.dir)?;
        let tmp = path.with_extension(format!("tmp{}", std::process::id()));
        std::fs::write(&tmp, bytes)?;
        std::fs::rename(&tmp, path).inspect_err(|_| {
            let _ = std::fs::remove_file(&tmp);
        })?;
        self.prune();
        Ok(())
    }

    /// Removes all but the newest [`KEEP`] seed files.
    fn prune(&self) {
        let Ok(entries) = std::fs::read_dir(&self.dir) else {
            return;
        };
        let mut files: Vec<(std::time::SystemTime, PathBuf)> = entries
            .flatten()
            .filter(|e| e.path().extension().is_some_and(|x| x == "seeds"))
            .filter_map(|e| Some((e.metadata().ok()?.modified().ok()?, e.path())))
            .collect();
        if files.len() > KEEP {
            files.sort();
            for (_, p) in &files[..files.len() - KEEP] {
                let _ = std::fs::remove_file(p);
            }
        }
    }
}

/// The file's bytes: magic, counts, area, seeds, clusters, then the digest of all before.
fn encode(set: &SeedSet) -> Vec<u8> {
    let mut b = Vec::with_capacity(64 + set.seeds.len() * 16 + set.clusters.len() * CLUSTER_BYTES);
    b.extend_from_slice(MAGIC);
    b.extend_from_slice(&(set.seeds.len() as u64).to_le_bytes());
    b.extend_from_slice(&(set.clusters.len() as u64).to_le_bytes());
    b.extend_from_slice(&set.area.to_le_bytes());
    for s in &set.seeds {
        for v in [
            s.bary[0].to_bits(),
            s.bary[1].to_bits(),
            s.triangle,
            s.rank.to_bits(),
        ] {
            b.extend_from_slice(&v.to_le_bytes());
        }
    }
    for c in &set.clusters {
        for span in c.spans {
            b.extend_from_slice(&span[0].to_le_bytes());
            b.extend_from_slice(&span[1].to_le_bytes());
        }
        let floats = [
            c.center.x, c.center.y, c.center.z, c.radius, c.axis.x, c.axis.y, c.axis.z,
        ];
        for f in floats.into_iter().chain([c.cos_spread]) {
            b.extend_from_slice(&f.to_le_bytes());
        }
    }
    let digest = blake3::hash(&b);
    b.extend_from_slice(digest.as_bytes());
    b
}

/// The set in `bytes`, or `None` where they are not a whole, unaltered file of this format.
fn decode(bytes: &[u8]) -> Option<SeedSet> {
    let (body, digest) = bytes.split_at_checked(bytes.len().checked_sub(32)?)?;
    if blake3::hash(body).as_bytes() != digest || !body.starts_with(MAGIC) {
        return None;
    }
    let mut r = Reader(&body[MAGIC.len()..]);
    let (n, clusters) = (r.u64()? as usize, r.u64()? as usize);
    let area = f64::from_bits(r.u64()?);
    if r.0.len()
        != n.checked_mul(16)?
            .checked_add(clusters.checked_mul(CLUSTER_BYTES)?)?
    {
        return None;
    }
    let seeds = (0..n)
        .map(|_| {
            Some(Seed {
                bary: [r.f32()?, r.f32()?],
                triangle: r.u32()?,
                rank: r.f32()?,
            })
        })
        .collect::<Option<Vec<_>>>()?;
    let clusters = (0..clusters)
        .map(|_| {
            let mut spans = [[0u32; 2]; RANK_BANDS];
            for span in &mut spans {
                *span = [r.u32()?, r.u32()?];
            }
            Some(Cluster {
                spans,
                center: Vec3::new(r.f32()?, r.f32()?, r.f32()?),
                radius: r.f32()?,
                axis: Vec3::new(r.f32()?, r.f32()?, r.f32()?),
                cos_spread: r.f32()?,
            })
        })
        .collect::<Option<Vec<_>>>()?;
    Some(SeedSet {
        seeds,
        clusters,
        area,
    })
}

struct Reader<'a>(&'a [u8]);

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> Option<[u8; N]> {
        let (head, rest) = self.0.split_first_chunk::<N>()?;
        self.0 = rest;
        Some(*head)
    }
    fn u32(&mut self) -> Option<u32> {
        self.take().map(u32::from_le_bytes)
    }
    fn u64(&mut self) -> Option<u64> {
        self.take().map(u64::from_le_bytes)
    }
    fn f32(&mut self) -> Option<f32> {
        self.take().map(f32::from_le_bytes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::mesh::shapes::Builtin;

    fn temp(name: &str) -> SeedCache {
        let dir =
            std::env::temp_dir().join(format!("painterly-seeds-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        SeedCache::new(dir)
    }

    #[test]
    fn the_seeds_are_the_versions() {
        let m = Builtin::Torus.mesh();
        let digest = blake3::hash(&encode(&seeds(&m.positions, &m.indices, 5_000, 3).unwrap()));
        assert_eq!(
            (SEEDS_VERSION, &digest.to_hex()[..16]),
            (1, "c2704a0ddca0c940"),
            "the seeds changed: bump SEEDS_VERSION and pin the new digest here"
        );
    }

    #[test]
    fn a_kept_set_reads_back_as_the_made_one() {
        let m = Builtin::Torus.mesh();
        let cache = temp("roundtrip");
        let (made, o1) = cache.seeds(&m.positions, &m.indices, 5_000, 3).unwrap();
        let (read, o2) = cache.seeds(&m.positions, &m.indices, 5_000, 3).unwrap();
        assert_eq!((o1, o2), (CacheOutcome::Made, CacheOutcome::Hit));
        assert_eq!(read, made);
        assert_eq!(made, seeds(&m.positions, &m.indices, 5_000, 3).unwrap());
        // Other inputs, other files.
        let p = |n, s| cache.path(&m.positions, &m.indices, n, s);
        assert_ne!(p(5_000, 3), p(5_000, 4));
        assert_ne!(p(5_000, 3), p(5_001, 3));
        let mut moved = m.positions.clone();
        moved[0].x += 1e-6;
        assert_ne!(p(5_000, 3), cache.path(&moved, &m.indices, 5_000, 3));
        let _ = std::fs::remove_dir_all(cache.dir());
    }

    #[test]
    fn a_damaged_file_is_made_again_and_rewritten() {
        let m = Builtin::Sphere.mesh();
        let cache = temp("damaged");
        let (made, _) = cache.seeds(&m.positions, &m.indices, 2_000, 1).unwrap();
        let path = cache.path(&m.positions, &m.indices, 2_000, 1);
        let good = std::fs::read(&path).unwrap();
        let mut flipped = good.clone();
        flipped[100] ^= 1;
        for bad in [
            flipped,
            good[..good.len() - 1].to_vec(),
            Vec::new(),
            vec![0; 31],
        ] {
            assert_eq!(decode(&bad), None);
            std::fs::write(&path, &bad).unwrap();
            let (again, o) = cache.seeds(&m.positions, &m.indices, 2_000, 1).unwrap();
            assert_eq!((again, o), (made.clone(), CacheOutcome::Made));
            assert_eq!(std::fs::read(&path).unwrap(), good);
        }
        let _ = std::fs::remove_dir_all(cache.dir());
    }

    #[test]
    fn an_unwritable_folder_still_gives_the_seeds() {
        let m = Builtin::Sphere.mesh();
        let file =
            std::env::temp_dir().join(format!("painterly-seeds-file-{}", std::process::id()));
        std::fs::write(&file, b"not a folder").unwrap();
        let cache = SeedCache::new(file.join("seeds"));
        let (set, o) = cache.seeds(&m.positions, &m.indices, 1_000, 1).unwrap();
        assert_eq!(o, CacheOutcome::Made);
        assert_eq!(set, seeds(&m.positions, &m.indices, 1_000, 1).unwrap());
        let _ = std::fs::remove_file(&file);
    }

    #[test]
    fn the_folder_keeps_the_newest_files() {
        let m = Builtin::Plane.mesh();
        let cache = temp("prune");
        for s in 0..(KEEP as u32 + 5) {
            cache.seeds(&m.positions, &m.indices, 64, s).unwrap();
        }
        let count = std::fs::read_dir(cache.dir()).unwrap().count();
        assert_eq!(count, KEEP);
        let _ = std::fs::remove_dir_all(cache.dir());
    }
}
