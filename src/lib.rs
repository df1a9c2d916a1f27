//! painterly: a model is shaded with Gooch warm-cool lighting into a G-buffer (colour with
//! coverage, depth, and a screen-space stroke direction); a compute pass turns a jittered grid
//! into brush-stroke instances, rejecting the background, aligning each stroke to the surface,
//! scaling it by depth and varying its size, angle and colour from a hash of its id; an
//! order-preserving prefix sum compacts them and writes indirect draw arguments; one instanced
//! indirect draw paints them over the underpainting. `docs/ARCHITECTURE.md` has the data flow.

pub mod accuracy;
pub mod animate;
pub mod bench;
pub mod brush;
pub mod camera;
pub mod coherence;
pub mod cpu;
pub mod effect_cost;
pub mod effects;
pub mod gpu;
pub mod layout;
pub mod mesh;
pub mod metrics;
pub mod output;
pub mod passes;
pub mod plan;
pub mod render;
pub mod scene;
pub mod scene_file;
pub mod shaders;
pub mod types;
pub mod viewer;

pub use render::{FrameOutput, Readback, Renderer};
pub use scene::{RenderSettings, Scene};
