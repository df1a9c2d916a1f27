//! Skin (compute, one thread a vertex): reads a skinned mesh's rest vertices, their joints and
//! weights, and this frame's joint palette; writes the posed vertices into the mesh's skinned
//! vertex buffer, which the G-buffer pass draws and the surface anchor's Generate reads (so the
//! seeds ride on the animated surface). Built only when a frame draws a skinned or animated
//! mesh. CPU twin: `skin_vertices` in `src/scene/mesh/rig.rs`.

use wgpu::ShaderStages;

use super::{Slot, compute_pipeline};
use crate::frame::types::{SkinVertex, Vertex, WORKGROUP_SIZE};
use crate::render::encode::FrameContext;
use crate::render::plan::{PassPlan, PlanContext, buffer};

/// Skin's bindings: `SkinParams`, rest vertices, joints and weights, the palette, the posed
/// vertices.
pub const BINDINGS: &[Slot] = &[
    Slot::Uniform(ShaderStages::COMPUTE),
    Slot::Storage { read_only: true },
    Slot::Storage { read_only: true },
    Slot::Storage { read_only: true },
    Slot::Storage { read_only: false },
];

/// The skinning pipeline.
pub struct SkinPass {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
}

/// The buffers of one skinned mesh's pass.
pub struct SkinBuffers<'a> {
    /// `SkinParams`.
    pub params: &'a wgpu::Buffer,
    /// Rest vertices (`Vertex` records).
    pub rest: &'a wgpu::Buffer,
    /// `SkinVertex` records.
    pub skin: &'a wgpu::Buffer,
    /// The joint palette (column-major 4x4 matrices).
    pub palette: &'a wgpu::Buffer,
    /// Where the posed vertices go (`Vertex` records).
    pub skinned: &'a wgpu::Buffer,
}

impl SkinPass {
    /// Builds the pipeline.
    pub fn new(device: &wgpu::Device) -> Self {
        let layout = super::group_layout(device, "painterly.skin", BINDINGS);
        let module = super::shader(device, "painterly.skin", crate::render::shaders::SKIN);
        let pipeline = compute_pipeline(device, "painterly.skin", &layout, &module, "main");
        Self { layout, pipeline }
    }

    /// Records the pass over `vertex_count` vertices.
    pub fn encode(
        &self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        b: &SkinBuffers<'_>,
        vertex_count: u32,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let resources = [
            b.params.as_entire_binding(),
            b.rest.as_entire_binding(),
            b.skin.as_entire_binding(),
            b.palette.as_entire_binding(),
            b.skinned.as_entire_binding(),
        ];
        let bind_group =
            super::bind_group(device, "painterly.skin", &self.layout, BINDINGS, &resources);
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("painterly.skin"),
            timestamp_writes: timestamps,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.dispatch_workgroups(skin_groups(vertex_count), 1, 1);
    }
}

/// Workgroups of the skinning dispatch for `vertex_count` vertices.
pub fn skin_groups(vertex_count: u32) -> u32 {
    vertex_count.div_ceil(WORKGROUP_SIZE).max(1)
}

/// The frame's node: each animated object posed before the G-buffer draws it.
pub(crate) struct Node;

impl super::node::PassNode for Node {
    fn name(&self) -> &'static str {
        "skin"
    }
    fn file(&self) -> &'static str {
        "src/render/passes/skin.rs"
    }
    fn when(&self) -> &'static str {
        "an object's mesh is skinned or animated"
    }
    fn runs(&self, shape: &super::node::FrameShape) -> bool {
        shape.skinned
    }
    fn plan(&self, p: &PlanContext<'_>) -> Vec<PassPlan> {
        let Some(k) = &p.mesh.skin else {
            return Vec::new();
        };
        let n = p.mesh.vertices.len() as u64;
        let vertices = n * size_of::<Vertex>() as u64;
        vec![PassPlan {
            name: "skin",
            kind: format!(
                "compute, {} workgroups of {WORKGROUP_SIZE} (one thread a vertex)",
                skin_groups(n as u32),
            ),
            reads: vec![
                buffer("mesh.vertices", "Vertex (rest pose)", vertices),
                buffer(
                    "mesh.skin",
                    "SkinVertex (32 B: four joints, four weights)",
                    n * size_of::<SkinVertex>() as u64,
                ),
                buffer(
                    "mesh.palette",
                    format!("{} x mat4x4<f32>", k.rig.palette.len()),
                    64 * k.rig.palette.len() as u64,
                ),
            ],
            writes: vec![buffer("mesh.posed", "Vertex (posed)", vertices)],
        }]
    }
    fn encode(&self, ctx: &mut FrameContext<'_>) -> anyhow::Result<()> {
        let device = &ctx.r.gpu.device;
        for o in ctx.frame.objects.iter().filter(|o| o.mesh.is_skinned()) {
            let skin = ctx.r.skin.get_or_init(|| SkinPass::new(device));
            o.mesh
                .encode_skin(device, &ctx.r.gpu.queue, ctx.encoder, skin, o.time, None);
        }
        Ok(())
    }
}
