//! What the source promises of its own shape, read as text:
//! - it stays in pieces a reader takes in at once: every `.rs` file under `src/` and `web/src/`
//!   at most 800 lines (its unit tests included), every function there at most 150 lines,
//!   every `.wgsl` file under `shaders/` at most 400 lines;
//! - nothing in `src/render/` outside `passes/` names a pass (the render core knows none);
//! - no shader writes an `#else` then an `#if` where `#elif` says it.

mod common;

use std::path::Path;

use common::files_under as files;

/// The functions of a rustfmt-formatted source: (first line, lines), from a line that opens a
/// `fn` with a body to the line that closes it at the same indentation.
fn functions(source: &str) -> Vec<(usize, usize)> {
    let lines: Vec<&str> = source.lines().collect();
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let trimmed = line.trim_start();
        let indent = &line[..line.len() - trimmed.len()];
        let words: Vec<&str> = trimmed.split_whitespace().collect();
        let opens = words.iter().take(4).any(|w| *w == "fn")
            && !trimmed.starts_with("//")
            && words.first().is_some_and(|w| {
                [
                    "fn",
                    "pub",
                    "pub(crate)",
                    "pub(super)",
                    "const",
                    "async",
                    "unsafe",
                ]
                .contains(w)
            });
        if !opens {
            continue;
        }
        // A declaration without a body (a trait's) or a body on the same line.
        let header_end = lines[i..]
            .iter()
            .position(|l| l.trim_end().ends_with('{') || l.trim_end().ends_with(';'))
            .map(|k| i + k);
        let Some(h) = header_end else { continue };
        if lines[h].trim_end().ends_with(';') {
            continue;
        }
        let close = format!("{indent}}}");
        if let Some(k) = lines[h + 1..].iter().position(|l| *l == close) {
            out.push((i + 1, h + 1 + k - i + 1));
        }
    }
    out
}

#[test]
fn files_and_functions_stay_within_their_sizes() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut read = 0;
    for dir in ["src", "web/src"] {
        for path in files(&root.join(dir), "rs") {
            let source = std::fs::read_to_string(&path).unwrap();
            let n = source.lines().count();
            assert!(n <= 800, "{}: {n} lines (at most 800)", path.display());
            for (line, len) in functions(&source) {
                assert!(
                    len <= 150,
                    "{}:{line}: a function of {len} lines (at most 150)",
                    path.display()
                );
            }
            read += 1;
        }
    }
    assert!(read > 100, "{read} Rust files read");
    for path in files(&root.join("shaders"), "wgsl") {
        let n = std::fs::read_to_string(&path).unwrap().lines().count();
        assert!(n <= 400, "{}: {n} lines (at most 400)", path.display());
    }
}

#[test]
fn the_function_reader_measures_bodies() {
    let source = "fn a() {\n    x;\n}\n\ntrait T {\n    fn b(&self);\n}\n    pub(crate) fn c(\n        y: u32,\n    ) -> u32 {\n        y\n    }\n";
    assert_eq!(functions(source), [(1, 3), (8, 5)]);
}

/// What follows `passes::` in a source: the identifiers it names there (one, or a `{...}`
/// list's first segments).
fn named_after(source: &str) -> Vec<String> {
    let ident = |t: &str| -> String {
        t.chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect()
    };
    let mut names = Vec::new();
    for (i, _) in source.match_indices("passes::") {
        let rest = &source[i + "passes::".len()..];
        match rest.strip_prefix('{') {
            Some(list) => {
                let list = &list[..list.find('}').unwrap_or(list.len())];
                names.extend(list.split(',').map(|item| ident(item.trim())));
            }
            None => names.push(ident(rest)),
        }
    }
    names
}

/// The render core and the rest of `src/render/` outside `passes/` name no pass: only the
/// pass list's own functions.
#[test]
fn nothing_outside_the_pass_folder_names_a_pass() {
    let list = [
        "ALL",
        "frame_passes",
        "names",
        "all_timers",
        "shader_checks",
        "pass_table",
    ];
    let render = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/render");
    let passes = render.join("passes");
    let sources: Vec<_> = files(&render, "rs")
        .into_iter()
        .filter(|p| !p.starts_with(&passes))
        .collect();
    assert!(sources.len() >= 15, "{} files read", sources.len());
    for path in sources {
        let source = std::fs::read_to_string(&path).unwrap();
        for name in named_after(&source) {
            assert!(
                list.contains(&name.as_str()),
                "{} names the pass module `passes::{name}`; the core may use the list only \
                 ({list:?})",
                path.display()
            );
        }
    }
    // The reader itself.
    assert_eq!(
        named_after("use crate::render::passes::{gbuffer, names}; passes::paint::NAME"),
        ["gbuffer", "names", "paint"]
    );
}

#[test]
fn no_shader_has_an_else_if_ladder() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let paths = files(&root, "wgsl");
    assert!(
        paths.len() > 10,
        "the shaders folder: {} files",
        paths.len()
    );
    for path in paths {
        let source = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = source.lines().map(str::trim).collect();
        for w in lines.windows(2) {
            assert!(
                !(w[0] == "#else" && w[1].starts_with("#if ")),
                "{}: `#else` then `{}`: use #elif",
                path.display(),
                w[1]
            );
        }
    }
}
