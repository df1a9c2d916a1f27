//! A frame's shared resources, kept by the renderer for the next frame of the same
//! [`FrameKey`] (the viewer's and the benchmarks' steady state): the G-buffer targets, the
//! stroke buffers, the uniforms, the styles and the canvases, which several passes read; and
//! beside them each pass's own ([`PassResources`], by type). Every texture and storage buffer
//! is cleared or fully rewritten by each frame; the uniforms are written only when their bytes
//! change.

use crate::frame::layout::FrameLayout;
use crate::frame::types::{
    DrawArgs, FrameUniforms, OBJECT_STRIDE, ObjectStyle, ObjectUniforms, StrokeParams,
};
use crate::render::core::formats::{
    CRYPTO_FORMAT, DEPTH_FORMAT, HEIGHT_FORMAT, STROKE_ID_FORMAT, canvas_texture,
};
use crate::render::core::state::PassResources;
use crate::render::core::targets::{GBufferTargets, target};
use crate::scene::brush::BrushKind;
use crate::settings::effects::{BrushFilter, GBufferVariant};

/// What the frame's textures and buffers depend on: a frame with the same key reuses them.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FrameKey {
    /// Size, grid, blocks and capacity.
    pub layout: FrameLayout,
    pub gbuffer: GBufferVariant,
    /// The frame's brushes ([`crate::RenderSettings::frame_brushes`]): one texture, or with
    /// several a texture array of them (the paint pass's BRUSHES variant).
    pub brushes: Vec<BrushKind>,
    pub brush_filter: BrushFilter,
    /// The canvas weave's size, with the canvas effect on.
    pub canvas: Option<u32>,
    /// The stroke-id target is made (a frame that reads the ids back).
    pub stroke_ids: bool,
    /// The impasto canvas and heights are made (the `impasto` effect, compute pipeline).
    pub relief: bool,
    /// The Cryptomatte pass's samples per pixel side (0: no pass, no target;
    /// [`crate::frame::layout::crypto_per_side`]).
    pub cryptomatte: u32,
    /// The stroke-layer canvas is made (a frame that reads the strokes alone back).
    pub stroke_layer: bool,
}

impl FrameKey {
    /// The outputs beyond the picture these resources make (the frame's shape reads them).
    pub fn outputs(&self) -> crate::render::Readback {
        crate::render::Readback {
            normals: self.gbuffer.normals,
            stroke_ids: self.stroke_ids,
            cryptomatte: self.cryptomatte,
            stroke_layer: self.stroke_layer,
            ..crate::render::Readback::NONE
        }
    }
}

/// The impasto effect's canvas: the painting the strokes paint into and their heights beside
/// it, which the relief pass lights into the frame's target.
pub(crate) struct ImpastoCanvas {
    /// The heights (the relief pass's test writes them).
    #[cfg_attr(not(test), allow(dead_code))]
    pub heights: wgpu::Texture,
    pub heights_view: wgpu::TextureView,
    _painted: wgpu::Texture,
    pub painted_view: wgpu::TextureView,
}

impl ImpastoCanvas {
    /// The heights and the painting of a `width` x `height` frame.
    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Self {
        let heights = crate::render::core::bindings::texture_2d(
            device,
            "painterly.relief.height",
            (width, height),
            HEIGHT_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::TEXTURE_BINDING
                | wgpu::TextureUsages::COPY_DST,
        );
        let painted = canvas_texture(device, "painterly.relief.painted", width, height);
        Self {
            heights_view: heights.create_view(&Default::default()),
            heights,
            painted_view: painted.create_view(&Default::default()),
            _painted: painted,
        }
    }
}

/// The stroke-layer pass's canvases: one, or one per coarse-to-fine layer of a layered frame
/// on a device that draws indirectly from a first instance past 0, with each layer's draw
/// arguments (the layer-args pass writes them) and the layers' first blocks.
pub(crate) struct StrokeLayers {
    /// The canvases, coarsest first.
    pub canvases: Vec<wgpu::Texture>,
    /// Per layer: [`DrawArgs`] (the layer-args pass's output), then the layers' count and
    /// first blocks; `None` for one canvas, painted by the frame's own draw arguments.
    pub args: Option<(wgpu::Buffer, wgpu::Buffer)>,
}

impl StrokeLayers {
    fn new(device: &wgpu::Device, layout: &FrameLayout) -> Self {
        use wgpu::util::DeviceExt;
        let layered = layout.layered_frame()
            && device
                .features()
                .contains(wgpu::Features::INDIRECT_FIRST_INSTANCE);
        let n = if layered { layout.layer_count } else { 1 };
        let canvases = (0..n)
            .map(|_| canvas_texture(device, "painterly.paint.layer", layout.width, layout.height))
            .collect();
        let args = layered.then(|| {
            let args = storage(
                device,
                "painterly.layer_args",
                n as u64 * size_of::<DrawArgs>() as u64,
                wgpu::BufferUsages::INDIRECT,
            );
            let firsts: Vec<u32> = std::iter::once(n)
                .chain((0..n as usize).map(|k| layout.layers[k].block_base))
                .collect();
            let firsts = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("painterly.layer_args.firsts"),
                contents: bytemuck::cast_slice(&firsts),
                usage: wgpu::BufferUsages::STORAGE,
            });
            (args, firsts)
        });
        Self { canvases, args }
    }
}

/// The Cryptomatte pass's sample target and its depth, `per_side` times the frame's size
/// each way.
pub(crate) struct CryptoTargets {
    /// The samples ([`CRYPTO_FORMAT`]), read back.
    pub samples: wgpu::Texture,
    pub samples_view: wgpu::TextureView,
    pub depth_view: wgpu::TextureView,
    _depth: wgpu::Texture,
}

impl CryptoTargets {
    fn new(device: &wgpu::Device, width: u32, height: u32, per_side: u32) -> Self {
        let (w, h) = (width * per_side, height * per_side);
        let samples = target(device, "painterly.cryptomatte.samples", CRYPTO_FORMAT, w, h);
        let depth = target(device, "painterly.cryptomatte.depth", DEPTH_FORMAT, w, h);
        Self {
            samples_view: samples.create_view(&Default::default()),
            samples,
            depth_view: depth.create_view(&Default::default()),
            _depth: depth,
        }
    }
}

pub(crate) struct FrameResources {
    pub key: FrameKey,
    pub targets: GBufferTargets,
    pub color_view: wgpu::TextureView,
    pub direction_view: Option<wgpu::TextureView>,
    pub depth_view: wgpu::TextureView,
    pub depth_copy_view: Option<wgpu::TextureView>,
    pub object_ids_view: Option<wgpu::TextureView>,
    /// The G-buffer's painted maps (screen anchor, a mesh with maps), if written.
    pub maps_view: Option<wgpu::TextureView>,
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
    /// The impasto canvas (`key.relief`).
    pub impasto: Option<ImpastoCanvas>,
    /// The stroke-id pass's target and view (`key.stroke_ids`).
    pub stroke_ids: Option<(wgpu::Texture, wgpu::TextureView)>,
    /// The Cryptomatte pass's targets (`key.cryptomatte`).
    pub cryptomatte: Option<CryptoTargets>,
    /// The stroke-layer pass's canvases (`key.stroke_layer`).
    pub stroke_layer: Option<StrokeLayers>,
    /// painterly's own canvas, made on the first [`crate::render::Renderer::render`] of this size.
    pub canvas: Option<wgpu::Texture>,
    /// Each pass's own resources (its bind groups, its textures and buffers no other pass
    /// reads), made by the pass on first use.
    pub own: PassResources,
    /// What the uniform buffers hold now (None: nothing written yet).
    written: Option<(FrameUniforms, StrokeParams, Vec<ObjectUniforms>)>,
    /// What the styles buffer holds now.
    written_styles: Vec<ObjectStyle>,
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

/// A uniform buffer of `size` bytes, written through the queue.
pub(crate) fn uniform(device: &wgpu::Device, label: &str, size: u64) -> wgpu::Buffer {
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
    /// The shared resources of `key`; the passes make their own on first use.
    pub fn new(device: &wgpu::Device, key: FrameKey) -> Self {
        let layout = &key.layout;
        let targets = GBufferTargets::new(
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
        let stroke_ids = key.stroke_ids.then(|| {
            let t = target(
                device,
                "painterly.paint.stroke_ids",
                STROKE_ID_FORMAT,
                layout.width,
                layout.height,
            );
            let v = view(&t);
            (t, v)
        });
        Self {
            color_view: view(&targets.color),
            direction_view: targets.direction.as_ref().map(view),
            depth_view: view(&targets.depth),
            depth_copy_view: targets.depth_copy.as_ref().map(view),
            object_ids_view: targets.object_ids.as_ref().map(view),
            maps_view: targets.painted.as_ref().map(view),
            styles: style_buffer(device, 1),
            style_slots: 1,
            written_styles: Vec::new(),
            targets,
            block_counts,
            block_offsets,
            strokes,
            keep_words,
            curves,
            draw_args,
            frame_uniforms: uniform(device, "painterly.frame", size_of::<FrameUniforms>() as u64),
            stroke_params: uniform(
                device,
                "painterly.stroke_params",
                size_of::<StrokeParams>() as u64,
            ),
            objects: object_buffer(device, 1),
            object_slots: 1,
            impasto: key
                .relief
                .then(|| ImpastoCanvas::new(device, layout.width, layout.height)),
            stroke_ids,
            cryptomatte: (key.cryptomatte > 0)
                .then(|| CryptoTargets::new(device, layout.width, layout.height, key.cryptomatte)),
            stroke_layer: key.stroke_layer.then(|| StrokeLayers::new(device, layout)),
            canvas: None,
            own: PassResources::default(),
            written: None,
            key,
        }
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
            // The passes' bind groups over the old buffer.
            self.own.clear();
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
    /// buffer past its slots, which drops the passes' bind groups); returns the bytes written.
    pub fn write_uniforms(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        frame: FrameUniforms,
        params: StrokeParams,
        objects: &[ObjectUniforms],
    ) -> u64 {
        if objects.len() > self.object_slots {
            self.object_slots = objects.len().next_power_of_two();
            self.objects = object_buffer(device, self.object_slots);
            // The passes' bind groups over the old buffer.
            self.own.clear();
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
