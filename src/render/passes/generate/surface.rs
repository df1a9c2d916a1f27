//! The surface anchor's dispatches: one per (layer, object), layer-major, each over the seed
//! runs its view can keep ([`crate::frame::cull`]); stroke order is layer, then object, then
//! seed order (rank band, cluster, rank). Each dispatch's uniform and run table go to the
//! frame's info (the CPU twin's input).

use std::sync::atomic::Ordering;

use anyhow::Result;

use super::{GenerateBindings, GeneratePass};
use crate::frame::cull::{self, ClusterView, surface_rank_bound};
use crate::frame::layout::FrameLayout;
use crate::render::core::context::FrameContext;

/// Binds every dispatch and clears the block counts (the blocks past each object's
/// dispatched prefix hold no strokes this frame).
pub(super) fn dispatches(
    ctx: &mut FrameContext<'_>,
    pass: &GeneratePass,
    bindings: &mut GenerateBindings,
) -> Result<Vec<(wgpu::BindGroup, [u32; 2])>> {
    let (frame, seeds, gpu) = (ctx.frame, ctx.seeds, &ctx.r.gpu);
    let (s, layout, camera) = (frame.settings, ctx.res.key.layout, &frame.camera);
    let counts: Vec<u32> = seeds.iter().map(|g| g.set.seeds.len() as u32).collect();
    let view_proj = camera.view_projection();
    let near = camera.depth_range()?.near;
    let mut groups = Vec::with_capacity(seeds.len());
    let layered = layout.layered_frame();
    let dispatches = (0..layout.layer_count as usize)
        .flat_map(|layer| (0..seeds.len()).map(move |k| (layer, k)));
    for (d, (layer, k)) in dispatches.enumerate() {
        let (o, g) = (&frame.objects[k], &seeds[k]);
        let cell = layout.layer_cell(layer);
        // The style's density thins or thickens the seeds the view keeps, as the seed density
        // over it would (none where it is 0).
        // An object of fewer layers than the frame's has no seeds past them.
        let painted = (layer as u32) < ctx.styles[k].layers.max(1);
        let style_density = if painted { ctx.styles[k].density } else { 0.0 };
        let seed_density = g.set.density() / f64::from(style_density);
        let rank = |margin| {
            surface_rank_bound(
                camera.view,
                camera.projection,
                o.transform,
                &o.mesh.bounds(),
                near,
                (s.width, s.height),
                cell,
                seed_density,
                margin,
            )
        };
        let needed = rank(0.0);
        if style_density > 0.0 && needed > 1.0 && !g.warned.swap(true, Ordering::Relaxed) {
            log::warn!(
                "this view asks for about {needed:.1} times the {} seeds of a mesh near its \
                 centre: its strokes thin out there; raise strokes.seeds (--seeds)",
                g.set.seeds.len()
            );
        }
        let runs = if style_density > 0.0 {
            cull::runs(
                &g.set.seeds,
                &g.set.clusters,
                &ClusterView {
                    view_model: camera.view * o.transform,
                    projection: camera.projection,
                    near,
                    size: (s.width, s.height),
                    cell,
                    density: seed_density,
                    deforming: o.mesh.is_deforming().then(|| rank(1.0)),
                },
            )
        } else {
            cull::Runs::default()
        };
        let params = crate::frame::types::SurfaceParams {
            maps: o.mesh.maps().is_some() as u32,
            ..layout.surface_params(
                &counts,
                layer,
                k,
                view_proj * o.transform,
                &runs,
                (g.set.density(), style_density),
                s.fade_band,
                s.depth_tolerance,
            )
        };
        let layer_params = layered.then(|| layout.layer_params(layer, s.layer_threshold));
        let table = runs.table();
        let (bg, written) = bindings
            .surface_bind_group(
                &gpu.device,
                &gpu.queue,
                pass,
                ctx.res,
                d,
                g,
                o.mesh,
                params,
                &table,
                (g.set.clusters.len(), g.set.seeds.len() as u32),
                layer_params.map(|p| (layer, p)),
            )
            .map_err(anyhow::Error::msg)?;
        ctx.r.count_uniform_bytes(written);
        groups.push((bg, FrameLayout::object_groups(&params, &gpu.limits)));
        ctx.surface.push(params);
        ctx.surface_runs.push(table);
    }
    if layered {
        ctx.layers = (0..layout.layer_count as usize)
            .map(|k| layout.layer_params(k, s.layer_threshold))
            .collect();
    }
    ctx.encoder.clear_buffer(&ctx.res.block_counts, 0, None);
    Ok(groups)
}
