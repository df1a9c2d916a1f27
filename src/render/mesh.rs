//! Meshes on the GPU: uploaded once by [`crate::Renderer::upload_mesh`] into a handle the
//! caller keeps; a frame refers to handles and never uploads vertex data again.

use std::sync::Arc;

use crate::scene::mesh::{Bounds, PreparedMesh};

/// A mesh's vertex and index buffers on the GPU. Cloning is cheap (a reference count); the
/// buffers are freed when the last clone is dropped.
#[derive(Clone, Debug)]
pub struct MeshHandle(Arc<GpuMesh>);

#[derive(Debug)]
struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    bounds: Bounds,
}

/// Why a mesh cannot go to the GPU.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum UploadError {
    /// No triangles.
    #[error("the mesh has no triangles to draw")]
    Empty,
    #[error(
        "the mesh's {what} buffer needs {bytes} bytes, past this device's {max}-byte buffer limit; \
         decimate the mesh"
    )]
    /// A buffer past the device's limit.
    TooLarge {
        /// Which buffer.
        what: &'static str,
        /// Bytes it needs.
        bytes: u64,
        /// The device's limit.
        max: u64,
    },
}

impl MeshHandle {
    pub(crate) fn new(
        device: &wgpu::Device,
        mesh: &PreparedMesh,
        max_buffer_size: u64,
    ) -> Result<Self, UploadError> {
        if mesh.indices.len() < 3 || mesh.vertices.is_empty() {
            return Err(UploadError::Empty);
        }
        let index_count = u32::try_from(mesh.indices.len()).map_err(|_| UploadError::TooLarge {
            what: "index",
            bytes: std::mem::size_of_val(mesh.indices.as_slice()) as u64,
            max: max_buffer_size,
        })?;
        let buffer = |what: &'static str, label: &str, bytes: &[u8], usage| {
            if bytes.len() as u64 > max_buffer_size {
                return Err(UploadError::TooLarge {
                    what,
                    bytes: bytes.len() as u64,
                    max: max_buffer_size,
                });
            }
            Ok(wgpu::util::DeviceExt::create_buffer_init(
                device,
                &wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents: bytes,
                    usage,
                },
            ))
        };
        Ok(Self(Arc::new(GpuMesh {
            vertices: buffer(
                "vertex",
                "painterly.mesh.vertices",
                bytemuck::cast_slice(&mesh.vertices),
                wgpu::BufferUsages::VERTEX,
            )?,
            indices: buffer(
                "index",
                "painterly.mesh.indices",
                bytemuck::cast_slice(&mesh.indices),
                wgpu::BufferUsages::INDEX,
            )?,
            index_count,
            bounds: mesh.bounds,
        })))
    }

    /// The vertex buffer ([`crate::frame::types::Vertex`] records).
    pub fn vertices(&self) -> &wgpu::Buffer {
        &self.0.vertices
    }

    /// The index buffer (u32, three per triangle).
    pub fn indices(&self) -> &wgpu::Buffer {
        &self.0.indices
    }

    /// Indices drawn.
    pub fn index_count(&self) -> u32 {
        self.0.index_count
    }

    /// The mesh's bounds in object space (for fitting a camera).
    pub fn bounds(&self) -> Bounds {
        self.0.bounds
    }

    /// Bytes of vertex and index data on the GPU.
    pub fn bytes(&self) -> u64 {
        self.0.vertices.size() + self.0.indices.size()
    }
}
