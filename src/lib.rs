//! painterly paints 3D models: a model is shaded with Gooch warm-cool lighting, and brush
//! strokes, generated, culled and oriented by a compute shader, repaint the picture.
//!
//! # The frame
//!
//! ```text
//! PreparedMesh (CPU, once) ─► Renderer::upload_mesh ─► MeshHandle (vertex + index buffers)
//!                                                          │
//! Frame { camera: view + projection, objects: [(handle, transform, colour)], settings }
//!    │
//!    ▼
//! G-buffer (raster)   each object at its transform: Gooch colour (+ highlight, coverage in
//!                     alpha), depth, screen-space stroke direction + confidence; the colour
//!                     again into the canvas, over the background: the underpainting
//!    ▼
//! Generate count      one thread per grid cell: keep it if the pixel under its centre is covered
//! Compact             order-preserving prefix sum of the kept counts ─► DrawIndirectArgs
//! Generate emit       orient (direction or fallback), scale by depth, vary size/angle/colour
//!                     from a hash of the cell id ─► stroke instances (32 bytes each)
//!    ▼
//! Paint (raster)      draw_indirect of instanced brush quads over the underpainting, blended
//!                     in stroke order, into the caller's colour target
//! ```
//!
//! Only what the frame's [`settings::effects::Effects`] ask for is built: a pass, attachment,
//! binding or shader branch of an effect that is off does not exist.
//!
//! # Use it
//!
//! A program with its own device keeps a [`Renderer`] made from it ([`Renderer::new`]),
//! uploads each mesh once ([`Renderer::upload_mesh`]), and each frame calls
//! [`Renderer::encode`] with its own command encoder and colour target ([`render::Target`]).
//! [`Renderer::render_frame`] and [`Renderer::render`] do the submission and readback too:
//!
//! ```
//! use painterly::render::{Frame, Object};
//! use painterly::scene::camera::OrbitCamera;
//! use painterly::scene::mesh::shapes::Builtin;
//! use painterly::{Readback, RenderSettings, Renderer};
//!
//! # fn main() -> anyhow::Result<()> {
//! let renderer = Renderer::from_gpu(painterly::gpu::Gpu::new()?);
//! let mesh = renderer.upload_mesh(&Builtin::Sphere.mesh().prepare()?)?;
//! let settings = RenderSettings { width: 160, height: 120, ..Default::default() };
//! let camera = OrbitCamera::fit(&mesh.bounds(), 20.0, 15.0, 35.0, 160.0 / 120.0);
//! let objects = [Object::new(&mesh)];
//! let frame = renderer.render_frame(&Frame::orbit(&objects, &camera, &settings), Readback::default())?;
//! assert!(frame.args.instance_count > 100);
//! assert_eq!(frame.image.dimensions(), (160, 120));
//! # Ok(())
//! # }
//! ```
//!
//! A frame read back with [`Readback::strokes`] exports its strokes, in paint order, as data
//! or vectors: [`export::StrokeExport::of_frame`], then `to_json` (docs/STROKES.md) or
//! `to_svg`.
//!
//! # Features
//!
//! With `default-features = false` the library builds without any window, UI, plotting,
//! progress or command-line crate. `measure` adds the benchmarks and metrics
//! (`painterly::measure`), `app` (default) the `painterly` program (`painterly::app`).
//!
//! `docs/ARCHITECTURE.md` has the passes, the variants and the facts measured on the way.

#![warn(missing_docs)]

pub mod aov;
pub mod cpu;
pub mod cryptomatte;
pub mod export;
pub mod frame;
pub mod gpu;
pub mod hash;
pub mod motion;
#[cfg(feature = "ora")]
pub mod ora;
pub mod pod;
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
