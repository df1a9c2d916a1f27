//! Blit (raster, viewer only): draws the painted canvas onto the window's surface texel for
//! texel (a full-screen triangle with `textureLoad`), decoding sRGB when the surface format
//! encodes it, with the viewer's panel layer over it (premultiplied, in the surface's format:
//! the panel is drawn into it only when it changes). Reads the canvas and the panel layer;
//! writes the surface texture.

use super::core::bindings::{
    Slot, bind_group, fullscreen_pipeline, group_layout, layout_entries, shader,
};

/// The blit shader.
pub const SHADER: &str = crate::render::shaders::compose!("shared.wgsl", "blit.wgsl");

/// The blit's module and its group, for the naga test.
pub fn shader_check() -> super::core::ShaderCheck {
    super::core::ShaderCheck {
        name: "blit".into(),
        source: SHADER.into(),
        groups: vec![(0, layout_entries(BINDINGS))],
    }
}

/// Blit's bindings: the canvas and the panel layer, read with `textureLoad`.
pub const BINDINGS: &[Slot] = &[Slot::FRAGMENT_LOAD, Slot::FRAGMENT_LOAD];

/// The viewer's canvas-to-surface copy.
pub struct BlitPass {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
}

impl BlitPass {
    /// The copy into a surface of `surface_format`.
    pub fn new(device: &wgpu::Device, surface_format: wgpu::TextureFormat) -> Self {
        let layout = group_layout(device, "painterly.blit", BINDINGS);
        let module = shader(device, "painterly.blit", SHADER);
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("painterly.blit"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let fragment = if surface_format.is_srgb() {
            "fs_decode"
        } else {
            "fs_copy"
        };
        let pipeline = fullscreen_pipeline(
            device,
            "painterly.blit",
            &pipeline_layout,
            &module,
            ("vs_main", fragment),
            surface_format,
        );
        Self { layout, pipeline }
    }

    /// Records the copy of `canvas`, under `panel` (premultiplied, transparent where there
    /// is no panel), onto `target`.
    pub fn encode(
        &self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        canvas: &wgpu::Texture,
        panel: &wgpu::TextureView,
        target: &wgpu::TextureView,
    ) {
        let view = canvas.create_view(&Default::default());
        let bind_group = bind_group(
            device,
            "painterly.blit",
            &self.layout,
            BINDINGS,
            &[
                wgpu::BindingResource::TextureView(&view),
                wgpu::BindingResource::TextureView(panel),
            ],
        );
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("painterly.blit"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
}
