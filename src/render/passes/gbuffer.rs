//! G-buffer pass (raster): reads each object's mesh, the frame uniform (group 0) and the
//! object's slot of the object uniform buffer (group 1, a dynamic offset: model and normal
//! matrices, Gooch tones); writes
//! - `color` (**Rgba8Unorm** by default; Rgba16Float or Rgba32Float at `precision` f16/f32): Gooch
//!   colour with the highlight; alpha is coverage (cleared to 0, 1 on the object), so background
//!   rejection never depends on the background colour. Eight bits match the 8-bit output and
//!   the stroke colour packing.
//! - `direction` (**Rg16Float**; Rg32Float at f32), only when the frame aligns strokes to the
//!   mesh's field: the screen-space stroke direction as a doubled-angle vector
//!   `c (cos 2a, sin 2a)`, c the confidence. A line field needs no sign, interpolates without
//!   cancelling opposite directions, and two half floats hold angle and confidence (≈0.03° steps).
//! - `depth`, **Depth32Float**: the depth test, and the depth Generate linearises for its scale.
//! - `object_ids`, **R16Uint**, only in frames of more than one object: each pixel's object
//!   (slot + 1; 0 the background), so that Generate keeps a stroke's samples on its own object
//!   and gives it that object's style. A lone object needs none: coverage says it all.
//! - `normals`, **Rgba16Float**, only in a frame that reads it back for the EXR's `N` layer
//!   (`Readback::normals`): the shaded view-space normal, w 1 on the objects. No pass reads it.
//!
//! One pipeline per [`GBufferVariant`]: without the direction there is no direction vertex
//! attribute, no projection code, no second colour target.

use crate::frame::types::{MaterialVertex, OBJECT_STRIDE, ObjectUniforms, Vertex};
use crate::render::encode::FrameContext;
use crate::render::plan::{PassPlan, PlanContext, Resource, buffer};
use crate::settings::effects::{GBufferVariant, Underpaint};

/// Group 0: the frame uniform.
pub const FRAME_BINDINGS: &[super::Slot] =
    &[super::Slot::Uniform(wgpu::ShaderStages::VERTEX_FRAGMENT)];

/// Group 1: the object uniform buffer, one [`OBJECT_STRIDE`] slot per object.
pub const OBJECT_BINDINGS: &[super::Slot] = &[super::Slot::UniformSlot(
    wgpu::ShaderStages::VERTEX_FRAGMENT,
    size_of::<ObjectUniforms>() as u64,
)];

/// Group 2, textured variants only: the mesh's texture array and its sampler.
pub const MATERIAL_BINDINGS: &[super::Slot] = &[
    super::Slot::Texture(
        wgpu::ShaderStages::FRAGMENT,
        wgpu::TextureSampleType::Float { filterable: true },
        wgpu::TextureViewDimension::D2Array,
    ),
    super::Slot::Sampler(
        wgpu::ShaderStages::FRAGMENT,
        wgpu::SamplerBindingType::Filtering,
    ),
];

/// The depth attachment's format.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// The format of the depth's colour copy (`GBufferVariant::depth_copy`): the depth's f32 bits,
/// since wgpu's GL backend cannot render to R32Float.
pub const DEPTH_COPY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Uint;
/// The object-id attachment's format (`GBufferVariant::object_ids`): 0 is the background, an
/// object's id its slot + 1, so a frame holds up to [`MAX_OBJECTS`] objects.
pub const OBJECT_ID_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R16Uint;
/// The normal attachment's format (`GBufferVariant::normals`): half floats, as the EXR holds
/// them.
pub const NORMAL_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// The most objects one frame draws (the object ids' range).
pub const MAX_OBJECTS: usize = u16::MAX as usize;

/// The colour attachments of `variant` at their fixed locations (colour 0, direction 1, depth
/// copy 2, object id 3, normal 4; `None` where the variant has none), trailing gaps dropped, and
/// then the canvas where the variant writes the underpainting ([`underpaint_location`]): the
/// pipeline's targets and the pass's attachments both follow it.
pub fn attachment_formats(variant: &GBufferVariant) -> Vec<Option<wgpu::TextureFormat>> {
    let mut f = vec![
        Some(variant.precision.color_format()),
        variant
            .direction
            .then(|| variant.precision.direction_format()),
        variant.depth_copy.then_some(DEPTH_COPY_FORMAT),
        variant.object_ids.then_some(OBJECT_ID_FORMAT),
        variant.normals.then_some(NORMAL_FORMAT),
    ];
    while f.last() == Some(&None) {
        f.pop();
    }
    if let Some(canvas) = variant.underpaint {
        f.push(Some(canvas.format));
    }
    f
}

/// Where `variant` writes the underpainting: the location after its other attachments (so it
/// adds no gap); `None` where it does not.
pub fn underpaint_location(variant: &GBufferVariant) -> Option<u32> {
    variant
        .underpaint
        .map(|_| attachment_formats(variant).len() as u32 - 1)
}

/// Whether `variant`'s attachments and a canvas of `canvas` format beside them fit `limits`:
/// as many colour attachments as the device allows, and their bytes per sample counted as wgpu
/// validates a pipeline's targets (each aligned to its component size, then its byte cost). Where
/// they do not (WebGL2's four attachments in a frame of several objects, or 32-bit colour with the
/// EXR's normals), the paint pass draws the underpainting itself.
pub fn underpaint_fits(
    variant: &GBufferVariant,
    canvas: wgpu::TextureFormat,
    limits: &wgpu::Limits,
) -> bool {
    let formats = attachment_formats(&variant.underpainted(Some(Underpaint::opaque(canvas))));
    let bytes = formats.iter().flatten().fold(0u32, |total, f| {
        let align = f.target_component_alignment().unwrap_or(1);
        total.next_multiple_of(align) + f.target_pixel_byte_cost().unwrap_or(0)
    });
    formats.len() as u32 <= limits.max_color_attachments
        && bytes <= limits.max_color_attachment_bytes_per_sample
}

const VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
/// The material vertex buffer's attributes ([`MaterialVertex`]): colour, then uv, layer and
/// sampling.
const MATERIAL_ATTRIBUTES: [wgpu::VertexAttribute; 4] =
    wgpu::vertex_attr_array![3 => Float32x4, 4 => Float32x2, 5 => Uint32, 6 => Uint32];

/// The G-buffer pipeline of one variant and its two bind group layouts.
pub struct GBufferPass {
    /// Group 0: the frame uniform.
    pub layout: wgpu::BindGroupLayout,
    /// Group 1: one object's uniform slot, at a dynamic offset.
    pub object_layout: wgpu::BindGroupLayout,
    /// Group 2 of the texture variant: the mesh's texture array and its sampler.
    pub material_layout: Option<wgpu::BindGroupLayout>,
    /// The variant it was built for.
    pub variant: GBufferVariant,
    pipeline: wgpu::RenderPipeline,
    /// Bilinear (trilinear between mips) and nearest-magnification samplers, repeating: the
    /// shader applies the file's wrap modes itself. One is bound per mesh (wgpu's GL backend
    /// cannot sample one texture through two samplers).
    samplers: Option<[wgpu::Sampler; 2]>,
}

/// One object's draw: its pipeline, mesh buffers and its slot in the object uniform buffer.
pub struct ObjectDraw<'a> {
    /// The pipeline of the object's variant ([`GBufferVariant::for_mesh`]).
    pub pipeline: &'a wgpu::RenderPipeline,
    /// The material vertex buffer, where the variant reads it.
    pub material: Option<&'a wgpu::Buffer>,
    /// Group 2 (the texture), where the variant samples it.
    pub material_bg: Option<&'a wgpu::BindGroup>,
    /// The mesh's vertex buffer.
    pub vertices: &'a wgpu::Buffer,
    /// The mesh's index buffer.
    pub indices: &'a wgpu::Buffer,
    /// Indices drawn.
    pub index_count: u32,
    /// Index of the object's [`OBJECT_STRIDE`] slot.
    pub slot: u32,
}

/// The G-buffer textures of one frame.
pub struct GBufferTargets {
    /// Gooch colour, coverage in alpha.
    pub color: wgpu::Texture,
    /// Absent when the variant writes no direction.
    pub direction: Option<wgpu::Texture>,
    /// Depth (Depth32Float).
    pub depth: wgpu::Texture,
    /// The depth's bits again as R32Uint, where the variant writes them (`depth_copy`).
    pub depth_copy: Option<wgpu::Texture>,
    /// Each pixel's object id (R16Uint, 0 the background), where the variant writes them.
    pub object_ids: Option<wgpu::Texture>,
    /// The view-space normal (Rgba16Float), where the variant writes it.
    pub normals: Option<wgpu::Texture>,
}

/// A `w` x `h` render target of one mip level that passes read and the frame reads back.
pub(crate) fn target(
    device: &wgpu::Device,
    label: &str,
    format: wgpu::TextureFormat,
    w: u32,
    h: u32,
) -> wgpu::Texture {
    target_mips(device, label, format, w, h, 1)
}

fn target_mips(
    device: &wgpu::Device,
    label: &str,
    format: wgpu::TextureFormat,
    w: u32,
    h: u32,
    mips: u32,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        mip_level_count: mips.max(1),
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    })
}

impl GBufferTargets {
    /// The targets of variant `v` at `width` x `height`, the colour with `color_mips` mip
    /// levels (1 but in a layered frame).
    pub fn new(
        device: &wgpu::Device,
        v: &GBufferVariant,
        width: u32,
        height: u32,
        color_mips: u32,
    ) -> Self {
        Self {
            color: target_mips(
                device,
                "painterly.gbuffer.color",
                v.precision.color_format(),
                width,
                height,
                color_mips,
            ),
            direction: v.direction.then(|| {
                target(
                    device,
                    "painterly.gbuffer.direction",
                    v.precision.direction_format(),
                    width,
                    height,
                )
            }),
            depth: target(
                device,
                "painterly.gbuffer.depth",
                DEPTH_FORMAT,
                width,
                height,
            ),
            depth_copy: v.depth_copy.then(|| {
                target(
                    device,
                    "painterly.gbuffer.depth_copy",
                    DEPTH_COPY_FORMAT,
                    width,
                    height,
                )
            }),
            object_ids: v.object_ids.then(|| {
                target(
                    device,
                    "painterly.gbuffer.object_ids",
                    OBJECT_ID_FORMAT,
                    width,
                    height,
                )
            }),
            normals: v.normals.then(|| {
                target(
                    device,
                    "painterly.gbuffer.normals",
                    NORMAL_FORMAT,
                    width,
                    height,
                )
            }),
        }
    }
}

impl GBufferPass {
    /// Builds the pipeline of `variant`.
    pub fn new(device: &wgpu::Device, variant: GBufferVariant) -> Self {
        let (layout, object_layout) = Self::bind_group_layouts(device);
        let module = super::shader(
            device,
            "painterly.gbuffer",
            &crate::render::shaders::gbuffer(&variant),
        );
        let attributes = if variant.direction {
            &VERTEX_ATTRIBUTES[..]
        } else {
            &VERTEX_ATTRIBUTES[..2]
        };
        let material_attributes = match (variant.vertex_color, variant.texture) {
            (true, true) => &MATERIAL_ATTRIBUTES[..],
            (true, false) => &MATERIAL_ATTRIBUTES[..1],
            (false, _) => &MATERIAL_ATTRIBUTES[1..],
        };
        let material_layout = variant
            .texture
            .then(|| super::group_layout(device, "painterly.gbuffer.material", MATERIAL_BINDINGS));
        let samplers = variant.texture.then(|| {
            let sampler = |label, mag| {
                device.create_sampler(&wgpu::SamplerDescriptor {
                    label: Some(label),
                    address_mode_u: wgpu::AddressMode::Repeat,
                    address_mode_v: wgpu::AddressMode::Repeat,
                    mag_filter: mag,
                    min_filter: wgpu::FilterMode::Linear,
                    mipmap_filter: wgpu::MipmapFilterMode::Linear,
                    ..Default::default()
                })
            };
            [
                sampler("painterly.gbuffer.albedo_linear", wgpu::FilterMode::Linear),
                sampler(
                    "painterly.gbuffer.albedo_nearest",
                    wgpu::FilterMode::Nearest,
                ),
            ]
        });
        let mut buffers = vec![Some(wgpu::VertexBufferLayout {
            array_stride: size_of::<Vertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes,
        })];
        if variant.material() {
            buffers.push(Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<MaterialVertex>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: material_attributes,
            }));
        }
        let targets: Vec<Option<wgpu::ColorTargetState>> = attachment_formats(&variant)
            .into_iter()
            .map(|f| f.map(Into::into))
            .collect();
        let shadow_layout = variant.shadows.then(|| {
            super::group_layout(
                device,
                "painterly.gbuffer.shadow",
                super::shadow::GBUFFER_BINDINGS,
            )
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("painterly.gbuffer"),
            bind_group_layouts: &[
                Some(&layout),
                Some(&object_layout),
                material_layout.as_ref(),
                shadow_layout.as_ref(),
            ],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("painterly.gbuffer"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &buffers,
            },
            // Back faces are drawn (shaded with the flipped normal: real meshes have holes and
            // mixed winding) but for the objects whose variant may skip them.
            primitive: wgpu::PrimitiveState {
                cull_mode: variant.cull_back.then_some(wgpu::Face::Back),
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &targets,
            }),
            multiview_mask: None,
            cache: None,
        });
        Self {
            layout,
            object_layout,
            material_layout,
            variant,
            pipeline,
            samplers,
        }
    }

    /// The pipeline of this variant, for an [`ObjectDraw`].
    pub fn pipeline(&self) -> &wgpu::RenderPipeline {
        &self.pipeline
    }

    /// Group 2 for a mesh's texture array, magnified `nearest` or bilinearly (`None` for a
    /// variant that samples no texture).
    pub fn material_bind_group(
        &self,
        device: &wgpu::Device,
        texture: &wgpu::Texture,
        nearest: bool,
    ) -> Option<wgpu::BindGroup> {
        let (layout, [linear, near]) = (self.material_layout.as_ref()?, self.samplers.as_ref()?);
        let view = texture.create_view(&wgpu::TextureViewDescriptor {
            label: Some("painterly.mesh.texture"),
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        Some(super::bind_group(
            device,
            "painterly.gbuffer.material",
            layout,
            MATERIAL_BINDINGS,
            &[
                wgpu::BindingResource::TextureView(&view),
                wgpu::BindingResource::Sampler(if nearest { near } else { linear }),
            ],
        ))
    }

    /// The layouts of group 0 (frame uniform) and group 1 (object slot): the same for every
    /// variant, so one pair of bind groups serves them all.
    pub fn bind_group_layouts(
        device: &wgpu::Device,
    ) -> (wgpu::BindGroupLayout, wgpu::BindGroupLayout) {
        let frame = super::group_layout(device, "painterly.gbuffer.frame", FRAME_BINDINGS);
        let object = super::group_layout(device, "painterly.gbuffer.object", OBJECT_BINDINGS);
        (frame, object)
    }

    /// The pass's bind groups: the frame uniform, and the object uniform buffer seen one
    /// slot at a time.
    pub fn bind_groups(
        &self,
        device: &wgpu::Device,
        frame: &wgpu::Buffer,
        objects: &wgpu::Buffer,
    ) -> (wgpu::BindGroup, wgpu::BindGroup) {
        let frame_bg = super::bind_group(
            device,
            "painterly.gbuffer.frame",
            &self.layout,
            FRAME_BINDINGS,
            &[frame.as_entire_binding()],
        );
        let object_bg = super::bind_group(
            device,
            "painterly.gbuffer.object",
            &self.object_layout,
            OBJECT_BINDINGS,
            &[wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer: objects,
                offset: 0,
                size: wgpu::BufferSize::new(size_of::<ObjectUniforms>() as u64),
            })],
        );
        (frame_bg, object_bg)
    }

    /// Records the pass: clears the targets, draws each object with its pipeline at its
    /// uniform slot. With `underpaint` (the canvas, and its alpha, opaque or 0 under impasto),
    /// the objects' pipelines also write their colour into the canvas, cleared to the
    /// background: the underpainting, for the paint pass to load.
    #[allow(clippy::too_many_arguments)] // reason: one call site; every argument is a distinct resource
    pub fn encode(
        encoder: &mut wgpu::CommandEncoder,
        targets: &GBufferTargets,
        frame_bg: &wgpu::BindGroup,
        object_bg: &wgpu::BindGroup,
        shadow_bg: Option<&wgpu::BindGroup>,
        objects: &[ObjectDraw<'_>],
        background: glam::Vec3,
        underpaint: Option<(&wgpu::TextureView, f64)>,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        // One mip level each: the colour's mips (a layered frame) come from the mips pass.
        let view = |t: &wgpu::Texture| {
            t.create_view(&wgpu::TextureViewDescriptor {
                mip_level_count: Some(1),
                ..Default::default()
            })
        };
        let depth = view(&targets.depth);
        // Location order (attachment_formats): colour, direction, depth copy, object id, normal.
        let views: Vec<Option<wgpu::TextureView>> = [
            Some(&targets.color),
            targets.direction.as_ref(),
            targets.depth_copy.as_ref(),
            targets.object_ids.as_ref(),
            targets.normals.as_ref(),
        ]
        .into_iter()
        .map(|t| t.map(view))
        .collect();
        let clears = [
            wgpu::Color {
                r: background.x as f64,
                g: background.y as f64,
                b: background.z as f64,
                a: 0.0,
            },
            wgpu::Color::TRANSPARENT,
            // The background's depth, as the depth attachment clears to: 1.0's bits.
            wgpu::Color {
                r: 1.0f32.to_bits() as f64,
                ..wgpu::Color::TRANSPARENT
            },
            // Object id 0: the background.
            wgpu::Color::TRANSPARENT,
            // No normal (and w 0) on the background.
            wgpu::Color::TRANSPARENT,
        ];
        let mut attachments: Vec<Option<wgpu::RenderPassColorAttachment>> = views
            .iter()
            .zip(clears)
            .map(|(v, clear)| {
                v.as_ref().map(|v| wgpu::RenderPassColorAttachment {
                    view: v,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(clear),
                        store: wgpu::StoreOp::Store,
                    },
                })
            })
            .collect();
        while attachments.last().is_some_and(|a| a.is_none()) {
            attachments.pop();
        }
        // After the others, as attachment_formats has it.
        if let Some((canvas, alpha)) = underpaint {
            attachments.push(Some(wgpu::RenderPassColorAttachment {
                view: canvas,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color {
                        a: alpha,
                        ..clears[0]
                    }),
                    store: wgpu::StoreOp::Store,
                },
            }));
        }
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("painterly.gbuffer"),
            color_attachments: &attachments,
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: timestamps,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        for o in objects {
            pass.set_pipeline(o.pipeline);
            pass.set_bind_group(0, frame_bg, &[]);
            let offset = (o.slot as u64 * OBJECT_STRIDE) as u32;
            pass.set_bind_group(1, object_bg, &[offset]);
            if let Some(bg) = o.material_bg {
                pass.set_bind_group(2, bg, &[]);
            }
            if let Some(bg) = shadow_bg {
                pass.set_bind_group(3, bg, &[]);
            }
            pass.set_vertex_buffer(0, o.vertices.slice(..));
            if let Some(m) = o.material {
                pass.set_vertex_buffer(1, m.slice(..));
            }
            pass.set_index_buffer(o.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..o.index_count, 0, 0..1);
        }
    }
}

/// The frame's node: every object drawn into the G-buffer with its own variant.
pub(crate) struct Node;

impl super::node::PassNode for Node {
    fn name(&self) -> &'static str {
        "gbuffer"
    }
    fn file(&self) -> &'static str {
        "src/render/passes/gbuffer.rs"
    }
    fn when(&self) -> &'static str {
        "always"
    }
    fn runs(&self, _: &super::node::FrameShape) -> bool {
        true
    }
    fn timers(&self) -> &'static [&'static str] {
        &["gbuffer"]
    }
    fn plan(&self, p: &PlanContext<'_>) -> Vec<PassPlan> {
        let (mesh, gv, mv) = (p.mesh, p.gv, p.mv);
        let mut reads = vec![
            buffer(
                if mesh.skin.is_some() {
                    "mesh.posed"
                } else {
                    "mesh.vertices"
                },
                if gv.direction {
                    "Vertex (40 B: position, normal, direction)"
                } else {
                    "Vertex (40 B; position and normal read, direction not)"
                },
                (mesh.vertices.len() * size_of::<Vertex>()) as u64,
            ),
            buffer("mesh.indices", "u32", (mesh.indices.len() * 4) as u64),
        ];
        if let Some(m) = mesh.material.as_ref().filter(|_| mv.material()) {
            reads.push(buffer(
                "mesh.material",
                "MaterialVertex (32 B: colour, uv, layer, sampling)",
                (m.vertices.len() * size_of::<MaterialVertex>()) as u64,
            ));
        }
        if let Some(m) = mesh.material.as_ref().filter(|_| mv.texture) {
            let (tw, th) = m.layer_size();
            reads.push(Resource {
                name: "mesh.texture",
                format: format!(
                    "Rgba8Unorm {tw}x{th} x {} layer(s), mipmapped",
                    m.textures.len()
                ),
                bytes: m.texture_bytes(),
            });
        }
        reads.push(p.frame_uniform.clone());
        reads.push(buffer(
            "objects",
            format!("ObjectUniforms (160 B in a 256 B slot) x {}", p.objects),
            OBJECT_STRIDE * p.objects as u64,
        ));
        let mut writes = vec![p.color.clone()];
        writes.extend(p.direction.clone());
        writes.push(p.depth.clone());
        writes.extend(p.object_ids.clone());
        if p.underpaint_in_gbuffer {
            // The underpainting, into the canvas paint then loads.
            writes.push(crate::render::passes::paint::canvas_resource(p));
        }
        vec![PassPlan {
            name: "gbuffer",
            kind: format!(
                "raster, {} triangles, {}",
                mesh.indices.len() / 3,
                if p.closed {
                    "back faces skipped while the camera is outside (a closed mesh)"
                } else {
                    "back faces drawn (the mesh is open or animated)"
                }
            ),
            reads,
            writes,
        }]
    }
    fn encode(&self, ctx: &mut FrameContext<'_>) -> anyhow::Result<()> {
        let draws: Vec<ObjectDraw> = ctx
            .frame
            .objects
            .iter()
            .zip(&ctx.object_passes)
            .zip(&ctx.material_bgs)
            .enumerate()
            .map(|(i, ((o, pass), material_bg))| ObjectDraw {
                pipeline: pass.pipeline(),
                material: o
                    .mesh
                    .material_vertices()
                    .filter(|_| pass.variant.material()),
                material_bg: material_bg.as_ref(),
                vertices: o.mesh.vertices(),
                indices: o.mesh.indices(),
                index_count: o.mesh.index_count(),
                slot: i as u32,
            })
            .collect();
        let canvas = crate::render::encode::Canvas::of(ctx.res, ctx.target);
        let underpaint = ctx.underpaint.map(|u| (canvas.view, u.alpha()));
        let res = &ctx.res;
        GBufferPass::encode(
            ctx.encoder,
            &res.targets,
            &res.gbuffer_bg,
            &res.object_bg,
            res.shadow.as_ref().map(|s| &s.gbuffer_bg),
            &draws,
            ctx.frame.settings.background,
            underpaint,
            ctx.timer.map(|t| t.render("gbuffer")),
        );
        Ok(())
    }
}

/// Whether `mesh` is a closed surface wound outwards ([`crate::scene::mesh::closed`]).
pub(crate) fn closed_mesh(mesh: &crate::scene::mesh::PreparedMesh) -> bool {
    let positions: Vec<glam::Vec3> = mesh
        .vertices
        .iter()
        .map(|v| glam::Vec3::from(v.position))
        .collect();
    crate::scene::mesh::closed::closed_outward(&positions, &mesh.indices)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::effects::{Accuracy, Effects, Precision};

    const CANVAS: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

    #[test]
    fn the_underpainting_fits_where_the_attachments_leave_room() {
        let web = wgpu::Limits::default();
        let webgl2 = wgpu::Limits::downlevel_webgl2_defaults();
        let default = GBufferVariant::of(&Effects::default(), &Accuracy::default());
        // Colour 8 + direction 4 + canvas 8 bytes (wgpu's table: 8-bit RGBA costs 8), 3 of 8.
        assert!(default.direction && default.precision == Precision::U8);
        assert!(underpaint_fits(&default, CANVAS, &web));
        assert!(underpaint_fits(&default, CANVAS, &webgl2));
        // WebGL2 allows four attachments: its depth copy and a frame's object ids fill them.
        let gl = GBufferVariant {
            depth_copy: true,
            ..default
        };
        assert!(underpaint_fits(&gl, CANVAS, &webgl2));
        assert!(!underpaint_fits(&gl.with_objects(2), CANVAS, &webgl2));
        // 32-bit colour with the EXR's normals: 16 + 8 + 8 + 8 bytes, over WebGPU's 32.
        let wide = GBufferVariant {
            precision: Precision::F32,
            normals: true,
            ..default
        };
        assert!(!underpaint_fits(&wide, CANVAS, &web));
        assert!(underpaint_fits(
            &wide,
            CANVAS,
            &wgpu::Limits {
                max_color_attachment_bytes_per_sample: 64,
                ..web
            }
        ));
        // The canvas goes after the others, gaps and all.
        let v = wide.underpainted(Some(Underpaint::opaque(CANVAS)));
        assert_eq!(underpaint_location(&v), Some(5));
        assert_eq!(attachment_formats(&v)[5], Some(CANVAS));
        assert_eq!(
            underpaint_location(&default.underpainted(Some(Underpaint::opaque(CANVAS)))),
            Some(2)
        );
        assert_eq!(underpaint_location(&default), None);
    }
}
