//! Generate's per-frame resources: its bind groups (one per variant, per layer, or per
//! (layer, object) dispatch with the surface anchor), the layers' and objects' uniforms and the
//! surface anchor's run tables, kept with the frame's shared resources (`PassResources`) and
//! rewritten only when they change.

use std::collections::HashMap;

use super::{GeneratePass, GenerateResources, SurfaceResources};
use crate::frame::layout::FrameLayout;
use crate::frame::types::{LayerParams, Stroke, SurfaceParams};
use crate::render::resources::{FrameResources, uniform};
use crate::settings::effects::GenerateVariant;

/// The buffers an object's surface bind group was made for (wgpu handles compare by identity).
#[derive(Clone, PartialEq)]
struct SurfaceKey {
    seeds: wgpu::Buffer,
    vertices: wgpu::Buffer,
    runs: wgpu::Buffer,
}

/// Generate's bind groups and uniforms for one frame key.
#[derive(Default)]
pub(super) struct GenerateBindings {
    /// Generate's bind group for each variant that ran on these resources.
    generate_bg: HashMap<GenerateVariant, wgpu::BindGroup>,
    /// Surface anchor: each object's `SurfaceParams` buffer and what it holds.
    surface_uniforms: Vec<(wgpu::Buffer, Option<SurfaceParams>)>,
    /// Surface anchor: each dispatch's run table buffer and the runs it holds.
    surface_runs: Vec<(wgpu::Buffer, Vec<[u32; 2]>)>,
    /// Surface anchor: Generate's bind group per (variant, object), with the seed and mesh
    /// buffers it was made for.
    surface_bg: HashMap<(GenerateVariant, usize), (SurfaceKey, wgpu::BindGroup)>,
    /// Layered frames: each layer's `LayerParams` buffer and what it holds.
    layer_uniforms: Vec<(wgpu::Buffer, Option<LayerParams>)>,
    /// Layered frames: Generate's bind group per (variant, layer).
    layer_bg: HashMap<(GenerateVariant, usize), wgpu::BindGroup>,
}

/// What Generate binds: the frame's shared resources, and an object's with the surface anchor.
fn generate_resources<'a>(
    res: &'a FrameResources,
    surface: Option<SurfaceResources<'a>>,
    layer: Option<&'a wgpu::Buffer>,
) -> GenerateResources<'a> {
    GenerateResources {
        params: &res.stroke_params,
        color: &res.color_view,
        direction: res.direction_view.as_ref(),
        depth: &res.depth_view,
        depth_copy: res.depth_copy_view.as_ref(),
        block_counts: &res.block_counts,
        block_offsets: &res.block_offsets,
        strokes: &res.strokes,
        split_bytes: res.key.layout.split as u64 * size_of::<Stroke>() as u64,
        keep_words: &res.keep_words,
        surface,
        object_ids: res.object_ids_view.as_ref(),
        painted: res.maps_view.as_ref(),
        styles: &res.styles,
        layer,
        curves: res.curves.as_ref(),
    }
}

impl GenerateBindings {
    /// Generate's bind group for `pass`'s variant, built the first time the variant runs here.
    pub fn generate_bind_group(
        &mut self,
        device: &wgpu::Device,
        pass: &GeneratePass,
        res: &FrameResources,
    ) -> Result<&wgpu::BindGroup, &'static str> {
        Ok(match self.generate_bg.entry(pass.variant) {
            std::collections::hash_map::Entry::Occupied(e) => e.into_mut(),
            std::collections::hash_map::Entry::Vacant(e) => {
                e.insert(pass.bind_group(device, &generate_resources(res, None, None))?)
            }
        })
    }

    /// Writes layer `k`'s uniform if it changed (making its buffer on first use); returns the
    /// bytes written.
    fn write_layer(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        k: usize,
        params: LayerParams,
    ) -> u64 {
        while self.layer_uniforms.len() <= k {
            self.layer_uniforms.push((
                uniform(
                    device,
                    "painterly.layer_params",
                    size_of::<LayerParams>() as u64,
                ),
                None,
            ));
        }
        let (buffer, held) = &mut self.layer_uniforms[k];
        if *held == Some(params) {
            return 0;
        }
        queue.write_buffer(buffer, 0, bytemuck::bytes_of(&params));
        *held = Some(params);
        size_of::<LayerParams>() as u64
    }

    /// Layered frames: layer `k`'s bind group for `pass`'s variant, after writing its uniform
    /// if it changed; returns the bind group and the uniform bytes written.
    pub fn layer_bind_group(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        pass: &GeneratePass,
        res: &FrameResources,
        k: usize,
        params: LayerParams,
    ) -> Result<(wgpu::BindGroup, u64), &'static str> {
        let written = self.write_layer(device, queue, k, params);
        if let Some(bg) = self.layer_bg.get(&(pass.variant, k)) {
            return Ok((bg.clone(), written));
        }
        let bg = pass.bind_group(
            device,
            &generate_resources(res, None, Some(&self.layer_uniforms[k].0)),
        )?;
        self.layer_bg.insert((pass.variant, k), bg.clone());
        Ok((bg, written))
    }

    /// Surface anchor: dispatch `k`'s bind group for `pass`'s variant, with its seeds and mesh
    /// (rebuilt when they change), after writing its uniform and its run table (`runs`, of an
    /// object of `clusters` seed clusters and `seed_count` seeds) if they changed; returns the
    /// bind group and the bytes written.
    #[allow(clippy::too_many_arguments)] // reason: one call site; each is a distinct input
    pub fn surface_bind_group(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        pass: &GeneratePass,
        res: &FrameResources,
        k: usize,
        gpu_seeds: &crate::render::GpuSeeds,
        mesh: &crate::render::MeshHandle,
        params: SurfaceParams,
        runs: &[[u32; 2]],
        (clusters, seed_count): (usize, u32),
        layer: Option<(usize, LayerParams)>,
    ) -> Result<(wgpu::BindGroup, u64), &'static str> {
        let seeds = &gpu_seeds.buffer;
        let bytes = FrameLayout::run_buffer_bytes(clusters, seed_count)
            .max(std::mem::size_of_val(runs) as u64);
        let run_buffer = |device: &wgpu::Device| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("painterly.surface_runs"),
                size: bytes,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        while self.surface_runs.len() <= k {
            self.surface_runs.push((run_buffer(device), Vec::new()));
        }
        let mut runs_written = 0;
        let (run_buf, held_runs) = &mut self.surface_runs[k];
        if run_buf.size() < bytes {
            *run_buf = run_buffer(device);
            held_runs.clear();
        }
        if held_runs.as_slice() != runs {
            if !runs.is_empty() {
                queue.write_buffer(run_buf, 0, bytemuck::cast_slice(runs));
            }
            held_runs.clear();
            held_runs.extend_from_slice(runs);
            runs_written = std::mem::size_of_val(runs) as u64;
        }
        let mut layer_written = 0;
        if let Some((l, lp)) = layer {
            layer_written = self.write_layer(device, queue, l, lp);
        }
        while self.surface_uniforms.len() <= k {
            self.surface_uniforms.push((
                uniform(
                    device,
                    "painterly.surface_params",
                    size_of::<SurfaceParams>() as u64,
                ),
                None,
            ));
        }
        let mut written = 0;
        let (buffer, held) = &mut self.surface_uniforms[k];
        if *held != Some(params) {
            queue.write_buffer(buffer, 0, bytemuck::bytes_of(&params));
            *held = Some(params);
            written = size_of::<SurfaceParams>() as u64;
        }
        let key = SurfaceKey {
            seeds: seeds.clone(),
            vertices: mesh.vertices().clone(),
            runs: self.surface_runs[k].0.clone(),
        };
        let written = written + layer_written + runs_written;
        if let Some((held, bg)) = self.surface_bg.get(&(pass.variant, k))
            && *held == key
        {
            return Ok((bg.clone(), written));
        }
        let bg = pass.bind_group(
            device,
            &generate_resources(
                res,
                Some(SurfaceResources {
                    seeds,
                    vertices: mesh.vertices(),
                    indices: mesh.indices(),
                    params: &self.surface_uniforms[k].0,
                    runs: &self.surface_runs[k].0,
                    maps: gpu_seeds.maps.as_ref().map_or(mesh.vertices(), |m| &m.1),
                }),
                layer.map(|(l, _)| &self.layer_uniforms[l].0),
            ),
        )?;
        self.surface_bg.insert((pass.variant, k), (key, bg.clone()));
        Ok((bg, written))
    }
}
