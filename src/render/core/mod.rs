//! The render core: what every pass reads and nothing that names one. A pass (a file under
//! `render/passes/`, listed once in [`crate::render::passes`]) imports the core; the core
//! never imports a pass (a test reads the sources to hold it so).
//!
//! - `pass`: the pass trait (`PassNode`) and [`FrameShape`], what decides which passes a frame
//!   records, and [`ShaderCheck`], a pass's modules as the naga test checks them;
//! - `context`: one frame being recorded, as every node sees it;
//! - `plan`: the rows of `render --explain` and what they are made from;
//! - `state`: what a pass keeps, by type: its pipelines (made on first use, kept by the
//!   renderer) and its per-frame resources (kept with the frame's);
//! - [`formats`] and [`targets`]: the formats and the G-buffer targets several passes share;
//! - [`bindings`]: binding tables and the builders of layouts, bind groups and pipelines.

pub mod bindings;
pub(crate) mod context;
pub mod formats;
pub(crate) mod pass;
pub(crate) mod plan;
pub(crate) mod state;
pub mod targets;

pub use pass::{FrameShape, ShaderCheck};
