//! WGSL sources, composed exactly as the pipelines compile them. Each pass's file is prefixed
//! with `shared.wgsl` (and Compact's with `scan.wgsl`); Generate is composed of the parts in
//! `shaders/generate/` that its variant's features need ([`GENERATE_PARTS`]); the passes whose
//! code depends on the scene's effects are cut into variants by [`preprocess`]. `tests/shader_validation.rs`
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
/// Generate's parts (`shaders/generate/`), in module order, each with the `#if` name that
/// includes it (`None`: every variant). [`generate`] composes a variant's module from the parts
/// its features need, so a variant's source holds only its own features.
pub const GENERATE_PARTS: [(&str, Option<&str>, &str); 8] = [
    (
        "generate/stroke.wgsl",
        None,
        include_str!("../../shaders/generate/stroke.wgsl"),
    ),
    (
        "generate/bindings.wgsl",
        None,
        include_str!("../../shaders/generate/bindings.wgsl"),
    ),
    (
        "generate/candidates.wgsl",
        None,
        include_str!("../../shaders/generate/candidates.wgsl"),
    ),
    (
        "generate/direction.wgsl",
        Some("DIRECTION_TEXTURE"),
        include_str!("../../shaders/generate/direction.wgsl"),
    ),
    (
        "generate/isophotes.wgsl",
        Some("DIRECTION_IMAGE"),
        include_str!("../../shaders/generate/isophotes.wgsl"),
    ),
    (
        "generate/surface.wgsl",
        Some("SURFACE"),
        include_str!("../../shaders/generate/surface.wgsl"),
    ),
    (
        "generate/layers.wgsl",
        Some("LAYERS"),
        include_str!("../../shaders/generate/layers.wgsl"),
    ),
    (
        "generate/curves.wgsl",
        Some("CURVE"),
        include_str!("../../shaders/generate/curves.wgsl"),
    ),
];
/// The benchmark's extra compute entry points, appended to the full Generate variant.
const BENCH_WGSL: &str = include_str!("../../shaders/bench.wgsl");
/// Compact's shader.
pub const COMPACT: &str = compose!("shared.wgsl", "scan.wgsl", "compact.wgsl");
/// Before [`preprocess`]: use [`paint`].
pub const PAINT_SOURCE: &str = compose!("shared.wgsl", "paint.wgsl");
/// The vertex baseline's shader.
pub const BASELINE: &str = compose!("shared.wgsl", "baseline.wgsl");
/// Before [`preprocess`]: use [`bench_paint`].
pub const BENCH_PAINT_SOURCE: &str = compose!("shared.wgsl", "paint.wgsl", "bench_paint.wgsl");
/// The viewer's canvas-to-surface copy.
pub const BLIT: &str = compose!("shared.wgsl", "blit.wgsl");
/// The colour mips pass's shader.
pub const MIPS: &str = compose!("shared.wgsl", "mips.wgsl");
/// The relief pass's shader.
pub const RELIEF: &str = compose!("shared.wgsl", "relief.wgsl");
/// The shadow pass's shader.
pub const SHADOW: &str = compose!("shared.wgsl", "shadow.wgsl");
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
    "NORMAL",
    "SHADOW",
    "UNDERPAINT",
    "UNDERPAINT_COVER",
    "STROKE_ID",
    "CLIP",
    "CLIP_SOFT",
    "IMPASTO",
    "CANVAS",
    "LAYERS",
    "CURVE",
];

/// Keeps the lines a variant needs. A line `#if NAME` or `#if !NAME` opens a block that is kept
/// when NAME is (or is not) in `defines`; `#elif [!]NAME`, `#else` and `#endif` work as in C
/// (the first branch whose condition holds is kept); blocks nest. Dropped lines and the
/// directives become empty lines, so naga's line numbers stay those of the file.
///
/// # Panics
/// On an unknown name or unbalanced directives: a bug in a shader, caught by the validation test.
pub fn preprocess(source: &str, defines: &[&str]) -> String {
    /// One open block: whether the current branch is kept, whether an enclosing block is
    /// dropped, and whether a branch of this block was already kept.
    struct Block {
        keep: bool,
        outer_dropped: bool,
        taken: bool,
    }
    let holds = |cond: &str, n: usize| {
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
        defines.contains(&name) != negate
    };
    let mut out = String::with_capacity(source.len());
    let mut stack: Vec<Block> = Vec::new();
    let live = |stack: &[Block]| stack.last().is_none_or(|b| b.keep && !b.outer_dropped);
    for (n, line) in source.lines().enumerate() {
        let t = line.trim();
        if let Some(cond) = t.strip_prefix("#if ") {
            let keep = holds(cond, n);
            let outer_dropped = !live(&stack);
            stack.push(Block {
                keep,
                outer_dropped,
                taken: keep,
            });
        } else if let Some(cond) = t.strip_prefix("#elif ") {
            let holds = holds(cond, n);
            let top = stack
                .last_mut()
                .unwrap_or_else(|| panic!("line {}: #elif without #if", n + 1));
            top.keep = !top.taken && holds;
            top.taken |= top.keep;
        } else if t == "#else" {
            let top = stack
                .last_mut()
                .unwrap_or_else(|| panic!("line {}: #else without #if", n + 1));
            top.keep = !top.taken;
            top.taken = true;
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

/// The G-buffer shader of variant `v` (its underpainting at the location after its other
/// attachments: [`crate::render::passes::gbuffer::underpaint_location`]).
pub fn gbuffer(v: &GBufferVariant) -> String {
    let source = preprocess(GBUFFER_SOURCE, &v.defines());
    match crate::render::passes::gbuffer::underpaint_location(v) {
        Some(n) => source.replace("@location(UNDERPAINT)", &format!("@location({n})")),
        None => source,
    }
}

/// Generate's module for variant `v` before [`preprocess`]: `shared.wgsl`, then the parts of
/// [`GENERATE_PARTS`] its features include.
pub fn generate_source(v: &GenerateVariant) -> String {
    let defines = v.defines();
    let mut source = format!("{SHARED}\n");
    for (_, feature, part) in GENERATE_PARTS {
        if feature.is_none_or(|f| defines.contains(&f)) {
            source.push_str(part);
            source.push('\n');
        }
    }
    source
}

/// The Generate shader of variant `v`.
pub fn generate(v: &GenerateVariant) -> String {
    preprocess(&generate_source(v), &v.defines())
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
    let full = GenerateVariant::full();
    preprocess(
        &format!("{}{BENCH_WGSL}\n", generate_source(&full)),
        &full.defines(),
    )
}

/// Every shader file as written (before composition), by its path under `shaders/`.
pub fn all_sources() -> Vec<(&'static str, &'static str)> {
    macro_rules! files {
        ($($file:literal),+) => {
            vec![$(($file, include_str!(concat!("../../shaders/", $file)))),+]
        };
    }
    let mut all = files!(
        "shared.wgsl",
        "gbuffer.wgsl",
        "paint.wgsl",
        "bench.wgsl",
        "bench_paint.wgsl",
        "baseline.wgsl",
        "blit.wgsl",
        "compact.wgsl",
        "scan.wgsl",
        "mips.wgsl",
        "skin.wgsl",
        "shadow.wgsl",
        "relief.wgsl"
    );
    all.extend(
        GENERATE_PARTS
            .iter()
            .map(|(name, _, source)| (*name, *source)),
    );
    all
}

/// Every module the program can compile, by a name that says which pass and variant.
pub fn all_modules() -> Vec<(String, String)> {
    let mut all: Vec<(String, String)> = [
        ("compact", COMPACT),
        ("skin", SKIN),
        ("shadow", SHADOW),
        ("mips", MIPS),
        ("baseline", BASELINE),
        ("blit", BLIT),
        ("relief", RELIEF),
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
    fn elif_keeps_the_first_branch_that_holds() {
        let src = "#if HIGHLIGHT\na\n#elif DIRECTION\nb\n#elif !CURVE\nc\n#else\nd\n#endif\n";
        let kept = |d: &[&str]| preprocess(src, d).replace('\n', "");
        assert_eq!(kept(&["HIGHLIGHT", "DIRECTION"]), "a");
        assert_eq!(kept(&["DIRECTION"]), "b");
        assert_eq!(kept(&[]), "c");
        assert_eq!(kept(&["CURVE"]), "d");
        // Inside a dropped block, no branch is kept.
        let nested = "#if LAYERS\n#if HIGHLIGHT\na\n#elif !CURVE\nb\n#else\nc\n#endif\n#endif\n";
        assert_eq!(preprocess(nested, &[]).replace('\n', ""), "");
        assert_eq!(preprocess(nested, &["LAYERS"]).replace('\n', ""), "b");
    }

    #[test]
    fn no_shader_has_an_else_if_ladder() {
        for (name, source) in super::all_sources() {
            let lines: Vec<&str> = source.lines().map(str::trim).collect();
            for w in lines.windows(2) {
                assert!(
                    !(w[0] == "#else" && w[1].starts_with("#if ")),
                    "{name}: `#else` then `{}`: use #elif",
                    w[1]
                );
            }
        }
    }

    #[test]
    #[should_panic(expected = "unknown shader define")]
    fn unknown_define_panics() {
        preprocess("#if HIGHLIGT\n#endif\n", &[]);
    }
}
