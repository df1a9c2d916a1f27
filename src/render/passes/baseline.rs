//! The seed project's vertex-shader approach, for comparison (`--pipeline vertex`).
//!
//! Kept from the seed: a fixed screen-space grid of quads built once on the CPU with random
//! width, length, rotation and colour variance; colour sampled per corner in the vertex shader;
//! background rejection by colour distance to the background; discard in the fragment shader.
//! Its accidents are dropped (see `docs/ARCHITECTURE.md`): 32-bit indices (the seed's 16-bit ones
//! wrapped past 128x128 quads), a tolerance on the colour test (the seed's exact match never fired),
//! no face culling (mirrored quads were culled), blending instead of the depth test.
//! It has no surface alignment, no depth scale and no compaction: every quad is drawn.
//!
//! Reads the frame uniform, the G-buffer colour and the brush (the paint pass's bind group);
//! writes the canvas, inside the paint pass.

use std::sync::Arc;

use anyhow::Result;

use crate::frame::layout::FrameLayout;
use crate::hash::{pcg, signed_float};
use crate::render::Renderer;
use crate::render::core::bindings::{blended, blended_pipeline, shader};
use crate::render::core::pass::ShaderCheck;
use crate::render::core::state::Pipelines;
use crate::settings::StrokeStyle;

/// The baseline's shader.
pub const SHADER: &str = crate::render::shaders::compose!("shared.wgsl", "baseline.wgsl");

pub use crate::frame::types::REJECT_TOLERANCE;

/// One quad corner.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Corner {
    /// Pixel position.
    pub position: [f32; 2],
    /// Brush texture coordinate.
    pub uv: [f32; 2],
    /// Colour jitter (rgb), w unused.
    pub jitter: [f32; 4],
}

const ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x2, 2 => Float32x4];

/// The grid of quads: one per cell at its centre, 4 corners and 6 indices each.
pub fn build_grid(layout: &FrameLayout, style: &StrokeStyle, seed: u32) -> (Vec<Corner>, Vec<u32>) {
    let mut corners = Vec::with_capacity(layout.candidates as usize * 4);
    let mut indices = Vec::with_capacity(layout.candidates as usize * 6);
    let cell = layout.cell as f32;
    let length_px = style.length * cell;
    for id in 0..layout.candidates {
        let centre = [
            ((id % layout.grid_w) as f32 + 0.5) * cell,
            ((id / layout.grid_w) as f32 + 0.5) * cell,
        ];
        let h = pcg(id.wrapping_add(pcg(seed)));
        let r: [f32; 6] = std::array::from_fn(|k| signed_float(pcg(h.wrapping_add(k as u32))));
        let half_len = 0.5 * length_px * (1.0 + style.size_variance * r[0]).max(0.1);
        let half_wid =
            0.5 * length_px * style.width_ratio * (1.0 + style.size_variance * r[1]).max(0.1);
        let angle = (style.fallback_angle_deg + style.angle_variance_deg * r[2]).to_radians();
        let jitter = [r[3], r[4], r[5], 0.0].map(|v| v * style.color_variance);
        let (sin, cos) = angle.sin_cos();
        let base = corners.len() as u32;
        for (u, v) in [(-1.0f32, -1.0f32), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
            // y up for the angle, pixels y down.
            let (ox, oy) = (
                u * half_len * cos - v * half_wid * sin,
                u * half_len * sin + v * half_wid * cos,
            );
            corners.push(Corner {
                position: [centre[0] + ox, centre[1] - oy],
                uv: [u * 0.5 + 0.5, v * 0.5 + 0.5],
                jitter,
            });
        }
        indices.extend_from_slice(&[base, base + 1, base + 2, base + 2, base + 1, base + 3]);
    }
    (corners, indices)
}

/// The baseline's pipeline for one target format.
pub struct BaselinePass {
    /// Draws the grid's quads inside the paint pass.
    pub pipeline: wgpu::RenderPipeline,
}

impl Pipelines for BaselinePass {
    /// The target format it paints into.
    type Key = wgpu::TextureFormat;
    fn build(r: &Renderer, format: &wgpu::TextureFormat) -> Result<Self> {
        let paint: Arc<super::paint::PaintPass> = r.pipelines(())?;
        Ok(Self::new(&r.gpu.device, &paint, *format))
    }
}

/// The baseline's module, checked against the paint pass's plain layout (it binds the same
/// group).
pub(crate) fn shader_check() -> ShaderCheck {
    ShaderCheck {
        name: "baseline".into(),
        source: SHADER.into(),
        groups: vec![(0, super::paint::plain_layout_entries())],
    }
}

impl BaselinePass {
    /// The baseline's pipeline, painting into `format`.
    pub fn new(
        device: &wgpu::Device,
        paint: &super::paint::PaintPass,
        format: wgpu::TextureFormat,
    ) -> Self {
        let module = shader(device, "painterly.baseline", SHADER);
        let pipeline = blended_pipeline(
            device,
            "painterly.baseline",
            &paint.pipeline_layout,
            &module,
            ("vs_main", "fs_main"),
            &[Some(wgpu::VertexBufferLayout {
                array_stride: size_of::<Corner>() as u64,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &ATTRIBUTES,
            })],
            wgpu::PrimitiveTopology::TriangleList,
            &[blended(format)],
            None,
        );
        Self { pipeline }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::layout::DeviceLimits;

    #[test]
    fn the_grid_has_one_quad_per_cell_with_32_bit_indices_past_the_seeds_cap() {
        let limits = DeviceLimits {
            max_texture_dimension_2d: 8192,
            max_storage_buffer_binding_size: 1 << 27,
            max_buffer_size: 1 << 28,
            max_compute_workgroups_per_dimension: 65535,
            min_storage_buffer_offset_alignment: 256,
        };
        // 200x200 cells: past the seed's 16-bit cap of 128x128 quads.
        let layout = FrameLayout::new(400, 400, 2, None, &limits).unwrap();
        let (corners, indices) = build_grid(&layout, &StrokeStyle::default(), 1);
        assert_eq!(corners.len(), 4 * 40_000);
        assert_eq!(indices.len(), 6 * 40_000);
        assert_eq!(*indices.iter().max().unwrap() as usize, corners.len() - 1);
        // Sizes never go negative (the seed's quads mirrored and were culled).
        for q in corners.chunks_exact(4) {
            let (a, b, c) = (q[0].position, q[1].position, q[2].position);
            let cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
            assert!(cross.abs() > 0.0);
        }
    }
}
