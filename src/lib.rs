//! painterly: a model is shaded with Gooch warm-cool lighting into a G-buffer (colour with
//! coverage, depth, and a screen-space stroke direction); a compute pass turns a jittered grid
//! into brush-stroke instances, rejecting the background, aligning each stroke to the surface,
//! scaling it by depth and varying its size, angle and colour from a hash of its id; an
//! order-preserving prefix sum compacts them and writes indirect draw arguments; one instanced
//! indirect draw paints them over the underpainting. `docs/ARCHITECTURE.md` has the data flow.

pub mod cpu;
pub mod frame;
pub mod gpu;
pub mod render;
pub mod scene;
pub mod settings;

#[cfg(feature = "measure")]
pub mod measure;

#[cfg(feature = "app")]
pub mod app;

pub use render::{FrameOutput, Readback, Renderer};
pub use scene::Scene;
pub use settings::{Gooch, Pipeline, RenderSettings, StrokeStyle};
