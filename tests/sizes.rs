//! The source stays in pieces a reader takes in at once: every `.rs` file under `src/` and
//! `web/src/` at most 800 lines (its unit tests included), every function there at most 150
//! lines, every `.wgsl` file under `shaders/` at most 400 lines.

use std::path::{Path, PathBuf};

/// Every file under `dir` whose name ends with `ext`.
fn files(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut dirs = vec![dir.to_path_buf()];
    while let Some(d) = dirs.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.to_string_lossy().ends_with(ext) {
                out.push(path);
            }
        }
    }
    out
}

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
        for path in files(&root.join(dir), ".rs") {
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
    for path in files(&root.join("shaders"), ".wgsl") {
        let n = std::fs::read_to_string(&path).unwrap().lines().count();
        assert!(n <= 400, "{}: {n} lines (at most 400)", path.display());
    }
}

#[test]
fn the_function_reader_measures_bodies() {
    let source = "fn a() {\n    x;\n}\n\ntrait T {\n    fn b(&self);\n}\n    pub(crate) fn c(\n        y: u32,\n    ) -> u32 {\n        y\n    }\n";
    assert_eq!(functions(source), [(1, 3), (8, 5)]);
}
