//! Generate (compute), one invocation per grid cell, two entry points of `shaders/generate/` (stroke.wgsl and the parts it is composed with):
//! - `count` reads the G-buffer colour (coverage only) and writes kept cells per block;
//! - `emit`, after Compact, reads the G-buffer colour, direction and depth and the block
//!   offsets, and writes each surviving stroke at `offset + lane prefix`, never past capacity.
//!
//! One pair of pipelines per [`GenerateVariant`]: the direction binding exists only when the
//! variant reads the direction attachment, the depth binding only with the depth scale; binding
//! numbers stay fixed (a variant leaves gaps).
//!
//! Background rejection: a stroke exists iff the pixel under its centre is covered. A stroke
//! that straddles the silhouette keeps its full size; its brush mask fades its edge, and it
//! is coloured from its (covered) centre, never from the background, so no "shadow" forms.
//! CPU twin: `src/cpu/generate.rs`.

use std::sync::Arc;

use wgpu::{ShaderStages, TextureSampleType};

use anyhow::Result;

use crate::frame::layout::FrameLayout;
use crate::render::Renderer;
use crate::render::core::bindings::{
    compute_pipeline, shader, storage_entry, texture_entry, uniform_entry,
};
use crate::render::core::context::FrameContext;
use crate::render::core::pass::{FrameShape, PassNode, ShaderCheck};
use crate::render::core::plan::{PassPlan, PlanContext, Resource, buffer};
use crate::render::core::state::Pipelines;
use crate::render::shaders::{SHARED, preprocess};
use crate::settings::effects::GenerateVariant;
use bindings::GenerateBindings;

mod bindings;
mod surface;

/// The count stage's name: its `--explain` row and its timer.
pub const COUNT: &str = "generate.count";
/// The emit stage's name: its `--explain` row and its timer.
pub const EMIT: &str = "generate.emit";

/// Generate's parts (`shaders/generate/`), in module order, each with the `#if` name that
/// includes it (`None`: every variant). [`source`] composes a variant's module from the parts
/// its features need, so a variant's source holds only its own features.
pub const PARTS: [(&str, Option<&str>, &str); 8] = [
    (
        "generate/stroke.wgsl",
        None,
        include_str!("../../../shaders/generate/stroke.wgsl"),
    ),
    (
        "generate/bindings.wgsl",
        None,
        include_str!("../../../shaders/generate/bindings.wgsl"),
    ),
    (
        "generate/candidates.wgsl",
        None,
        include_str!("../../../shaders/generate/candidates.wgsl"),
    ),
    (
        "generate/direction.wgsl",
        Some("DIRECTION_TEXTURE"),
        include_str!("../../../shaders/generate/direction.wgsl"),
    ),
    (
        "generate/isophotes.wgsl",
        Some("DIRECTION_IMAGE"),
        include_str!("../../../shaders/generate/isophotes.wgsl"),
    ),
    (
        "generate/surface.wgsl",
        Some("SURFACE"),
        include_str!("../../../shaders/generate/surface.wgsl"),
    ),
    (
        "generate/layers.wgsl",
        Some("LAYERS"),
        include_str!("../../../shaders/generate/layers.wgsl"),
    ),
    (
        "generate/curves.wgsl",
        Some("CURVE"),
        include_str!("../../../shaders/generate/curves.wgsl"),
    ),
];

/// Generate's module for variant `v` before [`preprocess`]: `shared.wgsl`, then the parts of
/// [`PARTS`] its features include.
pub fn unprocessed(v: &GenerateVariant) -> String {
    let defines = v.defines();
    let mut source = format!("{SHARED}\n");
    for (_, feature, part) in PARTS {
        if feature.is_none_or(|f| defines.contains(&f)) {
            source.push_str(part);
            source.push('\n');
        }
    }
    source
}

/// The Generate shader of variant `v`.
pub fn source(v: &GenerateVariant) -> String {
    preprocess(&unprocessed(v), &v.defines())
}

/// The layout entries of `variant`'s bindings, in binding order.
pub fn layout_entries(variant: &GenerateVariant) -> Vec<wgpu::BindGroupLayoutEntry> {
    GenerateBinding::of(variant)
        .into_iter()
        .map(|b| b.layout_entry(variant))
        .collect()
}

/// A binding of Generate (`shaders/generate/`), by what it holds; its number is [`GenerateBinding::number`].
/// [`GenerateBinding::of`] is the one statement of which bindings a variant has: the layout, the
/// bind group and the shader validation test all read it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GenerateBinding {
    /// `StrokeParams` uniform.
    Params,
    /// G-buffer colour (coverage in alpha).
    Color,
    /// G-buffer direction, when the variant reads the direction attachment.
    Direction,
    /// G-buffer depth, when the variant scales strokes by depth.
    Depth,
    /// Kept cells per block (written by `count`).
    BlockCounts,
    /// Exclusive prefix of the block counts (written by Compact).
    BlockOffsets,
    /// The stroke instances.
    Strokes,
    /// Surface anchor: the object's seeds.
    Seeds,
    /// Surface anchor: the object's vertices, read as floats.
    Vertices,
    /// Surface anchor: the object's triangle indices.
    Indices,
    /// Surface anchor: the object's `SurfaceParams` uniform.
    Surface,
    /// `count`'s keep flags, `WORKGROUP_SIZE / 32` words per block, read by `emit`.
    KeepWords,
    /// The stroke instances past the first binding's (`SPLIT_STROKES`): the same buffer
    /// from `StrokeParams::split` strokes on.
    StrokesHigh,
    /// The G-buffer's object ids (frames of several objects).
    ObjectIds,
    /// Each object's `ObjectStyle`, by id - 1 (frames of several objects).
    Styles,
    /// The layer's `LayerParams` (layered frames).
    Layer,
    /// Curve strokes: each stroke's control points, `StrokeParams::curve_points` apiece.
    Curves,
    /// Surface anchor: the dispatch's run table (`[first thread, first seed]` each).
    Runs,
    /// Surface anchor with painted maps (`MAPS`): the map values at each of the object's seeds.
    Maps,
    /// Screen anchor with painted maps (`MAPS`): the G-buffer's painted-maps attachment.
    Painted,
}

impl GenerateBinding {
    /// The bindings of `variant`, in binding order.
    pub fn of(variant: &GenerateVariant) -> Vec<GenerateBinding> {
        use GenerateBinding::*;
        [
            Some(Params),
            Some(Color),
            variant.reads_direction_texture().then_some(Direction),
            variant.reads_depth().then_some(Depth),
            Some(BlockCounts),
            Some(BlockOffsets),
            Some(Strokes),
            variant.surface.map(|_| Seeds),
            variant.surface.map(|_| Vertices),
            variant.surface.map(|_| Indices),
            variant.surface.map(|_| Surface),
            Some(KeepWords),
            variant.split_strokes.then_some(StrokesHigh),
            variant.object_ids.then_some(ObjectIds),
            variant.object_ids.then_some(Styles),
            variant.layers.then_some(Layer),
            variant.curve.then_some(Curves),
            variant.surface.map(|_| Runs),
            (variant.maps && variant.surface.is_some()).then_some(Maps),
            (variant.maps && variant.surface.is_none()).then_some(Painted),
        ]
        .into_iter()
        .flatten()
        .collect()
    }

    /// Its `@binding` number (fixed: a variant leaves gaps).
    pub fn number(self) -> u32 {
        self as u32
    }

    /// Its layout entry in `variant`.
    pub fn layout_entry(self, variant: &GenerateVariant) -> wgpu::BindGroupLayoutEntry {
        let float = TextureSampleType::Float { filterable: false };
        let n = self.number();
        match self {
            Self::Params | Self::Surface | Self::Layer => uniform_entry(n, ShaderStages::COMPUTE),
            Self::Color | Self::Direction | Self::Painted => {
                texture_entry(n, ShaderStages::COMPUTE, float)
            }
            Self::Depth if variant.depth_copy => {
                texture_entry(n, ShaderStages::COMPUTE, TextureSampleType::Uint)
            }
            Self::Depth => texture_entry(n, ShaderStages::COMPUTE, TextureSampleType::Depth),
            Self::BlockCounts
            | Self::Strokes
            | Self::KeepWords
            | Self::StrokesHigh
            | Self::Curves => storage_entry(n, false),
            Self::ObjectIds => texture_entry(n, ShaderStages::COMPUTE, TextureSampleType::Uint),
            Self::BlockOffsets
            | Self::Seeds
            | Self::Vertices
            | Self::Indices
            | Self::Styles
            | Self::Runs
            | Self::Maps => storage_entry(n, true),
        }
    }
}

/// What Generate's bindings are bound to.
pub struct GenerateResources<'a> {
    /// The StrokeParams uniform.
    pub params: &'a wgpu::Buffer,
    /// G-buffer colour.
    pub color: &'a wgpu::TextureView,
    /// G-buffer direction, if written.
    pub direction: Option<&'a wgpu::TextureView>,
    /// G-buffer depth.
    pub depth: &'a wgpu::TextureView,
    /// Its R32Float copy, if written.
    pub depth_copy: Option<&'a wgpu::TextureView>,
    /// Kept candidates per block.
    pub block_counts: &'a wgpu::Buffer,
    /// Prefix of the block counts.
    pub block_offsets: &'a wgpu::Buffer,
    /// The stroke instances.
    pub strokes: &'a wgpu::Buffer,
    /// Bytes of `strokes` in the first binding (the second starts there).
    pub split_bytes: u64,
    /// `count`'s keep flags.
    pub keep_words: &'a wgpu::Buffer,
    /// Surface anchor: the object's seeds, vertices, indices and uniform.
    pub surface: Option<SurfaceResources<'a>>,
    /// The G-buffer's object ids, if written.
    pub object_ids: Option<&'a wgpu::TextureView>,
    /// The G-buffer's painted maps, if written (screen anchor).
    pub painted: Option<&'a wgpu::TextureView>,
    /// Each object's style (frames with object ids).
    pub styles: &'a wgpu::Buffer,
    /// The layer's uniform, in a layered frame.
    pub layer: Option<&'a wgpu::Buffer>,
    /// The curve buffer, with curve strokes.
    pub curves: Option<&'a wgpu::Buffer>,
}

/// One object's buffers for the surface anchor.
#[derive(Clone, Copy)]
pub struct SurfaceResources<'a> {
    /// Its seeds.
    pub seeds: &'a wgpu::Buffer,
    /// Its vertex buffer.
    pub vertices: &'a wgpu::Buffer,
    /// Its index buffer.
    pub indices: &'a wgpu::Buffer,
    /// Its `SurfaceParams`.
    pub params: &'a wgpu::Buffer,
    /// The dispatch's run table.
    pub runs: &'a wgpu::Buffer,
    /// Its painted maps (`MAPS`; any buffer where it has none, as its uniform says).
    pub maps: &'a wgpu::Buffer,
}

/// The `count` and `emit` pipelines of one variant.
pub struct GeneratePass {
    /// Its bind group layout.
    pub layout: wgpu::BindGroupLayout,
    /// The variant it was built for.
    pub variant: GenerateVariant,
    count: wgpu::ComputePipeline,
    emit: wgpu::ComputePipeline,
}

impl Pipelines for GeneratePass {
    type Key = GenerateVariant;
    /// An error where this backend cannot build them (wgpu's GL backend: naga's GLSL output
    /// has no `textureLoad` of a depth texture), naming the backend and what to use instead.
    fn build(r: &Renderer, variant: &GenerateVariant) -> Result<Self> {
        r.gpu.checked("the Generate compute pipelines", || {
            GeneratePass::new(&r.gpu.device, *variant)
        })
    }
}

impl GeneratePass {
    /// Builds the pipelines of `variant`.
    pub fn new(device: &wgpu::Device, variant: GenerateVariant) -> Self {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("painterly.generate"),
            entries: &layout_entries(&variant),
        });
        let module = shader(device, "painterly.generate", &source(&variant));
        Self {
            count: compute_pipeline(
                device,
                "painterly.generate.count",
                &layout,
                &module,
                "count",
            ),
            emit: compute_pipeline(device, "painterly.generate.emit", &layout, &module, "emit"),
            layout,
            variant,
        }
    }

    /// The variant's bind group; errors if it reads a direction the G-buffer did not write.
    pub fn bind_group(
        &self,
        device: &wgpu::Device,
        r: &GenerateResources<'_>,
    ) -> Result<wgpu::BindGroup, &'static str> {
        use wgpu::BindingResource as R;
        let mut entries = Vec::new();
        for b in GenerateBinding::of(&self.variant) {
            let resource =
                match b {
                    GenerateBinding::Params => r.params.as_entire_binding(),
                    GenerateBinding::Color => R::TextureView(r.color),
                    GenerateBinding::Direction => R::TextureView(r.direction.ok_or(
                        "the Generate variant reads a direction the G-buffer does not write",
                    )?),
                    GenerateBinding::Depth if self.variant.depth_copy => {
                        R::TextureView(r.depth_copy.ok_or(
                            "the Generate variant reads a depth copy the G-buffer does not write",
                        )?)
                    }
                    GenerateBinding::Depth => R::TextureView(r.depth),
                    GenerateBinding::BlockCounts => r.block_counts.as_entire_binding(),
                    GenerateBinding::BlockOffsets => r.block_offsets.as_entire_binding(),
                    GenerateBinding::Strokes if self.variant.split_strokes => {
                        R::Buffer(wgpu::BufferBinding {
                            buffer: r.strokes,
                            offset: 0,
                            size: wgpu::BufferSize::new(r.split_bytes),
                        })
                    }
                    GenerateBinding::Strokes => r.strokes.as_entire_binding(),
                    GenerateBinding::StrokesHigh => R::Buffer(wgpu::BufferBinding {
                        buffer: r.strokes,
                        offset: r.split_bytes,
                        size: None,
                    }),
                    GenerateBinding::KeepWords => r.keep_words.as_entire_binding(),
                    GenerateBinding::ObjectIds => R::TextureView(r.object_ids.ok_or(
                        "the Generate variant reads object ids the G-buffer does not write",
                    )?),
                    GenerateBinding::Painted => R::TextureView(r.painted.ok_or(
                        "the Generate variant reads painted maps the G-buffer does not write",
                    )?),
                    GenerateBinding::Styles => r.styles.as_entire_binding(),
                    GenerateBinding::Curves => r
                        .curves
                        .ok_or("the curve Generate needs the curve buffer")?
                        .as_entire_binding(),
                    GenerateBinding::Layer => r
                        .layer
                        .ok_or("the layered Generate needs a layer's uniform")?
                        .as_entire_binding(),
                    GenerateBinding::Seeds
                    | GenerateBinding::Vertices
                    | GenerateBinding::Indices
                    | GenerateBinding::Surface
                    | GenerateBinding::Runs
                    | GenerateBinding::Maps => {
                        let o = r
                            .surface
                            .ok_or("the surface anchor's Generate needs an object's seeds")?;
                        match b {
                            GenerateBinding::Seeds => o.seeds,
                            GenerateBinding::Vertices => o.vertices,
                            GenerateBinding::Indices => o.indices,
                            GenerateBinding::Runs => o.runs,
                            GenerateBinding::Maps => o.maps,
                            _ => o.params,
                        }
                        .as_entire_binding()
                    }
                };
            entries.push(wgpu::BindGroupEntry {
                binding: b.number(),
                resource,
            });
        }
        Ok(device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("painterly.generate"),
            layout: &self.layout,
            entries: &entries,
        }))
    }

    fn dispatch(
        encoder: &mut wgpu::CommandEncoder,
        label: &str,
        pipeline: &wgpu::ComputePipeline,
        bind_group: &wgpu::BindGroup,
        groups: [u32; 2],
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some(label),
            timestamp_writes: timestamps,
        });
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, bind_group, &[]);
        pass.dispatch_workgroups(groups[0], groups[1], 1);
    }

    /// Records `count`.
    pub fn encode_count(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        bind_group: &wgpu::BindGroup,
        groups: [u32; 2],
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        Self::dispatch(
            encoder,
            "painterly.generate.count",
            &self.count,
            bind_group,
            groups,
            timestamps,
        );
    }

    /// Records `emit`.
    pub fn encode_emit(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        bind_group: &wgpu::BindGroup,
        groups: [u32; 2],
        timestamps: Option<wgpu::ComputePassTimestampWrites<'_>>,
    ) {
        Self::dispatch(
            encoder,
            "painterly.generate.emit",
            &self.emit,
            bind_group,
            groups,
            timestamps,
        );
    }
}

/// Generate's two nodes of the frame: `count` binds every dispatch (one, one per layer, or
/// one per (layer, object) with the surface anchor) and records `count` over each; `emit`
/// records `emit` over the same dispatches, after Compact.
pub(crate) struct Node(Stage);

#[derive(Clone, Copy, PartialEq, Eq)]
enum Stage {
    Count,
    Emit,
}

impl Node {
    /// The count node.
    pub(crate) const COUNT: Node = Node(Stage::Count);
    /// The emit node.
    pub(crate) const EMIT: Node = Node(Stage::Emit);
}

impl PassNode for Node {
    fn name(&self) -> &'static str {
        self.timers()[0]
    }
    fn file(&self) -> &'static str {
        file!()
    }
    fn when(&self) -> &'static str {
        "the compute pipeline"
    }
    fn runs(&self, shape: &FrameShape) -> bool {
        !shape.vertex
    }
    fn timers(&self) -> &'static [&'static str] {
        match self.0 {
            Stage::Count => &[COUNT],
            Stage::Emit => &[EMIT],
        }
    }
    fn plan(&self, p: &PlanContext<'_>) -> Vec<PassPlan> {
        let Some(rows) = plan_rows(p) else {
            return Vec::new();
        };
        let (reads, writes) = match self.0 {
            Stage::Count => (rows.count_reads, vec![p.blocks.clone(), p.keep.clone()]),
            Stage::Emit => {
                let mut writes = vec![p.strokes.clone()];
                if p.layout.curve_points > 0 {
                    writes.push(buffer(
                        "curves",
                        format!(
                            "{} points and the step count (8 B each) per stroke",
                            p.layout.curve_points
                        ),
                        p.layout.curve_buffer_bytes(),
                    ));
                }
                (rows.emit_reads, writes)
            }
        };
        vec![PassPlan {
            name: self.name(),
            kind: rows.kind,
            reads,
            writes,
        }]
    }
    fn prepare(&self, ctx: &FrameContext<'_>) -> Result<()> {
        // A backend that cannot build Generate (wgpu's GL: no depth textureLoad in compute)
        // fails here, before the frame records anything.
        ctx.r
            .pipelines::<GeneratePass>(ctx.generate_variant()?)
            .map(drop)
    }
    fn encode(&self, ctx: &mut FrameContext<'_>) -> Result<()> {
        let pass: Arc<GeneratePass> = ctx.r.pipelines(ctx.generate_variant()?)?;
        if self.0 == Stage::Count {
            let mut bindings = ctx.res.own.take::<GenerateBindings>().unwrap_or_default();
            let dispatches = if pass.variant.surface.is_some() {
                surface::dispatches(ctx, &pass, &mut bindings)
            } else if pass.variant.layers {
                layer_dispatches(ctx, &pass, &mut bindings)
            } else {
                bindings
                    .generate_bind_group(&ctx.r.gpu.device, &pass, ctx.res)
                    .map(|bg| vec![(bg.clone(), ctx.res.key.layout.generate_groups)])
                    .map_err(anyhow::Error::msg)
            };
            ctx.res.own.put(bindings);
            ctx.scratch.put(Dispatches(dispatches?));
        }
        let Dispatches(dispatches) = ctx
            .scratch
            .get()
            .ok_or_else(|| anyhow::anyhow!("Generate's emit before its count"))?;
        // One timestamp pair per pass name over several dispatches: the first carries it.
        let (timer, name) = (ctx.timer, self.name());
        for (k, (bg, g)) in dispatches.iter().enumerate() {
            let ts = timer.filter(|_| k == 0).map(|t| t.compute(name));
            match self.0 {
                Stage::Count => pass.encode_count(ctx.encoder, bg, *g, ts),
                Stage::Emit => pass.encode_emit(ctx.encoder, bg, *g, ts),
            }
        }
        Ok(())
    }
    fn shaders(&self) -> Vec<ShaderCheck> {
        if self.0 == Stage::Emit {
            // The count node checks the module both stages share.
            return Vec::new();
        }
        GenerateVariant::every()
            .into_iter()
            .map(|v| ShaderCheck {
                name: format!("generate {:?}", v.defines()),
                source: source(&v),
                groups: vec![(0, layout_entries(&v))],
            })
            .collect()
    }
}

/// Generate's dispatches this frame (bind group, workgroups), bound by the count node and read
/// by the emit node and the benchmark's passes.
pub(crate) struct Dispatches(pub Vec<(wgpu::BindGroup, [u32; 2])>);

/// A layered frame: one dispatch per layer (stroke order is layer order, coarse first, then
/// cell order), each with its layer's uniform.
fn layer_dispatches(
    ctx: &mut FrameContext<'_>,
    pass: &GeneratePass,
    bindings: &mut GenerateBindings,
) -> Result<Vec<(wgpu::BindGroup, [u32; 2])>> {
    let (s, layout, gpu) = (ctx.frame.settings, ctx.res.key.layout, &ctx.r.gpu);
    let mut groups = Vec::with_capacity(layout.layer_count as usize);
    for k in 0..layout.layer_count as usize {
        let params = layout.layer_params(k, s.layer_threshold);
        let (bg, written) = bindings
            .layer_bind_group(&gpu.device, &gpu.queue, pass, ctx.res, k, params)
            .map_err(anyhow::Error::msg)?;
        ctx.r.count_uniform_bytes(written);
        groups.push((bg, layout.layer_groups(k, &gpu.limits)));
        ctx.layers.push(params);
    }
    Ok(groups)
}

/// Generate's rows in the plan: the dispatch in words, and what `count` and `emit` read.
struct PlanRows {
    kind: String,
    count_reads: Vec<Resource>,
    emit_reads: Vec<Resource>,
}

fn plan_rows(p: &PlanContext<'_>) -> Option<PlanRows> {
    let (v, layout, mesh) = (p.generate?, p.layout, p.mesh);
    let mut count_reads = vec![p.params.clone(), p.color.clone()];
    let mut emit_reads = vec![p.params.clone(), p.color.clone()];
    if let Some(ids) = p.object_ids.as_ref().filter(|_| v.object_ids) {
        count_reads.push(ids.clone());
        emit_reads.push(ids.clone());
        emit_reads.push(p.styles.clone());
    }
    if v.reads_direction_texture() {
        emit_reads.extend(p.direction.clone());
    }
    if v.reads_depth() {
        emit_reads.push(p.depth.clone());
    }
    if let Some(m) = p.painted.as_ref().filter(|_| v.maps && v.surface.is_none()) {
        count_reads.push(m.clone());
        emit_reads.push(m.clone());
    }
    let kind = if v.surface.is_some() {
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
                (mesh.vertices.len() * size_of::<crate::frame::types::Vertex>()) as u64,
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
            p.depth.clone(),
        ];
        count_reads.extend(surface.iter().cloned());
        emit_reads.extend(surface.into_iter().take(5));
        if v.maps {
            let maps = buffer(
                "mesh.seed_maps",
                "[f32; 4] (16 B) a seed, where a style painted maps (its vertices' and its textures')",
                seeds * 16,
            );
            count_reads.push(maps.clone());
            emit_reads.push(maps);
        }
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
        let groups = layout.generate_groups;
        format!("compute, {} x {} workgroups of 256", groups[0], groups[1])
    };
    emit_reads.push(p.offsets.clone());
    emit_reads.push(p.keep.clone());
    Some(PlanRows {
        kind,
        count_reads,
        emit_reads,
    })
}
