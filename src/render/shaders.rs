//! How WGSL sources are composed, as the pipelines compile them: a pass's file is prefixed
//! with `shared.wgsl` (`compose!`, which each pass's file uses for its own shader); the
//! passes whose code depends on the scene's effects are cut into variants by [`preprocess`].
//! `tests/shader_validation.rs` validates every module of [`all_modules`] with naga, so a
//! broken shader fails without a GPU.

/// The structs and helpers every pass shares.
pub const SHARED: &str = include_str!("../../shaders/shared.wgsl");

/// The files under `shaders/` named, each followed by a newline, as one `&'static str`: a
/// pass's module as its pipeline compiles it (`compose!("shared.wgsl", "skin.wgsl")`).
macro_rules! compose {
    ($($file:literal),+) => {
        concat!($(include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/", $file)), "\n"),+)
    };
}
pub(crate) use compose;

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
    "DENSITY",
    "OPACITY",
    "MAPS",
    "MAP_TEXTURE",
    "FLOW_TEXTURE",
    "PAINTED",
    "OBJECT_LAYERS",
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
    "BRUSHES",
    "OBJECT_BLEED",
    "OBJECT_RELIEF",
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

/// Every module the program can compile, by a name that says which pass and variant: each
/// pass's ([`crate::render::passes::shader_checks`]) and the viewer's blit.
pub fn all_modules() -> Vec<(String, String)> {
    let mut all: Vec<(String, String)> = crate::render::passes::shader_checks()
        .into_iter()
        .map(|c| (c.name, c.source))
        .collect();
    let blit = crate::render::blit::shader_check();
    all.push((blit.name, blit.source));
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
    #[should_panic(expected = "unknown shader define")]
    fn unknown_define_panics() {
        preprocess("#if HIGHLIGT\n#endif\n", &[]);
    }
}
