//! The pass list: the one place that names the frame's passes, in the order a frame records
//! them. Each pass is a file here (its pipelines, its per-frame resources, its node) with its
//! shader of the same name under `shaders/`; it imports the render core
//! ([`crate::render::core`]), which never imports a pass. The renderer records
//! `frame_passes` in order, the timer and the benchmark read [`names`], `render --explain`
//! reads the same nodes' rows, the naga test reads [`shader_checks`], and
//! docs/ARCHITECTURE.md's pass table is [`pass_table`] (a test compares them).
//!
//! Adding a pass: a file here with its pipelines, its resources and a `Node` that implements
//! `PassNode`, its shader, and one line in `ALL` at its place in the frame
//! (docs/ARCHITECTURE.md walks through one). [`baseline`] is the seed's vertex-shader
//! alternative to the compute passes, drawn by the paint node.

pub mod baseline;
pub mod bench;
pub mod compact;
pub mod cryptomatte;
pub mod gbuffer;
pub mod generate;
pub mod layer_args;
pub mod mips;
pub mod paint;
pub mod relief;
pub mod shadow;
pub mod skin;

use crate::render::core::pass::{FrameShape, PassNode, ShaderCheck};

/// Every pass, in frame order.
pub(crate) static ALL: &[&dyn PassNode] = &[
    &skin::Node,
    &shadow::Node,
    &gbuffer::Node,
    &mips::Node,
    &generate::Node::COUNT,
    &compact::Node,
    &generate::Node::EMIT,
    &bench::Node,
    &paint::Node,
    &relief::Node,
    &paint::IdNode,
    &layer_args::Node,
    &paint::LayerNode,
    &cryptomatte::Node,
];

/// The passes a frame of `shape` records, in order.
pub(crate) fn frame_passes(shape: &FrameShape) -> Vec<&'static dyn PassNode> {
    ALL.iter().copied().filter(|n| n.runs(shape)).collect()
}

/// The names a frame of `shape` is timed under, in frame order (a skinned mesh's pose is
/// timed apart, by [`crate::Renderer::time_skinning`]).
pub fn names(shape: &FrameShape) -> Vec<&'static str> {
    frame_passes(shape)
        .iter()
        .flat_map(|n| n.timers().iter().copied())
        .collect()
}

/// Every timer name of the list, in frame order, whichever passes a frame records.
pub fn all_timers() -> Vec<&'static str> {
    ALL.iter()
        .flat_map(|n| n.timers().iter().copied())
        .collect()
}

/// Every pass's shader modules (each variant), with the bind groups each declares, for the
/// naga test.
pub fn shader_checks() -> Vec<ShaderCheck> {
    ALL.iter().flat_map(|n| n.shaders()).collect()
}

/// The list as a Markdown table: pass, file, when it runs, timing labels.
pub fn pass_table() -> String {
    let mut t = String::from("| # | pass | file | runs | timed as |\n|---|---|---|---|---|\n");
    for (i, n) in ALL.iter().enumerate() {
        let timers: Vec<String> = n.timers().iter().map(|t| format!("`{t}`")).collect();
        t += &format!(
            "| {} | {} | `{}` | {} | {} |\n",
            i + 1,
            n.name(),
            n.file(),
            n.when(),
            if timers.is_empty() {
                "timed alone".to_string()
            } else {
                timers.join(", ")
            }
        );
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lists_follow_the_frame() {
        assert_eq!(
            names(&FrameShape::COMPUTE),
            [
                "gbuffer",
                "generate.count",
                "compact",
                "generate.emit",
                "paint"
            ]
        );
        assert_eq!(names(&FrameShape::VERTEX), ["gbuffer", "paint"]);
        assert_eq!(
            names(&FrameShape::LAYERED),
            [
                "gbuffer",
                "mips",
                "generate.count",
                "compact",
                "generate.emit",
                "paint"
            ]
        );
        // The benchmark's passes run straight after Generate.
        assert_eq!(
            names(&FrameShape::BENCH),
            [
                "gbuffer",
                "generate.count",
                "compact",
                "generate.emit",
                "floor.load",
                "atomic.emit",
                "floor.paint",
                "paint"
            ]
        );
        // The pose is a pass of the frame, timed apart.
        let skinned = FrameShape {
            skinned: true,
            ..FrameShape::COMPUTE
        };
        assert_eq!(frame_passes(&skinned)[0].name(), "skin");
        assert_eq!(names(&skinned), names(&FrameShape::COMPUTE));
    }

    #[test]
    fn the_architecture_notes_show_the_list() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/ARCHITECTURE.md");
        let notes = std::fs::read_to_string(path).unwrap();
        let table = pass_table();
        assert!(
            notes.contains(&table),
            "docs/ARCHITECTURE.md's pass list differs from the frame's; it should read:\n{table}"
        );
    }

    #[test]
    fn every_node_names_its_own_file() {
        for n in ALL {
            let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(n.file());
            assert!(path.is_file(), "{}: {}", n.name(), n.file());
        }
    }

    /// docs/ARCHITECTURE.md's drawing of the frame has a line for each pass, named as the list
    /// names it and in its order, and its pass table a row for each.
    #[test]
    fn the_architecture_drawing_and_table_follow_the_list() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/ARCHITECTURE.md");
        let notes = std::fs::read_to_string(path).unwrap();
        let section = |title: &str| {
            let start = notes.find(title).unwrap_or_else(|| panic!("no {title}"));
            let rest = &notes[start + title.len()..];
            rest[..rest.find("\n## ").unwrap_or(rest.len())].to_string()
        };
        let names: Vec<&str> = ALL.iter().map(|n| n.name()).collect();
        let drawing = section("## The frame as data flow");
        let drawn: Vec<&str> = drawing
            .lines()
            .filter_map(|l| l.split(' ').next())
            .filter(|w| names.contains(w))
            .collect();
        assert_eq!(drawn, names, "the frame's drawing, pass by pass");
        let table = section("## The passes");
        let rows: Vec<&str> = table
            .lines()
            .filter_map(|l| l.strip_prefix("| `"))
            .filter_map(|l| l.split('`').next())
            .filter(|w| names.contains(w))
            .collect();
        assert_eq!(rows, names, "the passes table's rows");
    }
}
