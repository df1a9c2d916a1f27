//! Copies GPU buffers and textures back to the CPU.

use super::{Gpu, GpuError};

/// The bytes of `buffer[..size]`, through a staging buffer.
pub fn read_buffer(gpu: &Gpu, buffer: &wgpu::Buffer, size: u64) -> Result<Vec<u8>, GpuError> {
    read_buffer_at(gpu, buffer, 0, size)
}

/// `size` bytes of `buffer` from byte `offset` (a multiple of 4), copied to a mappable buffer
/// and read back.
pub fn read_buffer_at(
    gpu: &Gpu,
    buffer: &wgpu::Buffer,
    offset: u64,
    size: u64,
) -> Result<Vec<u8>, GpuError> {
    let staging = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("painterly.readback.buffer"),
        size: size.max(4).next_multiple_of(4),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = gpu
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("painterly.readback"),
        });
    if size > 0 {
        encoder.copy_buffer_to_buffer(
            buffer,
            offset,
            &staging,
            0,
            size.next_multiple_of(4)
                .min(buffer.size().saturating_sub(offset)),
        );
    }
    gpu.queue.submit([encoder.finish()]);
    let mut bytes = map_read(gpu, &staging)?;
    bytes.truncate(size as usize);
    Ok(bytes)
}

/// The texels of a 2D texture, rows tightly packed.
pub fn read_texture(
    gpu: &Gpu,
    texture: &wgpu::Texture,
    aspect: wgpu::TextureAspect,
    bytes_per_texel: u32,
) -> Result<Vec<u8>, GpuError> {
    read_texture_level(gpu, texture, aspect, bytes_per_texel, 0)
}

/// The texels of mip `level` of a 2D texture, rows tightly packed.
pub fn read_texture_level(
    gpu: &Gpu,
    texture: &wgpu::Texture,
    aspect: wgpu::TextureAspect,
    bytes_per_texel: u32,
    level: u32,
) -> Result<Vec<u8>, GpuError> {
    let (w, h) = (
        (texture.width() >> level).max(1),
        (texture.height() >> level).max(1),
    );
    let row = w * bytes_per_texel;
    let padded = row.next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
    let staging = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("painterly.readback.texture"),
        size: padded as u64 * h as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = gpu
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("painterly.readback"),
        });
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: level,
            origin: wgpu::Origin3d::ZERO,
            aspect,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &staging,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(h),
            },
        },
        wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
    );
    gpu.queue.submit([encoder.finish()]);
    let bytes = map_read(gpu, &staging)?;
    let mut out = Vec::with_capacity((row * h) as usize);
    for r in 0..h as usize {
        out.extend_from_slice(&bytes[r * padded as usize..][..row as usize]);
    }
    Ok(out)
}

fn map_read(gpu: &Gpu, staging: &wgpu::Buffer) -> Result<Vec<u8>, GpuError> {
    let (tx, rx) = std::sync::mpsc::channel();
    staging.map_async(wgpu::MapMode::Read, .., move |r| {
        let _ = tx.send(r);
    });
    gpu.wait()?;
    rx.recv()
        .map_err(|e| GpuError::Wgpu(e.to_string()))?
        .map_err(|e| GpuError::Wgpu(format!("mapping a readback buffer failed: {e}")))?;
    let bytes = staging
        .get_mapped_range(..)
        .map_err(|e| GpuError::Wgpu(e.to_string()))?
        .to_vec();
    staging.unmap();
    Ok(bytes)
}

/// The picture in an 8-bit RGBA or BGRA colour texture (with `COPY_SRC` usage), as RGBA: the
/// readback helper for a target that [`crate::render::Renderer::encode`] painted, after its submission.
pub fn read_rgba8(gpu: &Gpu, texture: &wgpu::Texture) -> Result<image::RgbaImage, GpuError> {
    use wgpu::TextureFormat as F;
    let bgra = match texture.format() {
        F::Rgba8Unorm | F::Rgba8UnormSrgb => false,
        F::Bgra8Unorm | F::Bgra8UnormSrgb => true,
        other => {
            return Err(GpuError::Wgpu(format!(
                "read_rgba8 reads 8-bit RGBA or BGRA textures, not {other:?}"
            )));
        }
    };
    let mut pixels = read_texture(gpu, texture, wgpu::TextureAspect::All, 4)?;
    if bgra {
        pixels.chunks_exact_mut(4).for_each(|p| p.swap(0, 2));
    }
    image::RgbaImage::from_raw(texture.width(), texture.height(), pixels)
        .ok_or_else(|| GpuError::Wgpu("texture readback has the wrong size".into()))
}
