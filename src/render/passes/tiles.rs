//! The tile compositor (`--paint tiles`), issue 26's experiment against the indirect draw:
//! one compute pass, timed as `paint`, in place of the paint pass's raster. Its dispatches
//! (`shaders/tiles.wgsl`): the binning sizes from the stroke count; a count of the strokes
//! touching each 8-pixel tile (a stroke's quad's bounding box); the tiles' starts (a prefix
//! sum); each stroke's index scattered into its tiles' lists; then a workgroup per tile sorts
//! its list back into paint order and composites it front to back, a lane a 2x2 block, each pixel
//! stopping once less than half an 8-bit level shows through.
//!
//! Reads the frame uniform, the strokes and their count, the G-buffer colour and depth and the
//! brush; writes the canvas (a storage texture). It paints what the free paint variant paints
//! (no clip, canvas, impasto, curves or stroke ids), into painterly's own Rgba8Unorm canvas.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use wgpu::util::DeviceExt;

use crate::render::encode::FrameContext;

/// A tile's edge in pixels (the shader's `TILE`).
pub const TILE: u32 = 8;
/// List entries reserved per stroke of the buffer's capacity (a stroke touching more tiles
/// than this on average overflows the list: the frame paints magenta).
pub const ENTRIES_PER_STROKE: u64 = 8;

/// The tile compositor's GPU mirror of `TileParams`.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct TileParams {
    tiles: [u32; 2],
    list_capacity: u32,
    _pad: u32,
}

/// Why a frame of `s` cannot be painted by tiles, if it cannot.
pub fn unsupported(
    s: &crate::settings::RenderSettings,
    variant: &crate::settings::effects::PaintVariant,
    stroke_ids: bool,
    format: wgpu::TextureFormat,
) -> Option<String> {
    use crate::settings::effects::PaintVariant;
    let free = PaintVariant {
        impasto: false,
        ..*variant
    } == PaintVariant::FREE;
    if s.pipeline == crate::settings::Pipeline::Vertex {
        Some("the vertex pipeline draws its own quads".into())
    } else if !free || variant.impasto {
        Some(format!(
            "it paints the free variant only (bleed 1, dabs, no canvas or impasto); this frame's is {:?}",
            variant.defines()
        ))
    } else if s.accuracy.brush_filter == crate::settings::effects::BrushFilter::Anisotropic {
        Some("it samples the brush at one mip level a stroke (bilinear or trilinear)".into())
    } else if stroke_ids {
        Some("it writes no stroke ids".into())
    } else if format != super::paint::CANVAS_FORMAT {
        Some(format!(
            "it paints only painterly's own {:?} canvas, not a {format:?} target",
            super::paint::CANVAS_FORMAT
        ))
    } else {
        None
    }
}

/// The binning and compositing pipelines of one variant (depth test, underpainting).
struct TilePipelines {
    count: wgpu::ComputePipeline,
    offsets: wgpu::ComputePipeline,
    scatter: wgpu::ComputePipeline,
    paint: wgpu::ComputePipeline,
}

/// The per-tile buffers of one frame size and stroke capacity.
struct TileBuffers {
    key: ([u32; 2], u64),
    params: wgpu::Buffer,
    counts: wgpu::Buffer,
    starts: wgpu::Buffer,
    ends: wgpu::Buffer,
    list: wgpu::Buffer,
    status: wgpu::Buffer,
    args: wgpu::Buffer,
    args_bg: wgpu::BindGroup,
}

/// The tile compositor: layouts, the shader, pipelines by variant (built on first use) and
/// the last frame's buffers.
pub struct TilesPass {
    layout: wgpu::BindGroupLayout,
    args_layout: wgpu::BindGroupLayout,
    module: wgpu::ShaderModule,
    args: wgpu::ComputePipeline,
    pipelines: Mutex<HashMap<(bool, bool), Arc<TilePipelines>>>,
    buffers: Mutex<Option<Arc<TileBuffers>>>,
}

fn storage(binding: u32, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    super::storage_entry(binding, read_only)
}

fn layout_entries() -> Vec<wgpu::BindGroupLayoutEntry> {
    use wgpu::{ShaderStages as S, TextureSampleType as T};
    let c = S::COMPUTE;
    vec![
        super::uniform_entry(0, c),
        super::uniform_entry(1, c),
        storage(2, true),
        storage(3, true),
        storage(4, false),
        storage(5, false),
        storage(6, false),
        storage(7, false),
        storage(8, false),
        super::texture_entry(9, c, T::Float { filterable: false }),
        super::texture_entry(10, c, T::Depth),
        super::texture_entry(11, c, T::Float { filterable: true }),
        wgpu::BindGroupLayoutEntry {
            binding: 12,
            visibility: c,
            ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
            count: None,
        },
        wgpu::BindGroupLayoutEntry {
            binding: 13,
            visibility: c,
            ty: wgpu::BindingType::StorageTexture {
                access: wgpu::StorageTextureAccess::WriteOnly,
                format: super::paint::CANVAS_FORMAT,
                view_dimension: wgpu::TextureViewDimension::D2,
            },
            count: None,
        },
    ]
}

impl TilesPass {
    /// Builds the layouts, the shader and the arguments pipeline.
    pub fn new(device: &wgpu::Device) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("painterly.tiles"),
            entries: &layout_entries(),
        });
        let args_layout = super::group_layout(
            device,
            "painterly.tiles.args",
            &[super::Slot::Storage { read_only: false }],
        );
        let module = super::shader(device, "painterly.tiles", crate::render::shaders::TILES);
        let args = super::compute_pipeline_with(
            device,
            "painterly.tiles.args",
            &[&layout, &args_layout],
            &module,
            "tiles_args",
        );
        Self {
            layout,
            args_layout,
            module,
            args,
            pipelines: Mutex::default(),
            buffers: Mutex::default(),
        }
    }

    fn pipelines(
        &self,
        device: &wgpu::Device,
        depth_test: bool,
        under: bool,
    ) -> Arc<TilePipelines> {
        let mut cache = self.pipelines.lock().unwrap_or_else(|e| e.into_inner());
        cache
            .entry((depth_test, under))
            .or_insert_with(|| {
                let constants = [
                    ("DEPTH_TEST", f64::from(u8::from(depth_test))),
                    ("UNDERPAINTING", f64::from(u8::from(under))),
                ];
                let pipeline_layout =
                    device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                        label: Some("painterly.tiles"),
                        bind_group_layouts: &[Some(&self.layout)],
                        immediate_size: 0,
                    });
                let make = |entry: &str| {
                    device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                        label: Some(&format!("painterly.{entry}")),
                        layout: Some(&pipeline_layout),
                        module: &self.module,
                        entry_point: Some(entry),
                        compilation_options: wgpu::PipelineCompilationOptions {
                            constants: &constants,
                            ..Default::default()
                        },
                        cache: None,
                    })
                };
                Arc::new(TilePipelines {
                    count: make("tiles_count"),
                    offsets: make("tiles_offsets"),
                    scatter: make("tiles_scatter"),
                    paint: make("tiles_paint"),
                })
            })
            .clone()
    }

    /// The buffers of a frame of `tiles` and a stroke buffer of `capacity` strokes (the last
    /// frame's where they fit).
    fn buffers(&self, device: &wgpu::Device, tiles: [u32; 2], capacity: u64) -> Arc<TileBuffers> {
        let max = device.limits().max_storage_buffer_binding_size / 4;
        let entries = (capacity * ENTRIES_PER_STROKE).clamp(1, max);
        let key = (tiles, entries);
        let mut last = self.buffers.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(b) = last.as_ref().filter(|b| b.key == key) {
            return b.clone();
        }
        let n = u64::from(tiles[0]) * u64::from(tiles[1]);
        let storage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST;
        let make = |label: &str, bytes: u64, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: bytes.max(16),
                usage,
                mapped_at_creation: false,
            })
        };
        let params = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("painterly.tiles.params"),
            contents: bytemuck::bytes_of(&TileParams {
                tiles,
                list_capacity: entries as u32,
                _pad: 0,
            }),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let args = make(
            "painterly.tiles.dispatch",
            12,
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::INDIRECT,
        );
        let args_bg = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("painterly.tiles.args"),
            layout: &self.args_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: args.as_entire_binding(),
            }],
        });
        let b = Arc::new(TileBuffers {
            key,
            params,
            counts: make("painterly.tiles.counts", n * 4, storage),
            starts: make("painterly.tiles.starts", n * 4, storage),
            ends: make("painterly.tiles.ends", n * 4, storage),
            list: make("painterly.tiles.list", entries * 4, storage),
            status: make("painterly.tiles.status", 8, storage),
            args,
            args_bg,
        });
        *last = Some(b.clone());
        b
    }

    /// Records the frame's tile compositor into the canvas `ctx.target`, timed as `paint`.
    pub(crate) fn encode(
        &self,
        ctx: &mut FrameContext<'_>,
        depth_test: bool,
    ) -> anyhow::Result<()> {
        let (s, device) = (ctx.frame.settings, &ctx.r.gpu.device);
        let strokes = &ctx.res.strokes;
        if strokes.size() > device.limits().max_storage_buffer_binding_size {
            anyhow::bail!(
                "--paint tiles binds the stroke buffer once: {} bytes is over the device's binding limit; use --paint draw",
                strokes.size()
            );
        }
        let tiles = [s.width.div_ceil(TILE), s.height.div_ceil(TILE)];
        let capacity = strokes.size() / size_of::<crate::frame::types::Stroke>() as u64;
        let b = self.buffers(device, tiles, capacity);
        let p = self.pipelines(device, depth_test, s.effects.underpainting);
        let sampler = &ctx.r.paint.samplers[ctx.res.key.brush_filter as usize];
        let resources = [
            ctx.res.frame_uniforms.as_entire_binding(),
            b.params.as_entire_binding(),
            strokes.as_entire_binding(),
            ctx.res.draw_args.as_entire_binding(),
            b.counts.as_entire_binding(),
            b.starts.as_entire_binding(),
            b.ends.as_entire_binding(),
            b.list.as_entire_binding(),
            b.status.as_entire_binding(),
            wgpu::BindingResource::TextureView(&ctx.res.color_view),
            wgpu::BindingResource::TextureView(&ctx.res.depth_view),
            wgpu::BindingResource::TextureView(&ctx.res.brush_view),
            wgpu::BindingResource::Sampler(sampler),
            wgpu::BindingResource::TextureView(ctx.target.view),
        ];
        let bg = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("painterly.tiles"),
            layout: &self.layout,
            entries: &super::entries(&resources),
        });
        ctx.encoder.clear_buffer(&b.counts, 0, None);
        let mut pass = ctx
            .encoder
            .begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("painterly.tiles"),
                timestamp_writes: ctx.timer.map(|t| t.compute("paint")),
            });
        pass.set_bind_group(0, &bg, &[]);
        pass.set_bind_group(1, &b.args_bg, &[]);
        pass.set_pipeline(&self.args);
        pass.dispatch_workgroups(1, 1, 1);
        pass.set_pipeline(&p.count);
        pass.dispatch_workgroups_indirect(&b.args, 0);
        pass.set_pipeline(&p.offsets);
        pass.dispatch_workgroups(1, 1, 1);
        pass.set_pipeline(&p.scatter);
        pass.dispatch_workgroups_indirect(&b.args, 0);
        pass.set_pipeline(&p.paint);
        pass.dispatch_workgroups(tiles[0], tiles[1], 1);
        Ok(())
    }
}
