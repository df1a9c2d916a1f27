//! Skin (compute, one thread a vertex): reads a skinned mesh's rest vertices, their joints and
//! weights, and this frame's joint palette; writes the posed vertices into the mesh's skinned
//! vertex buffer, which the G-buffer pass draws and the surface anchor's Generate reads (so the
//! seeds ride on the animated surface). Built only when a frame draws a skinned or animated
//! mesh. CPU twin: `skin_vertices` in `src/scene/mesh/rig.rs`.

use std::sync::Arc;

use anyhow::Result;
use wgpu::ShaderStages;

use crate::frame::types::{SkinVertex, Vertex, WORKGROUP_SIZE};
use crate::gpu::{Gpu, PassTimer};
use crate::render::core::bindings::{Slot, bind_group, compute_pipeline, group_layout, shader};
use crate::render::core::context::FrameContext;
use crate::render::core::pass::{FrameShape, PassNode, ShaderCheck};
use crate::render::core::plan::{PassPlan, PlanContext, buffer};
use crate::render::core::state::Pipelines;
use crate::render::mesh::SkinBuffers;
use crate::render::{MeshHandle, Renderer};

/// The pass's name: `--explain`'s row and its timer ([`Renderer::time_skinning`]).
pub const NAME: &str = "skin";

/// The skinning shader.
pub const SHADER: &str = crate::render::shaders::compose!("shared.wgsl", "skin.wgsl");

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

impl Pipelines for SkinPass {
    type Key = ();
    fn build(r: &Renderer, _: &()) -> Result<Self> {
        Ok(Self::new(&r.gpu.device))
    }
}

impl SkinPass {
    /// Builds the pipeline.
    pub fn new(device: &wgpu::Device) -> Self {
        let layout = group_layout(device, "painterly.skin", BINDINGS);
        let module = shader(device, "painterly.skin", SHADER);
        let pipeline = compute_pipeline(device, "painterly.skin", &layout, &module, "main");
        Self { layout, pipeline }
    }

    /// Records the pass over `mesh` posed at `time` (nothing for a static mesh).
    fn encode(
        &self,
        gpu: &Gpu,
        encoder: &mut wgpu::CommandEncoder,
        mesh: &MeshHandle,
        time: f32,
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let Some((b, vertex_count)) = mesh.pose(&gpu.queue, time) else {
            return;
        };
        let SkinBuffers {
            params,
            rest,
            skin,
            palette,
            skinned,
        } = b;
        let resources = [
            params.as_entire_binding(),
            rest.as_entire_binding(),
            skin.as_entire_binding(),
            palette.as_entire_binding(),
            skinned.as_entire_binding(),
        ];
        let bind_group = bind_group(
            &gpu.device,
            "painterly.skin",
            &self.layout,
            BINDINGS,
            &resources,
        );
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

impl PassNode for Node {
    fn name(&self) -> &'static str {
        NAME
    }
    fn file(&self) -> &'static str {
        file!()
    }
    fn when(&self) -> &'static str {
        "an object's mesh is skinned or animated"
    }
    fn runs(&self, shape: &FrameShape) -> bool {
        shape.skinned
    }
    fn plan(&self, p: &PlanContext<'_>) -> Vec<PassPlan> {
        let Some(k) = &p.mesh.skin else {
            return Vec::new();
        };
        let n = p.mesh.vertices.len() as u64;
        let vertices = n * size_of::<Vertex>() as u64;
        vec![PassPlan {
            name: NAME,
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
    fn encode(&self, ctx: &mut FrameContext<'_>) -> Result<()> {
        let pass: Arc<SkinPass> = ctx.r.pipelines(())?;
        for o in ctx.frame.objects.iter().filter(|o| o.mesh.is_skinned()) {
            pass.encode(&ctx.r.gpu, ctx.encoder, o.mesh, o.time, None);
        }
        Ok(())
    }
    fn shaders(&self) -> Vec<ShaderCheck> {
        vec![ShaderCheck::fixed(NAME, SHADER, &[(0, BINDINGS)])]
    }
}

impl Renderer {
    /// GPU milliseconds of the skinning pass of `mesh` posed at `time`, one value per
    /// repetition (empty where the device has no timestamp queries or the mesh is static). The
    /// frame's own skinning is not timed per pass: this is its measured price.
    pub fn time_skinning(&self, mesh: &MeshHandle, time: f32, reps: usize) -> Result<Vec<f64>> {
        static NAMES: &[&str] = &[NAME];
        if !mesh.is_skinned() || !self.gpu.timestamps {
            return Ok(Vec::new());
        }
        let Some(timer) = PassTimer::new(&self.gpu, NAMES) else {
            return Ok(Vec::new());
        };
        let pass: Arc<SkinPass> = self.pipelines(())?;
        let mut out = Vec::with_capacity(reps);
        for _ in 0..reps {
            let mut encoder =
                self.gpu
                    .device
                    .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                        label: Some("painterly.skin.timed"),
                    });
            pass.encode(
                &self.gpu,
                &mut encoder,
                mesh,
                time,
                Some(timer.compute(NAME)),
            );
            timer.resolve(&mut encoder);
            self.gpu.queue.submit([encoder.finish()]);
            out.push(timer.read(&self.gpu)?.pass_ms(NAME).unwrap_or(0.0));
        }
        Ok(out)
    }
}
