//! The plain data meshes and cameras hand the GPU: vertex records and the camera's depth
//! range. The ground floor: it imports nothing of the crate, so `scene/` (meshes, cameras)
//! builds them without reaching up into `frame/`, which re-exports them beside the frame's
//! own GPU structs (`frame::types`; the size checks there cover these too).

use bytemuck::{Pod, Zeroable};

/// One mesh vertex as the G-buffer pass reads it.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Vertex {
    /// Object-space position.
    pub position: [f32; 3],
    /// Object-space normal (unit).
    pub normal: [f32; 3],
    /// World-space stroke direction (xyz, unit or zero) and its confidence in w (0..=1).
    pub direction: [f32; 4],
}

/// A vertex's surface colour as the G-buffer pass reads it, in a second vertex buffer that
/// exists only for meshes with vertex colours or a texture (the `vertex_color` and `texture`
/// effects). Mirrors the `@location(3..=6)` inputs of `shaders/gbuffer.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct MaterialVertex {
    /// Albedo multiplier (RGB, display-referred like every painterly colour; alpha unused).
    pub color: [f32; 4],
    /// Texture coordinates of the base-colour texture.
    pub uv: [f32; 2],
    /// Layer of the mesh's texture array, or [`NO_TEXTURE`].
    pub layer: u32,
    /// How the layer is sampled: [`MaterialVertex::sampling`] bits.
    pub sampling: u32,
}

/// A vertex's joints and weights for the skinning pass: palette indices and their blend weights
/// (non-negative, summing to 1). Mirrors `SkinVertex` in `shaders/shared.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SkinVertex {
    /// Indices into the joint palette.
    pub joints: [u32; 4],
    /// Their weights.
    pub weights: [f32; 4],
}

/// `MaterialVertex::layer` of a vertex without a texture.
pub const NO_TEXTURE: u32 = u32::MAX;

impl MaterialVertex {
    /// The `sampling` bits: wrap mode of u in bits 0-1, of v in bits 2-3 (0 repeat, 1 clamp to
    /// edge, 2 mirrored repeat).
    pub fn sampling(wrap_u: u32, wrap_v: u32) -> u32 {
        (wrap_u & 3) | (wrap_v & 3) << 2
    }
}

/// The camera's clip range and the depth at which the depth scale is 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthRange {
    /// Near clip plane distance.
    pub near: f32,
    /// Far clip plane distance.
    pub far: f32,
    /// View depth at which the depth scale is 1.
    pub reference: f32,
}

impl DepthRange {
    /// The linear view depth of depth-buffer value `d` (Generate's `linear_depth`).
    pub fn linear(&self, d: f32) -> f32 {
        self.near * self.far / (self.far - d * (self.far - self.near))
    }

    /// The depth-buffer value of linear view depth `z`: the inverse of [`DepthRange::linear`].
    pub fn buffer(&self, z: f32) -> f32 {
        self.far * (z - self.near) / (z * (self.far - self.near))
    }
}
