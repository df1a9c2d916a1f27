//! Benchmark-only passes (`painterly bench`), never part of a rendered frame:
//! - `floor.load` (compute): loads the texels Generate loads and does nothing else;
//! - `atomic.emit` (compute): Generate with an atomic append, to price order-preserving compaction;
//! - `floor.paint` (raster): the same stroke quads with a constant colour and no texture.
//!
//! The compute variants bind Generate's group 0 plus a group 1 of their own (a sink, an append
//! counter, the appended strokes); the paint variant binds the paint pass's group.

use super::{compute_pipeline_with, storage_entry};

/// The benchmark's pipelines.
pub struct BenchPasses {
    /// Group 1 of the compute variants: sink, counter, appended strokes.
    pub layout: wgpu::BindGroupLayout,
    /// Loads what Generate loads, writes nothing: the load floor.
    pub floor_load: wgpu::ComputePipeline,
    /// Generate emit by atomic append instead of the prefix sum.
    pub atomic_emit: wgpu::ComputePipeline,
    /// The stroke quads in a constant colour: the paint floor.
    pub floor_paint: wgpu::RenderPipeline,
}

impl BenchPasses {
    /// Builds them against Generate's layout and the paint pass's.
    pub fn new(
        device: &wgpu::Device,
        generate: &super::generate::GeneratePass,
        paint: &super::paint::PaintPass,
    ) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("painterly.bench"),
            entries: &[
                storage_entry(0, false),
                storage_entry(1, false),
                storage_entry(2, false),
            ],
        });
        let module = super::shader(device, "painterly.bench", &crate::render::shaders::bench());
        let layouts = [&generate.layout, &layout];
        let floor_load = compute_pipeline_with(
            device,
            "painterly.bench.floor_load",
            &layouts,
            &module,
            "floor_load",
        );
        let atomic_emit = compute_pipeline_with(
            device,
            "painterly.bench.atomic_emit",
            &layouts,
            &module,
            "atomic_emit",
        );
        let paint_module = super::shader(
            device,
            "painterly.bench.paint",
            &crate::render::shaders::bench_paint(),
        );
        let floor_paint = super::paint::blended_pipeline(
            device,
            "painterly.bench.floor_paint",
            &paint.pipeline_layout,
            &paint_module,
            ("stroke_vs", "flat_fs"),
            &[Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<crate::frame::types::Stroke>() as u64,
                step_mode: wgpu::VertexStepMode::Instance,
                attributes: &super::paint::STROKE_ATTRIBUTES,
            })],
            wgpu::PrimitiveTopology::TriangleStrip,
            super::paint::CANVAS_FORMAT,
            None,
        );
        Self {
            layout,
            floor_load,
            atomic_emit,
            floor_paint,
        }
    }
}
