//! Paint (raster) into the canvas (**Rgba8Unorm**, cleared to the opaque background):
//! 1. the Gooch underpainting: the G-buffer pass wrote it into the canvas beside its own colour
//!    (the canvas is loaded), or where the device's colour attachments leave no room for it
//!    there ([`crate::render::core::targets::underpaint_fits`]), a full-screen triangle blends
//!    the G-buffer colour over the background by its coverage ([`Underpainting`]);
//! 2. `draw_indirect` of the strokes: four-vertex strips instanced from the stroke buffer (read
//!    as a per-instance vertex buffer), brush-textured and alpha blended in buffer order.
//!
//! Reads the frame uniform (viewport), the G-buffer colour, the brush mask, the strokes and the
//! draw arguments; writes the canvas.
//!
//! With a bleed below 1 ([`PaintVariant`]), each stroke is kept to its own object in the
//! fragment shader: the object under its centre (coverage, or the G-buffer's object ids in a
//! frame of several objects, bound at 4) against the object under the fragment; at bleed 0 a
//! fragment off it is discarded, in between it fades over `bleed / (1 - bleed)` stroke
//! half-widths past the silhouette (the distance walked towards the centre before reaching the
//! object, in four taps). Bleed 1 builds none of it. Where the objects' bleeds differ, each
//! stroke's fade is its own object's (`OBJECT_BLEED`, from the styles buffer at 8); where their
//! brushes differ, the brushes are one texture array and each stroke takes its object's layer
//! (`BRUSHES`).

use anyhow::Result;
use wgpu::{ShaderStages, TextureSampleType};

use crate::frame::types::Stroke;
use crate::render::Renderer;
use crate::render::core::bindings::{
    blended, blended_pipeline, shader, texture_entry, uniform_entry,
};
use crate::render::core::formats::{DEPTH_FORMAT, HEIGHT_FORMAT, STROKE_ID_FORMAT};
use crate::render::core::state::Pipelines;
use crate::settings::effects::{BrushFilter, PaintVariant};

mod bindings;
mod ids;
mod layer;
mod node;
pub(crate) use bindings::bind_group_of;
pub(crate) use ids::IdNode;
pub(crate) use layer::LayerNode;
pub(crate) use node::Node;

/// The pass's name: its `--explain` row and its timer.
pub const NAME: &str = "paint";

/// The paint shader before [`crate::render::shaders::preprocess`]: use [`source`].
pub const SHADER: &str = crate::render::shaders::compose!("shared.wgsl", "paint.wgsl");

/// The paint shader of variant `v`.
pub fn source(v: &PaintVariant) -> String {
    crate::render::shaders::preprocess(SHADER, &v.defines())
}

/// The layout entries of `variant`'s bindings, in binding order.
pub fn layout_entries(variant: &PaintVariant) -> Vec<wgpu::BindGroupLayoutEntry> {
    PaintBinding::of(variant)
        .into_iter()
        .map(PaintBinding::layout_entry)
        .collect()
}

/// The plain variant's layout entries, which the vertex baseline and the benchmark's paint
/// floor bind too.
pub fn plain_layout_entries() -> Vec<wgpu::BindGroupLayoutEntry> {
    layout_entries(&PaintVariant::FREE)
}

/// The per-instance attributes `stroke_vs` reads from a [`Stroke`].
pub(crate) const STROKE_ATTRIBUTES: [wgpu::VertexAttribute; 5] = [
    wgpu::VertexAttribute {
        format: wgpu::VertexFormat::Float32x2,
        offset: 0,
        shader_location: 0,
    },
    wgpu::VertexAttribute {
        format: wgpu::VertexFormat::Float32x2,
        offset: 8,
        shader_location: 1,
    },
    wgpu::VertexAttribute {
        format: wgpu::VertexFormat::Float32,
        offset: 16,
        shader_location: 2,
    },
    wgpu::VertexAttribute {
        format: wgpu::VertexFormat::Unorm8x4,
        offset: 24,
        shader_location: 3,
    },
    wgpu::VertexAttribute {
        format: wgpu::VertexFormat::Float32,
        offset: 20,
        shader_location: 4,
    },
];

/// The stroke-id pass's attributes: the paint pass's and the stroke's id.
pub(crate) const STROKE_ID_ATTRIBUTES: [wgpu::VertexAttribute; 6] = [
    STROKE_ATTRIBUTES[0],
    STROKE_ATTRIBUTES[1],
    STROKE_ATTRIBUTES[2],
    STROKE_ATTRIBUTES[3],
    STROKE_ATTRIBUTES[4],
    wgpu::VertexAttribute {
        format: wgpu::VertexFormat::Uint32,
        offset: 28,
        shader_location: 5,
    },
];

/// The paint pass: its bind group layout and sampler, and its pipelines for each target format
/// (built on first use).
pub struct PaintPass {
    /// The bind group layout.
    pub layout: wgpu::BindGroupLayout,
    /// Shared with the benchmark floor and the vertex baseline, which bind the same resources.
    pub pipeline_layout: wgpu::PipelineLayout,
    /// Every variant's layouts by [`PaintPass::slot`] (what it binds past `layout`'s four:
    /// object ids at 4, the canvas and its sampler at 5 and 6, the curves at 7, the styles at
    /// 8 with the brush array at 2); slot 0 is `layout`.
    layouts: Vec<(wgpu::BindGroupLayout, wgpu::PipelineLayout)>,
    /// The brush mask's sampler.
    pub samplers: [wgpu::Sampler; 3],
    /// The canvas weave's sampler: repeating, bilinear.
    canvas_sampler: wgpu::Sampler,
    modules: std::sync::Mutex<std::collections::HashMap<PaintVariant, wgpu::ShaderModule>>,
    pipelines: std::sync::Mutex<
        std::collections::HashMap<
            (wgpu::TextureFormat, bool, PaintVariant),
            std::sync::Arc<PaintPipelines>,
        >,
    >,
    /// The stroke-id pass's pipelines, by depth test and variant.
    id_pipelines:
        std::sync::Mutex<std::collections::HashMap<(bool, PaintVariant), wgpu::RenderPipeline>>,
}

/// The paint pass's pipelines for one target format.
pub struct PaintPipelines {
    /// The target format.
    pub format: wgpu::TextureFormat,
    /// Whether the strokes are tested against the G-buffer's depth.
    pub depth_test: bool,
    /// The shader variant (the silhouette clip).
    pub variant: PaintVariant,
    underpaint: wgpu::RenderPipeline,
    strokes: wgpu::RenderPipeline,
}

/// The paint pass's targets for a canvas of `format`: with `impasto`, the height target too,
/// blended as the colour is where `heights` (the strokes), masked off where not (the
/// underpainting, which then leaves the canvas's alpha alone too: the relief pass reads it as
/// the strokes' cover).
fn paint_targets(
    format: wgpu::TextureFormat,
    impasto: bool,
    heights: bool,
) -> Vec<Option<wgpu::ColorTargetState>> {
    let mut targets = vec![blended(format)];
    if impasto && !heights {
        targets[0] = Some(wgpu::ColorTargetState {
            write_mask: wgpu::ColorWrites::COLOR,
            ..blended(format).expect("a target")
        });
    }
    if impasto {
        targets.push(Some(wgpu::ColorTargetState {
            write_mask: if heights {
                wgpu::ColorWrites::ALL
            } else {
                wgpu::ColorWrites::empty()
            },
            ..blended(HEIGHT_FORMAT).expect("a target")
        }));
    }
    targets
}

/// A binding of `shaders/paint.wgsl`, by what it holds; its number is [`PaintBinding::number`].
/// [`PaintBinding::of`] is the one statement of which bindings a variant has: the layouts, the
/// bind group and the shader validation test all read it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PaintBinding {
    /// `FrameUniforms`.
    Frame,
    /// The G-buffer colour (the underpainting, and each stroke's coverage test).
    GBufferColor,
    /// The brush mask (mipmapped).
    Brush,
    /// The frame's brushes as one array, a layer each (BRUSHES, at the brush's number).
    Brushes,
    /// The brush mask's sampler (its filter is an accuracy knob).
    BrushSampler,
    /// The G-buffer's object ids (frames of several objects).
    ObjectIds,
    /// The canvas weave (the canvas effect).
    Canvas,
    /// The canvas's sampler (tiling).
    CanvasSampler,
    /// Curve strokes' control points.
    Curves,
    /// The objects' styles (BRUSHES: each object's brush layer).
    Styles,
}

impl PaintBinding {
    /// The bindings of `variant`, in binding order.
    pub fn of(variant: &PaintVariant) -> Vec<PaintBinding> {
        Self::of_flags(
            variant.object_ids || variant.reads_styles(),
            variant.canvas,
            variant.curve,
            variant.brushes,
            variant.reads_styles(),
        )
    }

    /// The bindings of a variant with (or without) object ids, the canvas, curves, several
    /// brushes and the styles: what the fields of a [`PaintVariant`] add.
    fn of_flags(
        object_ids: bool,
        canvas: bool,
        curve: bool,
        brushes: bool,
        styles: bool,
    ) -> Vec<PaintBinding> {
        use PaintBinding::*;
        [
            Some(Frame),
            Some(GBufferColor),
            Some(if brushes { Brushes } else { Brush }),
            Some(BrushSampler),
            object_ids.then_some(ObjectIds),
            canvas.then_some(Canvas),
            canvas.then_some(CanvasSampler),
            curve.then_some(Curves),
            styles.then_some(Styles),
        ]
        .into_iter()
        .flatten()
        .collect()
    }

    /// Its `@binding` number (fixed: a variant leaves gaps).
    pub fn number(self) -> u32 {
        match self {
            Self::Frame => 0,
            Self::GBufferColor => 1,
            Self::Brush | Self::Brushes => 2,
            Self::BrushSampler => 3,
            Self::ObjectIds => 4,
            Self::Canvas => 5,
            Self::CanvasSampler => 6,
            Self::Curves => 7,
            Self::Styles => 8,
        }
    }

    /// Its layout entry.
    pub fn layout_entry(self) -> wgpu::BindGroupLayoutEntry {
        let frag = ShaderStages::FRAGMENT;
        let both = ShaderStages::VERTEX_FRAGMENT;
        let n = self.number();
        let filterable = TextureSampleType::Float { filterable: true };
        let sampler = |n| wgpu::BindGroupLayoutEntry {
            binding: n,
            visibility: frag,
            ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
            count: None,
        };
        let storage = |n| wgpu::BindGroupLayoutEntry {
            binding: n,
            visibility: ShaderStages::VERTEX,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only: true },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        match self {
            Self::Frame => uniform_entry(n, both),
            Self::GBufferColor => {
                texture_entry(n, both, TextureSampleType::Float { filterable: false })
            }
            Self::Brush | Self::Canvas => texture_entry(n, frag, filterable),
            Self::Brushes => wgpu::BindGroupLayoutEntry {
                binding: n,
                visibility: frag,
                ty: wgpu::BindingType::Texture {
                    sample_type: filterable,
                    view_dimension: wgpu::TextureViewDimension::D2Array,
                    multisampled: false,
                },
                count: None,
            },
            Self::BrushSampler | Self::CanvasSampler => sampler(n),
            Self::ObjectIds => texture_entry(n, both, TextureSampleType::Uint),
            Self::Curves | Self::Styles => storage(n),
        }
    }
}

impl Pipelines for PaintPass {
    type Key = ();
    fn build(r: &Renderer, _: &()) -> Result<Self> {
        Ok(Self::new(&r.gpu.device))
    }
}

impl PaintPass {
    /// The layouts, sampler and shader (pipelines come per format).
    pub fn new(device: &wgpu::Device) -> Self {
        let layouts: Vec<(wgpu::BindGroupLayout, wgpu::PipelineLayout)> = (0..32)
            .map(|slot| {
                let entries: Vec<_> = PaintBinding::of_flags(
                    slot & 1 != 0,
                    slot & 2 != 0,
                    slot & 4 != 0,
                    slot & 8 != 0,
                    slot & 16 != 0,
                )
                .into_iter()
                .map(PaintBinding::layout_entry)
                .collect();
                let bind = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                    label: Some("painterly.paint"),
                    entries: &entries,
                });
                let pipeline = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                    label: Some("painterly.paint"),
                    bind_group_layouts: &[Some(&bind)],
                    immediate_size: 0,
                });
                (bind, pipeline)
            })
            .collect();
        let canvas_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("painterly.paint.canvas"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let samplers = BrushFilter::ALL.map(|f| {
            let mipmaps = f != BrushFilter::Bilinear;
            device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some(&format!("painterly.paint.brush.{f:?}")),
                mag_filter: wgpu::FilterMode::Linear,
                min_filter: wgpu::FilterMode::Linear,
                mipmap_filter: wgpu::MipmapFilterMode::Linear,
                // Bilinear reads the full-size level only.
                lod_max_clamp: if mipmaps { 32.0 } else { 0.0 },
                anisotropy_clamp: if f == BrushFilter::Anisotropic { 16 } else { 1 },
                ..Default::default()
            })
        });
        Self {
            layout: layouts[0].0.clone(),
            pipeline_layout: layouts[0].1.clone(),
            layouts,
            canvas_sampler,
            samplers,
            modules: Default::default(),
            pipelines: Default::default(),
            id_pipelines: Default::default(),
        }
    }

    /// The pipelines that paint into `format` (one of [`TARGET_FORMATS`](crate::render::core::formats::TARGET_FORMATS)), with strokes
    /// tested against the G-buffer's depth if `depth_test`, clipped as `variant` says, built
    /// on first use.
    pub fn pipelines(
        &self,
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        depth_test: bool,
        variant: PaintVariant,
    ) -> std::sync::Arc<PaintPipelines> {
        let module = self.module(device, variant);
        let layout = &self.layouts[Self::slot(&variant)].1;
        let mut cache = self.pipelines.lock().unwrap_or_else(|e| e.into_inner());
        let (under, strokes) = if depth_test {
            (
                Some(wgpu::CompareFunction::Always),
                Some(wgpu::CompareFunction::LessEqual),
            )
        } else {
            (None, None)
        };
        cache
            .entry((format, depth_test, variant))
            .or_insert_with(|| {
                std::sync::Arc::new(PaintPipelines {
                    format,
                    underpaint: blended_pipeline(
                        device,
                        "painterly.paint.underpaint",
                        layout,
                        &module,
                        ("underpaint_vs", "underpaint_fs"),
                        &[],
                        wgpu::PrimitiveTopology::TriangleList,
                        &paint_targets(format, variant.impasto, false),
                        under,
                    ),
                    strokes: blended_pipeline(
                        device,
                        "painterly.paint.strokes",
                        layout,
                        &module,
                        ("stroke_vs", "stroke_fs"),
                        &[Some(wgpu::VertexBufferLayout {
                            array_stride: size_of::<Stroke>() as u64,
                            step_mode: wgpu::VertexStepMode::Instance,
                            attributes: &STROKE_ATTRIBUTES,
                        })],
                        wgpu::PrimitiveTopology::TriangleStrip,
                        &paint_targets(format, variant.impasto, true),
                        strokes,
                    ),
                    depth_test,
                    variant,
                })
            })
            .clone()
    }

    /// The shader module of `variant`, built on first use.
    fn module(&self, device: &wgpu::Device, variant: PaintVariant) -> wgpu::ShaderModule {
        let mut modules = self.modules.lock().unwrap_or_else(|e| e.into_inner());
        modules
            .entry(variant)
            .or_insert_with(|| shader(device, "painterly.paint", &source(&variant)))
            .clone()
    }

    /// The stroke-id pass's pipeline for the paint variant `variant` (its quads, clip and
    /// canvas), into a [`STROKE_ID_FORMAT`] target, unblended: the last stroke drawn over a
    /// pixel with at least half coverage keeps it. Tested against the G-buffer's depth if
    /// `depth_test`, as the paint pass is.
    pub fn id_pipeline(
        &self,
        device: &wgpu::Device,
        depth_test: bool,
        variant: PaintVariant,
    ) -> wgpu::RenderPipeline {
        let variant = variant.with_stroke_id();
        let mut cache = self.id_pipelines.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(p) = cache.get(&(depth_test, variant)) {
            return p.clone();
        }
        let module = self.module(device, variant);
        let layout = &self.layouts[Self::slot(&variant)].1;
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("painterly.paint.stroke_ids"),
            layout: Some(layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("stroke_vs"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: size_of::<Stroke>() as u64,
                    step_mode: wgpu::VertexStepMode::Instance,
                    attributes: &STROKE_ID_ATTRIBUTES,
                })],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleStrip,
                ..Default::default()
            },
            depth_stencil: depth_test.then(|| wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(false),
                depth_compare: Some(wgpu::CompareFunction::LessEqual),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("stroke_id_fs"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: STROKE_ID_FORMAT,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        cache.insert((depth_test, variant), pipeline.clone());
        pipeline
    }

    /// Which of the layouts `variant` uses: bit 0 the object ids, bit 1 the canvas, bit 2 the
    /// curve buffer, bit 3 the brush array, bit 4 the styles.
    pub fn slot(variant: &PaintVariant) -> usize {
        let styles = variant.reads_styles();
        (variant.object_ids || styles) as usize
            | (variant.canvas as usize) << 1
            | (variant.curve as usize) << 2
            | (variant.brushes as usize) << 3
            | (styles as usize) << 4
    }

    /// The pass's bind group for `variant`: frame uniform, G-buffer colour, brush mask and its
    /// sampler, and where the variant reads them the object ids and the canvas; errors if one
    /// it reads is not given.
    pub fn bind_group(
        &self,
        device: &wgpu::Device,
        variant: &PaintVariant,
        inputs: &PaintInputs<'_>,
    ) -> Result<wgpu::BindGroup, &'static str> {
        use wgpu::BindingResource as R;
        let mut entries = Vec::new();
        for b in PaintBinding::of(variant) {
            let resource = match b {
                PaintBinding::Frame => inputs.frame.as_entire_binding(),
                PaintBinding::GBufferColor => R::TextureView(inputs.gbuffer_color),
                PaintBinding::Brush | PaintBinding::Brushes => R::TextureView(inputs.brush),
                PaintBinding::BrushSampler => R::Sampler(&self.samplers[inputs.filter as usize]),
                PaintBinding::ObjectIds => R::TextureView(
                    inputs
                        .object_ids
                        .ok_or("the paint variant reads object ids the G-buffer does not write")?,
                ),
                PaintBinding::Canvas => R::TextureView(
                    inputs
                        .canvas
                        .ok_or("the paint variant reads a canvas the frame did not make")?,
                ),
                PaintBinding::CanvasSampler => R::Sampler(&self.canvas_sampler),
                PaintBinding::Curves => inputs
                    .curves
                    .ok_or("the paint variant reads curves the frame did not make")?
                    .as_entire_binding(),
                PaintBinding::Styles => inputs
                    .styles
                    .ok_or("the paint variant reads styles the frame did not give")?
                    .as_entire_binding(),
            };
            entries.push(wgpu::BindGroupEntry {
                binding: b.number(),
                resource,
            });
        }
        Ok(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("painterly.paint"),
            layout: &self.layouts[Self::slot(variant)].0,
            entries: &entries,
        }))
    }

    /// The canvas weave as an R8Unorm texture.
    pub fn canvas_texture(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        canvas: &crate::scene::canvas::CanvasTexture,
    ) -> wgpu::Texture {
        let size = wgpu::Extent3d {
            width: canvas.size,
            height: canvas.size,
            depth_or_array_layers: 1,
        };
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("painterly.paint.canvas"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::R8Unorm,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            &canvas.texels,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(canvas.size),
                rows_per_image: Some(canvas.size),
            },
            size,
        );
        texture
    }

    /// Records the pass into `canvas` (and with impasto, the strokes' heights into `heights`):
    /// the canvas cleared to the background or loaded with the underpainting the G-buffer pass
    /// wrote (`underpainting`), the underpainting drawn where the G-buffer could not, strokes.
    #[allow(clippy::too_many_arguments)] // reason: every argument is a distinct resource
    pub fn encode(
        pipelines: &PaintPipelines,
        encoder: &mut wgpu::CommandEncoder,
        canvas: &wgpu::TextureView,
        heights: Option<&wgpu::TextureView>,
        depth: &wgpu::TextureView,
        bind_group: &wgpu::BindGroup,
        background: glam::Vec3,
        underpainting: Underpainting,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
        strokes: StrokeSource<'_>,
    ) {
        // With impasto the canvas is the relief pass's, whose alpha counts the strokes' cover.
        let clear = wgpu::Color {
            r: background.x as f64,
            g: background.y as f64,
            b: background.z as f64,
            a: if heights.is_some() { 0.0 } else { 1.0 },
        };
        let attachment = |view, load| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load,
                    store: wgpu::StoreOp::Store,
                },
            })
        };
        let canvas_load = match underpainting {
            Underpainting::Written => wgpu::LoadOp::Load,
            Underpainting::None | Underpainting::Draw => wgpu::LoadOp::Clear(clear),
            Underpainting::Transparent => wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
        };
        let mut attachments = vec![attachment(canvas, canvas_load)];
        attachments
            .extend(heights.map(|h| attachment(h, wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT))));
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("painterly.paint"),
            color_attachments: &attachments,
            // Read only: the strokes are tested against the G-buffer's depth, never write it.
            depth_stencil_attachment: pipelines.depth_test.then_some(
                wgpu::RenderPassDepthStencilAttachment {
                    view: depth,
                    depth_ops: None,
                    stencil_ops: None,
                },
            ),
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, bind_group, &[]);
        if underpainting == Underpainting::Draw {
            pass.push_debug_group("underpaint");
            pass.set_pipeline(&pipelines.underpaint);
            pass.draw(0..3, 0..1);
            pass.pop_debug_group();
        }
        pass.push_debug_group("strokes");
        match strokes {
            StrokeSource::Indirect {
                strokes,
                draw_args,
                offset,
                pipeline,
            } => {
                pass.set_pipeline(pipeline.unwrap_or(&pipelines.strokes));
                pass.set_vertex_buffer(0, strokes.slice(..));
                pass.draw_indirect(draw_args, offset);
            }
            StrokeSource::Baseline {
                pipeline,
                vertices,
                indices,
                index_count,
            } => {
                pass.set_pipeline(pipeline);
                pass.set_vertex_buffer(0, vertices.slice(..));
                pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..index_count, 0, 0..1);
            }
        }
        pass.pop_debug_group();
    }
}

/// The underpainting, and who paints it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Underpainting {
    /// None: the canvas is cleared to the background.
    None,
    /// The paint pass draws it: a full-screen triangle blends the G-buffer's colour over the
    /// cleared canvas by its coverage.
    Draw,
    /// The G-buffer pass wrote it into the canvas beside its own colour (the same bytes: the
    /// colour is opaque on the objects, and the background where the G-buffer is clear); the
    /// paint pass loads it.
    Written,
    /// None, and no background either: the strokes alone over a transparent canvas (the
    /// stroke layer, [`crate::Readback::stroke_layer`]).
    Transparent,
}

/// What the paint pass's bind group is made of.
pub struct PaintInputs<'a> {
    /// The frame uniform.
    pub frame: &'a wgpu::Buffer,
    /// The G-buffer colour.
    pub gbuffer_color: &'a wgpu::TextureView,
    /// The brush mask (with BRUSHES, the array of the frame's brushes).
    pub brush: &'a wgpu::TextureView,
    /// How it is sampled.
    pub filter: BrushFilter,
    /// The G-buffer's object ids, if written.
    pub object_ids: Option<&'a wgpu::TextureView>,
    /// The canvas weave, if the frame has one.
    pub canvas: Option<&'a wgpu::TextureView>,
    /// Curve strokes' control points, if the frame has them.
    pub curves: Option<&'a wgpu::Buffer>,
    /// The objects' styles (read with BRUSHES).
    pub styles: Option<&'a wgpu::Buffer>,
}

/// What the paint pass draws after the underpainting.
pub enum StrokeSource<'a> {
    /// The compute pipeline's instances and indirect arguments; `pipeline` overrides the
    /// textured stroke pipeline (the benchmark's constant-colour floor).
    Indirect {
        /// The stroke instances.
        strokes: &'a wgpu::Buffer,
        /// The draw arguments Compact wrote (or the layer-args pass, one per layer).
        draw_args: &'a wgpu::Buffer,
        /// Where in `draw_args` the draw's arguments are, in bytes.
        offset: u64,
        /// Another stroke pipeline, if any.
        pipeline: Option<&'a wgpu::RenderPipeline>,
    },
    /// The seed project's CPU-built quads ([`super::baseline`]).
    Baseline {
        /// The baseline's pipeline.
        pipeline: &'a wgpu::RenderPipeline,
        /// The grid's corners.
        vertices: &'a wgpu::Buffer,
        /// The grid's indices.
        indices: &'a wgpu::Buffer,
        /// Indices drawn.
        index_count: u32,
    },
}
