//! The frame's paint node: the strokes Generate wrote (an indirect instanced draw), or with
//! the vertex pipeline the seed's CPU-built quad grid, over the underpainting.

use std::sync::Arc;

use anyhow::Result;
use wgpu::util::DeviceExt;

use super::{NAME, PaintPass, StrokeSource, Underpainting};
use crate::render::core::context::{Canvas, FrameContext};
use crate::render::core::pass::{FrameShape, PassNode, ShaderCheck};
use crate::render::core::plan::{PassPlan, PlanContext, Resource, buffer};
use crate::render::passes::baseline::{self, BaselinePass, Corner};
use crate::settings::effects::{Clip, PaintVariant};

/// The frame's paint variant, and whether its strokes are tested against the G-buffer's
/// depth (the stroke-id pass draws the same).
pub(super) fn variant(ctx: &FrameContext<'_>) -> (bool, PaintVariant) {
    let s = ctx.frame.settings;
    // Surface anchor: a farther surface's strokes never paint over a nearer one.
    let surface_anchor = ctx.generate.is_some_and(|g| g.surface.is_some());
    let depth_test = surface_anchor && s.effects.stroke_occlusion;
    // Bleed below 1 keeps each stroke to its own object (the vertex baseline paints freely).
    let variant = if ctx.generate.is_none() {
        PaintVariant::FREE
    } else {
        let bleed = s.frame_bleed(&ctx.frame.own_styles());
        let own = ctx.frame.own_styles();
        PaintVariant::of_settings(s, ctx.res.key.gbuffer.object_ids, bleed)
            .with_brushes(ctx.res.key.brushes.len())
            .with_object_relief(s.frame_relief(&own).is_none())
    };
    (depth_test, variant)
}

/// The paint pass as a node of the frame.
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
        let (s, layout, vertex) = (p.s, p.layout, p.generate.is_none());
        let mut reads = vec![p.frame_uniform.clone()];
        if p.generate.is_some_and(|g| g.surface.is_some()) && s.effects.stroke_occlusion {
            // A read-only depth attachment: strokes are tested against the G-buffer's depth.
            reads.push(p.depth.clone());
        }
        let draw_underpainting = s.effects.underpainting && !p.underpaint_in_gbuffer;
        if draw_underpainting {
            reads.push(p.color.clone());
        }
        let strokes = if vertex {
            "the CPU-built quad grid"
        } else {
            "indirect instanced stroke quads"
        };
        let draws = if draw_underpainting {
            format!("raster: underpainting triangle + {strokes}")
        } else if s.effects.underpainting {
            format!("raster: {strokes}, over the underpainting the G-buffer wrote")
        } else {
            format!("raster: {strokes}")
        };
        if vertex {
            let corners = layout.candidates as u64 * 4;
            reads.push(p.color.clone());
            reads.push(buffer(
                "baseline.corners",
                format!("{corners} x Corner"),
                corners * size_of::<Corner>() as u64,
            ));
            reads.push(buffer(
                "baseline.indices",
                "u32",
                layout.candidates as u64 * 6 * 4,
            ));
        } else {
            reads.push(p.strokes.clone());
            if layout.curve_points > 0 {
                reads.push(buffer(
                    "curves",
                    format!(
                        "{} points and the step count (8 B each) per stroke, read as ribbons",
                        layout.curve_points
                    ),
                    layout.curve_buffer_bytes(),
                ));
            }
            reads.push(p.args.clone());
        }
        if p.paint.brushes {
            reads.push(buffer(
                "brushes",
                format!("R8Unorm masks, {} layers", p.brushes),
                128 * 128 * p.brushes as u64,
            ));
        } else {
            reads.push(buffer("brush", "R8Unorm mask", 128 * 128));
        }
        if p.paint.reads_styles() {
            if !p.paint.object_ids {
                reads.extend(p.object_ids.clone());
            }
            reads.push(p.styles.clone());
        }
        if p.paint.canvas {
            let n = s.canvas_size as u64;
            reads.push(Resource {
                name: "canvas",
                format: format!("R8Unorm {n}x{n} weave, tiled"),
                bytes: n * n,
            });
        }
        if p.paint.object_ids {
            reads.extend(p.object_ids.clone());
        } else if p.paint.clip != Clip::None && !draw_underpainting {
            // The silhouette clip reads coverage (the underpainting reads the colour anyway).
            reads.push(p.color.clone());
        }
        let mut writes = vec![p.paint_canvas()];
        if p.paint.impasto {
            writes.push(p.heights());
        }
        vec![PassPlan {
            name: NAME,
            kind: draws,
            reads,
            writes,
        }]
    }
    fn encode(&self, ctx: &mut FrameContext<'_>) -> Result<()> {
        let (depth_test, variant) = variant(ctx);
        let (pass, bind_group) = super::bind_group_of(ctx, &variant)?;
        let (s, device) = (ctx.frame.settings, &ctx.r.gpu.device);
        let vertex = ctx.generate.is_none();
        // With impasto, the impasto canvas and the heights; the relief pass writes the target.
        let canvas = Canvas::of(ctx.res, ctx.target);
        if variant.impasto != canvas.heights.is_some() {
            anyhow::bail!(
                "the frame's resources {} a height target for a paint variant {} impasto",
                if canvas.heights.is_some() {
                    "have"
                } else {
                    "lack"
                },
                if variant.impasto { "with" } else { "without" }
            );
        }
        let (heights, format) = (canvas.heights, canvas.format);
        let underpainting = match (s.effects.underpainting, ctx.underpaint.is_some()) {
            (false, _) => Underpainting::None,
            (true, false) => Underpainting::Draw,
            (true, true) => Underpainting::Written,
        };
        // The vertex pipeline's quads, built on the CPU each frame as the seed did.
        let grid = vertex.then(|| -> Result<_> {
            let (corners, indices) = baseline::build_grid(&ctx.res.key.layout, &s.style, s.seed);
            let init = |label: &str, contents: &[u8], usage| {
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents,
                    usage,
                })
            };
            let pass: Arc<BaselinePass> = ctx.r.pipelines(format)?;
            Ok((
                init(
                    "painterly.baseline.corners",
                    bytemuck::cast_slice(&corners),
                    wgpu::BufferUsages::VERTEX,
                ),
                init(
                    "painterly.baseline.indices",
                    bytemuck::cast_slice(&indices),
                    wgpu::BufferUsages::INDEX,
                ),
                indices.len() as u32,
                pass,
            ))
        });
        let grid = grid.transpose()?;
        let source = match &grid {
            Some((corners, indices, index_count, pass)) => StrokeSource::Baseline {
                pipeline: &pass.pipeline,
                vertices: corners,
                indices,
                index_count: *index_count,
            },
            None => StrokeSource::Indirect {
                strokes: &ctx.res.strokes,
                draw_args: &ctx.res.draw_args,
                offset: 0,
                pipeline: None,
            },
        };
        PaintPass::encode(
            &pass.pipelines(device, format, depth_test, variant),
            ctx.encoder,
            canvas.view,
            heights,
            &ctx.res.depth_view,
            &bind_group,
            s.background,
            underpainting,
            ctx.timer.map(|t| t.render(NAME)),
            source,
        );
        Ok(())
    }
    fn shaders(&self) -> Vec<ShaderCheck> {
        let mut checks: Vec<ShaderCheck> = PaintVariant::all()
            .into_iter()
            .map(|v| ShaderCheck {
                name: format!("paint {:?}", v.defines()),
                source: super::source(&v),
                groups: vec![(0, super::layout_entries(&v))],
            })
            .collect();
        checks.push(baseline::shader_check());
        checks
    }
}
