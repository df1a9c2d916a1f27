//! A pass as the frame sees it: [`PassNode`] (when it runs, its names, its `--explain` rows,
//! its shaders and its recording) and [`FrameShape`], what decides which passes a frame
//! records. The list of passes is `render::passes`'s; nothing here names one.

use anyhow::Result;

use super::bindings::{Slot, layout_entries};
use super::context::FrameContext;
use super::plan::{PassPlan, PlanContext};
use crate::frame::layout::FrameLayout;
use crate::render::Readback;
use crate::settings::RenderSettings;
use crate::settings::effects::Effects;

/// What decides which passes a frame records: read off its settings, sizes, meshes and the
/// outputs it makes. A pass's condition is a function of it (`PassNode::runs`): a new pass on
/// a new effect or output reads the effect or output here, and names nothing else.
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
    /// The frame's effects (`shadows`: the shadow pass; `impasto`: the relief pass).
    pub effects: Effects,
    /// The outputs the frame's resources make beyond the picture (`stroke_ids`: the stroke-id
    /// pass; `normals`: the G-buffer's normal attachment).
    pub outputs: Readback,
}

impl FrameShape {
    /// The shape of a frame of `s` with `layout`: `skinned` where an object's mesh is
    /// animated, `bench` with the benchmark's passes, no outputs but the picture.
    pub fn of(s: &RenderSettings, layout: &FrameLayout, skinned: bool, bench: bool) -> Self {
        Self {
            vertex: s.pipeline == crate::settings::Pipeline::Vertex,
            skinned,
            layered: layout.color_mips > 1,
            bench,
            effects: s.effects,
            outputs: Readback::NONE,
        }
    }

    /// This shape with the outputs `outputs`.
    pub fn with_outputs(self, outputs: Readback) -> Self {
        Self { outputs, ..self }
    }

    /// A compute-pipeline frame of one layer, static meshes and the default effects.
    pub const COMPUTE: FrameShape = FrameShape {
        vertex: false,
        skinned: false,
        layered: false,
        bench: false,
        effects: Effects::DEFAULT,
        outputs: Readback::NONE,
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
    /// Builds (or fetches) what it needs before any pass of the frame records, so that a device
    /// that cannot build it fails the frame before the caller's encoder holds any of it (the
    /// default: nothing to prepare).
    fn prepare(&self, _ctx: &FrameContext<'_>) -> Result<()> {
        Ok(())
    }
    /// Records it into the frame's encoder.
    fn encode(&self, ctx: &mut FrameContext<'_>) -> Result<()>;
    /// Every shader module it can build, with the bind groups each declares, for the naga
    /// test (`tests/shader_validation.rs`).
    fn shaders(&self) -> Vec<ShaderCheck> {
        Vec::new()
    }
}

/// One shader module of a pass, as the naga test checks it: its source and each of its bind
/// groups' layout entries (a group the module must not declare has none).
#[derive(Clone, Debug)]
pub struct ShaderCheck {
    /// The module's name in the test's messages (the pass and its variant).
    pub name: String,
    /// The composed WGSL source.
    pub source: String,
    /// Bind groups by number: each one's layout entries, as the pass's tables make them.
    pub groups: Vec<(u32, Vec<wgpu::BindGroupLayoutEntry>)>,
}

impl ShaderCheck {
    /// A module whose groups are fixed tables of [`Slot`]s (`(group, table)` each).
    pub fn fixed(name: &str, source: &str, groups: &[(u32, &[Slot])]) -> Self {
        Self {
            name: name.to_string(),
            source: source.to_string(),
            groups: groups
                .iter()
                .map(|(g, table)| (*g, layout_entries(table)))
                .collect(),
        }
    }
}
