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
//! - `painted`, **Rgba8Unorm**, only in a screen-anchor frame of which a mesh has painted maps:
//!   the density, size, opacity and colour-variance scales under each pixel, interpolated from
//!   the object's vertices (its maps read as a vertex buffer), 1 on an object without maps.
//!   Generate reads them under each cell's sample, as the surface anchor reads them at a seed.
//!
//! One pipeline per [`GBufferVariant`]: without the direction there is no direction vertex
//! attribute, no projection code, no second colour target.

use std::sync::Arc;

use anyhow::Result;

use crate::frame::types::{MaterialVertex, OBJECT_STRIDE, ObjectUniforms, Vertex};
use crate::render::Renderer;
use crate::render::core::bindings::{Slot, bind_group, group_layout, shader};
use crate::render::core::context::{Canvas, FrameContext};
use crate::render::core::formats::DEPTH_FORMAT;
use crate::render::core::pass::{FrameShape, PassNode, ShaderCheck};
use crate::render::core::plan::{PassPlan, PlanContext, Resource, buffer};
use crate::render::core::state::Pipelines;
use crate::render::core::targets::{GBufferTargets, attachment_formats, underpaint_location};
use crate::settings::effects::GBufferVariant;

/// The pass's name: its `--explain` row and its timer.
pub const NAME: &str = "gbuffer";

/// The G-buffer shader before [`crate::render::shaders::preprocess`]: use [`source`].
pub const SHADER: &str = crate::render::shaders::compose!("shared.wgsl", "gbuffer.wgsl");

/// The G-buffer shader of variant `v` (its underpainting at the location after its other
/// attachments: [`underpaint_location`]).
pub fn source(v: &GBufferVariant) -> String {
    let mut source = crate::render::shaders::preprocess(SHADER, &v.defines());
    // Group 2's slots, as material_bindings numbers them.
    let first_map = 2 * v.texture as u32;
    let first_flow = first_map + 2 * v.map_texture as u32;
    for (slot, n) in [
        ("MAP_TEXTURE_SLOT", first_map),
        ("MAP_SAMPLER_SLOT", first_map + 1),
        ("FLOW_TEXTURE_SLOT", first_flow),
        ("FLOW_SAMPLER_SLOT", first_flow + 1),
    ] {
        source = source.replace(&format!("@binding({slot})"), &format!("@binding({n})"));
    }
    match underpaint_location(v) {
        Some(n) => source.replace("@location(UNDERPAINT)", &format!("@location({n})")),
        None => source,
    }
}

/// Group 0: the frame uniform.
pub const FRAME_BINDINGS: &[Slot] = &[Slot::Uniform(wgpu::ShaderStages::VERTEX_FRAGMENT)];

/// Group 1: the object uniform buffer, one [`OBJECT_STRIDE`] slot per object.
pub const OBJECT_BINDINGS: &[Slot] = &[Slot::UniformSlot(
    wgpu::ShaderStages::VERTEX_FRAGMENT,
    size_of::<ObjectUniforms>() as u64,
)];

/// Group 2, textured variants only: the mesh's texture array and its sampler.
pub const MATERIAL_BINDINGS: &[Slot] = &[
    Slot::Texture(
        wgpu::ShaderStages::FRAGMENT,
        wgpu::TextureSampleType::Float { filterable: true },
        wgpu::TextureViewDimension::D2Array,
    ),
    Slot::Sampler(
        wgpu::ShaderStages::FRAGMENT,
        wgpu::SamplerBindingType::Filtering,
    ),
];

const VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
/// The material vertex buffer's attributes ([`MaterialVertex`]): colour, then uv, layer and
/// sampling.
const MATERIAL_ATTRIBUTES: [wgpu::VertexAttribute; 4] =
    wgpu::vertex_attr_array![3 => Float32x4, 4 => Float32x2, 5 => Uint32, 6 => Uint32];
/// The painted maps' vertex buffer (`MAPS`): four scales a vertex.
const MAPS_ATTRIBUTES: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![7 => Float32x4];
/// The texture maps' UVs (`MAP_TEXTURE`): two floats a vertex.
const MAP_UV_ATTRIBUTES: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![8 => Float32x2];
/// The flow texture's UVs (`FLOW_TEXTURE`): two floats a vertex.
const FLOW_UV_ATTRIBUTES: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![9 => Float32x2];

/// Group 2's bindings of variant `v`: the texture array and its sampler where it samples the
/// albedo texture, then the texture maps and their sampler where it reads them, then the flow
/// texture and its sampler where it reads one.
pub fn material_bindings(v: &GBufferVariant) -> Vec<Slot> {
    let map = [
        Slot::Texture(
            wgpu::ShaderStages::FRAGMENT,
            wgpu::TextureSampleType::Float { filterable: true },
            wgpu::TextureViewDimension::D2,
        ),
        Slot::Sampler(
            wgpu::ShaderStages::FRAGMENT,
            wgpu::SamplerBindingType::Filtering,
        ),
    ];
    let mut slots = Vec::new();
    if v.texture {
        slots.extend_from_slice(MATERIAL_BINDINGS);
    }
    if v.map_texture {
        slots.extend_from_slice(&map);
    }
    if v.flow_texture {
        slots.extend_from_slice(&map);
    }
    slots
}

/// The G-buffer pipeline of one variant and its two bind group layouts.
pub struct GBufferPass {
    /// Group 0: the frame uniform.
    pub layout: wgpu::BindGroupLayout,
    /// Group 1: one object's uniform slot, at a dynamic offset.
    pub object_layout: wgpu::BindGroupLayout,
    /// Group 2 of the texture and texture-map variants ([`material_bindings`]).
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
    /// The painted maps' vertex buffer, where the variant reads it (`MAPS`).
    pub maps: Option<&'a wgpu::Buffer>,
    /// The texture maps' UV vertex buffer, where the variant reads it (`MAP_TEXTURE`).
    pub map_uvs: Option<&'a wgpu::Buffer>,
    /// The flow texture's UV vertex buffer, where the variant reads it (`FLOW_TEXTURE`).
    pub flow_uvs: Option<&'a wgpu::Buffer>,
    /// The mesh's vertex buffer.
    pub vertices: &'a wgpu::Buffer,
    /// The mesh's index buffer.
    pub indices: &'a wgpu::Buffer,
    /// Indices drawn.
    pub index_count: u32,
    /// Index of the object's [`OBJECT_STRIDE`] slot.
    pub slot: u32,
}

impl Pipelines for GBufferPass {
    type Key = GBufferVariant;
    fn build(r: &Renderer, variant: &GBufferVariant) -> Result<Self> {
        Ok(Self::new(&r.gpu.device, *variant))
    }
}

impl GBufferPass {
    /// Builds the pipeline of `variant`.
    pub fn new(device: &wgpu::Device, variant: GBufferVariant) -> Self {
        let (layout, object_layout) = Self::bind_group_layouts(device);
        let module = shader(device, "painterly.gbuffer", &source(&variant));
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
        let material_layout = (!material_bindings(&variant).is_empty()).then(|| {
            group_layout(
                device,
                "painterly.gbuffer.material",
                &material_bindings(&variant),
            )
        });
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
        if variant.maps {
            buffers.push(Some(wgpu::VertexBufferLayout {
                array_stride: 16,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &MAPS_ATTRIBUTES,
            }));
        }
        for (on, attributes) in [
            (variant.map_texture, &MAP_UV_ATTRIBUTES),
            (variant.flow_texture, &FLOW_UV_ATTRIBUTES),
        ] {
            if on {
                buffers.push(Some(wgpu::VertexBufferLayout {
                    array_stride: 8,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes,
                }));
            }
        }
        let targets: Vec<Option<wgpu::ColorTargetState>> = attachment_formats(&variant)
            .into_iter()
            .map(|f| f.map(Into::into))
            .collect();
        let shadow_layout = variant.shadows.then(|| {
            group_layout(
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

    /// Group 2 for a mesh: its texture array, magnified `nearest` or bilinearly, where the
    /// variant samples it (`albedo`), its texture maps' image and sampler (`map`) and its flow
    /// texture's (`flow`) where the variant reads them; `None` for a variant of none.
    pub fn material_bind_group(
        &self,
        device: &wgpu::Device,
        albedo: Option<(&wgpu::Texture, bool)>,
        map: Option<(&wgpu::TextureView, &wgpu::Sampler)>,
        flow: Option<(&wgpu::TextureView, &wgpu::Sampler)>,
    ) -> Option<wgpu::BindGroup> {
        let layout = self.material_layout.as_ref()?;
        let albedo = albedo
            .filter(|_| self.variant.texture)
            .map(|(texture, nearest)| {
                let [linear, near] = self
                    .samplers
                    .as_ref()
                    .expect("made with the texture variant");
                let view = texture.create_view(&wgpu::TextureViewDescriptor {
                    label: Some("painterly.mesh.texture"),
                    dimension: Some(wgpu::TextureViewDimension::D2Array),
                    ..Default::default()
                });
                (view, if nearest { near } else { linear })
            });
        let mut entries = Vec::new();
        if let Some((view, sampler)) = &albedo {
            entries.push(wgpu::BindingResource::TextureView(view));
            entries.push(wgpu::BindingResource::Sampler(sampler));
        }
        let map = map.filter(|_| self.variant.map_texture);
        let flow = flow.filter(|_| self.variant.flow_texture);
        for (view, sampler) in map.into_iter().chain(flow) {
            entries.push(wgpu::BindingResource::TextureView(view));
            entries.push(wgpu::BindingResource::Sampler(sampler));
        }
        (entries.len() == material_bindings(&self.variant).len()).then(|| {
            bind_group(
                device,
                "painterly.gbuffer.material",
                layout,
                &material_bindings(&self.variant),
                &entries,
            )
        })
    }

    /// The layouts of group 0 (frame uniform) and group 1 (object slot): the same for every
    /// variant, so one pair of bind groups serves them all.
    pub fn bind_group_layouts(
        device: &wgpu::Device,
    ) -> (wgpu::BindGroupLayout, wgpu::BindGroupLayout) {
        let frame = group_layout(device, "painterly.gbuffer.frame", FRAME_BINDINGS);
        let object = group_layout(device, "painterly.gbuffer.object", OBJECT_BINDINGS);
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
        let frame_bg = bind_group(
            device,
            "painterly.gbuffer.frame",
            &self.layout,
            FRAME_BINDINGS,
            &[frame.as_entire_binding()],
        );
        let object_bg = bind_group(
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
        // Location order (attachment_formats): colour, direction, depth copy, object id, normal,
        // painted maps.
        let views: Vec<Option<wgpu::TextureView>> = [
            Some(&targets.color),
            targets.direction.as_ref(),
            targets.depth_copy.as_ref(),
            targets.object_ids.as_ref(),
            targets.normals.as_ref(),
            targets.painted.as_ref(),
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
            // No scaling on the background (no stroke is born there).
            wgpu::Color::WHITE,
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
            let mut slot = 1;
            if let Some(m) = o.material {
                pass.set_vertex_buffer(slot, m.slice(..));
                slot += 1;
            }
            if let Some(m) = o.maps {
                pass.set_vertex_buffer(slot, m.slice(..));
                slot += 1;
            }
            for m in o.map_uvs.into_iter().chain(o.flow_uvs) {
                pass.set_vertex_buffer(slot, m.slice(..));
                slot += 1;
            }
            pass.set_index_buffer(o.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..o.index_count, 0, 0..1);
        }
    }
}

/// The frame's node: every object drawn into the G-buffer with its own variant.
pub(crate) struct Node;

impl PassNode for Node {
    fn name(&self) -> &'static str {
        NAME
    }
    fn file(&self) -> &'static str {
        file!()
    }
    fn when(&self) -> &'static str {
        "always"
    }
    fn runs(&self, _: &FrameShape) -> bool {
        true
    }
    fn timers(&self) -> &'static [&'static str] {
        &[NAME]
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
        if let Some(m) = mesh.maps.as_ref().filter(|_| mv.maps) {
            reads.push(buffer(
                "mesh.maps",
                "[f32; 4] (16 B) a vertex: the painted maps, as a vertex buffer",
                (m.vertices.len() * 16) as u64,
            ));
        }
        // The textures read at the mesh's UVs: its UVs' vertex buffer and the image, each.
        let map = (mesh.maps.as_ref()).and_then(|m| m.texture.as_ref());
        let uv_textures = [
            (
                map.filter(|_| mv.map_texture),
                ["mesh.map_uvs", "mesh.map_texture"],
                ["the texture maps' UVs", "the texture maps"],
            ),
            (
                mesh.flow_texture.as_ref().filter(|_| mv.flow_texture),
                ["mesh.flow_uvs", "mesh.flow_texture"],
                ["the flow texture's UVs", "the painted flow"],
            ),
        ];
        for (image, [uvs, texture], [uvs_are, texture_is]) in uv_textures {
            let Some((image, _)) = image else { continue };
            reads.push(buffer(
                uvs,
                format!("[f32; 2] (8 B) a vertex: {uvs_are}, as a vertex buffer"),
                (mesh.vertices.len() * 8) as u64,
            ));
            let (w, h) = image.image.dimensions();
            reads.push(Resource {
                name: texture,
                format: format!("Rgba8Unorm {w}x{h}: {texture_is}, bilinear"),
                bytes: w as u64 * h as u64 * 4,
            });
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
        writes.extend(p.painted.clone());
        if p.underpaint_in_gbuffer {
            // The underpainting, into the canvas paint then loads.
            writes.push(p.paint_canvas());
        }
        vec![PassPlan {
            name: NAME,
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
    fn encode(&self, ctx: &mut FrameContext<'_>) -> Result<()> {
        let device = &ctx.r.gpu.device;
        let passes = (ctx.object_variants.iter())
            .map(|v| ctx.r.pipelines::<GBufferPass>(*v))
            .collect::<Result<Vec<_>>>()?;
        let material_bgs: Vec<Option<wgpu::BindGroup>> = (ctx.frame.objects.iter())
            .zip(&passes)
            .map(|(o, p)| {
                let albedo = o.mesh.texture().map(|t| (t, o.mesh.texture_nearest()));
                let map = o
                    .mesh
                    .map_texture()
                    .map(|(_, view, sampler)| (view, sampler));
                let flow = o
                    .mesh
                    .flow_texture()
                    .map(|(_, view, sampler)| (view, sampler));
                p.material_bind_group(device, albedo, map, flow)
            })
            .collect();
        let draws: Vec<ObjectDraw> = (ctx.frame.objects.iter())
            .zip(&passes)
            .zip(&material_bgs)
            .enumerate()
            .map(|(i, ((o, pass), material_bg))| ObjectDraw {
                pipeline: pass.pipeline(),
                material: o
                    .mesh
                    .material_vertices()
                    .filter(|_| pass.variant.material()),
                material_bg: material_bg.as_ref(),
                maps: o.mesh.maps().filter(|_| pass.variant.maps),
                map_uvs: (o.mesh.map_texture())
                    .map(|(uvs, _, _)| uvs)
                    .filter(|_| pass.variant.map_texture),
                flow_uvs: (o.mesh.flow_texture())
                    .map(|(uvs, _, _)| uvs)
                    .filter(|_| pass.variant.flow_texture),
                vertices: o.mesh.vertices(),
                indices: o.mesh.indices(),
                index_count: o.mesh.index_count(),
                slot: i as u32,
            })
            .collect();
        let bindings = frame_bindings(ctx)?;
        let (frame_bg, object_bg) = (bindings.frame.clone(), bindings.object.clone());
        let shadow = ctx.res.own.get::<super::shadow::ShadowResources>();
        let canvas = Canvas::of(ctx.res, ctx.target);
        let underpaint = ctx.underpaint.map(|u| (canvas.view, u.alpha()));
        GBufferPass::encode(
            ctx.encoder,
            &ctx.res.targets,
            &frame_bg,
            &object_bg,
            shadow.map(|s| &s.gbuffer_bg),
            &draws,
            ctx.frame.settings.background,
            underpaint,
            ctx.timer.map(|t| t.render(NAME)),
        );
        Ok(())
    }
    fn shaders(&self) -> Vec<ShaderCheck> {
        GBufferVariant::all()
            .into_iter()
            .map(|v| {
                let material = material_bindings(&v);
                let shadow: &[Slot] = if v.shadows {
                    super::shadow::GBUFFER_BINDINGS
                } else {
                    &[]
                };
                ShaderCheck::fixed(
                    &format!("{NAME} {:?}", v.defines()),
                    &source(&v),
                    &[
                        (0, FRAME_BINDINGS),
                        (1, OBJECT_BINDINGS),
                        (2, &material),
                        (3, shadow),
                    ],
                )
            })
            .collect()
    }
}

/// The frame uniform's and the object slots' bind groups (group 0 and 1 of every variant, and
/// group 1 of the shadow pass): the pass's per-frame resource.
pub(crate) struct FrameBindings {
    /// Group 0: the frame uniform.
    pub frame: wgpu::BindGroup,
    /// Group 1: the object uniform buffer, one slot at a dynamic offset.
    pub object: wgpu::BindGroup,
}

/// The frame's [`FrameBindings`], made on first use (by the shadow pass or this one).
pub(crate) fn frame_bindings<'c>(ctx: &'c mut FrameContext<'_>) -> Result<&'c FrameBindings> {
    let r = ctx.r;
    let res = &mut *ctx.res;
    let bindings = res.own.get_or_try_insert_with(|| {
        // The layouts every variant shares: those of the frame's variant without material code.
        let pass: Arc<GBufferPass> = r.pipelines(res.key.gbuffer.for_mesh(false, false))?;
        let (frame, object) = pass.bind_groups(&r.gpu.device, &res.frame_uniforms, &res.objects);
        Ok(FrameBindings { frame, object })
    })?;
    Ok(bindings)
}
