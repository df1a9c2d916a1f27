//! A size check of USD's binary format (`.usdc`, "crate" files) before the `openusd` crate
//! reads one.
//!
//! openusd 0.6 allocates what a count read from the file asks for before it reads that many
//! values, and it follows a dictionary's or time samples' offsets recursively with no bound.
//! An absurd count fails the allocation, and Rust aborts the process; a cycle of offsets
//! overflows the stack. Neither can be caught. This module walks the same structure and
//! values first, reading each count and offset as openusd would, and refuses the file where
//! an allocation would pass its budget or a value nests deeper than [`MAX_DEPTH`].
//!
//! It checks sizes only: a file it passes may still be broken, and openusd then says so. Its
//! bound is far above what a real file needs (64 MiB plus 1,024 times the file's length for any
//! one allocation), so it refuses no file that Pixar's library writes.
//!
//! Text files (`.usda`) and crate files alike have their prim names checked ([`prim_names`]):
//! openusd composes a prim named with path characters (`"a\\:b"`, which Pixar's library
//! refuses) into a path that is its own parent and recurses until the stack overflows. A text
//! file's brackets may nest at most [`MAX_NESTING`] deep (openusd's parser recurses into each).

/// How deep values may nest (dictionaries in dictionaries, time samples of dictionaries).
pub const MAX_DEPTH: u32 = 64;

/// How deep a text file's brackets may nest.
pub const MAX_NESTING: usize = 256;

/// The bytes of a crate file, read at positions with bounds checked.
struct Crate<'a> {
    b: &'a [u8],
    /// The most bytes one allocation may take: 64 MiB plus 1,024 times the file's length.
    budget: u128,
    /// Version (major, minor).
    version: (u8, u8),
    /// Steps left for the value walk (a loop of offsets ends here).
    steps: std::cell::Cell<u64>,
}

type Check<T> = Result<T, String>;

impl Crate<'_> {
    /// The `N` bytes at `pos`.
    fn at<const N: usize>(&self, pos: u64) -> Check<[u8; N]> {
        let past = || format!("offset {pos} past the file's {} bytes", self.b.len());
        let p = usize::try_from(pos).map_err(|_| past())?;
        let bytes = self.b.get(p..p.saturating_add(N)).ok_or_else(past)?;
        Ok(bytes.try_into().expect("N bytes"))
    }

    fn u64_at(&self, pos: u64) -> Check<u64> {
        self.at(pos).map(u64::from_le_bytes)
    }

    fn u32_at(&self, pos: u64) -> Check<u64> {
        self.at(pos).map(|b| u32::from_le_bytes(b) as u64)
    }

    fn u8_at(&self, pos: u64) -> Check<u8> {
        self.at::<1>(pos).map(|b| b[0])
    }

    /// `count` values of `size` bytes, as one allocation of openusd's.
    fn alloc(&self, count: u64, size: u64, what: &str) -> Check<()> {
        let bytes = count as u128 * size as u128;
        if bytes > self.budget {
            return Err(format!(
                "{what} asks for {count} values ({bytes} bytes), past what a file of {} bytes \
                 can hold",
                self.b.len()
            ));
        }
        Ok(())
    }

    /// One step of the value walk.
    fn step(&self) -> Check<()> {
        let left = self.steps.get();
        if left == 0 {
            return Err("its values' offsets loop".into());
        }
        self.steps.set(left - 1);
        Ok(())
    }

    fn at_least(&self, major: u8, minor: u8) -> bool {
        self.version >= (major, minor)
    }

    /// An LZ4 block (a u64 size, then the bytes) at `pos` whose data is `unpacked` bytes:
    /// where the next thing starts.
    fn compressed(&self, pos: u64, unpacked: u64, what: &str) -> Check<u64> {
        let size = self.u64_at(pos)?;
        let end = (pos + 8).saturating_add(size);
        if end > self.b.len() as u64 {
            return Err(format!(
                "{what}: a compressed block of {size} bytes past the file"
            ));
        }
        self.alloc(unpacked, 1, what)?;
        Ok(end)
    }

    /// `count` integers of `size` bytes, integer-coded then compressed, at `pos` (what
    /// openusd's `read_encoded_ints` reads): where the next thing starts.
    fn encoded_ints(&self, pos: u64, count: u64, size: u64, what: &str) -> Check<u64> {
        // openusd's estimate of the coded size (`coding::encoded_buffer_size::<u32>`).
        let coded = if count == 0 {
            0
        } else {
            4u64.saturating_add(count.saturating_mul(2).div_ceil(8))
                .saturating_add(count.saturating_mul(4))
        };
        let end = self.compressed(pos, coded, what)?;
        self.alloc(count, size, what)?;
        Ok(end)
    }
}

/// The sections of the table of contents: name, start.
fn sections(c: &Crate<'_>) -> Check<Vec<(String, u64)>> {
    let toc = c.u64_at(16)?;
    let count = c.u64_at(toc)?;
    if !(1..64).contains(&count) {
        return Err(format!("{count} sections (a crate file has 1 to 63)"));
    }
    (0..count)
        .map(|i| {
            let at = toc + 8 + i * 32;
            let name = (c.b.get(at as usize..at as usize + 16))
                .ok_or("the table of contents runs past the file")?;
            let name = name.split(|&b| b == 0).next().unwrap_or_default();
            Ok((
                String::from_utf8_lossy(name).into_owned(),
                c.u64_at(at + 16)?,
            ))
        })
        .collect()
}

/// Each structural section's counts (what openusd's `CrateFile::open` allocates).
fn structure(c: &Crate<'_>) -> Check<()> {
    let sections = sections(c)?;
    let start = |name: &str| sections.iter().find(|s| s.0 == name).map(|s| s.1);
    if let Some(p) = start("TOKENS") {
        let unpacked = c.u64_at(p + 8)?;
        c.compressed(p + 16, unpacked, "TOKENS")?;
    }
    if let Some(p) = start("STRINGS") {
        c.alloc(c.u64_at(p)?, 4, "STRINGS")?;
    }
    if let Some(p) = start("FIELDS") {
        let count = c.u64_at(p)?;
        let next = c.encoded_ints(p + 8, count, 4, "FIELDS")?;
        c.compressed(next, count.saturating_mul(8), "FIELDS")?;
    }
    if let Some(p) = start("FIELDSETS") {
        c.encoded_ints(p + 8, c.u64_at(p)?, 4, "FIELDSETS")?;
    }
    if let Some(p) = start("PATHS") {
        // A path is a few words (openusd's `sdf::Path`).
        c.alloc(c.u64_at(p)?, 64, "PATHS")?;
        let count = c.u64_at(p + 8)?;
        let mut at = p + 16;
        for _ in 0..3 {
            at = c.encoded_ints(at, count, 4, "PATHS")?;
        }
    }
    if let Some(p) = start("SPECS") {
        let count = c.u64_at(p)?;
        let mut at = p + 8;
        for _ in 0..3 {
            at = c.encoded_ints(at, count, 4, "SPECS")?;
        }
    }
    Ok(())
}

/// A value's representation: its type, flags and payload (an offset, or the value inlined).
#[derive(Clone, Copy, Debug)]
struct Rep {
    ty: u32,
    array: bool,
    inlined: bool,
    compressed: bool,
    payload: u64,
}

impl Rep {
    fn of(raw: u64) -> Self {
        Self {
            ty: ((raw >> 48) & 0xff) as u32,
            array: raw & (1 << 63) != 0,
            inlined: raw & (1 << 62) != 0,
            compressed: raw & (1 << 61) != 0,
            payload: raw & ((1 << 48) - 1),
        }
    }
}

/// Bytes of one element of the scalar types that may be arrays (by type number), and
/// whether their arrays may be integer-coded (`Some(true)`) or float-coded (`Some(false)`).
fn element(ty: u32) -> Option<(u64, Option<bool>)> {
    Some(match ty {
        1 | 2 => (1, None),
        3 | 4 => (4, Some(true)),
        5 | 6 => (8, Some(true)),
        7 => (2, Some(false)),
        8 => (4, Some(false)),
        9 | 48 | 56 => (8, Some(false)),
        13 => (32, None),
        14 => (72, None),
        15 => (128, None),
        16 => (32, None),
        17 => (16, None),
        18 => (8, None),
        19 => (16, None),
        20 | 22 => (8, None),
        21 => (4, None),
        23 => (24, None),
        24 | 26 => (12, None),
        25 => (6, None),
        27 => (32, None),
        28 | 30 => (16, None),
        29 => (8, None),
        _ => return None,
    })
}

/// A count-prefixed vector of `size`-byte items at `pos`, kept as values of `kept` bytes:
/// where it ends.
fn vector(c: &Crate<'_>, pos: u64, size: u64, kept: u64, what: &str) -> Check<u64> {
    let count = c.u64_at(pos)?;
    c.alloc(count, size.max(kept), what)?;
    Ok((pos + 8).saturating_add(count.saturating_mul(size)))
}

/// An array value at `rep.payload` (openusd's `unpack_array_len` and the reads after it).
fn array(c: &Crate<'_>, rep: Rep, size: u64, coded: Option<bool>) -> Check<()> {
    if rep.payload == 0 {
        return Ok(());
    }
    let mut at = rep.payload;
    if !c.at_least(0, 5) {
        at += 4;
    }
    let count = if c.at_least(0, 7) {
        let n = c.u64_at(at)?;
        at += 8;
        n
    } else {
        let n = c.u32_at(at)?;
        at += 4;
        n
    };
    let what = "an array";
    let compressed = rep.compressed && count >= 4;
    match coded {
        Some(true) if compressed && c.at_least(0, 5) => {
            c.encoded_ints(at, count, size, what)?;
        }
        Some(false) if compressed && c.at_least(0, 6) => match c.u8_at(at)? {
            b'i' => {
                c.encoded_ints(at + 1, count, 4, what)?;
            }
            b't' => {
                let lut = c.u32_at(at + 1)?;
                c.alloc(lut, size, what)?;
                c.encoded_ints(at + 5 + lut * size, count, 4, what)?;
            }
            _ => {}
        },
        _ => {}
    }
    // The values themselves (strings of tokens: a word or three each).
    c.alloc(count, size.max(32), what)
}

/// A list op at `pos`: its header, then each list it has, read by `list` (where each ends).
fn list_op(c: &Crate<'_>, pos: u64, list: &dyn Fn(u64) -> Check<u64>) -> Check<()> {
    let header = c.u8_at(pos)?;
    let mut at = pos + 1;
    // In openusd's order: explicit, added, prepended, appended, deleted, then ordered items
    // (header bits 1, 2, 5, 6, 3 and 4).
    for bit in [1, 2, 5, 6, 3, 4] {
        if header & (1 << bit) != 0 {
            at = list(at)?;
        }
    }
    Ok(())
}

/// A dictionary at `pos` (openusd's `read_custom_data`): where its last entry's
/// representation ends.
fn dictionary(c: &Crate<'_>, pos: u64, depth: u32) -> Check<u64> {
    let count = c.u64_at(pos)?;
    let mut at = pos + 8;
    for _ in 0..count {
        c.step()?;
        // The key's string, then an offset (from before it) to the value's representation.
        let offset = c.u64_at(at + 4)? as i64;
        let rep_at = (at + 4)
            .checked_add_signed(offset)
            .ok_or("a dictionary offset before the file")?;
        value(c, Rep::of(c.u64_at(rep_at)?), depth + 1)?;
        at = rep_at + 8;
    }
    Ok(at)
}

/// One value (openusd's `CrateFile::value`).
fn value(c: &Crate<'_>, rep: Rep, depth: u32) -> Check<()> {
    if depth > MAX_DEPTH {
        return Err(format!("its values nest more than {MAX_DEPTH} deep"));
    }
    c.step()?;
    let at = rep.payload;
    let strings = |pos| vector(c, pos, 4, 32, "a vector of strings");
    if let Some((size, coded)) = element(rep.ty) {
        if rep.array || rep.ty == 48 {
            return array(c, rep, size, coded);
        }
        return Ok(());
    }
    match rep.ty {
        // Strings, asset paths and path expressions: arrays are string vectors.
        10 | 12 | 57 if rep.array => strings(at).map(drop),
        // Token arrays: a count as arrays have, then indices.
        11 if rep.array => array(c, rep, 4, None),
        // Token, string, path and unregistered-value list ops; path, token and string vectors.
        32 | 33 | 34 | 54 if !rep.inlined => list_op(c, at, &strings),
        40 | 41 | 50 if !rep.inlined => strings(at).map(drop),
        35 if !rep.inlined => list_op(c, at, &|pos| {
            let count = c.u64_at(pos)?;
            c.alloc(count, 256, "a reference list")?;
            let mut p = pos + 8;
            for _ in 0..count {
                c.step()?;
                // Asset path, prim path and layer offset, then its custom data.
                p = dictionary(c, p + 24, depth + 1)?;
            }
            Ok(p)
        }),
        36 | 38 if !rep.inlined => list_op(c, at, &|pos| vector(c, pos, 4, 4, "an int list")),
        37 | 39 if !rep.inlined => list_op(c, at, &|pos| vector(c, pos, 8, 8, "an int list")),
        55 => list_op(c, at, &|pos| {
            let payload = if c.at_least(0, 8) { 24 } else { 8 };
            vector(c, pos, payload, 128, "a payload list")
        }),
        45 if !rep.inlined => vector(c, at, 8, 64, "a variant selection").map(drop),
        49 if !rep.inlined => vector(c, at, 16, 16, "a layer offset vector").map(drop),
        58 if !rep.inlined => vector(c, at, 8, 48, "relocates").map(drop),
        31 if !rep.inlined => dictionary(c, at, depth).map(drop),
        46 if !rep.inlined => time_samples(c, at, depth),
        _ => Ok(()),
    }
}

/// Time samples at `pos`: an offset to the times, then an offset to the count and each
/// sample's representation.
fn time_samples(c: &Crate<'_>, pos: u64, depth: u32) -> Check<()> {
    let jump = |p: u64| -> Check<u64> {
        let offset = c.u64_at(p)? as i64;
        p.checked_add_signed(offset)
            .ok_or_else(|| "a time samples offset before the file".into())
    };
    let times = jump(pos)?;
    value(c, Rep::of(c.u64_at(times)?), depth + 1)?;
    let counted = jump(times + 8)?;
    let count = c.u64_at(counted)?;
    c.alloc(count, 64, "time samples")?;
    for k in 0..count {
        value(c, Rep::of(c.u64_at(counted + 8 + 8 * k)?), depth + 1)?;
    }
    Ok(())
}

/// Checks the crate file `bytes` (it starts `PXR-USDC`) for what openusd would allocate or
/// recurse into; the error says what is too large.
pub fn check(bytes: &[u8]) -> Result<(), String> {
    if bytes.len() < 88 {
        return Err("shorter than a crate file's header".into());
    }
    let c = Crate {
        b: bytes,
        budget: (64 << 20) + 1024 * bytes.len() as u128,
        version: (bytes[8], bytes[9]),
        steps: std::cell::Cell::new(64 * bytes.len() as u64 + 4096),
    };
    if !c.at_least(0, 4) {
        return Err(format!(
            "crate version {}.{} (painterly reads 0.4 and later)",
            c.version.0, c.version.1
        ));
    }
    structure(&c)?;
    // The fields' value representations, as openusd decodes them (now within bounds).
    let file = openusd::usdc::CrateFile::open(std::io::Cursor::new(bytes))
        .map_err(|e| format!("{e:#}"))?;
    prim_names(file.paths.iter())?;
    for f in &file.fields {
        let r = f.value_rep;
        let Ok(ty) = r.ty() else { continue };
        let rep = Rep {
            ty: ty as u32,
            array: r.is_array(),
            inlined: r.is_inlined(),
            compressed: r.is_compressed(),
            payload: r.payload(),
        };
        value(&c, rep, 0)?;
    }
    Ok(())
}

/// Each spec path's prim names (before its property, past its variant selections) must be
/// identifiers, as Pixar's library requires.
pub fn prim_names<'a>(paths: impl Iterator<Item = &'a openusd::sdf::Path>) -> Result<(), String> {
    for path in paths {
        let s = path.as_str();
        let prim = s.split('.').next().unwrap_or_default();
        let mut plain = String::with_capacity(prim.len());
        let mut depth = 0usize;
        let mut balanced = true;
        for ch in prim.chars() {
            match ch {
                '{' => depth += 1,
                '}' if depth == 0 => balanced = false,
                '}' => depth -= 1,
                _ if depth == 0 => plain.push(ch),
                _ => {}
            }
        }
        // openusd's composition walks up a path's parents and its prim path, each step
        // assumed shorter: a name it misreads (a stray brace) is its own parent.
        let mut up = path.clone();
        let mut shrinks = balanced && depth == 0 && path.prim_path().as_str().len() <= s.len();
        while let (true, Some(parent)) = (shrinks, up.parent()) {
            shrinks = parent.as_str().len() < up.as_str().len();
            up = parent;
        }
        if !shrinks {
            return Err(format!(
                "the path \"{}\" is not a USD path (its parts do not nest)",
                s.chars().take(80).collect::<String>().escape_debug()
            ));
        }
        let bad = (plain
            .split('/')
            .filter(|e| !e.is_empty() && *e != "." && *e != ".."))
        .find(|e| !openusd::sdf::Path::is_valid_identifier(e));
        if let Some(name) = bad {
            let shown = |t: &str, n: usize| {
                t.chars()
                    .take(n)
                    .collect::<String>()
                    .escape_debug()
                    .to_string()
            };
            return Err(format!(
                "the prim name \"{}\" (at \"{}\") is not a USD identifier (letters, digits and _)",
                shown(name, 40),
                shown(s, 80)
            ));
        }
    }
    Ok(())
}

/// A text layer's brackets nest at most [`MAX_NESTING`] deep (outside strings and comments),
/// and its prim names are identifiers (where it parses: openusd says why where not).
pub fn text(bytes: &[u8]) -> Result<(), String> {
    let (mut depth, mut deepest) = (0usize, 0usize);
    let (mut quote, mut comment, mut escaped) = (None::<u8>, false, false);
    // Path literals (`</World/Looks/Red>`): targets and connections, checked as spec paths are.
    let (mut paths, mut path) = (Vec::new(), None::<Vec<u8>>);
    for &b in bytes {
        if let Some(p) = path.as_mut() {
            if b == b'>' {
                paths.push(String::from_utf8_lossy(p).into_owned());
                path = None;
            } else {
                p.push(b);
            }
            continue;
        }
        match (quote, comment) {
            (_, true) => comment = b != b'\n',
            (Some(q), _) => {
                if escaped {
                    escaped = false;
                } else if b == b'\\' {
                    escaped = true;
                } else if b == q {
                    quote = None;
                }
            }
            (None, false) => match b {
                b'"' | b'\'' => quote = Some(b),
                b'#' => comment = true,
                b'<' => path = Some(Vec::new()),
                b'(' | b'[' | b'{' => {
                    depth += 1;
                    deepest = deepest.max(depth);
                }
                b')' | b']' | b'}' => depth = depth.saturating_sub(1),
                _ => {}
            },
        }
    }
    if deepest > MAX_NESTING {
        return Err(format!(
            "its brackets nest {deepest} deep (at most {MAX_NESTING})"
        ));
    }
    let parsed = (paths.iter())
        .map(|p| {
            openusd::sdf::Path::new(p).map_err(|_| {
                let shown: String = p.chars().take(80).collect();
                format!("<{}> is not a USD path", shown.escape_debug())
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    prim_names(parsed.iter())?;
    let Ok(text) = std::str::from_utf8(bytes) else {
        return Ok(());
    };
    if let Ok(data) = openusd::usda::parse(text) {
        use openusd::sdf::AbstractData;
        prim_names(data.spec_paths().iter())?;
    }
    Ok(())
}

/// An asset resolver that checks every crate file it opens (and each one inside a `.usdz`)
/// with [`check`] before openusd reads it; otherwise the default resolver.
pub struct Checked(pub openusd::ar::DefaultResolver);

impl openusd::ar::Resolver for Checked {
    fn create_identifier(
        &self,
        asset_path: &str,
        anchor: Option<&openusd::ar::ResolvedPath>,
    ) -> String {
        self.0.create_identifier(asset_path, anchor)
    }
    fn resolve(&self, asset_path: &str) -> Option<openusd::ar::ResolvedPath> {
        self.0.resolve(asset_path)
    }
    fn resolve_for_new_asset(&self, asset_path: &str) -> Option<openusd::ar::ResolvedPath> {
        self.0.resolve_for_new_asset(asset_path)
    }
    fn open_asset(
        &self,
        resolved: &openusd::ar::ResolvedPath,
    ) -> std::io::Result<Box<dyn openusd::ar::Asset>> {
        let bytes = self.0.open_asset(resolved)?.read_all()?;
        let bad = |e: String| std::io::Error::new(std::io::ErrorKind::InvalidData, e);
        if bytes.starts_with(b"PXR-USDC") {
            check(&bytes).map_err(bad)?;
        } else if bytes.starts_with(b"PK") {
            packaged(&bytes).map_err(bad)?;
        } else if bytes.starts_with(b"#usda") {
            text(&bytes).map_err(bad)?;
        }
        Ok(Box::new(std::io::Cursor::new(bytes)))
    }
    fn get_extension<'a>(&self, asset_path: &'a str) -> &'a str {
        self.0.get_extension(asset_path)
    }
    fn get_asset_info(
        &self,
        asset_path: &str,
        resolved: &openusd::ar::ResolvedPath,
    ) -> openusd::ar::AssetInfo {
        self.0.get_asset_info(asset_path, resolved)
    }
    fn get_modification_timestamp(
        &self,
        asset_path: &str,
        resolved: &openusd::ar::ResolvedPath,
    ) -> Option<std::time::SystemTime> {
        self.0.get_modification_timestamp(asset_path, resolved)
    }
    fn identity(&self) -> String {
        self.0.identity()
    }
}

/// Each crate file inside the zip `bytes` (a `.usdz`) through [`check`].
fn packaged(bytes: &[u8]) -> Result<(), String> {
    let Ok(mut zip) = zip::ZipArchive::new(std::io::Cursor::new(bytes)) else {
        return Ok(()); // not a zip after all: openusd says what it is
    };
    for i in 0..zip.len() {
        let Ok(entry) = zip.by_index(i) else { continue };
        let name = entry.name().map(|n| n.to_string()).unwrap_or_default();
        // A usdz stores its layers uncompressed; read at most the entry's own size.
        let mut data = Vec::new();
        use std::io::Read;
        let limit = (bytes.len() as u64).saturating_mul(2);
        if entry.take(limit).read_to_end(&mut data).is_err() {
            continue;
        }
        let checked = if data.starts_with(b"PXR-USDC") {
            check(&data)
        } else if data.starts_with(b"#usda") {
            text(&data)
        } else {
            Ok(())
        };
        checked.map_err(|e| format!("{name}: {e}"))?;
    }
    Ok(())
}

/// The resolver painterly opens stages with.
pub fn resolver() -> Checked {
    Checked(openusd::ar::DefaultResolver::new())
}
