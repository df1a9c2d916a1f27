//! WGSL sources, composed exactly as the pipelines compile them. Each pass's file is prefixed
//! with `shared.wgsl` (and Compact's with `scan.wgsl`); the passes whose code depends on the
//! scene's effects are cut into variants by [`preprocess`]. `tests/shader_validation.rs`
//! validates every module of [`all_modules`] with naga, so a broken shader fails without a GPU.

use crate::settings::effects::{GBufferVariant, GenerateVariant, PaintVariant};

/// The structs and helpers every pass shares.
pub const SHARED: &str = include_str!("../../shaders/shared.wgsl");

macro_rules! compose {
    ($($file:literal),+) => {
        concat!($(include_str!(concat!("../../shaders/", $file)), "\n"),+)
    };
}

/// Before [`preprocess`]: use [`gbuffer`].
pub const GBUFFER_SOURCE: &str = compose!("shared.wgsl", "gbuffer.wgsl");
/// Before [`preprocess`]: use [`generate`].
pub const GENERATE_SOURCE: &str = compose!("shared.wgsl", "generate.wgsl");
/// Compact's shader.
pub const COMPACT: &str = compose!("shared.wgsl", "scan.wgsl", "compact.wgsl");
/// Before [`preprocess`]: use [`paint`].
pub const PAINT_SOURCE: &str = compose!("shared.wgsl", "paint.wgsl");
/// The vertex baseline's shader.
pub const BASELINE: &str = compose!("shared.wgsl", "baseline.wgsl");
/// Before [`preprocess`]: use [`bench()`].
pub const BENCH_SOURCE: &str = compose!("shared.wgsl", "generate.wgsl", "bench.wgsl");
/// Before [`preprocess`]: use [`bench_paint`].
pub const BENCH_PAINT_SOURCE: &str = compose!("shared.wgsl", "paint.wgsl", "bench_paint.wgsl");
/// The viewer's canvas-to-surface copy.
pub const BLIT: &str = compose!("shared.wgsl", "blit.wgsl");
/// The colour mips pass's shader.
pub const MIPS: &str = compose!("shared.wgsl", "mips.wgsl");
/// The skinning pass's shader.
pub const SKIN: &str = compose!("shared.wgsl", "skin.wgsl");

/// Every `#if` name the shaders may use; any other is a typo, and [`preprocess`] panics on it.
pub const KNOWN_DEFINES: &[&str] = &[
    "DIRECTION",
    "HIGHLIGHT",
    "DIRECTION_TEXTURE",
    "DIRECTION_IMAGE",
    "SAMPLE_BILINEAR",
    "SAMPLE_TENSOR",
    "DEPTH_SCALE",
    "COLOR_JITTER",
    "COLOR_FOOTPRINT",
    "DEPTH_TEXTURE",
    "SURFACE",
    "LOD_FADE",
    "SPLIT_STROKES",
    "DEPTH_COPY",
    "VERTEX_COLOR",
    "TEXTURE",
    "OBJECT_ID",
    "CLIP",
    "CLIP_SOFT",
    "IMPASTO",
    "CANVAS",
    "LAYERS",
    "CURVE",
];

/// Keeps the lines a variant needs. A line `#if NAME` or `#if !NAME` opens a block that is kept
/// when NAME is (or is not) in `defines`; `#else` and `#endif` work as in C; blocks nest.
/// Dropped lines and the directives become empty lines, so naga's line numbers stay those of
/// the file.
///
/// # Panics
/// On an unknown name or unbalanced directives: a bug in a shader, caught by the validation test.
pub fn preprocess(source: &str, defines: &[&str]) -> String {
    let mut out = String::with_capacity(source.len());
    // Per open block: (this branch is kept, an enclosing block is dropped).
    let mut stack: Vec<(bool, bool)> = Vec::new();
    let live = |stack: &[(bool, bool)]| stack.last().is_none_or(|&(keep, outer)| keep && !outer);
    for (n, line) in source.lines().enumerate() {
        let t = line.trim();
        if let Some(cond) = t.strip_prefix("#if ") {
            let cond = cond.trim();
            let (negate, name) = match cond.strip_prefix('!') {
                Some(name) => (true, name.trim()),
                None => (false, cond),
            };
            assert!(
                KNOWN_DEFINES.contains(&name),
                "line {}: unknown shader define {name}",
                n + 1
            );
            let outer_dropped = !live(&stack);
            stack.push((defines.contains(&name) != negate, outer_dropped));
        } else if t == "#else" {
            let top = stack
                .last_mut()
                .unwrap_or_else(|| panic!("line {}: #else without #if", n + 1));
            top.0 = !top.0;
        } else if t == "#endif" {
            stack
                .pop()
                .unwrap_or_else(|| panic!("line {}: #endif without #if", n + 1));
        } else if live(&stack) {
            out.push_str(line);
        }
        out.push('\n');
    }
    assert!(stack.is_empty(), "#if without #endif");
    out
}

/// The G-buffer shader of variant `v`.
pub fn gbuffer(v: &GBufferVariant) -> String {
    preprocess(GBUFFER_SOURCE, &v.defines())
}

/// The Generate shader of variant `v`.
pub fn generate(v: &GenerateVariant) -> String {
    preprocess(GENERATE_SOURCE, &v.defines())
}

/// The paint shader of variant `v`.
pub fn paint(v: &PaintVariant) -> String {
    preprocess(PAINT_SOURCE, &v.defines())
}

/// The benchmark's paint floor (on the unclipped paint shader).
pub fn bench_paint() -> String {
    preprocess(BENCH_PAINT_SOURCE, &PaintVariant::FREE.defines())
}

/// The benchmark's compute variants, built on the full Generate variant.
pub fn bench() -> String {
    preprocess(BENCH_SOURCE, &GenerateVariant::full().defines())
}

/// Every module the program can compile, by a name that says which pass and variant.
pub fn all_modules() -> Vec<(String, String)> {
    let mut all: Vec<(String, String)> = [
        ("compact", COMPACT),
        ("skin", SKIN),
        ("mips", MIPS),
        ("baseline", BASELINE),
        ("blit", BLIT),
    ]
    .iter()
    .map(|(n, s)| (n.to_string(), s.to_string()))
    .collect();
    all.push(("bench".into(), bench()));
    all.push(("bench_paint".into(), bench_paint()));
    for v in PaintVariant::all() {
        all.push((format!("paint {:?}", v.defines()), paint(&v)));
    }
    for v in GBufferVariant::all() {
        all.push((format!("gbuffer {:?}", v.defines()), gbuffer(&v)));
    }
    for v in GenerateVariant::every() {
        all.push((format!("generate {:?}", v.defines()), generate(&v)));
    }
    all
}

#[cfg(test)]
mod tests {
    use super::preprocess;

    #[test]
    fn keeps_and_drops_blocks() {
        let src = "a\n#if HIGHLIGHT\nb\n#if !DIRECTION\nc\n#else\nd\n#endif\n#else\ne\n#endif\nf\n";
        let lines = |s: String| {
            s.lines()
                .filter(|l| !l.is_empty())
                .collect::<Vec<_>>()
                .join("")
        };
        assert_eq!(lines(preprocess(src, &[])), "aef");
        assert_eq!(lines(preprocess(src, &["HIGHLIGHT"])), "abcf");
        assert_eq!(lines(preprocess(src, &["HIGHLIGHT", "DIRECTION"])), "abdf");
        assert_eq!(lines(preprocess(src, &["DIRECTION"])), "aef");
        // Line numbers are kept.
        assert_eq!(preprocess(src, &[]).lines().count(), src.lines().count());
    }

    #[test]
    #[should_panic(expected = "unknown shader define")]
    fn unknown_define_panics() {
        preprocess("#if HIGHLIGT\n#endif\n", &[]);
    }
}
