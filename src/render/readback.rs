//! The outputs: a frame rendered, submitted and read back (the picture, and what the
//! [`Readback`] asks for: the G-buffer, the strokes).

use super::*;

impl Renderer {
    /// One frame of a scene (its model and its other objects), read back as `readback` says.
    /// Uploads the meshes each call: a program that draws a mesh more than once keeps a handle
    /// ([`Renderer::upload_mesh`]) and calls [`Renderer::render_frame`].
    pub fn render(
        &self,
        scene: &Scene,
        s: &RenderSettings,
        readback: Readback,
    ) -> Result<FrameOutput> {
        let mesh = self.upload_mesh(&scene.mesh)?;
        let others = scene
            .others
            .iter()
            .map(|o| self.upload_mesh(&o.mesh))
            .collect::<Result<Vec<_>, _>>()?;
        let objects = draw::scene_objects(scene, &mesh, &others);
        let s = scene.lit(s, &scene.camera.view());
        self.render_frame(&Frame::orbit(&objects, &scene.camera, &s), readback)
    }

    /// A frame with the benchmark's extra passes (compute pipeline only;
    /// [`FrameShape::BENCH`] names them): the paint floor in every such frame, the
    /// compute floors where the default Generate runs in one dispatch. Nothing is read back but
    /// the draw's arguments and the timings (as [`Readback::NONE`]).
    pub fn render_bench(&self, frame: &Frame<'_>) -> Result<FrameOutput> {
        self.render_with(frame, Readback::NONE, true)
    }

    /// One frame into painterly's own canvas (Rgba8Unorm, the settings' size), submitted and
    /// waited for, timed per pass where the device can, and read back as `readback` says.
    pub fn render_frame(&self, frame: &Frame<'_>, readback: Readback) -> Result<FrameOutput> {
        self.render_with(frame, readback, false)
    }

    pub(super) fn render_with(
        &self,
        frame: &Frame<'_>,
        readback: Readback,
        bench: bool,
    ) -> Result<FrameOutput> {
        // The frame paints as many layers as its objects' styles ask for (its settings copied
        // only where that is more than theirs).
        let layers = frame.settings.frame_layers(&frame.own_styles());
        if layers == frame.settings.layers {
            return self.render_layered(frame, readback, bench);
        }
        let mut layered = frame.settings.clone();
        layered.layers = layers;
        let frame = Frame {
            settings: &layered,
            ..frame.clone()
        };
        self.render_layered(&frame, readback, bench)
    }

    fn render_layered(
        &self,
        frame: &Frame<'_>,
        readback: Readback,
        bench: bool,
    ) -> Result<FrameOutput> {
        let s = frame.settings;
        let device = &self.gpu.device;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let (layout, seeds) = self.frame_layout(frame)?;
        let mut res = self.take_resources(frame, layout, &readback)?;
        let canvas = res
            .canvas
            .get_or_insert_with(|| {
                core::formats::canvas_texture(device, "painterly.canvas", s.width, s.height)
            })
            .clone();
        let canvas_view = canvas.create_view(&Default::default());
        let vertex = s.pipeline == Pipeline::Vertex;
        // The pose is timed apart (Renderer::time_skinning): no timer of its own here.
        let shape = FrameShape::of(s, &layout, false, bench).with_outputs(res.key.outputs());
        let timer = PassTimer::new(&self.gpu, &passes::names(&shape));
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("painterly.frame"),
        });
        let info = self.encode_into(
            &mut res,
            &mut encoder,
            &Target::new(&canvas, &canvas_view),
            frame,
            &seeds,
            timer.as_ref(),
            bench,
        );
        let info = match info {
            Ok(info) => info,
            Err(e) => {
                self.put_back(res);
                return Err(e);
            }
        };
        if let Some(t) = &timer {
            t.resolve(&mut encoder);
        }
        let start = std::time::Instant::now();
        self.gpu.queue.submit([encoder.finish()]);
        self.gpu.wait()?;
        let wall_ms = start.elapsed().as_secs_f64() * 1e3;
        if let Some(e) = pollster::block_on(oom.pop()) {
            bail!(
                "the GPU ran out of memory for a {}x{} frame: {e}",
                s.width,
                s.height
            );
        }
        if let Some(e) = pollster::block_on(scope.pop()) {
            bail!("GPU validation error: {}", self.gpu.describe_error(&e));
        }
        if let Some(e) = self.gpu.take_error() {
            bail!("{e}");
        }
        let timings = match &timer {
            Some(t) => t.read(&self.gpu)?,
            None => Timings::Wall(wall_ms),
        };
        let layout = info.layout;
        let args: DrawArgs = if vertex {
            // Every quad of the grid is drawn; its fragments decide what shows.
            DrawArgs {
                vertex_count: 6,
                instance_count: layout.candidates,
                kept: layout.candidates,
                ..Default::default()
            }
        } else {
            bytemuck::pod_read_unaligned(&read_buffer(
                &self.gpu,
                &res.draw_args,
                size_of::<DrawArgs>() as u64,
            )?)
        };
        if args.kept > layout.capacity {
            log::warn!(
                "{} strokes survived but the instance buffer holds {}: the last {} were dropped",
                args.kept,
                layout.capacity,
                args.kept - layout.capacity
            );
        }
        let image = if readback.image {
            let pixels = read_texture(&self.gpu, &canvas, wgpu::TextureAspect::All, 4)?;
            image::RgbaImage::from_raw(s.width, s.height, pixels)
                .context("canvas readback has the wrong size")?
        } else {
            image::RgbaImage::new(0, 0)
        };
        let gbuffer = if readback.gbuffer {
            Some(self.read_gbuffer(&res.targets, &res.key.gbuffer, s)?)
        } else {
            None
        };
        let strokes = if readback.strokes && !vertex {
            let bytes = read_buffer(
                &self.gpu,
                &res.strokes,
                args.instance_count as u64 * size_of::<Stroke>() as u64,
            )?;
            Some(bytemuck::pod_collect_to_vec(&bytes))
        } else {
            None
        };
        let (curves, curve_steps, curve_drawn) = match (&res.curves, readback.strokes && !vertex) {
            (Some(buffer), true) => {
                let (points, steps, drawn) =
                    self.read_curves(buffer, &layout, args.instance_count)?;
                (Some(points), Some(steps), Some(drawn))
            }
            _ => (None, None, None),
        };
        let (normals, stroke_ids) = self.read_outputs(&res, readback)?;
        let (cryptomatte, stroke_layers) = self.read_extras(&res, frame)?;
        self.put_back(res);
        Ok(FrameOutput {
            cryptomatte,
            stroke_layers,
            normals,
            stroke_ids,
            curves,
            curve_steps,
            curve_drawn,
            image,
            canvas,
            layout,
            params: info.params,
            generate: info.generate,
            args,
            timings,
            gbuffer,
            strokes,
            surface: info.surface,
            surface_runs: info.surface_runs,
            styles: info.styles,
            brushes: info.brushes,
            layers: info.layers,
        })
    }

    /// Curve strokes' buffer, for the first `drawn` strokes: their control points, their step
    /// counts and the masks of the points their ribbons are drawn through.
    #[allow(clippy::type_complexity)] // reason: the three lists, as FrameOutput holds them
    fn read_curves(
        &self,
        buffer: &wgpu::Buffer,
        layout: &FrameLayout,
        drawn: u32,
    ) -> Result<(Vec<[f32; 2]>, Vec<u32>, Vec<u32>)> {
        let drawn = drawn as u64;
        let bytes = read_buffer(&self.gpu, buffer, drawn * layout.curve_points as u64 * 8)?;
        let at = layout.curve_steps_at() as u64 * 8;
        let steps: Vec<[f32; 2]> =
            bytemuck::pod_collect_to_vec(&read_buffer_at(&self.gpu, buffer, at, drawn * 8)?);
        Ok((
            bytemuck::pod_collect_to_vec(&bytes),
            steps.iter().map(|s| s[0] as u32).collect(),
            steps.iter().map(|s| s[1] as u32).collect(),
        ))
    }

    /// The targets only an EXR asks for, where the frame made them: the view-space normals and
    /// the stroke ids.
    #[allow(clippy::type_complexity)] // reason: the two outputs, as FrameOutput holds them
    fn read_outputs(
        &self,
        res: &FrameResources,
        readback: Readback,
    ) -> Result<(Option<Vec<[f32; 3]>>, Option<Vec<u32>>)> {
        let normals = match (&res.targets.normals, readback.normals) {
            (Some(t), true) => Some(
                halves(&read_texture(&self.gpu, t, wgpu::TextureAspect::All, 8)?)
                    .chunks_exact(4)
                    .map(|n| [n[0], n[1], n[2]])
                    .collect(),
            ),
            _ => None,
        };
        let stroke_ids = match &res.stroke_ids {
            Some((t, _)) => Some(bytemuck::pod_collect_to_vec(&read_texture(
                &self.gpu,
                t,
                wgpu::TextureAspect::All,
                4,
            )?)),
            None => None,
        };
        Ok((normals, stroke_ids))
    }

    /// The Cryptomatte samples and the stroke layer, where the frame made them.
    fn read_extras(
        &self,
        res: &FrameResources,
        frame: &Frame<'_>,
    ) -> Result<(
        Option<crate::cryptomatte::CryptoSamples>,
        Vec<image::RgbaImage>,
    )> {
        let (w, h) = (res.key.layout.width, res.key.layout.height);
        let canvases = res.stroke_layer.iter().flat_map(|l| &l.canvases);
        let layer = canvases
            .map(|t| {
                let bytes = read_texture(&self.gpu, t, wgpu::TextureAspect::All, 4)?;
                image::RgbaImage::from_raw(w, h, bytes)
                    .context("the stroke layer's readback has the wrong size")
            })
            .collect::<Result<Vec<_>>>()?;
        Ok((self.read_cryptomatte(res, frame)?, layer))
    }

    /// The Cryptomatte pass's samples, where the frame made them, with the names of the
    /// frame's objects (`object N` for one without) and of their meshes' materials.
    fn read_cryptomatte(
        &self,
        res: &FrameResources,
        frame: &Frame<'_>,
    ) -> Result<Option<crate::cryptomatte::CryptoSamples>> {
        let Some(t) = &res.cryptomatte else {
            return Ok(None);
        };
        let bytes = read_texture(&self.gpu, &t.samples, wgpu::TextureAspect::All, 4)?;
        let objects = frame.objects.iter();
        Ok(Some(crate::cryptomatte::CryptoSamples {
            width: res.key.layout.width,
            height: res.key.layout.height,
            per_side: res.key.cryptomatte,
            samples: bytemuck::pod_collect_to_vec(&bytes),
            objects: (objects.clone().enumerate())
                .map(|(i, o)| (o.name.clone()).unwrap_or_else(|| format!("object {}", i + 1)))
                .collect(),
            materials: objects.map(|o| o.mesh.materials().names.clone()).collect(),
        }))
    }

    pub(super) fn read_gbuffer(
        &self,
        t: &core::targets::GBufferTargets,
        v: &GBufferVariant,
        s: &RenderSettings,
    ) -> Result<GBufferImages> {
        // Mip `level` of the colour, in its format, as RGBA floats.
        let color_level = |level: u32| -> Result<Vec<[f32; 4]>> {
            let texel = match v.precision {
                Precision::U8 => 4,
                Precision::F16 => 8,
                Precision::F32 => 16,
            };
            let bytes = crate::gpu::read_texture_level(
                &self.gpu,
                &t.color,
                wgpu::TextureAspect::All,
                texel,
                level,
            )?;
            let values: Vec<f32> = match v.precision {
                Precision::U8 => bytes.iter().map(|&b| b as f32 / 255.0).collect(),
                Precision::F16 => halves(&bytes),
                Precision::F32 => bytemuck::pod_collect_to_vec(&bytes),
            };
            Ok(values
                .chunks_exact(4)
                .map(|c| [c[0], c[1], c[2], c[3]])
                .collect())
        };
        let direction = match &t.direction {
            None => Vec::new(),
            Some(d) if v.precision == Precision::F32 => bytemuck::pod_collect_to_vec(
                &read_texture(&self.gpu, d, wgpu::TextureAspect::All, 8)?,
            ),
            Some(d) => halves(&read_texture(&self.gpu, d, wgpu::TextureAspect::All, 4)?),
        };
        let depth = read_texture(&self.gpu, &t.depth, wgpu::TextureAspect::DepthOnly, 4)?;
        // The colour's mips past the first (a layered frame).
        let mips = (1..t.color.mip_level_count())
            .map(|level| {
                Ok(crate::cpu::MipImage {
                    width: (s.width >> level).max(1),
                    height: (s.height >> level).max(1),
                    texels: color_level(level)?,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let object = match &t.object_ids {
            None => Vec::new(),
            Some(o) => read_texture(&self.gpu, o, wgpu::TextureAspect::All, 2)?
                .chunks_exact(2)
                .map(|b| u16::from_le_bytes([b[0], b[1]]) as u32)
                .collect(),
        };
        let painted = match &t.painted {
            None => Vec::new(),
            Some(m) => read_texture(&self.gpu, m, wgpu::TextureAspect::All, 4)?
                .chunks_exact(4)
                .map(|b| [b[0], b[1], b[2], b[3]].map(|k| k as f32 / 255.0))
                .collect(),
        };
        let direction: Vec<f32> = direction;
        Ok(GBufferImages {
            width: s.width,
            height: s.height,
            color: color_level(0)?,
            direction: direction.chunks_exact(2).map(|c| [c[0], c[1]]).collect(),
            depth: bytemuck::pod_collect_to_vec(&depth),
            object,
            mips,
            painted,
        })
    }
}

/// Half floats (little-endian texel bytes) widened to f32.
fn halves(bytes: &[u8]) -> Vec<f32> {
    bytes
        .chunks_exact(2)
        .map(|h| half::f16::from_le_bytes([h[0], h[1]]).to_f32())
        .collect()
}
