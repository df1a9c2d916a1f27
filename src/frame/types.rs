//! GPU-visible structs. Every struct here is mirrored in `shaders/shared.wgsl`;
//! the two must be kept in sync, and `size_checks` below pins each size.

use bytemuck::{Pod, Zeroable};

pub use crate::pod::{MaterialVertex, NO_TEXTURE, SkinVertex, Vertex};

/// Workgroup size of every compute entry point (`WG` in `shaders/shared.wgsl`).
pub const WORKGROUP_SIZE: u32 = 256;

/// The skinning pass's uniform. Mirrors `SkinParams` in `shaders/shared.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SkinParams {
    /// Vertices to skin.
    pub vertex_count: u32,
    /// Entries in the palette (a joint index at or past it counts as the identity).
    pub palette_len: u32,
    /// Padding to 16 bytes.
    pub _pad: [u32; 2],
}

/// Colour distance (RGB, 0..1 units) under which the vertex baseline's corner counts as
/// background (the frame uniform's `background.w`).
pub const REJECT_TOLERANCE: f32 = 0.02;

/// Per-frame uniform of the G-buffer pass. Mirrors `FrameUniforms` in `shaders/shared.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct FrameUniforms {
    /// World to clip.
    pub view_proj: [[f32; 4]; 4],
    /// World to view.
    pub view: [[f32; 4]; 4],
    /// View-space direction towards the light (unit), w unused.
    pub light_dir: [f32; 4],
    /// x: highlight strength, y: shininess exponent, zw unused.
    pub highlight: [f32; 4],
    /// x: width, y: height in pixels, z: near, w: far clip plane.
    pub viewport: [f32; 4],
    /// Background colour (rgb) and, in w, the vertex pipeline's colour-distance rejection tolerance.
    pub background: [f32; 4],
    /// The paint pass: x bleed (0: strokes clipped to their object, 1: free), y impasto
    /// relief, z canvas strength, w canvas size in pixels.
    pub paint: [f32; 4],
    /// x: curve strokes' control points per stroke (0: dabs), y: where their step counts
    /// start in the curve buffer (FrameLayout::curve_uniform); zw unused.
    pub curve: [u32; 4],
}

/// Per-object uniform of the G-buffer pass, one [`OBJECT_STRIDE`]-aligned slot per object in
/// one buffer (a dynamic offset picks the slot). Mirrors `ObjectUniforms` in
/// `shaders/shared.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ObjectUniforms {
    /// Object to world.
    pub model: [[f32; 4]; 4],
    /// Inverse transpose of the model matrix's upper 3x3 (in a 4x4, w row and column zero):
    /// carries normals under non-uniform scale.
    pub normal: [[f32; 4]; 4],
    /// The object's diffuse colour `kd` (RGB), multiplied per pixel by the vertex colour and
    /// the texture into the albedo the Gooch tones are made of.
    pub kd: [f32; 3],
    /// The object's id in the frame (its slot + 1; 0 is the background), written to the
    /// G-buffer's object-id attachment where the frame has one.
    pub id: u32,
    /// Gooch constants: x `k_blue`, y `k_yellow`, z `alpha`, w `beta` (cool = (0, 0, k_blue) +
    /// alpha * albedo, warm = (k_yellow, k_yellow, 0) + beta * albedo).
    pub gooch: [f32; 4],
}

/// Bytes between two objects' slots in the object uniform buffer: a multiple of every device's
/// `min_uniform_buffer_offset_alignment` (at most 256 by the WebGPU spec).
pub const OBJECT_STRIDE: u64 = 256;

/// Uniform of Generate and Compact. Mirrors `StrokeParams` in `shaders/shared.wgsl`.
/// Built only by [`crate::frame::layout::FrameLayout::stroke_params`].
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct StrokeParams {
    /// Frame width in pixels.
    pub width: u32,
    /// Frame height in pixels.
    pub height: u32,
    /// Grid columns.
    pub grid_w: u32,
    /// Grid rows.
    pub grid_h: u32,
    /// Grid cell edge in pixels.
    pub cell: u32,
    /// Grid cells: candidate strokes.
    pub candidates: u32,
    /// Strokes the instance buffer holds; the drawn count is clamped to it.
    pub capacity: u32,
    /// Seed of every random attribute.
    pub seed: u32,
    /// Blocks of `WORKGROUP_SIZE` candidates.
    pub num_blocks: u32,
    /// Disc radius in texels of tensor direction sampling and of the image source's tensor.
    pub tensor_radius: u32,
    /// Samples of footprint colour sampling, the centre included (at least 1).
    pub color_samples: u32,
    /// Strokes in the instance buffer's first storage binding: Generate writes the rest
    /// through a second binding of the same buffer (`SPLIT_STROKES`), so the buffer can hold
    /// more strokes than one binding may (`capacity` where one binding holds them all).
    pub split: u32,
    /// The frame's stroke style (length before depth scale and variance, width, variances,
    /// fallback angle, confidence threshold): the same struct an object's entry of the styles
    /// buffer is.
    pub style: ObjectStyle,
    /// Exponent of the depth-scale curve `(depth_ref / z)^gamma`.
    pub depth_gamma: f32,
    /// View depth at which the depth scale is 1.
    pub depth_ref: f32,
    /// Smallest depth scale.
    pub scale_min: f32,
    /// Largest depth scale.
    pub scale_max: f32,
    /// Near clip plane distance.
    pub near: f32,
    /// Far clip plane distance.
    pub far: f32,
    /// Vertices of one stroke's strip: 4 for a dab, 2 x `curve_points` for a curve (Compact
    /// writes it into the draw arguments).
    pub strip_vertices: u32,
    /// Curve strokes: control points per stroke in the curve buffer (0: dabs).
    pub curve_points: u32,
    /// Curve strokes: the colour departure that stops a trace.
    pub curve_threshold: f32,
    /// Curve strokes: the longest trace in stroke lengths.
    pub curve_length: f32,
    /// Curve strokes: how far in pixels a ribbon may depart from its trace (0: every point
    /// drawn).
    pub curve_tolerance: f32,
    /// Padding to a 16-byte multiple.
    pub _pad1: u32,
}

/// One stroke instance, 32 bytes. Mirrors `Stroke` in `shaders/shared.wgsl`; also the
/// per-instance vertex layout of the paint pass (`passes::paint::STROKE_ATTRIBUTES`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Stroke {
    /// Centre in pixels (x right, y down), anywhere inside its pixel (16-bit fixed-point jitter).
    pub center: [f32; 2],
    /// Half length and half width in pixels.
    pub half_size: [f32; 2],
    /// Angle of the long axis, radians, y up, counter-clockwise from +x.
    pub angle: f32,
    /// Linear view depth of the surface under the centre (0 when the depth scale is off).
    pub depth: f32,
    /// RGBA8 colour packed like WGSL `pack4x8unorm` (r in the low byte).
    pub color: u32,
    /// Grid cell id (`row * grid_w + column`): every random attribute derives from it.
    pub id: u32,
}

/// One object's uniform of the surface anchor's Generate. Mirrors `SurfaceParams` in
/// `shaders/shared.wgsl`. Built only by [`crate::frame::layout::FrameLayout::surface_params`].
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SurfaceParams {
    /// Object to clip (projection x view x model).
    pub mvp: [[f32; 4]; 4],
    /// The object's seeds.
    pub seed_count: u32,
    /// Its first block in the frame's block counts and offsets.
    pub block_base: u32,
    /// Its first stroke id (the seeds of earlier objects come first).
    pub id_base: u32,
    /// Its blocks of `WORKGROUP_SIZE` seeds.
    pub num_blocks: u32,
    /// Seeds per unit of object-space area.
    pub density: f32,
    /// The object's style density over cell²: the target strokes per pixel.
    pub inv_cell_sq: f32,
    /// Share of the rank threshold over which a stroke fades in.
    pub fade_band: f32,
    /// Relative depth under which a seed is on the visible surface.
    pub depth_tolerance: f32,
    /// The object's id (as [`ObjectUniforms::id`]): with object ids, a seed is seen only where
    /// the G-buffer shows this object.
    pub object: u32,
    /// Runs in the dispatch's run table: `[first thread, first seed]` each, the threads of a
    /// run taking consecutive seeds of one cluster ([`crate::frame::cull`]).
    pub run_count: u32,
    /// A power of two near `sqrt(density)`: object-space edges times it are about a seed
    /// spacing, so Generate's area test holds in f32 whatever the model's unit (a power of two
    /// changes no rounding).
    pub edge_scale: f32,
    /// 1 where the object has painted maps (read with the `MAPS` variant), else 0.
    pub maps: u32,
}

/// The cast-shadow uniform (the `shadows` effect): the shadow pass draws depth through
/// `light_view_proj`; the G-buffer compares against it. Mirrors `ShadowUniforms` in
/// `shaders/shared.wgsl`. Built only by [`crate::frame::layout::shadow_uniforms`].
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ShadowUniforms {
    /// World to the light's clip space (orthographic, along the light, around the scene).
    pub light_view_proj: [[f32; 4]; 4],
    /// The depth the map's nearest surface may lie in front of a lit one (light clip units).
    pub bias: f32,
    /// One shadow-map texel in the map's uv, for the filter's taps.
    pub texel: f32,
    /// Padding to 16 bytes.
    pub _pad: [f32; 2],
}

/// One layer's uniform of a layered Generate (`LAYERS`, `strokes.layers` above 1); with the
/// surface anchor only its detail test and size are read (the seeds' own uniform places them).
/// Mirrors `LayerParams` in `shaders/shared.wgsl`. Built only by
/// [`crate::frame::layout::FrameLayout::layer_params`].
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct LayerParams {
    /// The layer's grid columns.
    pub grid_w: u32,
    /// Its rows.
    pub grid_h: u32,
    /// Its cell edge in pixels.
    pub cell: u32,
    /// Its cells.
    pub candidates: u32,
    /// Its first block in the frame's block counts and offsets.
    pub block_base: u32,
    /// Its blocks.
    pub num_blocks: u32,
    /// Its first stroke id (the cells of coarser layers come first).
    pub id_base: u32,
    /// 0 for the coarsest layer, which covers the object without a detail test.
    pub index: u32,
    /// The colour mip at this layer's stroke scale.
    pub fine_level: u32,
    /// The colour mip at the coarser layer's stroke scale.
    pub coarse_level: u32,
    /// A cell of a finer layer is kept where the two mips, each interpolated at its pixel,
    /// differ by at least this (the largest channel difference).
    pub threshold: f32,
    /// This layer's stroke size over the coarsest layer's.
    pub length_scale: f32,
}

/// A stroke style, as Generate reads it: an object's where the frame has object ids (the
/// `styles` storage buffer, entry `id - 1`), else the frame's own ([`StrokeParams::style`]). Mirrors `ObjectStyle` in `shaders/shared.wgsl`. Built only by
/// [`ObjectStyle::of`].
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ObjectStyle {
    /// Stroke length in pixels at the reference depth.
    pub length_px: f32,
    /// Width over length.
    pub width_ratio: f32,
    /// Relative size variance.
    pub size_var: f32,
    /// Angle variance, radians.
    pub angle_var: f32,
    /// Per-channel colour variance.
    pub color_var: f32,
    /// Angle where the direction is not trusted, radians.
    pub fallback_angle: f32,
    /// Squared confidence below which the fallback angle is used.
    pub conf_min_sq: f32,
    /// Strokes per unit area over the cell's: the screen anchor keeps a candidate with this
    /// chance (with the `DENSITY` variant); the surface anchor's seed threshold carries it
    /// ([`SurfaceParams::inv_cell_sq`]).
    pub density: f32,
    /// Each stroke's opacity (with the `OPACITY` variant).
    pub opacity: f32,
    /// Its brush: a layer of the paint pass's brush array (with the `BRUSHES` variant;
    /// [`crate::RenderSettings::frame_brushes`]), 0 in a frame of one brush.
    pub brush: u32,
    /// How far its strokes bleed past its silhouette (the paint pass's `OBJECT_BLEED`, where
    /// the objects' bleeds differ).
    pub bleed: f32,
    /// How strongly its strokes' relief is lit (the paint pass's `OBJECT_RELIEF`, where the
    /// objects' reliefs differ: it scales their heights).
    pub relief: f32,
    /// Its coarse-to-fine layers: a layered frame keeps its strokes of the first this many
    /// (Generate's `OBJECT_LAYERS` on the screen anchor, where the objects' layers differ; the
    /// surface anchor dispatches none of its seeds past them).
    pub layers: u32,
    /// Padding to 64 bytes: the struct is a member of the `StrokeParams` uniform.
    pub _pad0: u32,
    /// Padding.
    pub _pad1: u32,
    /// Padding.
    pub _pad2: u32,
}

impl ObjectStyle {
    /// A frame's styles under `s` for objects whose own styles are `objects` (`None`: the
    /// settings'): its own uniform's ([`crate::RenderSettings::frame_style`]: a lone object's,
    /// else the settings') and each object's, as the styles buffer holds them.
    pub fn of_frame(
        s: &crate::RenderSettings,
        objects: &[Option<&crate::settings::StrokeStyle>],
    ) -> (Self, Vec<Self>) {
        let (_, brushes) = s.frame_brushes(objects);
        let each = objects
            .iter()
            .zip(brushes)
            .map(|(o, brush)| Self {
                brush,
                layers: o.and_then(|o| o.layers).unwrap_or(s.layers),
                ..Self::of(o.unwrap_or(&s.style), s.cell)
            })
            .collect();
        let own = Self {
            layers: s.frame_layers(objects),
            ..Self::of(s.frame_style(objects), s.cell)
        };
        (own, each)
    }

    /// `style` at grid cell `cell` pixels: the same values [`StrokeParams`] carries for the
    /// frame's own style.
    pub fn of(style: &crate::settings::StrokeStyle, cell: u32) -> Self {
        Self {
            length_px: style.length * cell as f32,
            width_ratio: style.width_ratio,
            size_var: style.size_variance,
            angle_var: style.angle_variance_deg.to_radians(),
            color_var: style.color_variance,
            fallback_angle: style.fallback_angle_deg.to_radians(),
            conf_min_sq: style.confidence_min * style.confidence_min,
            density: style.density,
            opacity: style.opacity,
            brush: 0,
            bleed: style.bleed,
            relief: style.relief,
            layers: style.layers.unwrap_or(0),
            _pad0: 0,
            _pad1: 0,
            _pad2: 0,
        }
    }
}

/// `DrawIndirectArgs` followed by the statistics Compact writes. Mirrors `DrawArgs` in
/// `shaders/shared.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct DrawArgs {
    /// Vertices per instance (4: a strip).
    pub vertex_count: u32,
    /// Strokes drawn (kept, clamped to capacity).
    pub instance_count: u32,
    /// Always 0.
    pub first_vertex: u32,
    /// Always 0.
    pub first_instance: u32,
    /// Strokes that passed background rejection, before clamping to capacity.
    pub kept: u32,
    /// Padding.
    pub _pad: [u32; 3],
}

#[cfg(test)]
mod size_checks {
    use super::*;
    use crate::scene::mesh::seeds::Seed;
    use std::mem::offset_of;
    // The WGSL side declares the same layouts; see shaders/shared.wgsl.
    const _: () = assert!(size_of::<Vertex>() == 40);
    const _: () = assert!(size_of::<MaterialVertex>() == 32);
    const _: () = assert!(size_of::<SkinVertex>() == 32);
    const _: () = assert!(size_of::<SkinParams>() == 16);
    const _: () = assert!(size_of::<FrameUniforms>() == 224);
    const _: () = assert!(size_of::<ObjectUniforms>() == 160);
    const _: () = assert!(size_of::<ObjectUniforms>() as u64 <= OBJECT_STRIDE);
    const _: () = assert!(size_of::<StrokeParams>() == 160);
    const _: () = assert!(size_of::<Stroke>() == 32);
    const _: () = assert!(size_of::<DrawArgs>() == 32);
    const _: () = assert!(size_of::<SurfaceParams>() == 112);
    const _: () = assert!(size_of::<ObjectStyle>() == 64);
    const _: () = assert!(size_of::<LayerParams>() == 48);
    const _: () = assert!(size_of::<ShadowUniforms>() == 80);
    const _: () = assert!(size_of::<crate::scene::mesh::seeds::Seed>() == 16);

    /// What a plain-data member is made of: a scalar kind, or a struct of both sides (by its
    /// name, checked as a struct of its own).
    #[derive(Clone, Copy, Debug, PartialEq)]
    enum Kind {
        Scalar(naga::ScalarKind),
        Struct(&'static str),
    }

    /// What a member's Rust type is made of, and so must be on the WGSL side.
    trait Scalar {
        const KIND: Kind;
    }
    impl Scalar for f32 {
        const KIND: Kind = Kind::Scalar(naga::ScalarKind::Float);
    }
    impl Scalar for u32 {
        const KIND: Kind = Kind::Scalar(naga::ScalarKind::Uint);
    }
    impl Scalar for i32 {
        const KIND: Kind = Kind::Scalar(naga::ScalarKind::Sint);
    }
    impl<T: Scalar, const N: usize> Scalar for [T; N] {
        const KIND: Kind = T::KIND;
    }
    impl Scalar for ObjectStyle {
        const KIND: Kind = Kind::Struct("ObjectStyle");
    }

    /// A member's size and kind, read off the member's own Rust type.
    fn field<S, F: Scalar>(_: fn(&S) -> &F) -> (usize, Kind) {
        (size_of::<F>(), F::KIND)
    }

    /// What a WGSL type is made of (a vector's, matrix's, array's or atomic's scalar, or a
    /// struct by name).
    fn wgsl_scalar(module: &naga::Module, ty: naga::Handle<naga::Type>) -> Kind {
        let t = &module.types[ty];
        match &t.inner {
            naga::TypeInner::Scalar(s)
            | naga::TypeInner::Vector { scalar: s, .. }
            | naga::TypeInner::Matrix { scalar: s, .. }
            | naga::TypeInner::Atomic(s) => Kind::Scalar(s.kind),
            naga::TypeInner::Array { base, .. } => wgsl_scalar(module, *base),
            naga::TypeInner::Struct { .. } => match t.name.as_deref() {
                Some("ObjectStyle") => Kind::Struct("ObjectStyle"),
                other => panic!("a struct member of a struct this test does not know: {other:?}"),
            },
            other => panic!("not plain data: {other:?}"),
        }
    }

    /// Each Rust struct's size, and the offset, size and scalar kind of each of its members
    /// (from the members' own types), by the WGSL member name (padding members are named
    /// `_...` on both sides and checked through the offsets after them and the total size).
    macro_rules! members {
        ($t:ty { $($field:ident),* $(,)? }) => {
            (
                stringify!($t),
                size_of::<$t>(),
                vec![$((stringify!($field), offset_of!($t, $field), field::<$t, _>(|s| &s.$field))),*],
            )
        };
    }

    /// A struct's name, size and members (name, offset, size and kind), as `members!` gives.
    type Layout = (
        &'static str,
        usize,
        Vec<(&'static str, usize, (usize, Kind))>,
    );

    /// Every struct shared with `shaders/shared.wgsl`, as Rust lays it out.
    fn rust_layouts() -> Vec<Layout> {
        vec![
            members!(FrameUniforms {
                view_proj,
                view,
                light_dir,
                highlight,
                viewport,
                background,
                paint,
                curve,
            }),
            members!(ObjectUniforms {
                model,
                normal,
                kd,
                id,
                gooch,
            }),
            members!(StrokeParams {
                width,
                height,
                grid_w,
                grid_h,
                cell,
                candidates,
                capacity,
                seed,
                num_blocks,
                tensor_radius,
                color_samples,
                split,
                style,
                depth_gamma,
                depth_ref,
                scale_min,
                scale_max,
                near,
                far,
                strip_vertices,
                curve_points,
                curve_threshold,
                curve_length,
                curve_tolerance,
            }),
            members!(Stroke {
                center,
                half_size,
                angle,
                depth,
                color,
                id,
            }),
            members!(SurfaceParams {
                mvp,
                seed_count,
                block_base,
                id_base,
                num_blocks,
                density,
                inv_cell_sq,
                fade_band,
                depth_tolerance,
                object,
                run_count,
                edge_scale,
                maps,
            }),
            members!(ShadowUniforms {
                light_view_proj,
                bias,
                texel,
            }),
            members!(LayerParams {
                grid_w,
                grid_h,
                cell,
                candidates,
                block_base,
                num_blocks,
                id_base,
                index,
                fine_level,
                coarse_level,
                threshold,
                length_scale,
            }),
            members!(ObjectStyle {
                length_px,
                width_ratio,
                size_var,
                angle_var,
                color_var,
                fallback_angle,
                conf_min_sq,
                density,
                opacity,
                brush,
                bleed,
                relief,
                layers,
            }),
            members!(SkinVertex { joints, weights }),
            members!(SkinParams {
                vertex_count,
                palette_len,
            }),
            members!(Seed {
                bary,
                triangle,
                rank,
            }),
            members!(DrawArgs {
                vertex_count,
                instance_count,
                first_vertex,
                first_instance,
                kept,
            }),
        ]
    }

    #[test]
    fn layouts_match_wgsl() {
        let module = naga::front::wgsl::parse_str(crate::render::shaders::SHARED)
            .expect("shared.wgsl parses");
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).unwrap();
        for (name, size, fields) in rust_layouts() {
            let (handle, ty) = module
                .types
                .iter()
                .find(|(_, t)| t.name.as_deref() == Some(name))
                .unwrap_or_else(|| panic!("{name} is declared in shared.wgsl"));
            assert_eq!(layouter[handle].size as usize, size, "size of {name}");
            let naga::TypeInner::Struct { members, .. } = &ty.inner else {
                panic!("{name} is a struct in shared.wgsl");
            };
            let named: Vec<_> = members
                .iter()
                .filter(|m| !m.name.as_deref().unwrap_or("_").starts_with('_'))
                .collect();
            assert_eq!(
                named.len(),
                fields.len(),
                "{name}: WGSL has {:?}",
                named.iter().map(|m| m.name.clone()).collect::<Vec<_>>()
            );
            for (m, (field, offset, (bytes, kind))) in named.iter().zip(&fields) {
                assert_eq!(m.name.as_deref(), Some(*field), "{name}: member order");
                assert_eq!(m.offset as usize, *offset, "{name}.{field}: offset");
                assert_eq!(layouter[m.ty].size as usize, *bytes, "{name}.{field}: size");
                assert_eq!(
                    wgsl_scalar(&module, m.ty),
                    *kind,
                    "{name}.{field}: scalar type (Rust against WGSL)"
                );
            }
        }
    }
}
