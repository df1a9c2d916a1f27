//! The one place that computes grid sizes, buffer sizes, capacities and dispatch counts, so the
//! uniform, the buffers and the dispatches cannot disagree.

use crate::frame::types::{
    LayerParams, ObjectStyle, ShadowUniforms, Stroke, StrokeParams, SurfaceParams, WORKGROUP_SIZE,
};
pub use crate::pod::DepthRange;
use crate::settings::effects::GenerateVariant;

/// The shadow map's side in texels (the `shadows` effect): 2048² Depth32Float, 16 MiB.
pub const SHADOW_MAP_SIZE: u32 = 2048;

/// The Cryptomatte pass's samples per pixel side for a `width` x `height` frame that asks for
/// `asked` (0: no pass): as asked, within the device's `max_side` a target side (at least 1).
pub fn crypto_per_side(asked: u32, width: u32, height: u32, max_side: u32) -> u32 {
    let fits = max_side / width.max(height).max(1);
    asked.min(fits).max(u32::from(asked > 0))
}

/// The shadow uniform of a frame whose objects lie in the world box `min`..`max`, lit from
/// `towards_light` (world space, towards the light): an orthographic view along the light
/// that holds the box's bounding sphere, its depth over the sphere's diameter. The bias is
/// three texels of depth: acne is left only where a surface grazes the light, where lit and
/// shadowed tones nearly agree (the G-buffer scales the shadow by the surface's facing).
/// An empty or non-finite box, or a zero light, falls back to the unit sphere and +z.
pub fn shadow_uniforms(
    min: glam::Vec3,
    max: glam::Vec3,
    towards_light: glam::Vec3,
) -> ShadowUniforms {
    use glam::{Mat4, Vec3};
    let (mut c, mut r) = (0.5 * (min + max), 0.5 * (max - min).length());
    if !(c.is_finite() && r.is_finite() && r > 0.0) {
        (c, r) = (Vec3::ZERO, 1.0);
    }
    let l = towards_light.try_normalize().unwrap_or(Vec3::Z);
    let up = if l.y.abs() < 0.99 { Vec3::Y } else { Vec3::Z };
    let view = Mat4::look_at_rh(c + l * (2.0 * r), c, up);
    let proj = Mat4::orthographic_rh(-r, r, -r, r, r, 3.0 * r);
    ShadowUniforms {
        light_view_proj: (proj * view).to_cols_array_2d(),
        bias: 3.0 / SHADOW_MAP_SIZE as f32,
        texel: 1.0 / SHADOW_MAP_SIZE as f32,
        _pad: [0.0; 2],
    }
}

/// Errors in the size of a frame.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum LayoutError {
    #[error("image size {width}x{height} is impossible: --width and --height must be at least 1")]
    /// Nothing to draw or read.
    Empty {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
    },
    #[error(
        "image size {width}x{height} exceeds this GPU's maximum texture size of {max} pixels per side; choose a smaller --width/--height"
    )]
    /// Past the device's limit.
    TooLarge {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
        /// The device's limit.
        max: u32,
    },
    /// The grid cell is zero pixels.
    #[error("--cell must be at least 1 pixel (got {0})")]
    Cell(u32),
    /// More grid cells than 32-bit stroke ids.
    #[error("{0} grid cells exceed the 2^32 stroke ids; choose a larger --cell")]
    TooManyCells(u64),
    /// A buffer the surface anchor's Generate binds is larger than one storage binding.
    #[error(
        "the surface anchor binds {what} of {bytes} bytes, past this GPU's storage binding limit of {max} bytes; {hint}"
    )]
    BindingTooLarge {
        /// The buffer.
        what: &'static str,
        /// Its size.
        bytes: u64,
        /// The device's limit.
        max: u64,
        /// What to do.
        hint: String,
    },
}

/// The device limits the layout depends on.
#[derive(Clone, Copy, Debug)]
pub struct DeviceLimits {
    /// Largest texture side.
    pub max_texture_dimension_2d: u32,
    /// Largest storage buffer binding, bytes.
    pub max_storage_buffer_binding_size: u64,
    /// Largest buffer, bytes.
    pub max_buffer_size: u64,
    /// Largest dispatch per dimension, workgroups.
    pub max_compute_workgroups_per_dimension: u32,
    /// Alignment of a storage binding's offset, bytes.
    pub min_storage_buffer_offset_alignment: u32,
}

impl DeviceLimits {
    /// The limits painterly reads from a device's `wgpu::Limits`.
    pub fn from_wgpu(limits: &wgpu::Limits) -> Self {
        Self {
            max_texture_dimension_2d: limits.max_texture_dimension_2d,
            max_storage_buffer_binding_size: limits.max_storage_buffer_binding_size,
            max_buffer_size: limits.max_buffer_size,
            max_compute_workgroups_per_dimension: limits.max_compute_workgroups_per_dimension,
            min_storage_buffer_offset_alignment: limits.min_storage_buffer_offset_alignment,
        }
    }
}

/// Most coarse-to-fine layers a frame paints (`strokes.layers`).
pub const MAX_LAYERS: usize = crate::settings::params::MAX_LAYERS as usize;

/// One layer's grid in a layered frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LayerGrid {
    /// Cell edge in pixels.
    pub cell: u32,
    /// Columns.
    pub grid_w: u32,
    /// Rows.
    pub grid_h: u32,
    /// Cells.
    pub candidates: u32,
    /// First block in the frame's block buffers.
    pub block_base: u32,
    /// Blocks.
    pub num_blocks: u32,
    /// First stroke id.
    pub id_base: u32,
    /// Stroke size over the coarsest layer's.
    pub length_scale: f32,
    /// The colour mip at this layer's stroke scale.
    pub level: u32,
}

/// Storage bindings the stroke buffer may be written through (one buffer, consecutive
/// ranges): at 32 bytes a stroke and a 128 MiB binding limit, 8,388,608 strokes.
pub const STROKE_BINDINGS: u64 = 2;

/// Sizes and counts of one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameLayout {
    /// Frame width in pixels.
    pub width: u32,
    /// Frame height in pixels.
    pub height: u32,
    /// Grid cell edge in pixels.
    pub cell: u32,
    /// Grid columns.
    pub grid_w: u32,
    /// Grid rows.
    pub grid_h: u32,
    /// Grid cells: one Generate invocation and at most one stroke each.
    pub candidates: u32,
    /// Blocks of `WORKGROUP_SIZE` cells; one workgroup each.
    pub num_blocks: u32,
    /// Workgroups of the Generate dispatches, folded into 2D to respect the per-dimension limit.
    pub generate_groups: [u32; 2],
    /// Strokes the instance buffer holds.
    pub capacity: u32,
    /// Strokes in the buffer's first storage binding: `capacity`, or where one binding cannot
    /// hold them all, as many as it can, the rest in a second binding of the same buffer.
    pub split: u32,
    /// Coarse-to-fine layers (1: today's single grid, `layers[0]` unused).
    pub layer_count: u32,
    /// Each layer's grid, coarsest first (the first `layer_count`).
    pub layers: [LayerGrid; MAX_LAYERS],
    /// Mip levels of the G-buffer colour (1: none past the full size; more with layers).
    pub color_mips: u32,
    /// Curve strokes: control points per stroke in the curve buffer (0: dabs).
    pub curve_points: u32,
}

impl FrameLayout {
    /// `max_strokes` caps the capacity below what the device allows (`None`: the device's limit).
    pub fn new(
        width: u32,
        height: u32,
        cell: u32,
        max_strokes: Option<u32>,
        limits: &DeviceLimits,
    ) -> Result<Self, LayoutError> {
        if width == 0 || height == 0 {
            return Err(LayoutError::Empty { width, height });
        }
        let max = limits.max_texture_dimension_2d;
        if width > max || height > max {
            return Err(LayoutError::TooLarge { width, height, max });
        }
        if cell == 0 {
            return Err(LayoutError::Cell(cell));
        }
        let grid_w = width.div_ceil(cell);
        let grid_h = height.div_ceil(cell);
        // Stroke ids are u32: a grid with more cells than that is refused, never wrapped.
        let cells = grid_w as u64 * grid_h as u64;
        let candidates = u32::try_from(cells).map_err(|_| LayoutError::TooManyCells(cells))?;
        let num_blocks = candidates.div_ceil(WORKGROUP_SIZE);
        let max_x = limits.max_compute_workgroups_per_dimension.max(1);
        let generate_groups = [num_blocks.min(max_x), num_blocks.div_ceil(max_x)];

        let (capacity, split) = Self::capacity(candidates, max_strokes, limits);
        Ok(Self {
            width,
            height,
            cell,
            grid_w,
            grid_h,
            candidates,
            num_blocks,
            generate_groups,
            capacity,
            split,
            layer_count: 1,
            layers: [LayerGrid::default(); MAX_LAYERS],
            color_mips: 1,
            curve_points: 0,
        })
    }

    /// The same layout with curve strokes of `segments` segments (0: dabs): their control
    /// points and step counts in one storage binding, the capacity lowered to what it holds.
    pub fn with_curves(mut self, segments: u32, limits: &DeviceLimits) -> Self {
        if segments == 0 {
            return self;
        }
        self.curve_points = segments + 1;
        let per_stroke = (self.curve_points as u64 + 1) * 8;
        let most = (limits.max_storage_buffer_binding_size / per_stroke).max(1) as u32;
        self.capacity = self.capacity.min(most);
        self.split = self.split.min(self.capacity);
        self
    }

    /// The sizes of a frame of `s`: the vertex pipeline's grid; the compute pipeline's
    /// layers, over the grid or (`seed_counts`, the surface anchor) each object's seeds; and
    /// the curve buffer of curve strokes. The one call every frame's layout is made by.
    pub fn of_settings(
        s: &crate::settings::RenderSettings,
        seed_counts: Option<&[u32]>,
        limits: &DeviceLimits,
    ) -> Result<Self, LayoutError> {
        if s.pipeline == crate::settings::Pipeline::Vertex {
            return Self::new(s.width, s.height, s.cell, s.max_strokes, limits);
        }
        let (w, h, cell, most) = (s.width, s.height, s.cell, s.max_strokes);
        let (layers, scale, len) = (s.layers, s.layer_scale, s.style.length);
        let l = match seed_counts {
            Some(c) => Self::surface_layered(w, h, cell, c, layers, scale, len, most, limits)?,
            None => Self::layered(w, h, cell, layers, scale, len, most, limits)?,
        };
        Ok(l.with_curves(Self::curve_segments(s), limits))
    }

    /// Segments of a curve stroke of `s` (0: dabs, and the vertex pipeline, which draws its
    /// own quads).
    pub fn curve_segments(s: &crate::settings::RenderSettings) -> u32 {
        use crate::settings::{Pipeline, StrokeShape};
        if s.shape == StrokeShape::Curve && s.pipeline != Pipeline::Vertex {
            s.max_segments
        } else {
            0
        }
    }

    /// Bytes of the curve buffer (never zero): every stroke's `curve_points` control points
    /// (`[f32; 2]` each), then from [`Self::curve_steps_at`] every stroke's count of real
    /// steps (`[f32; 2]`, the count in x: the ribbon's arc length, without summing it).
    pub fn curve_buffer_bytes(&self) -> u64 {
        match self.curve_points {
            0 => 8,
            n => self.capacity as u64 * (n as u64 + 1) * 8,
        }
    }

    /// Where the step counts start in the curve buffer, in its `[f32; 2]` elements.
    pub fn curve_steps_at(&self) -> u32 {
        self.capacity * self.curve_points
    }

    /// The frame uniform's `curve`: control points per stroke (0: dabs) and
    /// [`Self::curve_steps_at`].
    pub fn curve_uniform(&self) -> [u32; 4] {
        [self.curve_points, self.curve_steps_at(), 0, 0]
    }

    /// Vertices of one stroke's strip: a dab's quad, or a curve's ribbon.
    pub fn strip_vertices(&self) -> u32 {
        if self.curve_points == 0 {
            4
        } else {
            2 * self.curve_points
        }
    }

    /// The colour mip whose texels are about a stroke's size: a stroke `length_px` long is
    /// compared at level round(log2(length_px)) - 1 (its half length), clamped to the chain.
    pub fn stroke_level(length_px: f32, mips: u32) -> u32 {
        let level = length_px.max(1.0).log2().round() as i64 - 1;
        level.clamp(0, mips as i64 - 1) as u32
    }

    /// A layered frame's coarsest stroke length in pixels and the colour mips it needs (up to
    /// that stroke's level).
    fn layer_mips(width: u32, height: u32, cell: u32, length_cells: f32) -> (f32, u32) {
        let full = Self::full_mips(width, height);
        let coarsest = length_cells * cell as f32;
        (coarsest, (Self::stroke_level(coarsest, full) + 1).min(full))
    }

    /// Layer `k`'s cell edge, stroke size over the coarsest layer's, and colour mip level.
    fn layer_scale(k: usize, scale: f32, cell: u32, coarsest: f32, mips: u32) -> (u32, f32, u32) {
        let length_scale = scale.powi(k as i32);
        let c = ((cell as f32 * length_scale).round() as u32).max(1);
        (
            c,
            length_scale,
            Self::stroke_level(coarsest * length_scale, mips),
        )
    }

    /// Full mip chain length of a `width` x `height` texture.
    pub fn full_mips(width: u32, height: u32) -> u32 {
        32 - width.max(height).max(1).leading_zeros()
    }

    /// The layout of a screen-anchor frame of `layers` coarse-to-fine layers (1: the same as
    /// [`FrameLayout::new`]): layer `l` has strokes `scale^l` the size of the first layer's
    /// (`length_cells` cells of `cell` pixels long) on a grid of cells `scale^l` as wide (at
    /// least 1 pixel), its cells' blocks after the coarser layers'; the G-buffer colour gets
    /// the mips up to the coarsest layer's stroke scale.
    #[allow(clippy::too_many_arguments)] // reason: the one place these values meet
    pub fn layered(
        width: u32,
        height: u32,
        cell: u32,
        layers: u32,
        scale: f32,
        length_cells: f32,
        max_strokes: Option<u32>,
        limits: &DeviceLimits,
    ) -> Result<Self, LayoutError> {
        let mut l = Self::new(width, height, cell, max_strokes, limits)?;
        if layers <= 1 {
            return Ok(l);
        }
        let layers = (layers as usize).min(MAX_LAYERS);
        let (coarsest, mips) = Self::layer_mips(width, height, cell, length_cells);
        let (mut candidates, mut blocks) = (0u64, 0u32);
        for k in 0..layers {
            let (c, length_scale, level) = Self::layer_scale(k, scale, cell, coarsest, mips);
            let (gw, gh) = (width.div_ceil(c), height.div_ceil(c));
            let n = gw as u64 * gh as u64;
            let id_base =
                u32::try_from(candidates).map_err(|_| LayoutError::TooManyCells(candidates))?;
            let n32 = u32::try_from(n).map_err(|_| LayoutError::TooManyCells(n))?;
            l.layers[k] = LayerGrid {
                cell: c,
                grid_w: gw,
                grid_h: gh,
                candidates: n32,
                block_base: blocks,
                num_blocks: n32.div_ceil(WORKGROUP_SIZE),
                id_base,
                length_scale,
                level,
            };
            candidates += n;
            blocks += n32.div_ceil(WORKGROUP_SIZE);
        }
        l.layer_count = layers as u32;
        l.candidates =
            u32::try_from(candidates).map_err(|_| LayoutError::TooManyCells(candidates))?;
        l.num_blocks = blocks;
        l.color_mips = mips;
        (l.capacity, l.split) = Self::capacity(l.candidates, max_strokes, limits);
        Ok(l)
    }

    /// Layer `k`'s cell edge (the frame's cell without layers).
    pub fn layer_cell(&self, k: usize) -> u32 {
        if self.layered_frame() {
            self.layers[k].cell
        } else {
            self.cell
        }
    }

    /// Whether the frame paints more than one layer.
    pub fn layered_frame(&self) -> bool {
        self.layer_count > 1
    }

    /// Layer `k`'s uniform, its detail test at `threshold` (none for the coarsest layer).
    pub fn layer_params(&self, k: usize, threshold: f32) -> LayerParams {
        let g = &self.layers[k];
        LayerParams {
            grid_w: g.grid_w,
            grid_h: g.grid_h,
            cell: g.cell,
            candidates: g.candidates,
            block_base: g.block_base,
            num_blocks: g.num_blocks,
            id_base: g.id_base,
            index: k as u32,
            fine_level: g.level,
            coarse_level: if k == 0 {
                g.level
            } else {
                self.layers[k - 1].level
            },
            threshold,
            length_scale: g.length_scale,
        }
    }

    /// The workgroups of layer `k`'s Generate dispatches (folded into 2D like the grid's).
    pub fn layer_groups(&self, k: usize, limits: &DeviceLimits) -> [u32; 2] {
        let n = self.layers[k].num_blocks;
        let max_x = limits.max_compute_workgroups_per_dimension.max(1);
        [n.min(max_x), n.div_ceil(max_x)]
    }

    /// The layout of a surface-anchored frame: one candidate per seed of each object
    /// (`seed_counts`, in object order), their blocks back to back.
    pub fn surface(
        width: u32,
        height: u32,
        cell: u32,
        seed_counts: &[u32],
        max_strokes: Option<u32>,
        limits: &DeviceLimits,
    ) -> Result<Self, LayoutError> {
        let mut l = Self::new(width, height, cell, max_strokes, limits)?;
        let seeds: u64 = seed_counts.iter().map(|&n| n as u64).sum();
        l.candidates = u32::try_from(seeds).map_err(|_| LayoutError::TooManyCells(seeds))?;
        l.num_blocks = seed_counts.iter().map(|n| n.div_ceil(WORKGROUP_SIZE)).sum();
        l.generate_groups = [0, 0];
        (l.capacity, l.split) = Self::capacity(l.candidates, max_strokes, limits);
        Ok(l)
    }

    /// The layout of a surface-anchored frame of `layers` coarse-to-fine layers (1: the same as
    /// [`FrameLayout::surface`]): every layer dispatches every object's seeds again, at its own
    /// density (cells `scale^k` as wide) and stroke size; layer `k`'s blocks and ids come after
    /// the coarser layers' (each layer `sum of seeds` ids long), so every layer's strokes are
    /// distinct and ordered coarse first.
    #[allow(clippy::too_many_arguments)] // reason: the one place these values meet
    pub fn surface_layered(
        width: u32,
        height: u32,
        cell: u32,
        seed_counts: &[u32],
        layers: u32,
        scale: f32,
        length_cells: f32,
        max_strokes: Option<u32>,
        limits: &DeviceLimits,
    ) -> Result<Self, LayoutError> {
        let mut l = Self::surface(width, height, cell, seed_counts, max_strokes, limits)?;
        if layers <= 1 {
            return Ok(l);
        }
        let layers = (layers as usize).min(MAX_LAYERS);
        let (coarsest, mips) = Self::layer_mips(width, height, cell, length_cells);
        let (seeds, blocks) = (l.candidates as u64, l.num_blocks);
        for k in 0..layers {
            let (c, length_scale, level) = Self::layer_scale(k, scale, cell, coarsest, mips);
            let id_base = seeds * k as u64;
            l.layers[k] = LayerGrid {
                cell: c,
                grid_w: 0,
                grid_h: 0,
                candidates: l.candidates,
                block_base: blocks * k as u32,
                num_blocks: blocks,
                id_base: u32::try_from(id_base).map_err(|_| LayoutError::TooManyCells(id_base))?,
                length_scale,
                level,
            };
        }
        let total = seeds * layers as u64;
        l.layer_count = layers as u32;
        l.candidates = u32::try_from(total).map_err(|_| LayoutError::TooManyCells(total))?;
        l.num_blocks = blocks * layers as u32;
        l.color_mips = mips;
        (l.capacity, l.split) = Self::capacity(l.candidates, max_strokes, limits);
        Ok(l)
    }

    /// The stroke buffer's capacity for `candidates` and the strokes of its first binding:
    /// at most [`STROKE_BINDINGS`] bindings' worth, within the device's buffer size.
    fn capacity(candidates: u32, max_strokes: Option<u32>, limits: &DeviceLimits) -> (u32, u32) {
        let stroke = size_of::<Stroke>() as u64;
        // A binding's size is a whole number of strokes, and the second binding's offset
        // (the first's size) a multiple of the storage offset alignment.
        let align = limits.min_storage_buffer_offset_alignment.max(1) as u64;
        let per_binding =
            limits.max_storage_buffer_binding_size / stroke * stroke / align * align / stroke;
        let device = (per_binding * STROKE_BINDINGS)
            .min(limits.max_buffer_size / stroke)
            .min(u32::MAX as u64) as u32;
        let capacity = candidates
            .min(device)
            .min(max_strokes.unwrap_or(u32::MAX))
            .max(1);
        (capacity, capacity.min(per_binding.max(1) as u32))
    }

    /// Checks that the buffers the surface anchor's Generate binds for one object (its
    /// `seeds` records, its vertex and index buffers of the given sizes) each fit one storage
    /// binding of the device.
    pub fn check_surface_bindings(
        seeds: u32,
        vertex_bytes: u64,
        index_bytes: u64,
        limits: &DeviceLimits,
    ) -> Result<(), LayoutError> {
        let max = limits.max_storage_buffer_binding_size;
        let seed_bytes = seeds as u64 * size_of::<crate::scene::mesh::seeds::Seed>() as u64;
        let per_seed = size_of::<crate::scene::mesh::seeds::Seed>() as u64;
        for (what, bytes, hint) in [
            (
                "the seeds",
                seed_bytes,
                format!("use at most --seeds {}", max / per_seed),
            ),
            (
                "the vertices",
                vertex_bytes,
                "simplify the mesh, or use --anchor screen".to_string(),
            ),
            (
                "the triangle indices",
                index_bytes,
                "simplify the mesh, or use --anchor screen".to_string(),
            ),
        ] {
            if bytes > max {
                return Err(LayoutError::BindingTooLarge {
                    what,
                    bytes,
                    max,
                    hint,
                });
            }
        }
        Ok(())
    }

    /// Whether the stroke buffer needs its second binding.
    pub fn split_strokes(&self) -> bool {
        self.split < self.capacity
    }

    /// Each object's uniform for the surface anchor's Generate: where its blocks and ids
    /// start (from every object's full seed count, so they do not move between frames), how
    /// many of its seeds the view's runs dispatch (`runs`, from [`crate::frame::cull::runs`]),
    /// its seed density and the view's target density (`density`: seeds per unit area, and
    /// the style's `strokes.density`, which scales the target); `mvp` is object to clip.
    #[allow(clippy::too_many_arguments)] // reason: the one place these values meet
    pub fn surface_params(
        &self,
        seed_counts: &[u32],
        layer: usize,
        object: usize,
        mvp: glam::Mat4,
        runs: &crate::frame::cull::Runs,
        (density, style_density): (f64, f32),
        fade_band: f32,
        depth_tolerance: f32,
    ) -> SurfaceParams {
        let before = &seed_counts[..object];
        // A run never goes past its cluster, so the runs hold at most the object's seeds.
        let dispatched = runs.threads.min(seed_counts[object]);
        // A layered frame's layer `layer`: its own blocks, ids and density.
        let (block_base, id_base, cell) = if self.layered_frame() {
            let g = &self.layers[layer];
            (g.block_base, g.id_base, g.cell)
        } else {
            (0, 0, self.cell)
        };
        SurfaceParams {
            mvp: mvp.to_cols_array_2d(),
            seed_count: dispatched,
            block_base: block_base
                + before
                    .iter()
                    .map(|n| n.div_ceil(WORKGROUP_SIZE))
                    .sum::<u32>(),
            id_base: id_base + before.iter().sum::<u32>(),
            num_blocks: dispatched.div_ceil(WORKGROUP_SIZE),
            density: density as f32,
            inv_cell_sq: style_density / (cell as f32 * cell as f32),
            fade_band,
            depth_tolerance,
            object: object as u32 + 1,
            run_count: runs.runs.len() as u32,
            edge_scale: (0.5 * density.log2()).round().exp2() as f32,
            maps: 0,
        }
    }

    /// Bytes of one dispatch's run table ([`crate::frame::cull::Runs::table`]) for an object
    /// of `seeds` seeds in `clusters` clusters (never zero): a run per cluster and rank band at
    /// most and a span per workgroup, 8 bytes each.
    pub fn run_buffer_bytes(clusters: usize, seeds: u32) -> u64 {
        let runs = clusters * crate::scene::mesh::seeds::RANK_BANDS;
        (runs + seeds.div_ceil(WORKGROUP_SIZE) as usize).max(1) as u64 * 8
    }

    /// The workgroups of one object's Generate dispatches (folded into 2D like the grid's).
    pub fn object_groups(p: &SurfaceParams, limits: &DeviceLimits) -> [u32; 2] {
        let max_x = limits.max_compute_workgroups_per_dimension.max(1);
        [p.num_blocks.min(max_x), p.num_blocks.div_ceil(max_x)]
    }

    /// Bytes of the stroke instance buffer (never zero).
    pub fn stroke_buffer_bytes(&self) -> u64 {
        self.capacity as u64 * size_of::<Stroke>() as u64
    }

    /// Bytes of Generate's keep flags: one bit per candidate, `WORKGROUP_SIZE / 32` words per
    /// block (never zero).
    pub fn keep_buffer_bytes(&self) -> u64 {
        self.block_buffer_bytes() * (WORKGROUP_SIZE / 32) as u64
    }

    /// Bytes of each per-block buffer (counts, offsets; never zero).
    pub fn block_buffer_bytes(&self) -> u64 {
        self.num_blocks.max(1) as u64 * 4
    }

    /// The Generate variant of a frame of `s` with this layout: the settings' variant, with a
    /// second stroke binding where the capacity needs one, layers and curves as the layout
    /// sizes them. (The variant is derived here, in frame/, so that settings/ needs no layout.)
    pub fn generate_variant(&self, s: &crate::settings::RenderSettings) -> GenerateVariant {
        GenerateVariant {
            split_strokes: self.split_strokes(),
            layers: self.layered_frame(),
            curve: self.curve_points > 0,
            ..GenerateVariant::of_settings(s)
        }
    }

    /// The uniform of Generate and Compact, with the sizes filled in from this layout.
    pub fn stroke_params(
        &self,
        style: &crate::settings::StrokeStyle,
        accuracy: &crate::settings::effects::Accuracy,
        seed: u32,
        depth: &DepthRange,
    ) -> StrokeParams {
        StrokeParams {
            width: self.width,
            height: self.height,
            grid_w: self.grid_w,
            grid_h: self.grid_h,
            cell: self.cell,
            candidates: self.candidates,
            capacity: self.capacity,
            split: self.split,
            seed,
            num_blocks: self.num_blocks,
            tensor_radius: accuracy.tensor_radius,
            color_samples: accuracy.color_samples.max(1),
            style: ObjectStyle::of(style, self.cell),
            depth_gamma: style.depth_gamma,
            depth_ref: depth.reference,
            scale_min: style.depth_scale_min,
            scale_max: style.depth_scale_max,
            near: depth.near,
            far: depth.far,
            strip_vertices: self.strip_vertices(),
            curve_points: self.curve_points,
            ..Default::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> DeviceLimits {
        DeviceLimits {
            max_texture_dimension_2d: 8192,
            max_storage_buffer_binding_size: 128 << 20,
            max_buffer_size: 256 << 20,
            max_compute_workgroups_per_dimension: 65535,
            min_storage_buffer_offset_alignment: 256,
        }
    }

    #[test]
    fn grid_covers_the_image() {
        let l = FrameLayout::new(1280, 720, 7, None, &limits()).unwrap();
        assert_eq!((l.grid_w, l.grid_h), (183, 103));
        assert!(l.grid_w * l.cell >= 1280 && (l.grid_w - 1) * l.cell < 1280);
        assert_eq!(l.candidates, 183 * 103);
        assert_eq!(l.num_blocks, (183 * 103u32).div_ceil(256));
        assert_eq!(l.capacity, l.candidates);
    }

    #[test]
    fn capacity_follows_the_binding_limit() {
        // 8192^2 cells of 1 px = 67 M candidates; 128 MiB / 32 B = 4,194,304 strokes a
        // binding, two bindings, within the 256 MiB buffer.
        let l = FrameLayout::new(8192, 8192, 1, None, &limits()).unwrap();
        assert_eq!((l.capacity, l.split), (8_388_608, 4_194_304));
        assert!(l.split_strokes());
        assert_eq!(l.stroke_buffer_bytes(), 256 << 20);
        // A 4K frame at one stroke per pixel fits: 8,294,400 strokes.
        let k4 = FrameLayout::new(3840, 2160, 1, None, &limits()).unwrap();
        assert_eq!((k4.capacity, k4.split), (8_294_400, 4_194_304));
        // The buffer size caps it too: a 160 MiB buffer holds 5,242,880.
        let small = DeviceLimits {
            max_buffer_size: 160 << 20,
            ..limits()
        };
        let l = FrameLayout::new(8192, 8192, 1, None, &small).unwrap();
        assert_eq!((l.capacity, l.split), (5_242_880, 4_194_304));
        // What one binding holds needs no second one.
        let one = FrameLayout::new(1920, 1080, 1, None, &limits()).unwrap();
        assert_eq!((one.capacity, one.split), (2_073_600, 2_073_600));
        assert!(!one.split_strokes());
        // A binding limit that is not a multiple of the alignment: the split is aligned.
        let odd = DeviceLimits {
            max_storage_buffer_binding_size: (128 << 20) - 100,
            ..limits()
        };
        let l = FrameLayout::new(8192, 8192, 1, None, &odd).unwrap();
        assert_eq!(l.split as u64 * 32 % 256, 0);
        assert!(l.split as u64 * 32 <= (128 << 20) - 100);
        assert_eq!(l.generate_groups, [65535, (l.num_blocks).div_ceil(65535)]);
        assert!(l.generate_groups[0] as u64 * l.generate_groups[1] as u64 >= l.num_blocks as u64);
        let capped = FrameLayout::new(64, 64, 1, Some(10), &limits()).unwrap();
        assert_eq!(capped.capacity, 10);
    }

    #[test]
    fn layers_lay_their_grids_blocks_and_ids_end_to_end() {
        let l = FrameLayout::layered(320, 200, 8, 3, 0.5, 3.0, None, &limits()).unwrap();
        assert_eq!(l.layer_count, 3);
        let g = &l.layers[..3];
        assert_eq!((g[0].cell, g[1].cell, g[2].cell), (8, 4, 2));
        assert_eq!(g[0].candidates, 40 * 25);
        for k in 1..3 {
            assert_eq!(g[k].block_base, g[k - 1].block_base + g[k - 1].num_blocks);
            assert_eq!(g[k].id_base, g[k - 1].id_base + g[k - 1].candidates);
        }
        assert_eq!(l.num_blocks, g.iter().map(|x| x.num_blocks).sum::<u32>());
        assert_eq!(l.candidates, g.iter().map(|x| x.candidates).sum::<u32>());
        // A 24-pixel stroke is compared at level 4 (16-pixel texels), then 3 and 2.
        assert_eq!((g[0].level, g[1].level, g[2].level), (4, 3, 2));
        assert_eq!(l.color_mips, 5);
        // One layer is the plain layout.
        assert_eq!(
            FrameLayout::layered(320, 200, 8, 1, 0.5, 3.0, None, &limits()).unwrap(),
            FrameLayout::new(320, 200, 8, None, &limits()).unwrap()
        );
        // The surface anchor's layers repeat every object's seeds.
        let s =
            FrameLayout::surface_layered(320, 200, 8, &[1000, 300], 2, 0.5, 3.0, None, &limits())
                .unwrap();
        assert_eq!(s.candidates, 2 * 1300);
        assert_eq!(s.layers[1].id_base, 1300);
        assert_eq!(s.layers[1].block_base, 4 + 2);
    }

    #[test]
    fn impossible_sizes_are_errors() {
        assert!(matches!(
            FrameLayout::new(0, 10, 1, None, &limits()),
            Err(LayoutError::Empty { .. })
        ));
        assert!(matches!(
            FrameLayout::new(9000, 10, 1, None, &limits()),
            Err(LayoutError::TooLarge { .. })
        ));
        assert!(matches!(
            FrameLayout::new(10, 10, 0, None, &limits()),
            Err(LayoutError::Cell(0))
        ));
        let one = FrameLayout::new(1, 1, 1, None, &limits()).unwrap();
        assert_eq!((one.candidates, one.num_blocks, one.capacity), (1, 1, 1));
        assert!(one.stroke_buffer_bytes() > 0 && one.block_buffer_bytes() > 0);
    }
}
