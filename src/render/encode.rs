//! Recording a frame: its layout and seeds, its resources (reused while they fit), and the
//! passes in frame order into the caller's encoder.

use super::*;

impl Renderer {
    /// Records a frame into `encoder`, painting into the caller's `target` (cleared to the
    /// background; its size overrides the settings'). Nothing is submitted or read back: the
    /// caller submits, and may then read the target ([`crate::gpu::read_rgba8`]).
    ///
    /// The frame's uniforms are written through the queue, so submit each encoded frame before
    /// encoding the next one with this renderer.
    pub fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        target: &Target<'_>,
        frame: &Frame<'_>,
    ) -> Result<FrameInfo> {
        if !paint::TARGET_FORMATS.contains(&target.format) {
            bail!(
                "painterly paints into {:?} targets, not {:?}; use a view in the non-sRGB format \
                 (format.remove_srgb_suffix())",
                paint::TARGET_FORMATS,
                target.format
            );
        }
        let mut s = frame.settings.clone();
        (s.width, s.height) = (target.width, target.height);
        let frame = Frame {
            settings: &s,
            ..frame.clone()
        };
        let (layout, seeds) = self.frame_layout(&frame)?;
        let mut res = self.take_resources(&s, layout, frame.objects.len())?;
        let result = self.encode_into(&mut res, encoder, target, &frame, &seeds, None, false);
        self.put_back(res);
        result
    }

    /// The frame's sizes, and with the surface anchor each object's seeds (made and uploaded
    /// on first use).
    pub(super) fn frame_layout(
        &self,
        frame: &Frame<'_>,
    ) -> Result<(FrameLayout, Vec<Arc<GpuSeeds>>)> {
        let s = frame.settings;
        if s.anchor != crate::settings::effects::Anchor::Surface || s.pipeline == Pipeline::Vertex {
            return Ok((self.layout(s)?, Vec::new()));
        }

        let mut seeds = Vec::with_capacity(frame.objects.len());
        for o in frame.objects {
            let (vertices, indices) = o.mesh.buffer_sizes();
            FrameLayout::check_surface_bindings(s.seeds, vertices, indices, &self.gpu.limits)?;
            let (set, new) = o.mesh.seeds(&self.gpu.device, s.seeds, s.seed)?;
            if new {
                self.uploads
                    .seed_bytes
                    .fetch_add(set.buffer.size(), Ordering::Relaxed);
            }
            seeds.push(set);
        }
        let counts: Vec<u32> = seeds.iter().map(|g| g.set.seeds.len() as u32).collect();
        let layout = FrameLayout::surface_layered(
            s.width,
            s.height,
            s.cell,
            &counts,
            s.layers,
            s.layer_scale,
            s.style.length,
            s.max_strokes,
            &self.gpu.limits,
        )?
        .with_curves(Self::curve_segments(s), &self.gpu.limits);
        Ok((layout, seeds))
    }

    /// The last frame's resources if they fit `s` and `layout`, else new ones.
    pub(super) fn take_resources(
        &self,
        s: &RenderSettings,
        layout: FrameLayout,
        objects: usize,
    ) -> Result<FrameResources> {
        if objects > gbuffer::MAX_OBJECTS {
            bail!(
                "a frame draws at most {} objects (its object ids are 16-bit); this one has {objects}",
                gbuffer::MAX_OBJECTS
            );
        }
        let key = FrameKey {
            layout,
            gbuffer: self.gbuffer_variant(s, objects),
            brush: s.brush.clone(),
            brush_filter: s.accuracy.brush_filter,
            canvas: s.effects.canvas.then_some(s.canvas_size),
        };
        let cached = self
            .frame_cache
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .take()
            .filter(|r| r.key == key);
        Ok(match cached {
            Some(r) => r,
            None => {
                let brush = s.brush.mask()?;
                let gbuffer = self.gbuffer_pass(key.gbuffer.for_mesh(false, false));
                let mips = (key.layout.color_mips > 1)
                    .then(|| self.mips_pass(key.gbuffer.precision.color_format()));
                FrameResources::new(
                    &self.gpu.device,
                    &self.gpu.queue,
                    key,
                    &brush,
                    &resources::Passes {
                        gbuffer: &gbuffer,
                        compact: &self.compact,
                        paint: &self.paint,
                        mips: mips.as_deref(),
                    },
                )
            }
        })
    }

    pub(super) fn put_back(&self, res: FrameResources) {
        *self.frame_cache.lock().unwrap_or_else(|e| e.into_inner()) = Some(res);
    }

    /// Records the frame's passes; `frame.settings` has the target's size; `seeds` are the
    /// objects' seeds with the surface anchor (else empty).
    #[allow(clippy::too_many_arguments)] // reason: two call sites; each is a distinct input
    pub(super) fn encode_into(
        &self,
        res: &mut FrameResources,
        encoder: &mut wgpu::CommandEncoder,
        target: &Target<'_>,
        frame: &Frame<'_>,
        seeds: &[Arc<GpuSeeds>],
        timer: Option<&PassTimer>,
        bench: bool,
    ) -> Result<FrameInfo> {
        let s = frame.settings;
        let device = &self.gpu.device;
        let layout = res.key.layout;
        let depth = frame.camera.depth_range()?;
        // The frame's variant without material code; an object whose mesh has colours or a
        // texture draws with its own (the key keeps which material effects are on).
        let gbuffer_pass = self.gbuffer_pass(res.key.gbuffer.for_mesh(false, false));
        let vertex = s.pipeline == Pipeline::Vertex;
        // The vertex pipeline builds no Generate (a backend that cannot compile it can still
        // run the vertex pipeline).
        let generate_pass = if vertex {
            None
        } else {
            Some(self.generate_pass(self.generate_variant(s, &layout, frame.objects.len()))?)
        };
        let variant = generate_pass.as_ref().map(|p| p.variant);
        let surface_anchor = variant.is_some_and(|v| v.surface.is_some());
        if bench && variant != Some(GenerateVariant::full()) {
            bail!("the benchmark's extra passes need the compute pipeline with every effect on");
        }
        let params = StrokeParams {
            curve_threshold: s.curve_threshold,
            curve_length: s.curve_length,
            ..layout.stroke_params(&s.style, &s.accuracy, s.seed, &depth)
        };
        // Each object's G-buffer variant: the frame's, with material code only for the
        // meshes that have vertex colours or a texture.
        let object_passes: Vec<Arc<GBufferPass>> = frame
            .objects
            .iter()
            .map(|o| {
                self.gbuffer_pass(
                    res.key
                        .gbuffer
                        .for_mesh(o.mesh.has_colors(), o.mesh.texture().is_some()),
                )
            })
            .collect();
        let material_bgs: Vec<Option<wgpu::BindGroup>> = frame
            .objects
            .iter()
            .zip(&object_passes)
            .map(|(o, p)| {
                o.mesh
                    .texture()
                    .and_then(|t| p.material_bind_group(device, t, o.mesh.texture_nearest()))
            })
            .collect();
        let objects: Vec<ObjectUniforms> = frame
            .objects
            .iter()
            .zip(&object_passes)
            .enumerate()
            .map(|(i, (o, p))| o.uniforms(s, p.variant.material(), i as u32 + 1))
            .collect();
        // Each object's style, by id - 1 (read by a Generate with object ids).
        let styles: Vec<ObjectStyle> = frame
            .objects
            .iter()
            .map(|o| ObjectStyle::of(o.style.as_ref().unwrap_or(&s.style), s.cell))
            .collect();
        let written_styles = if variant.is_some_and(|v| v.object_ids) {
            res.write_styles(device, &self.gpu.queue, &styles)
        } else {
            0
        };
        let written = res.write_uniforms(
            device,
            &self.gpu.queue,
            &gbuffer_pass,
            Self::frame_uniforms(&frame.camera, s),
            params,
            &objects,
        );
        self.uploads
            .uniform_bytes
            .fetch_add(written + written_styles, Ordering::Relaxed);

        let ts_c = |name| timer.map(|t| t.compute(name));
        let ts_r = |name| timer.map(|t| t.render(name));
        let draws: Vec<gbuffer::ObjectDraw> = frame
            .objects
            .iter()
            .enumerate()
            .map(|(i, o)| gbuffer::ObjectDraw {
                pipeline: object_passes[i].pipeline(),
                material: o
                    .mesh
                    .material_vertices()
                    .filter(|_| object_passes[i].variant.material()),
                material_bg: material_bgs[i].as_ref(),
                vertices: o.mesh.vertices(),
                indices: o.mesh.indices(),
                index_count: o.mesh.index_count(),
                slot: i as u32,
            })
            .collect();
        // Animated meshes first: their posed vertices are what the G-buffer draws.
        for o in frame.objects.iter().filter(|o| o.mesh.is_skinned()) {
            let skin = self.skin.get_or_init(|| SkinPass::new(device));
            o.mesh
                .encode_skin(device, &self.gpu.queue, encoder, skin, o.time, None);
        }
        GBufferPass::encode(
            encoder,
            &res.targets,
            &res.gbuffer_bg,
            &res.object_bg,
            &draws,
            s.background,
            ts_r("gbuffer"),
        );
        if let Some(levels) = &res.mip_levels {
            self.mips_pass(res.key.gbuffer.precision.color_format())
                .encode(encoder, levels, ts_r("mips"));
        }
        let (mut surface, mut surface_runs) = (Vec::new(), Vec::new());
        let mut layers = Vec::new();
        if let Some(generate_pass) = generate_pass.as_deref().filter(|_| surface_anchor) {
            (surface, surface_runs) =
                self.encode_surface(encoder, res, generate_pass, frame, seeds, timer)?;
            if layout.layered_frame() {
                layers = (0..layout.layer_count as usize)
                    .map(|k| layout.layer_params(k, s.layer_threshold))
                    .collect();
            }
        } else if let Some(generate_pass) = generate_pass.as_deref().filter(|p| p.variant.layers) {
            if bench {
                bail!("the benchmark's extra passes need a single layer (--layers 1)");
            }
            // One count per layer, one Compact over every layer's blocks, one emit per layer:
            // stroke order is layer order (coarse first), then cell order.
            let mut groups = Vec::with_capacity(layout.layer_count as usize);
            for k in 0..layout.layer_count as usize {
                let params = layout.layer_params(k, s.layer_threshold);
                let (bg, written) = res
                    .layer_bind_group(device, &self.gpu.queue, generate_pass, k, params)
                    .map_err(anyhow::Error::msg)?;
                self.uploads
                    .uniform_bytes
                    .fetch_add(written, Ordering::Relaxed);
                groups.push((bg, layout.layer_groups(k, &self.gpu.limits)));
                layers.push(params);
            }
            let ts = |name, k: usize| timer.filter(|_| k == 0).map(|t| t.compute(name));
            for (k, (bg, g)) in groups.iter().enumerate() {
                generate_pass.encode_count(encoder, bg, *g, ts("generate.count", k));
            }
            self.compact
                .encode(encoder, &res.compact_bg, ts_c("compact"));
            for (k, (bg, g)) in groups.iter().enumerate() {
                generate_pass.encode_emit(encoder, bg, *g, ts("generate.emit", k));
            }
        } else if let Some(generate_pass) = generate_pass.as_deref() {
            let generate_bg = res
                .generate_bind_group(device, generate_pass)
                .map_err(anyhow::Error::msg)?
                .clone();
            generate_pass.encode_count(
                encoder,
                &generate_bg,
                layout.generate_groups,
                ts_c("generate.count"),
            );
            self.compact
                .encode(encoder, &res.compact_bg, ts_c("compact"));
            generate_pass.encode_emit(
                encoder,
                &generate_bg,
                layout.generate_groups,
                ts_c("generate.emit"),
            );
            // The benchmark's compute passes go straight after Generate: on llvmpipe, compute
            // passes recorded after a render pass reported near-zero times (0.03 ms for 921,600
            // cells).
            if bench {
                self.encode_bench(encoder, res, &generate_bg, s, timer)?;
            }
        }
        let grid = vertex.then(|| {
            let (corners, quad_indices) = baseline::build_grid(&layout, &s.style, s.seed);
            let init = |label: &str, contents: &[u8], usage| {
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents,
                    usage,
                })
            };
            let c = init(
                "painterly.baseline.corners",
                bytemuck::cast_slice(&corners),
                wgpu::BufferUsages::VERTEX,
            );
            let i = init(
                "painterly.baseline.indices",
                bytemuck::cast_slice(&quad_indices),
                wgpu::BufferUsages::INDEX,
            );
            (c, i, quad_indices.len() as u32)
        });
        let baseline_pass = vertex.then(|| {
            cached(&self.baseline, target.format, || {
                BaselinePass::new(device, &self.paint, target.format)
            })
        });
        // Surface anchor: a farther surface's strokes never paint over a nearer one.
        let depth_test = surface_anchor && s.effects.stroke_occlusion;
        // Bleed below 1 keeps each stroke to its own object (the vertex baseline paints freely).
        let paint_variant = if vertex {
            PaintVariant::FREE
        } else {
            PaintVariant::of_settings(s, res.key.gbuffer.object_ids)
        };
        let paint_bg = res
            .paint_bind_group(device, &self.paint, &paint_variant)
            .map_err(anyhow::Error::msg)?
            .clone();
        let source = match (&grid, &baseline_pass) {
            (Some((corners, quad_indices, index_count)), Some(b)) => StrokeSource::Baseline {
                pipeline: &b.pipeline,
                vertices: corners,
                indices: quad_indices,
                index_count: *index_count,
            },
            _ => StrokeSource::Indirect {
                strokes: &res.strokes,
                draw_args: &res.draw_args,
                pipeline: None,
            },
        };
        PaintPass::encode(
            &self
                .paint
                .pipelines(device, target.format, depth_test, paint_variant),
            encoder,
            target.view,
            &res.depth_view,
            &paint_bg,
            s.background,
            s.effects.underpainting,
            ts_r("paint"),
            source,
        );
        Ok(FrameInfo {
            layout,
            params,
            generate: variant,
            surface,
            surface_runs,
            styles,
            layers,
            draw_args: (!vertex).then(|| res.draw_args.clone()),
        })
    }

    /// The surface anchor's Generate: count per object, one Compact over every object's
    /// blocks, emit per object; stroke order is object order, then seed order (rank band,
    /// cluster, rank). Each dispatch runs the seed runs its view can keep
    /// ([`crate::frame::cull`]); returns each dispatch's uniform and runs.
    pub(super) fn encode_surface(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        res: &mut FrameResources,
        pass: &GeneratePass,
        frame: &Frame<'_>,
        seeds: &[Arc<GpuSeeds>],
        timer: Option<&PassTimer>,
    ) -> Result<(Vec<SurfaceParams>, Vec<RunTable>)> {
        let s = frame.settings;
        let device = &self.gpu.device;
        let layout = res.key.layout;
        let counts: Vec<u32> = seeds.iter().map(|g| g.set.seeds.len() as u32).collect();
        let view_proj = frame.camera.view_projection();
        let near = frame.camera.depth_range()?.near;
        let mut groups = Vec::with_capacity(seeds.len());
        let mut all = Vec::with_capacity(seeds.len());
        let mut all_runs = Vec::with_capacity(seeds.len());
        let layered = layout.layered_frame();
        // One dispatch per (layer, object), layer-major: dispatch `d` is layer d / objects's.
        let dispatches = (0..layout.layer_count as usize)
            .flat_map(|layer| (0..seeds.len()).map(move |k| (layer, k)));
        for (d, (layer, k)) in dispatches.enumerate() {
            let (o, g) = (&frame.objects[k], &seeds[k]);
            let cell = layout.layer_cell(layer);
            let rank = |margin| {
                crate::frame::layout::surface_rank_bound(
                    frame.camera.view,
                    frame.camera.projection,
                    o.transform,
                    &o.mesh.bounds(),
                    near,
                    (s.width, s.height),
                    cell,
                    g.set.density(),
                    margin,
                )
            };
            let needed = rank(0.0);
            if needed > 1.0 && !g.warned.swap(true, Ordering::Relaxed) {
                log::warn!(
                    "this view asks for about {needed:.1} times the {} seeds of a mesh near its \
                     centre: its strokes thin out there; raise strokes.seeds (--seeds)",
                    g.set.seeds.len()
                );
            }
            let runs = crate::frame::cull::runs(
                &g.set.seeds,
                &g.set.clusters,
                &crate::frame::cull::ClusterView {
                    view_model: frame.camera.view * o.transform,
                    projection: frame.camera.projection,
                    near,
                    size: (s.width, s.height),
                    cell,
                    density: g.set.density(),
                    deforming: o.mesh.is_skinned().then(|| rank(1.0)),
                },
            );
            let params = layout.surface_params(
                &counts,
                layer,
                k,
                view_proj * o.transform,
                &runs,
                g.set.density(),
                s.fade_band,
                s.depth_tolerance,
            );
            let layer_params = layered.then(|| layout.layer_params(layer, s.layer_threshold));
            let table = runs.table();
            let (bg, written) = res
                .surface_bind_group(
                    device,
                    &self.gpu.queue,
                    pass,
                    d,
                    &g.buffer,
                    o.mesh,
                    params,
                    &table,
                    (g.set.clusters.len(), g.set.seeds.len() as u32),
                    layer_params.map(|p| (layer, p)),
                )
                .map_err(anyhow::Error::msg)?;
            self.uploads
                .uniform_bytes
                .fetch_add(written, Ordering::Relaxed);
            groups.push((bg, FrameLayout::object_groups(&params, &self.gpu.limits)));
            all.push(params);
            all_runs.push(table);
        }
        // The blocks past each object's dispatched prefix hold no strokes this frame.
        encoder.clear_buffer(&res.block_counts, 0, None);
        // One timestamp pair per pass name: the first object's dispatch carries it.
        let ts = |name, k: usize| timer.filter(|_| k == 0).map(|t| t.compute(name));
        for (k, (bg, g)) in groups.iter().enumerate() {
            pass.encode_count(encoder, bg, *g, ts("generate.count", k));
        }
        self.compact.encode(
            encoder,
            &res.compact_bg,
            timer.map(|t| t.compute("compact")),
        );
        for (k, (bg, g)) in groups.iter().enumerate() {
            pass.encode_emit(encoder, bg, *g, ts("generate.emit", k));
        }
        Ok((all, all_runs))
    }

    pub(super) fn encode_bench(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        res: &FrameResources,
        generate_bg: &wgpu::BindGroup,
        s: &RenderSettings,
        timer: Option<&PassTimer>,
    ) -> Result<()> {
        let device = &self.gpu.device;
        let layout = &res.key.layout;
        let generate = self.generate_pass(GenerateVariant::full())?;
        let passes = self
            .bench
            .get_or_init(|| BenchPasses::new(device, &generate, &self.paint));
        let storage = |label, size, extra| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC | extra,
                mapped_at_creation: false,
            })
        };
        let sink = storage("painterly.bench.sink", 4, wgpu::BufferUsages::empty());
        let counter = storage(
            "painterly.bench.append_count",
            4,
            wgpu::BufferUsages::COPY_DST,
        );
        let appended = storage(
            "painterly.bench.appended",
            layout.stroke_buffer_bytes(),
            wgpu::BufferUsages::empty(),
        );
        let bench_bg = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("painterly.bench"),
            layout: &passes.layout,
            entries: &passes::entries(&[
                sink.as_entire_binding(),
                counter.as_entire_binding(),
                appended.as_entire_binding(),
            ]),
        });
        encoder.clear_buffer(&counter, 0, None);
        for (name, pipeline) in [
            ("floor.load", &passes.floor_load),
            ("atomic.emit", &passes.atomic_emit),
        ] {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some(name),
                timestamp_writes: timer.map(|t| t.compute(name)),
            });
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, generate_bg, &[]);
            pass.set_bind_group(1, &bench_bg, &[]);
            pass.dispatch_workgroups(layout.generate_groups[0], layout.generate_groups[1], 1);
        }
        let scratch = paint::canvas_texture(device, "painterly.bench.canvas", s.width, s.height);
        PaintPass::encode(
            &self
                .paint
                .pipelines(device, paint::CANVAS_FORMAT, false, PaintVariant::FREE),
            encoder,
            &scratch.create_view(&Default::default()),
            &res.depth_view,
            &res.paint_bg,
            s.background,
            false,
            timer.map(|t| t.render("floor.paint")),
            StrokeSource::Indirect {
                strokes: &res.strokes,
                draw_args: &res.draw_args,
                pipeline: Some(&passes.floor_paint),
            },
        );
        Ok(())
    }
}
