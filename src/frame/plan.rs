//! What a frame builds, from its settings alone: the passes in order, the textures and buffers
//! each reads and writes with formats and sizes, the shader variants, and the bytes written per
//! frame. The renderer takes its variants from the same functions ([`GBufferVariant::of`],
//! [`GenerateVariant::of`]), so the plan is what runs; `painterly render --explain` prints it.

use std::fmt;

use crate::frame::layout::FrameLayout;
use crate::frame::types::{DrawArgs, FrameUniforms, Stroke, StrokeParams, Vertex};
use crate::render::passes::gbuffer::DEPTH_FORMAT;
use crate::render::passes::paint::CANVAS_FORMAT;
use crate::scene::mesh::PreparedMesh;
use crate::settings::Pipeline;
use crate::settings::RenderSettings;
use crate::settings::effects::{
    Clip, DirectionRead, GBufferVariant, GenerateVariant, PaintVariant,
};

/// A texture or buffer a pass touches.
#[derive(Clone, Debug, PartialEq)]
pub struct Resource {
    /// The resource's label.
    pub name: &'static str,
    /// Format (textures) or element layout (buffers).
    pub format: String,
    /// Size in bytes; for the stroke buffer's writes, the most a frame can write.
    pub bytes: u64,
}

/// One pass of the plan: what it is, reads and writes.
#[derive(Clone, Debug, PartialEq)]
pub struct PassPlan {
    /// The name the pass is timed under.
    pub name: &'static str,
    /// "raster" or "compute", with its draw or dispatch.
    pub kind: String,
    /// Resources the pass reads.
    pub reads: Vec<Resource>,
    /// Resources the pass writes.
    pub writes: Vec<Resource>,
}

/// What a frame builds and runs, as `render --explain` prints it.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Compute or vertex pipeline.
    pub pipeline: Pipeline,
    /// Frame width in pixels.
    pub width: u32,
    /// Frame height in pixels.
    pub height: u32,
    /// Candidate strokes (grid cells).
    pub candidates: u32,
    /// Strokes the instance buffer holds.
    pub capacity: u32,
    /// The G-buffer variant.
    pub gbuffer: GBufferVariant,
    /// None for the vertex pipeline.
    pub generate: Option<GenerateVariant>,
    /// The paint shader variant (silhouette clip, impasto, canvas, ribbons).
    pub paint: PaintVariant,
    /// The passes in frame order.
    pub passes: Vec<PassPlan>,
    /// What the effects that are off removed, one line each.
    pub removed: Vec<String>,
}

fn texture(name: &'static str, format: wgpu::TextureFormat, w: u32, h: u32) -> Resource {
    let aspect = format
        .is_depth_stencil_format()
        .then_some(wgpu::TextureAspect::DepthOnly);
    let texel = format.block_copy_size(aspect).unwrap_or(4) as u64;
    Resource {
        name,
        format: format!("{format:?}"),
        bytes: texel * w as u64 * h as u64,
    }
}

fn buffer(name: &'static str, layout: impl Into<String>, bytes: u64) -> Resource {
    Resource {
        name,
        format: layout.into(),
        bytes,
    }
}

impl Plan {
    /// The plan of a frame of `s` with `mesh` as its model, among `objects` objects in all
    /// (the model's passes are listed; each further object adds a draw and, with the surface
    /// anchor, a dispatch).
    pub fn new(
        s: &RenderSettings,
        layout: &FrameLayout,
        mesh: &PreparedMesh,
        objects: usize,
    ) -> Self {
        let (w, h) = (s.width, s.height);
        let vertex = s.pipeline == Pipeline::Vertex;
        let gv = GBufferVariant::of(&s.effects, &s.accuracy).with_objects(if vertex {
            1
        } else {
            objects
        });
        let generate = (!vertex).then(|| layout.generate_variant(s).with_objects(objects));
        let object_ids = gv.object_ids.then(|| {
            texture(
                "gbuffer.object_ids",
                crate::render::passes::gbuffer::OBJECT_ID_FORMAT,
                w,
                h,
            )
        });
        let styles = buffer(
            "styles",
            format!("ObjectStyle (32 B) x {objects}"),
            (objects * size_of::<crate::frame::types::ObjectStyle>()) as u64,
        );

        let color = texture("gbuffer.color", gv.precision.color_format(), w, h);
        let direction = gv
            .direction
            .then(|| texture("gbuffer.direction", gv.precision.direction_format(), w, h));
        let depth = texture("gbuffer.depth", DEPTH_FORMAT, w, h);
        let canvas = texture("canvas", CANVAS_FORMAT, w, h);
        let frame_uniform = buffer("frame", "FrameUniforms", size_of::<FrameUniforms>() as u64);
        let params = buffer(
            "stroke_params",
            "StrokeParams",
            size_of::<StrokeParams>() as u64,
        );
        let blocks = buffer(
            "block_counts",
            format!("{} x u32", layout.num_blocks),
            layout.block_buffer_bytes(),
        );
        let offsets = buffer(
            "block_offsets",
            format!("{} x u32", layout.num_blocks),
            layout.block_buffer_bytes(),
        );
        let args = buffer("draw_args", "DrawArgs", size_of::<DrawArgs>() as u64);
        let keep = buffer(
            "keep_words",
            format!(
                "{} x u32 (a bit per candidate)",
                layout.keep_buffer_bytes() / 4
            ),
            layout.keep_buffer_bytes(),
        );
        let most = layout.candidates.min(layout.capacity) as u64;
        let strokes = buffer(
            "strokes",
            if layout.split_strokes() {
                format!(
                    "Stroke (32 B), at most {most} of capacity {}, written through two bindings \
                     (the first {} strokes, then the rest)",
                    layout.capacity, layout.split
                )
            } else {
                format!(
                    "Stroke (32 B), at most {most} of capacity {}",
                    layout.capacity
                )
            },
            most * size_of::<Stroke>() as u64,
        );

        // The material code of the one mesh the plan is made for.
        let (colors, textured) = mesh
            .material
            .as_ref()
            .map_or((false, false), |m| (m.has_colors, !m.textures.is_empty()));
        let mv = gv.for_mesh(colors, textured);
        let mut material_reads = Vec::new();
        if let Some(m) = mesh.material.as_ref().filter(|_| mv.material()) {
            material_reads.push(buffer(
                "mesh.material",
                "MaterialVertex (32 B: colour, uv, layer, sampling)",
                (m.vertices.len() * size_of::<crate::frame::types::MaterialVertex>()) as u64,
            ));
        }
        if let Some(m) = mesh.material.as_ref().filter(|_| mv.texture) {
            let (tw, th) = m.layer_size();

            material_reads.push(Resource {
                name: "mesh.texture",
                format: format!(
                    "Rgba8Unorm {tw}x{th} x {} layer(s), mipmapped",
                    m.textures.len()
                ),
                bytes: m.texture_bytes(),
            });
        }
        let mut gbuffer_writes = vec![color.clone()];
        gbuffer_writes.extend(direction.clone());
        gbuffer_writes.push(depth.clone());
        gbuffer_writes.extend(object_ids.clone());
        let mut passes = vec![PassPlan {
            name: "gbuffer",
            kind: format!("raster, {} triangles", mesh.indices.len() / 3),
            reads: vec![
                buffer(
                    if mesh.skin.is_some() {
                        "mesh.posed"
                    } else {
                        "mesh.vertices"
                    },
                    if gv.direction {
                        "Vertex (40 B: position, normal, direction)"
                    } else {
                        "Vertex (40 B; position and normal read, direction not)"
                    },
                    (mesh.vertices.len() * size_of::<Vertex>()) as u64,
                ),
                buffer("mesh.indices", "u32", (mesh.indices.len() * 4) as u64),
            ]
            .into_iter()
            .chain(material_reads)
            .chain([
                frame_uniform.clone(),
                buffer(
                    "objects",
                    format!("ObjectUniforms (160 B in a 256 B slot) x {objects}"),
                    crate::frame::types::OBJECT_STRIDE * objects as u64,
                ),
            ])
            .collect(),
            writes: gbuffer_writes,
        }];
        if let Some(k) = &mesh.skin {
            // The pose first: the G-buffer and Generate read the posed vertices.
            let n = mesh.vertices.len() as u64;
            passes.insert(
                0,
                PassPlan {
                    name: "skin",
                    kind: format!(
                        "compute, {} workgroups of {} (one thread a vertex)",
                        crate::render::passes::skin::skin_groups(n as u32),
                        crate::frame::types::WORKGROUP_SIZE
                    ),
                    reads: vec![
                        buffer(
                            "mesh.vertices",
                            "Vertex (rest pose)",
                            n * size_of::<Vertex>() as u64,
                        ),
                        buffer(
                            "mesh.skin",
                            "SkinVertex (32 B: four joints, four weights)",
                            n * size_of::<crate::frame::types::SkinVertex>() as u64,
                        ),
                        buffer(
                            "mesh.palette",
                            format!("{} x mat4x4<f32>", k.rig.palette.len()),
                            64 * k.rig.palette.len() as u64,
                        ),
                    ],
                    writes: vec![buffer(
                        "mesh.posed",
                        "Vertex (posed)",
                        n * size_of::<Vertex>() as u64,
                    )],
                },
            );
        }
        if layout.layered_frame() {
            let levels = layout.color_mips - 1;
            let mip_bytes: u64 = (1..layout.color_mips)
                .map(|k| {
                    texture(
                        "",
                        gv.precision.color_format(),
                        (w >> k).max(1),
                        (h >> k).max(1),
                    )
                    .bytes
                })
                .sum();
            let at = passes.iter().position(|p| p.name == "gbuffer").unwrap_or(0) + 1;
            passes.insert(
                at,
                PassPlan {
                    name: "mips",
                    kind: format!("raster, {levels} full-screen triangle(s), one per mip level"),
                    reads: vec![color.clone()],
                    writes: vec![Resource {
                        name: "gbuffer.color mips",
                        format: format!(
                            "{:?}, levels 1..{}",
                            gv.precision.color_format(),
                            layout.color_mips
                        ),
                        bytes: mip_bytes,
                    }],
                },
            );
        }
        let groups = layout.generate_groups;
        if let Some(v) = &generate {
            let mut count_reads = vec![params.clone(), color.clone()];
            let mut emit_reads = vec![params.clone(), color.clone()];
            if let Some(ids) = object_ids.as_ref().filter(|_| v.object_ids) {
                count_reads.push(ids.clone());
                emit_reads.push(ids.clone());
                emit_reads.push(styles.clone());
            }
            if v.reads_direction_texture() {
                emit_reads.extend(direction.clone());
            }
            if v.reads_depth() {
                emit_reads.push(depth.clone());
            }
            let count_kind = if v.surface.is_some() {
                // Each object's seeds, each cluster's prefix by rank as the view allows.
                let seeds = layout.candidates as u64;
                let clusters = crate::scene::mesh::seeds::cluster_count(seeds as usize);
                let surface = [
                    buffer(
                        "mesh.seeds",
                        format!("Seed (16 B) x {seeds}, made once per mesh"),
                        seeds * size_of::<crate::scene::mesh::seeds::Seed>() as u64,
                    ),
                    buffer(
                        "mesh.vertices",
                        "Vertex (40 B; read as storage)",
                        (mesh.vertices.len() * size_of::<Vertex>()) as u64,
                    ),
                    buffer("mesh.indices", "u32", (mesh.indices.len() * 4) as u64),
                    buffer(
                        "surface_params",
                        "SurfaceParams, one per object",
                        size_of::<crate::frame::types::SurfaceParams>() as u64,
                    ),
                    buffer(
                        "surface_runs",
                        format!(
                            "[u32; 2] (8 B) x ({clusters} clusters x {} rank bands + a span per \
                             workgroup), written per frame",
                            crate::scene::mesh::seeds::RANK_BANDS
                        ),
                        FrameLayout::run_buffer_bytes(clusters, seeds as u32),
                    ),
                    depth.clone(),
                ];
                count_reads.extend(surface.iter().cloned());
                emit_reads.extend(surface.into_iter().take(5));
                format!(
                    "compute, one dispatch per object over the seeds of its clusters' prefixes \
                     the view can keep (at most {} seeds)",
                    layout.candidates
                )
            } else if layout.layered_frame() {
                let cells: Vec<String> = layout.layers[..layout.layer_count as usize]
                    .iter()
                    .map(|g| format!("{} cells of {} px", g.candidates, g.cell))
                    .collect();
                emit_reads.push(buffer(
                    "layer_params",
                    "LayerParams, one per layer",
                    size_of::<crate::frame::types::LayerParams>() as u64,
                ));
                format!(
                    "compute, one dispatch per layer ({}; a finer layer keeps detail only)",
                    cells.join(", ")
                )
            } else {
                format!("compute, {} x {} workgroups of 256", groups[0], groups[1])
            };
            emit_reads.push(offsets.clone());
            emit_reads.push(keep.clone());
            let mut emit_writes = vec![strokes.clone()];
            if layout.curve_points > 0 {
                emit_writes.push(buffer(
                    "curves",
                    format!("{} points (8 B) per stroke", layout.curve_points),
                    layout.curve_buffer_bytes(),
                ));
            }
            passes.extend([
                PassPlan {
                    name: "generate.count",
                    kind: count_kind.clone(),
                    reads: count_reads,
                    writes: vec![blocks.clone(), keep.clone()],
                },
                PassPlan {
                    name: "compact",
                    kind: "compute, 1 workgroup of 256".into(),
                    reads: vec![params.clone(), blocks],
                    writes: vec![offsets, args.clone()],
                },
                PassPlan {
                    name: "generate.emit",
                    kind: count_kind,
                    reads: emit_reads,
                    writes: emit_writes,
                },
            ]);
        }
        let mut paint_reads = vec![frame_uniform];
        if generate.is_some_and(|g| g.surface.is_some()) && s.effects.stroke_occlusion {
            // A read-only depth attachment: strokes are tested against the G-buffer's depth.
            paint_reads.push(depth.clone());
        }
        if s.effects.underpainting {
            paint_reads.push(color.clone());
        }
        let draws = match (vertex, s.effects.underpainting) {
            (false, true) => "raster: underpainting triangle + indirect instanced stroke quads",
            (false, false) => "raster: indirect instanced stroke quads",
            (true, true) => "raster: underpainting triangle + the CPU-built quad grid",
            (true, false) => "raster: the CPU-built quad grid",
        };
        if vertex {
            let corners = layout.candidates as u64 * 4;
            paint_reads.push(color.clone());
            paint_reads.push(buffer(
                "baseline.corners",
                format!("{corners} x Corner"),
                corners * size_of::<crate::render::passes::baseline::Corner>() as u64,
            ));
            paint_reads.push(buffer(
                "baseline.indices",
                "u32",
                layout.candidates as u64 * 6 * 4,
            ));
        } else {
            paint_reads.push(strokes);
            if layout.curve_points > 0 {
                paint_reads.push(buffer(
                    "curves",
                    format!(
                        "{} points (8 B) per stroke, read as ribbons",
                        layout.curve_points
                    ),
                    layout.curve_buffer_bytes(),
                ));
            }
            paint_reads.push(args);
        }
        paint_reads.push(buffer("brush", "R8Unorm mask", 128 * 128));
        let paint_variant = if vertex {
            PaintVariant::FREE
        } else {
            PaintVariant::of_settings(s, gv.object_ids)
        };
        if paint_variant.canvas {
            let n = s.canvas_size as u64;
            paint_reads.push(Resource {
                name: "canvas",
                format: format!("R8Unorm {n}x{n} weave, tiled"),
                bytes: n * n,
            });
        }
        if paint_variant.object_ids {
            paint_reads.extend(object_ids.clone());
        } else if paint_variant.clip != Clip::None && !s.effects.underpainting {
            // The silhouette clip reads coverage (the underpainting reads the colour anyway).
            paint_reads.push(color.clone());
        }
        passes.push(PassPlan {
            name: "paint",
            kind: draws.into(),
            reads: paint_reads,
            writes: vec![canvas],
        });

        let mut removed = Vec::new();
        let e = &s.effects;
        if !gv.direction {
            removed.push(format!(
                "direction {:?}{}: no direction attachment, no direction vertex attribute or projection in gbuffer, no mesh direction fit",
                e.direction_read(),
                if e.tangent_align { "" } else { " (tangent_align off)" }
            ));
        }
        match generate.map(|g| g.direction) {
            Some(DirectionRead::Fixed) => removed
                .push("generate: no direction read or code; strokes at the fallback angle".into()),
            Some(DirectionRead::Image { .. }) => removed.push(
                "generate: direction from the colour's luminance gradient (no direction binding)"
                    .into(),
            ),
            _ => {}
        }
        if !e.depth_scale {
            removed.push(
                "depth_scale off: generate has no depth binding or depth code (depth stays for the depth test)"
                    .into(),
            );
        }
        if !e.color_variance {
            removed.push("color_variance off: no colour jitter code in generate".into());
        }
        if !e.highlight {
            removed.push("highlight off: no highlight code in gbuffer".into());
        }
        if !e.underpainting {
            removed.push("underpainting off: no underpainting draw in paint".into());
        }
        if !mv.vertex_color {
            removed.push(format!(
                "vertex_color {}: no colour attribute or code in gbuffer",
                if e.vertex_color {
                    "unused (the mesh has no vertex colours)"
                } else {
                    "off"
                }
            ));
        }
        if !mv.texture {
            removed.push(format!(
                "texture {}: no texture, sampler, uv or sampling code in gbuffer",
                if e.texture {
                    "unused (the mesh has no texture)"
                } else {
                    "off"
                }
            ));
        }
        if !mv.material() {
            removed.push("no material vertex buffer".into());
        }
        if paint_variant.clip == Clip::None {
            removed.push(
                "bleed 1: strokes paint past their silhouette freely; no clip code in paint".into(),
            );
        }
        if layout.curve_points == 0 {
            removed.push(
                "shape dab: no curve trace in generate, no curve buffer, no ribbon in paint".into(),
            );
        }
        if !layout.layered_frame() {
            removed.push("one layer: no colour mips, no layer dispatches or detail test".into());
        }
        if !paint_variant.impasto {
            removed.push("impasto off: no relief taps or lighting in paint".into());
        }
        if !paint_variant.canvas {
            removed.push("canvas off: no canvas texture, sampler or code in paint".into());
        }
        if !gv.object_ids {
            removed.push(
                "one object: no object-id attachment, no styles buffer, no object test in generate"
                    .into(),
            );
        }
        if mesh.skin.is_none() {
            removed.push("a static mesh: no skinning pass, no posed vertex buffer".into());
        }
        match generate.and_then(|g| g.surface) {
            None => removed
                .push("anchor screen: no seeds, no mesh reads or surface code in generate".into()),
            Some(sv) => {
                if !sv.fade {
                    removed.push("lod_fade off: no fade code in generate (strokes pop)".into());
                }
                if !e.stroke_occlusion {
                    removed
                        .push("stroke_occlusion off: no depth attachment or test in paint".into());
                }
            }
        }
        Plan {
            pipeline: s.pipeline,
            width: w,
            height: h,
            candidates: layout.candidates,
            capacity: layout.capacity,
            gbuffer: mv,
            generate,
            paint: paint_variant,
            passes,
            removed,
        }
    }

    /// Bytes the frame's passes write, at most (every candidate a stroke), blended stroke
    /// fragments aside.
    pub fn bytes_written(&self) -> u64 {
        self.passes
            .iter()
            .flat_map(|p| &p.writes)
            .map(|r| r.bytes)
            .sum()
    }

    /// Every texture the G-buffer pass writes, by name.
    pub fn attachments(&self) -> Vec<&'static str> {
        self.passes[0].writes.iter().map(|r| r.name).collect()
    }

    /// The passes' names in order.
    pub fn pass_names(&self) -> Vec<&'static str> {
        self.passes.iter().map(|p| p.name).collect()
    }
}

fn size(bytes: u64) -> String {
    match bytes {
        b if b >= 1 << 20 => format!("{:.2} MiB", b as f64 / (1u64 << 20) as f64),
        b if b >= 1 << 10 => format!("{:.1} KiB", b as f64 / 1024.0),
        b => format!("{b} B"),
    }
}

impl fmt::Display for Plan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "plan: {:?} pipeline, {}x{}, {} candidate strokes, capacity {}",
            self.pipeline, self.width, self.height, self.candidates, self.capacity
        )?;
        writeln!(f, "shader variants:")?;
        writeln!(f, "  gbuffer  {:?}", self.gbuffer.defines())?;
        if let Some(g) = &self.generate {
            writeln!(f, "  generate {:?}", g.defines())?;
        }
        writeln!(f, "  paint    {:?}", self.paint.defines())?;
        writeln!(f, "passes:")?;
        for (i, p) in self.passes.iter().enumerate() {
            writeln!(f, "  {}. {} ({})", i + 1, p.name, p.kind)?;
            for (verb, list) in [("reads ", &p.reads), ("writes", &p.writes)] {
                for r in list {
                    writeln!(
                        f,
                        "       {verb} {:<18} {:<44} {:>11}",
                        r.name,
                        r.format,
                        size(r.bytes)
                    )?;
                }
            }
        }
        writeln!(
            f,
            "bytes written per frame: at most {} (blended stroke fragments aside)",
            size(self.bytes_written())
        )?;
        if self.removed.is_empty() {
            writeln!(f, "not built: nothing (every effect is on)")?;
        } else {
            writeln!(f, "not built:")?;
            for r in &self.removed {
                writeln!(f, "  - {r}")?;
            }
        }
        Ok(())
    }
}
