//! Relief (raster, the `impasto` effect): one full-screen pass that lights the paint's relief.
//! With impasto the paint pass paints into the frame's impasto canvas (`ImpastoCanvas`) and
//! writes each stroke's height into a
//! [`HEIGHT_FORMAT`](crate::render::core::formats::HEIGHT_FORMAT) target as it paints it (blended as the colour
//! is, so the height at a pixel is the paint on top there); this pass reads the height's screen
//! gradient as a normal and writes the painting times the light's ratio into the frame's
//! target, once a pixel, however many strokes overlap there. Reads the painting, the height and
//! the frame uniform; writes the frame's target.

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use anyhow::Result;

use crate::render::Renderer;
use crate::render::core::bindings::{
    Slot, bind_group, fullscreen_pass, fullscreen_pipeline, group_layout, shader,
};
use crate::render::core::context::FrameContext;
use crate::render::core::pass::{FrameShape, PassNode, ShaderCheck};
use crate::render::core::plan::{PassPlan, PlanContext};
use crate::render::core::state::Pipelines;
use crate::render::resources::ImpastoCanvas;

/// The pass's name: its `--explain` row and its timer.
pub const NAME: &str = "relief";

/// The relief shader.
pub const SHADER: &str = crate::render::shaders::compose!("shared.wgsl", "relief.wgsl");

/// The relief pass's bindings: the frame uniform (light, relief), the height target, the
/// sampler its texels are gathered with, and the painting.
pub const BINDINGS: &[Slot] = &[
    Slot::Uniform(wgpu::ShaderStages::FRAGMENT),
    Slot::FRAGMENT_LOAD,
    Slot::Sampler(
        wgpu::ShaderStages::FRAGMENT,
        wgpu::SamplerBindingType::NonFiltering,
    ),
    Slot::FRAGMENT_LOAD,
];

/// The relief pass: its layout, shader and a pipeline per target format.
pub struct ReliefPass {
    layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    module: wgpu::ShaderModule,
    pipelines: Mutex<HashMap<wgpu::TextureFormat, wgpu::RenderPipeline>>,
}

impl Pipelines for ReliefPass {
    type Key = ();
    fn build(r: &Renderer, _: &()) -> Result<Self> {
        Ok(Self::new(&r.gpu.device))
    }
}

impl ReliefPass {
    /// The pass's layout and shader.
    pub fn new(device: &wgpu::Device) -> Self {
        let layout = group_layout(device, "painterly.relief", BINDINGS);
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("painterly.relief"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let module = shader(device, "painterly.relief", SHADER);
        Self {
            layout,
            pipeline_layout,
            module,
            pipelines: Mutex::new(HashMap::new()),
        }
    }

    /// The pipeline that writes a target of `format`, built on first use.
    fn pipeline(&self, device: &wgpu::Device, format: wgpu::TextureFormat) -> wgpu::RenderPipeline {
        let mut cache = self.pipelines.lock().unwrap_or_else(|e| e.into_inner());
        cache
            .entry(format)
            .or_insert_with(|| {
                fullscreen_pipeline(
                    device,
                    "painterly.relief",
                    &self.pipeline_layout,
                    &self.module,
                    ("relief_vs", "relief_fs"),
                    format,
                )
            })
            .clone()
    }

    /// Records the pass: the impasto canvas `bindings` binds, lit by its heights, into `canvas`
    /// (of `format`).
    pub(crate) fn encode(
        &self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        canvas: &wgpu::TextureView,
        format: wgpu::TextureFormat,
        bindings: &ReliefBindings,
        timestamps: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let pipeline = self.pipeline(device, format);
        let mut pass = fullscreen_pass(encoder, "painterly.relief", canvas, timestamps);
        pass.set_bind_group(0, &bindings.0, &[]);
        pass.set_pipeline(&pipeline);
        pass.draw(0..3, 0..1);
    }
}

/// The relief pass's bind group over a frame's impasto canvas (its per-frame resource).
pub(crate) struct ReliefBindings(wgpu::BindGroup);

impl ReliefBindings {
    /// The bind group of `pass` over `impasto`, read with the frame uniform `frame`.
    pub fn new(
        device: &wgpu::Device,
        pass: &ReliefPass,
        frame: &wgpu::Buffer,
        impasto: &ImpastoCanvas,
    ) -> Self {
        // Nearest texels, clamped at the edge (the defaults).
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("painterly.relief.height"),
            ..Default::default()
        });
        Self(bind_group(
            device,
            "painterly.relief",
            &pass.layout,
            BINDINGS,
            &[
                frame.as_entire_binding(),
                wgpu::BindingResource::TextureView(&impasto.heights_view),
                wgpu::BindingResource::Sampler(&sampler),
                wgpu::BindingResource::TextureView(&impasto.painted_view),
            ],
        ))
    }
}

/// The relief pass as a node of the frame.
pub(crate) struct Node;

impl PassNode for Node {
    fn name(&self) -> &'static str {
        NAME
    }
    fn file(&self) -> &'static str {
        file!()
    }
    fn when(&self) -> &'static str {
        "`impasto` on, compute pipeline"
    }
    fn runs(&self, shape: &FrameShape) -> bool {
        shape.effects.impasto && !shape.vertex
    }
    fn timers(&self) -> &'static [&'static str] {
        &[NAME]
    }
    fn plan(&self, p: &PlanContext<'_>) -> Vec<PassPlan> {
        vec![PassPlan {
            name: NAME,
            kind: "raster: full-screen triangle, the painting times the relief's light".into(),
            reads: vec![p.frame_uniform.clone(), p.heights(), p.paint_canvas()],
            writes: vec![p.canvas.clone()],
        }]
    }
    fn encode(&self, ctx: &mut FrameContext<'_>) -> Result<()> {
        let pass: Arc<ReliefPass> = ctx.r.pipelines(())?;
        let device = &ctx.r.gpu.device;
        let res = &mut *ctx.res;
        let impasto = res
            .impasto
            .as_ref()
            .ok_or_else(|| anyhow::anyhow!("the frame's resources have no height target"))?;
        let bindings = res.own.get_or_try_insert_with(|| {
            Ok(ReliefBindings::new(
                device,
                &pass,
                &res.frame_uniforms,
                impasto,
            ))
        })?;
        pass.encode(
            device,
            ctx.encoder,
            ctx.target.view,
            ctx.target.format,
            bindings,
            ctx.timer.map(|t| t.render(NAME)),
        );
        Ok(())
    }
    fn shaders(&self) -> Vec<ShaderCheck> {
        vec![ShaderCheck::fixed(NAME, SHADER, &[(0, BINDINGS)])]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wgpu::util::DeviceExt;

    /// The pass against its CPU twin: a canvas of one grey, painted over all or half of each
    /// pixel (its alpha), under a field of bumps lit from the upper right; every pixel the grey
    /// times the light's ratio weighted by the paint, rounded.
    #[test]
    fn relief_lights_a_height_field_as_the_cpu_does() {
        let gpu = crate::gpu::Gpu::new().expect("a GPU adapter");
        let (device, queue) = (&gpu.device, &gpu.queue);
        let (w, h) = (48i32, 32i32);
        let (light, relief, grey) = (glam::Vec3::new(0.6, 0.5, 0.62).normalize(), 1.3, 100.0f32);
        // The heights as the target holds them (f16), clamped at the edge as the sampler is.
        let at = |x: i32, y: i32| {
            let (x, y) = (x.clamp(0, w - 1) as f32, y.clamp(0, h - 1) as f32);
            half::f16::from_f32(3.0 * (0.4 * x).sin() * (0.3 * y).cos())
        };
        let texels: Vec<u8> = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .flat_map(|(x, y)| at(x, y).to_le_bytes())
            .collect();
        let mut u: crate::frame::types::FrameUniforms = bytemuck::Zeroable::zeroed();
        u.light_dir = light.extend(0.0).to_array();
        u.paint = [0.0, relief, 0.0, 0.0];
        let frame = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("painterly.test.frame"),
            contents: bytemuck::bytes_of(&u),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let pass = ReliefPass::new(device);
        let res = ImpastoCanvas::new(device, w as u32, h as u32);
        let bindings = ReliefBindings::new(device, &pass, &frame, &res);
        queue.write_texture(
            res.heights.as_image_copy(),
            &texels,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(w as u32 * 2),
                rows_per_image: None,
            },
            res.heights.size(),
        );
        let canvas = crate::render::core::formats::canvas_texture(
            device,
            "painterly.test.canvas",
            w as u32,
            h as u32,
        );
        let view = canvas.create_view(&Default::default());
        let (mut lo, mut hi) = (f32::MAX, f32::MIN);
        for cover in [1.0f32, 0.5] {
            let mut encoder = device.create_command_encoder(&Default::default());
            let g = grey as f64 / 255.0;
            encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("painterly.test.clear"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &res.painted_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: g,
                            g,
                            b: g,
                            a: cover as f64,
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                ..Default::default()
            });
            pass.encode(
                device,
                &mut encoder,
                &view,
                canvas.format(),
                &bindings,
                None,
            );
            queue.submit([encoder.finish()]);
            let image = crate::gpu::read_rgba8(&gpu, &canvas).unwrap();
            let mut worst = 0.0f32;
            for (x, y, p) in image.enumerate_pixels() {
                let (x, y) = (x as i32, y as i32);
                let d = |a: half::f16, b: half::f16| a.to_f32() - b.to_f32();
                let slope = 0.5
                    * glam::Vec2::new(d(at(x + 1, y), at(x - 1, y)), d(at(x, y - 1), at(x, y + 1)))
                    * relief;
                let n = (-slope).extend(1.0).normalize();
                let lit =
                    ((0.5 + 0.5 * n.dot(light)) / (0.5 + 0.5 * light.z).max(0.05)).clamp(0.5, 1.5);
                // The cover as the canvas holds it (8 bits).
                let stored = (cover * 255.0).round() / 255.0;
                let want = grey * (1.0 + (lit - 1.0) * stored);
                for c in 0..3 {
                    worst = worst.max((p.0[c] as f32 - want).abs());
                }
                assert_eq!(p.0[3], 255, "the painting is opaque");
                (lo, hi) = (lo.min(lit), hi.max(lit));
            }
            eprintln!("relief, cover {cover}: worst {worst:.2} levels from the CPU");
            // The rounding to 8 bits only.
            assert!(
                worst <= 0.51,
                "cover {cover}: {worst} levels from the CPU twin"
            );
        }
        eprintln!("relief: light ratio {lo:.3} to {hi:.3}");
        assert!(
            lo < 0.8 && hi > 1.2,
            "the field is lit and shaded: {lo} to {hi}"
        );
    }
}
