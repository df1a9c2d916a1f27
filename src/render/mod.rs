//! The renderer: long-lived pipelines (one per shader variant and target format) in
//! [`Renderer`], created from a caller's device or painterly's own; meshes uploaded once into
//! [`MeshHandle`]s; a frame ([`Frame`]: camera, objects, settings) encoded into a caller's
//! command encoder and colour target ([`Renderer::encode`]), or rendered and read back in one
//! call ([`Renderer::render_frame`], [`Renderer::render`]).
//!
//! A frame records the passes of [`passes`]'s one list, in its order (G-buffer,
//! Generate count, Compact, Generate emit and Paint, and what the settings add); [`plan`]
//! describes them from the same list for `render --explain`. The render [`core`] is what the
//! passes share (the pass trait, the frame's shape and context, the plan's rows, the shared
//! formats and targets); it names no pass. A pass keeps its own pipelines (by type, in the
//! renderer) and its own per-frame resources (by type, beside the frame's shared textures,
//! buffers and uniforms, `resources.rs`), all kept for the next frame of the same size,
//! variant and brush; uniforms are written only when they change.

pub mod blit;
pub mod core;
mod draw;
mod encode;
mod mesh;
pub mod passes;
pub mod plan;
mod readback;
mod renderer;
mod resources;
pub mod shaders;
pub mod surface;

pub use draw::{Frame, Object, Target, scene_objects};
pub use mesh::{GpuSeeds, MeshHandle, UpdateError, UploadError};

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use anyhow::{Context, Result, bail};

use self::core::pass::FrameShape;
use crate::cpu::GBufferImages;
use crate::frame::layout::FrameLayout;
use crate::frame::types::{
    DrawArgs, FrameUniforms, LayerParams, ObjectStyle, Stroke, StrokeParams, SurfaceParams,
};
use crate::gpu::{Gpu, PassTimer, Timings, read_buffer, read_buffer_at, read_texture};
use crate::render::core::state::{PipelineStore, Pipelines};
use crate::scene::Scene;
use crate::scene::camera::Camera;
use crate::settings::Pipeline;
use crate::settings::RenderSettings;
use crate::settings::effects::{GBufferVariant, GenerateVariant, Precision};
use resources::{FrameKey, FrameResources};

/// What to read back to the CPU.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Readback {
    /// The painted picture ([`FrameOutput::image`]; else an empty image, and only the GPU
    /// texture [`FrameOutput::canvas`] holds it).
    pub image: bool,
    /// The G-buffer textures, as Generate reads them.
    pub gbuffer: bool,
    /// The stroke instances that were drawn.
    pub strokes: bool,
    /// The view-space normals ([`FrameOutput::normals`]): the G-buffer writes a normal
    /// attachment only in a frame that asks for it.
    pub normals: bool,
    /// Each pixel's top stroke ([`FrameOutput::stroke_ids`]): the stroke-id pass runs only in a
    /// frame that asks for it (compute pipeline).
    pub stroke_ids: bool,
    /// Cryptomatte's samples per pixel side ([`FrameOutput::cryptomatte`]): the Cryptomatte
    /// pass draws the objects again, each material's triangles apart, into a target this many
    /// times the frame's size each way (fewer where the device's largest texture is smaller);
    /// 0: no pass.
    pub cryptomatte: u32,
    /// The strokes alone, painted again over a transparent canvas
    /// ([`FrameOutput::stroke_layers`]: an OpenRaster file's stroke layers); the stroke-layer
    /// pass runs only in a frame that asks for it (compute pipeline, without impasto).
    pub stroke_layer: bool,
}

impl Default for Readback {
    /// The picture only.
    fn default() -> Self {
        Self {
            image: true,
            ..Self::NONE
        }
    }
}

impl Readback {
    /// The picture, the G-buffer and the strokes: what every frame makes anyway (no normal
    /// attachment, no stroke-id pass).
    pub const ALL: Readback = Readback {
        image: true,
        gbuffer: true,
        strokes: true,
        normals: false,
        stroke_ids: false,
        cryptomatte: 0,
        stroke_layer: false,
    };
    /// Nothing: the picture stays on the GPU (the viewer draws it from there).
    pub const NONE: Readback = Readback {
        image: false,
        gbuffer: false,
        strokes: false,
        normals: false,
        stroke_ids: false,
        cryptomatte: 0,
        stroke_layer: false,
    };
}

/// A surface dispatch's run table ([`crate::frame::cull::Runs::table`]).
pub type RunTable = Vec<[u32; 2]>;

/// What an encoded frame is: its sizes, the Generate uniform and variant.
#[derive(Clone, Debug)]
pub struct FrameInfo {
    /// The frame's sizes and dispatch counts.
    pub layout: FrameLayout,
    /// The uniform Generate and Compact read.
    pub params: StrokeParams,
    /// The Generate variant that ran (None for the vertex pipeline).
    pub generate: Option<GenerateVariant>,
    /// Surface anchor: each dispatch's uniform (empty for the screen anchor).
    pub surface: Vec<SurfaceParams>,
    /// Surface anchor: each dispatch's run table ([`crate::frame::cull::Runs::table`]),
    /// beside its uniform.
    pub surface_runs: Vec<RunTable>,
    /// Each object's style as the styles buffer holds it (read where the frame has object
    /// ids, that is more than one object).
    pub styles: Vec<ObjectStyle>,
    /// The brushes the frame painted with: one, or with the paint pass's BRUSHES variant
    /// each layer of its brush array; an object's is `brushes[styles[i].brush]`.
    pub brushes: Vec<crate::scene::brush::BrushKind>,
    /// Layered frames: each layer's uniform (empty for one layer).
    pub layers: Vec<LayerParams>,
    /// The compute pipeline's indirect draw arguments ([`DrawArgs`], with `instance_count` the
    /// strokes drawn), for a caller that wants the count without blocking: copy it into its
    /// own buffer in the same encoder and map that after submitting. `None` for the vertex
    /// pipeline, which draws every quad.
    pub draw_args: Option<wgpu::Buffer>,
}

/// The result of one frame rendered by [`Renderer::render_frame`].
pub struct FrameOutput {
    /// The picture, if [`Readback::image`]; else 0x0.
    pub image: image::RgbaImage,
    /// The canvas texture the picture was painted into (Rgba8Unorm, COPY_SRC and TEXTURE_BINDING).
    /// The renderer paints its next frame of the same size into it again: read it before that.
    pub canvas: wgpu::Texture,
    /// The frame's sizes and dispatch counts.
    pub layout: FrameLayout,
    /// The uniform Generate and Compact read.
    pub params: StrokeParams,
    /// The Generate variant that ran (None for the vertex pipeline).
    pub generate: Option<GenerateVariant>,
    /// The draw arguments Compact wrote (strokes drawn, strokes kept).
    pub args: DrawArgs,
    /// Per-pass GPU time, or the frame's wall time.
    pub timings: Timings,
    /// The G-buffer, if [`Readback::gbuffer`].
    pub gbuffer: Option<GBufferImages>,
    /// The drawn strokes in draw order, if [`Readback::strokes`] (compute pipeline only).
    pub strokes: Option<Vec<Stroke>>,
    /// Each pixel's shaded view-space normal (x right, y up, z towards the camera; zero on the
    /// background), row-major from the top, if [`Readback::normals`].
    pub normals: Option<Vec<[f32; 3]>>,
    /// Each pixel's top stroke: its [`Stroke::id`] + 1, 0 where no stroke covers half of it;
    /// row-major from the top, if [`Readback::stroke_ids`] (compute pipeline only).
    pub stroke_ids: Option<Vec<u32>>,
    /// Surface anchor: each dispatch's Generate uniform (empty for the screen anchor).
    pub surface: Vec<SurfaceParams>,
    /// Surface anchor: each dispatch's run table, beside its uniform (the CPU twin's input).
    pub surface_runs: Vec<RunTable>,
    /// Each object's style, as Generate read it with object ids.
    pub styles: Vec<ObjectStyle>,
    /// The brushes the frame painted with ([`FrameInfo::brushes`]).
    pub brushes: Vec<crate::scene::brush::BrushKind>,
    /// Curve strokes: each drawn stroke's `curve_points` control points in draw order, if
    /// [`Readback::strokes`].
    pub curves: Option<Vec<[f32; 2]>>,
    /// Curve strokes: each drawn stroke's count of steps its trace took (its points past the
    /// first that are not the last repeated; the ribbon's arc length in steps), if
    /// [`Readback::strokes`].
    pub curve_steps: Option<Vec<u32>>,
    /// Curve strokes: each drawn stroke's mask of the control points its ribbon is drawn
    /// through (bit i: point i; [`crate::cpu::generate::drawn_points`]), if
    /// [`Readback::strokes`].
    pub curve_drawn: Option<Vec<u32>>,
    /// Layered frames: each layer's Generate uniform (empty for one layer).
    pub layers: Vec<LayerParams>,
    /// The Cryptomatte pass's samples and the names they stand for, if
    /// [`Readback::cryptomatte`].
    pub cryptomatte: Option<crate::cryptomatte::CryptoSamples>,
    /// The strokes alone over a transparent canvas, premultiplied by their cover (the paint
    /// pass's blend over transparent black), rows from the top, if [`Readback::stroke_layer`]:
    /// one canvas, or one per coarse-to-fine layer (coarsest first) of a layered frame on a
    /// device with `INDIRECT_FIRST_INSTANCE`; composited in order, they are the one. Empty
    /// without the readback.
    pub stroke_layers: Vec<image::RgbaImage>,
}

/// Bytes the renderer has written to the GPU through its queue, by kind, since it was made.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct UploadStats {
    /// Meshes uploaded ([`Renderer::upload_mesh`]).
    pub meshes: u64,
    /// Vertex and index bytes uploaded.
    pub mesh_bytes: u64,
    /// Uniform bytes written (only those that changed since the last frame).
    pub uniform_bytes: u64,
    /// Surface-seed bytes uploaded (once per mesh and seed count).
    pub seed_bytes: u64,
    /// Seed sets read back from the seed cache ([`Renderer::with_seed_cache`]) instead of
    /// made.
    pub seed_cache_hits: u64,
}

#[derive(Default)]
struct UploadCounters {
    meshes: AtomicU64,
    mesh_bytes: AtomicU64,
    uniform_bytes: AtomicU64,
    seed_bytes: AtomicU64,
    seed_cache_hits: AtomicU64,
}

/// The long-lived half of painterly: pipelines and layouts, and the last frame's resources.
pub struct Renderer {
    /// The device and queue.
    pub gpu: Gpu,
    /// Every pass's pipelines, by its type and variant key, built on first use.
    pipelines: PipelineStore,
    /// The last frame's resources. A frame takes them out and puts its own back, so renders
    /// on several threads never share a texture (a concurrent one builds its own).
    frame_cache: Mutex<Option<FrameResources>>,
    uploads: UploadCounters,
    /// Where seed sets are kept between runs; none unless asked.
    seed_cache: Option<crate::scene::mesh::seed_cache::SeedCache>,
}
