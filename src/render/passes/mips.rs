//! Colour mips (raster, a layered frame only): reads each level of the G-buffer colour and
//! writes the next, `shaders/mips.wgsl` once per level (a full-screen triangle over the
//! smaller level). A frame of one layer has no mips and never records this pass. CPU twin:
//! `src/cpu/mips.rs`.

use std::sync::Arc;

use anyhow::Result;

use crate::render::Renderer;
use crate::render::core::bindings::{
    Slot, bind_group, fullscreen_pass, fullscreen_pipeline, group_layout, shader,
};
use crate::render::core::context::FrameContext;
use crate::render::core::pass::{FrameShape, PassNode, ShaderCheck};
use crate::render::core::plan::{PassPlan, PlanContext, Resource, texture};
use crate::render::core::state::Pipelines;

/// The pass's name: its `--explain` row and its timer.
pub const NAME: &str = "mips";

/// The mips shader.
pub const SHADER: &str = crate::render::shaders::compose!("shared.wgsl", "mips.wgsl");

/// The mips pass's binding: the level above, read with `textureLoad`.
pub const BINDINGS: &[Slot] = &[Slot::FRAGMENT_LOAD];

/// The mips pipeline for one colour format.
pub struct MipsPass {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
}

impl Pipelines for MipsPass {
    /// The colour format the mips are written in.
    type Key = wgpu::TextureFormat;
    fn build(r: &Renderer, format: &wgpu::TextureFormat) -> Result<Self> {
        Ok(Self::new(&r.gpu.device, *format))
    }
}

/// One level's read view and its source's bind group, made once per frame's targets (the
/// pass's per-frame resource).
pub struct MipLevels {
    /// Per level from 1: (the level's render view, the bind group of the level above).
    levels: Vec<(wgpu::TextureView, wgpu::BindGroup)>,
}

impl MipsPass {
    /// The pipeline that writes `format` mips.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> Self {
        let layout = group_layout(device, "painterly.mips", BINDINGS);
        let module = shader(device, "painterly.mips", SHADER);
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("painterly.mips"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = fullscreen_pipeline(
            device,
            "painterly.mips",
            &pipeline_layout,
            &module,
            ("vs_main", "fs_main"),
            format,
        );
        Self { layout, pipeline }
    }

    /// The views and bind groups of every level of `color` past the first.
    pub fn levels(&self, device: &wgpu::Device, color: &wgpu::Texture) -> MipLevels {
        let level = |k: u32| {
            color.create_view(&wgpu::TextureViewDescriptor {
                label: Some("painterly.gbuffer.color.mip"),
                base_mip_level: k,
                mip_level_count: Some(1),
                ..Default::default()
            })
        };
        let levels = (1..color.mip_level_count())
            .map(|k| {
                let above = level(k - 1);
                let bg = bind_group(
                    device,
                    "painterly.mips",
                    &self.layout,
                    BINDINGS,
                    &[wgpu::BindingResource::TextureView(&above)],
                );
                (level(k), bg)
            })
            .collect();
        MipLevels { levels }
    }

    /// Records one render pass per level, coarser after finer.
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        levels: &MipLevels,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let last = levels.levels.len().saturating_sub(1);
        for (k, (view, bg)) in levels.levels.iter().enumerate() {
            // One timestamp pair over the whole chain: the first pass begins it, the last ends it.
            let ts = timestamps
                .as_ref()
                .map(|t| wgpu::RenderPassTimestampWrites {
                    query_set: t.query_set,
                    beginning_of_pass_write_index: t
                        .beginning_of_pass_write_index
                        .filter(|_| k == 0),
                    end_of_pass_write_index: t.end_of_pass_write_index.filter(|_| k == last),
                })
                .filter(|t| {
                    t.beginning_of_pass_write_index.is_some() || t.end_of_pass_write_index.is_some()
                });
            let mut pass = fullscreen_pass(encoder, "painterly.mips", view, ts);
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, bg, &[]);
            pass.draw(0..3, 0..1);
        }
    }
}

/// The frame's node: the colour's mips, for the coarser layers' samples.
pub(crate) struct Node;

impl PassNode for Node {
    fn name(&self) -> &'static str {
        NAME
    }
    fn file(&self) -> &'static str {
        file!()
    }
    fn when(&self) -> &'static str {
        "more than one layer (`strokes.layers`)"
    }
    fn runs(&self, shape: &FrameShape) -> bool {
        shape.layered
    }
    fn timers(&self) -> &'static [&'static str] {
        &[NAME]
    }
    fn plan(&self, p: &PlanContext<'_>) -> Vec<PassPlan> {
        let (layout, format) = (p.layout, p.gv.precision.color_format());
        let mip_bytes: u64 = (1..layout.color_mips)
            .map(|k| {
                let size = |n: u32| (n >> k).max(1);
                texture("", format, size(p.s.width), size(p.s.height)).bytes
            })
            .sum();
        vec![PassPlan {
            name: NAME,
            kind: format!(
                "raster, {} full-screen triangle(s), one per mip level",
                layout.color_mips - 1
            ),
            reads: vec![p.color.clone()],
            writes: vec![Resource {
                name: "gbuffer.color mips",
                format: format!("{format:?}, levels 1..{}", layout.color_mips),
                bytes: mip_bytes,
            }],
        }]
    }
    fn encode(&self, ctx: &mut FrameContext<'_>) -> Result<()> {
        let pass: Arc<MipsPass> = ctx
            .r
            .pipelines(ctx.res.key.gbuffer.precision.color_format())?;
        let res = &mut *ctx.res;
        let levels = res
            .own
            .get_or_try_insert_with(|| Ok(pass.levels(&ctx.r.gpu.device, &res.targets.color)))?;
        pass.encode(ctx.encoder, levels, ctx.timer.map(|t| t.render(NAME)));
        Ok(())
    }
    fn shaders(&self) -> Vec<ShaderCheck> {
        vec![ShaderCheck::fixed(NAME, SHADER, &[(0, BINDINGS)])]
    }
}
