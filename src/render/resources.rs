//! A frame's textures, buffers, uniforms and bind groups, kept by the renderer for the next
//! frame of the same [`FrameKey`] (the viewer's and the benchmarks' steady state). Every
//! texture and storage buffer is cleared or fully rewritten by each frame; the uniforms are
//! written only when their bytes change, and the bind groups are built once.

use std::collections::HashMap;

use crate::frame::layout::FrameLayout;
use crate::frame::types::{
    DrawArgs, FrameUniforms, LayerParams, OBJECT_STRIDE, ObjectStyle, ObjectUniforms, Stroke,
    StrokeParams, SurfaceParams,
};
use crate::render::passes::generate::{GeneratePass, GenerateResources, SurfaceResources};
use crate::render::passes::shadow::ShadowResources;
use crate::render::passes::{gbuffer, paint};
use crate::scene::brush::BrushKind;
use crate::settings::effects::{BrushFilter, GBufferVariant, GenerateVariant};

/// What the frame's textures and buffers depend on: a frame with the same key reuses them.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FrameKey {
    /// Size, grid, blocks and capacity.
    pub layout: FrameLayout,
    pub gbuffer: GBufferVariant,
    pub brush: BrushKind,
    pub brush_filter: BrushFilter,
    /// The canvas weave's size, with the canvas effect on.
    pub canvas: Option<u32>,
    /// The stroke-id target is made (a frame that reads the ids back).
    pub stroke_ids: bool,
    /// The height target is made (the `impasto` effect, compute pipeline).
    pub relief: bool,
}

pub(crate) struct FrameResources {
    pub key: FrameKey,
    pub targets: gbuffer::GBufferTargets,
    pub color_view: wgpu::TextureView,
    pub direction_view: Option<wgpu::TextureView>,
    pub depth_view: wgpu::TextureView,
    pub depth_copy_view: Option<wgpu::TextureView>,
    pub object_ids_view: Option<wgpu::TextureView>,
    /// Each object's `ObjectStyle` (read by Generate variants with object ids), `style_slots`
    /// entries long.
    pub styles: wgpu::Buffer,
    pub style_slots: usize,
    pub block_counts: wgpu::Buffer,
    pub block_offsets: wgpu::Buffer,
    pub strokes: wgpu::Buffer,
    pub keep_words: wgpu::Buffer,
    /// Curve strokes: each stroke's control points.
    pub curves: Option<wgpu::Buffer>,
    pub draw_args: wgpu::Buffer,
    pub frame_uniforms: wgpu::Buffer,
    pub stroke_params: wgpu::Buffer,
    /// `object_slots` slots of [`OBJECT_STRIDE`] bytes.
    pub objects: wgpu::Buffer,
    pub object_slots: usize,
    pub gbuffer_bg: wgpu::BindGroup,
    pub object_bg: wgpu::BindGroup,
    pub compact_bg: wgpu::BindGroup,
    pub paint_bg: wgpu::BindGroup,
    /// Paint's bind groups of the variants past the plain one, by `PaintPass::slot`.
    pub paint_bgs: HashMap<usize, wgpu::BindGroup>,
    pub brush_view: wgpu::TextureView,
    /// The canvas weave and its view, with the canvas effect on.
    pub canvas_texture: Option<(wgpu::Texture, wgpu::TextureView)>,
    /// Generate's bind group for each variant that ran on these resources.
    pub generate_bg: HashMap<GenerateVariant, wgpu::BindGroup>,
    /// Surface anchor: each object's `SurfaceParams` buffer and what it holds.
    pub surface_uniforms: Vec<(wgpu::Buffer, Option<SurfaceParams>)>,
    /// Surface anchor: each dispatch's run table buffer and the runs it holds.
    pub surface_runs: Vec<(wgpu::Buffer, Vec<[u32; 2]>)>,
    /// Surface anchor: Generate's bind group per (variant, object), with the seed and mesh
    /// buffers it was made for.
    pub surface_bg: HashMap<(GenerateVariant, usize), (SurfaceKey, wgpu::BindGroup)>,
    /// Layered frames: each layer's `LayerParams` buffer and what it holds.
    pub layer_uniforms: Vec<(wgpu::Buffer, Option<LayerParams>)>,
    /// Layered frames: Generate's bind group per (variant, layer).
    pub layer_bg: HashMap<(GenerateVariant, usize), wgpu::BindGroup>,
    /// Layered frames: the colour mips' views and bind groups.
    pub mip_levels: Option<crate::render::passes::mips::MipLevels>,
    /// The `shadows` effect's map, uniform and bind groups (`key.gbuffer.shadows`).
    pub shadow: Option<ShadowResources>,
    /// The `impasto` effect's height target and the relief pass's bind group (`key.relief`).
    pub relief: Option<crate::render::passes::relief::ReliefResources>,
    /// The stroke-id pass's target and view (`key.stroke_ids`).
    pub stroke_ids: Option<(wgpu::Texture, wgpu::TextureView)>,
    /// painterly's own canvas, made on the first [`crate::render::Renderer::render`] of this size.
    pub canvas: Option<wgpu::Texture>,
    /// The benchmark's scratch canvas and buffers, made on its first frame here (kept, so that
    /// no timed pass writes fresh pages).
    pub bench: Option<crate::render::passes::bench::BenchResources>,
    /// What the uniform buffers hold now (None: nothing written yet).
    written: Option<(FrameUniforms, StrokeParams, Vec<ObjectUniforms>)>,
    /// What the styles buffer holds now.
    written_styles: Vec<ObjectStyle>,
    _brush: wgpu::Texture,
}

pub(crate) fn storage(
    device: &wgpu::Device,
    label: &str,
    size: u64,
    extra: wgpu::BufferUsages,
) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | extra,
        mapped_at_creation: false,
    })
}

fn uniform(device: &wgpu::Device, label: &str, size: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

fn style_buffer(device: &wgpu::Device, slots: usize) -> wgpu::Buffer {
    storage(
        device,
        "painterly.styles",
        slots.max(1) as u64 * size_of::<ObjectStyle>() as u64,
        wgpu::BufferUsages::COPY_DST,
    )
}

fn object_buffer(device: &wgpu::Device, slots: usize) -> wgpu::Buffer {
    uniform(
        device,
        "painterly.objects",
        slots.max(1) as u64 * OBJECT_STRIDE,
    )
}

/// The buffers an object's surface bind group was made for (wgpu handles compare by identity).
#[derive(Clone, PartialEq)]
pub(crate) struct SurfaceKey {
    seeds: wgpu::Buffer,
    vertices: wgpu::Buffer,
    runs: wgpu::Buffer,
}

/// The passes whose bind groups the resources hold.
pub(crate) struct Passes<'a> {
    pub gbuffer: &'a gbuffer::GBufferPass,
    pub compact: &'a crate::render::passes::compact::CompactPass,
    pub paint: &'a paint::PaintPass,
    /// The colour mips pass of the frame's colour format, in a layered frame.
    pub mips: Option<&'a crate::render::passes::mips::MipsPass>,
    /// The shadow pass, in a frame with the `shadows` effect.
    pub shadow: Option<&'a crate::render::passes::shadow::ShadowPass>,
    /// The relief pass, in a frame with the `impasto` effect.
    pub relief: Option<&'a crate::render::passes::relief::ReliefPass>,
}

/// The buffers Generate, Compact and paint share, sized by the frame's layout.
struct StrokeBuffers {
    block_counts: wgpu::Buffer,
    block_offsets: wgpu::Buffer,
    strokes: wgpu::Buffer,
    keep_words: wgpu::Buffer,
    curves: Option<wgpu::Buffer>,
    draw_args: wgpu::Buffer,
}

impl StrokeBuffers {
    fn new(device: &wgpu::Device, layout: &FrameLayout) -> Self {
        let block_counts = storage(
            device,
            "painterly.block_counts",
            layout.block_buffer_bytes(),
            wgpu::BufferUsages::COPY_DST,
        );
        let block_offsets = storage(
            device,
            "painterly.block_offsets",
            layout.block_buffer_bytes(),
            wgpu::BufferUsages::empty(),
        );
        let strokes = storage(
            device,
            "painterly.strokes",
            layout.stroke_buffer_bytes(),
            wgpu::BufferUsages::VERTEX,
        );
        let keep_words = storage(
            device,
            "painterly.keep_words",
            layout.keep_buffer_bytes(),
            wgpu::BufferUsages::empty(),
        );
        let curves = (layout.curve_points > 0).then(|| {
            storage(
                device,
                "painterly.curves",
                layout.curve_buffer_bytes(),
                wgpu::BufferUsages::empty(),
            )
        });
        let draw_args = storage(
            device,
            "painterly.draw_args",
            size_of::<DrawArgs>() as u64,
            wgpu::BufferUsages::INDIRECT,
        );
        Self {
            block_counts,
            block_offsets,
            strokes,
            keep_words,
            curves,
            draw_args,
        }
    }
}

impl FrameResources {
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        key: FrameKey,
        brush: &crate::scene::brush::BrushMask,
        passes: &Passes<'_>,
    ) -> Self {
        let layout = &key.layout;
        let targets = gbuffer::GBufferTargets::new(
            device,
            &key.gbuffer,
            layout.width,
            layout.height,
            layout.color_mips,
        );
        let view = |t: &wgpu::Texture| t.create_view(&Default::default());
        let StrokeBuffers {
            block_counts,
            block_offsets,
            strokes,
            keep_words,
            curves,
            draw_args,
        } = StrokeBuffers::new(device, layout);
        let frame_uniforms = uniform(device, "painterly.frame", size_of::<FrameUniforms>() as u64);
        let stroke_params = uniform(
            device,
            "painterly.stroke_params",
            size_of::<StrokeParams>() as u64,
        );
        let objects = object_buffer(device, 1);
        let brush_texture = paint::PaintPass::brush_texture(device, queue, brush);
        let (gbuffer_bg, object_bg) = passes
            .gbuffer
            .bind_groups(device, &frame_uniforms, &objects);
        let color_view = view(&targets.color);
        let compact_bg = passes.compact.bind_group(
            device,
            &stroke_params,
            &block_counts,
            &block_offsets,
            &draw_args,
        );
        let brush_view = view(&brush_texture);
        let relief = passes.relief.map(|p| {
            crate::render::passes::relief::ReliefResources::new(
                device,
                p,
                &frame_uniforms,
                layout.width,
                layout.height,
            )
        });
        let paint_bg = passes
            .paint
            .bind_group(
                device,
                &crate::settings::effects::PaintVariant::FREE,
                &paint::PaintInputs {
                    frame: &frame_uniforms,
                    gbuffer_color: &color_view,
                    brush: &brush_view,
                    filter: key.brush_filter,
                    object_ids: None,
                    canvas: None,
                    curves: None,
                },
            )
            .expect("the plain paint variant binds only what every frame has");
        let mip_levels = passes
            .mips
            .filter(|_| layout.color_mips > 1)
            .map(|m| m.levels(device, &targets.color));
        // The support is the same whatever the strokes' seed.
        let canvas_texture = key.canvas.map(|size| {
            let t = paint::PaintPass::canvas_texture(
                device,
                queue,
                &crate::scene::canvas::CanvasTexture::weave(size, 1),
            );
            let v = view(&t);
            (t, v)
        });
        Self {
            direction_view: targets.direction.as_ref().map(view),
            depth_view: view(&targets.depth),
            depth_copy_view: targets.depth_copy.as_ref().map(view),
            object_ids_view: targets.object_ids.as_ref().map(view),
            styles: style_buffer(device, 1),
            style_slots: 1,
            written_styles: Vec::new(),
            color_view,
            targets,
            block_counts,
            block_offsets,
            strokes,
            keep_words,
            curves,
            draw_args,
            frame_uniforms,
            stroke_params,
            objects,
            object_slots: 1,
            gbuffer_bg,
            object_bg,
            compact_bg,
            paint_bg,
            paint_bgs: HashMap::new(),
            brush_view,
            canvas_texture,
            generate_bg: HashMap::new(),
            surface_uniforms: Vec::new(),
            surface_runs: Vec::new(),
            surface_bg: HashMap::new(),
            layer_uniforms: Vec::new(),
            layer_bg: HashMap::new(),
            mip_levels,
            shadow: (passes.shadow).map(|p| ShadowResources::new(device, p)),
            relief,
            stroke_ids: key
                .stroke_ids
                .then(|| paint::stroke_id_target(device, layout.width, layout.height)),
            canvas: None,
            bench: None,
            written: None,
            _brush: brush_texture,
            key,
        }
    }

    /// Paint's bind group for `variant` (built the first time it runs here).
    pub fn paint_bind_group(
        &mut self,
        device: &wgpu::Device,
        pass: &paint::PaintPass,
        variant: &crate::settings::effects::PaintVariant,
    ) -> Result<&wgpu::BindGroup, &'static str> {
        let slot = paint::PaintPass::slot(variant);
        if slot == 0 {
            return Ok(&self.paint_bg);
        }
        if !self.paint_bgs.contains_key(&slot) {
            let bg = pass.bind_group(
                device,
                variant,
                &paint::PaintInputs {
                    frame: &self.frame_uniforms,
                    gbuffer_color: &self.color_view,
                    brush: &self.brush_view,
                    filter: self.key.brush_filter,
                    object_ids: self.object_ids_view.as_ref(),
                    canvas: self.canvas_texture.as_ref().map(|(_, v)| v),
                    curves: self.curves.as_ref(),
                },
            )?;
            self.paint_bgs.insert(slot, bg);
        }
        Ok(&self.paint_bgs[&slot])
    }

    /// What Generate binds: these resources, and an object's with the surface anchor.
    fn generate_resources<'a>(
        &'a self,
        surface: Option<SurfaceResources<'a>>,
        layer: Option<&'a wgpu::Buffer>,
    ) -> GenerateResources<'a> {
        GenerateResources {
            params: &self.stroke_params,
            color: &self.color_view,
            direction: self.direction_view.as_ref(),
            depth: &self.depth_view,
            depth_copy: self.depth_copy_view.as_ref(),
            block_counts: &self.block_counts,
            block_offsets: &self.block_offsets,
            strokes: &self.strokes,
            split_bytes: self.key.layout.split as u64 * size_of::<Stroke>() as u64,
            keep_words: &self.keep_words,
            surface,
            object_ids: self.object_ids_view.as_ref(),
            styles: &self.styles,
            layer,
            curves: self.curves.as_ref(),
        }
    }

    /// Generate's bind group for `pass`'s variant, built the first time the variant runs here.
    pub fn generate_bind_group(
        &mut self,
        device: &wgpu::Device,
        pass: &GeneratePass,
    ) -> Result<&wgpu::BindGroup, &'static str> {
        if !self.generate_bg.contains_key(&pass.variant) {
            let bg = pass.bind_group(device, &self.generate_resources(None, None))?;
            self.generate_bg.insert(pass.variant, bg);
        }
        Ok(&self.generate_bg[&pass.variant])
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
        k: usize,
        params: LayerParams,
    ) -> Result<(wgpu::BindGroup, u64), &'static str> {
        let written = self.write_layer(device, queue, k, params);
        if let Some(bg) = self.layer_bg.get(&(pass.variant, k)) {
            return Ok((bg.clone(), written));
        }
        let bg = pass.bind_group(
            device,
            &self.generate_resources(None, Some(&self.layer_uniforms[k].0)),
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
        k: usize,
        seeds: &wgpu::Buffer,
        mesh: &crate::render::MeshHandle,
        params: SurfaceParams,
        runs: &[[u32; 2]],
        (clusters, seed_count): (usize, u32),
        layer: Option<(usize, LayerParams)>,
    ) -> Result<(wgpu::BindGroup, u64), &'static str> {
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
            &self.generate_resources(
                Some(SurfaceResources {
                    seeds,
                    vertices: mesh.vertices(),
                    indices: mesh.indices(),
                    params: &self.surface_uniforms[k].0,
                    runs: &self.surface_runs[k].0,
                }),
                layer.map(|(l, _)| &self.layer_uniforms[l].0),
            ),
        )?;
        self.surface_bg.insert((pass.variant, k), (key, bg.clone()));
        Ok((bg, written))
    }

    /// Writes the objects' styles if they changed (growing the buffer past its slots, which
    /// drops Generate's bind groups made for the old one); returns the bytes written.
    pub fn write_styles(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        styles: &[ObjectStyle],
    ) -> u64 {
        if styles.len() > self.style_slots {
            self.style_slots = styles.len().next_power_of_two();
            self.styles = style_buffer(device, self.style_slots);
            self.generate_bg.clear();
            self.surface_bg.clear();
            self.layer_bg.clear();
            self.written_styles.clear();
        }
        if styles.is_empty() || self.written_styles == styles {
            return 0;
        }
        queue.write_buffer(&self.styles, 0, bytemuck::cast_slice(styles));
        self.written_styles = styles.to_vec();
        std::mem::size_of_val(styles) as u64
    }

    /// Writes the uniforms whose bytes differ from what the buffers hold (growing the object
    /// buffer, and rebuilding its bind group, past its slots); returns the bytes written.
    pub fn write_uniforms(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        gbuffer: &gbuffer::GBufferPass,
        frame: FrameUniforms,
        params: StrokeParams,
        objects: &[ObjectUniforms],
    ) -> u64 {
        if objects.len() > self.object_slots {
            self.object_slots = objects.len().next_power_of_two();
            self.objects = object_buffer(device, self.object_slots);
            (self.gbuffer_bg, self.object_bg) =
                gbuffer.bind_groups(device, &self.frame_uniforms, &self.objects);
            self.written = None;
        }
        let mut bytes = 0;
        let old = self.written.take();
        let (old_frame, old_params, old_objects) = match &old {
            Some((f, p, o)) => (Some(f), Some(p), o.as_slice()),
            None => (None, None, &[][..]),
        };
        if old_frame != Some(&frame) {
            queue.write_buffer(&self.frame_uniforms, 0, bytemuck::bytes_of(&frame));
            bytes += size_of::<FrameUniforms>() as u64;
        }
        if old_params != Some(&params) {
            queue.write_buffer(&self.stroke_params, 0, bytemuck::bytes_of(&params));
            bytes += size_of::<StrokeParams>() as u64;
        }
        for (i, o) in objects.iter().enumerate() {
            if old_objects.get(i) != Some(o) {
                queue.write_buffer(
                    &self.objects,
                    i as u64 * OBJECT_STRIDE,
                    bytemuck::bytes_of(o),
                );
                bytes += size_of::<ObjectUniforms>() as u64;
            }
        }
        self.written = Some((frame, params, objects.to_vec()));
        bytes
    }
}
