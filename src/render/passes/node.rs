//! The frame's passes as one ordered list. Each pass file holds a node (`PassNode`): when it
//! runs ([`FrameShape`]), its timing labels, its `--explain` rows and its recording into the
//! frame's encoder. `ALL` is the list; the renderer records `frame_passes` in order, the
//! timer and the benchmark read [`names`], `render --explain` reads the same nodes' rows, and
//! docs/ARCHITECTURE.md's pass table is [`pass_table`] (a test compares them).
//!
//! Adding a pass: a file here with its pipeline and a `Node` that implements `PassNode`, and
//! one line in `ALL` at its place in the frame.

use anyhow::Result;

use crate::render::encode::FrameContext;
use crate::render::plan::{PassPlan, PlanContext};

/// What decides which passes a frame records: read off its settings, sizes and meshes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FrameShape {
    /// The seed's vertex pipeline (`--pipeline vertex`): no compute passes.
    pub vertex: bool,
    /// An object's mesh is skinned or animated: its pose is computed first.
    pub skinned: bool,
    /// More than one layer (`strokes.layers` above 1): the colour has mips.
    pub layered: bool,
    /// The benchmark's extra passes ([`crate::Renderer::render_bench`]).
    pub bench: bool,
    /// The stroke ids are read back ([`crate::Readback::stroke_ids`]): the stroke-id pass.
    pub stroke_ids: bool,
    /// The `shadows` effect: the shadow pass.
    pub shadows: bool,
    /// The `impasto` effect: the relief pass.
    pub relief: bool,
}

impl FrameShape {
    /// The shape of a frame of `s` with `layout`: `skinned` where an object's mesh is
    /// animated, `bench` with the benchmark's passes.
    pub fn of(
        s: &crate::settings::RenderSettings,
        layout: &crate::frame::layout::FrameLayout,
        skinned: bool,
        bench: bool,
    ) -> Self {
        Self {
            vertex: s.pipeline == crate::settings::Pipeline::Vertex,
            skinned,
            layered: layout.color_mips > 1,
            bench,
            stroke_ids: false,
            shadows: s.effects.shadows,
            relief: s.effects.impasto,
        }
    }

    /// This shape with the stroke-id pass if `stroke_ids`.
    pub fn with_stroke_ids(self, stroke_ids: bool) -> Self {
        Self { stroke_ids, ..self }
    }

    /// A compute-pipeline frame of one layer and static meshes.
    pub const COMPUTE: FrameShape = FrameShape {
        vertex: false,
        skinned: false,
        layered: false,
        bench: false,
        stroke_ids: false,
        shadows: false,
        relief: false,
    };
    /// The vertex pipeline's frame.
    pub const VERTEX: FrameShape = FrameShape {
        vertex: true,
        ..Self::COMPUTE
    };
    /// The benchmark's frame: the compute pipeline with its extra passes.
    pub const BENCH: FrameShape = FrameShape {
        bench: true,
        ..Self::COMPUTE
    };
    /// A layered compute-pipeline frame.
    pub const LAYERED: FrameShape = FrameShape {
        layered: true,
        ..Self::COMPUTE
    };
}

/// One pass of a frame.
pub(crate) trait PassNode: Sync {
    /// The pass's name, as `--explain` lists it.
    fn name(&self) -> &'static str;
    /// Its file, for the architecture notes.
    fn file(&self) -> &'static str;
    /// When a frame records it, in words.
    fn when(&self) -> &'static str;
    /// Whether a frame of `shape` records it.
    fn runs(&self, shape: &FrameShape) -> bool;
    /// The names its GPU time is measured under (a timestamp pair each), in frame order.
    fn timers(&self) -> &'static [&'static str] {
        &[]
    }
    /// Its rows in `render --explain` (none for a pass the plan does not describe).
    fn plan(&self, p: &PlanContext<'_>) -> Vec<PassPlan>;
    /// Records it into the frame's encoder.
    fn encode(&self, ctx: &mut FrameContext<'_>) -> Result<()>;
}

use super::{bench, compact, gbuffer, generate, mips, paint, relief, shadow, skin};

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
}
