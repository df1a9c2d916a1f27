//! Drawing into a window's surface: the format painterly paints into chosen from the
//! surface's own, the surface configured for it (with the non-sRGB view an sRGB surface needs),
//! resized, and each frame acquired as a [`Target`] and presented. The embed example, the
//! browser page and the viewer all draw through it; it needs wgpu only (no window crate).

use super::Target;
use super::core::formats::TARGET_FORMATS;

/// What a [`WindowSurface`] asks of its surface beyond the painting.
#[derive(Clone, Copy, Debug)]
pub struct SurfaceOptions {
    /// Width and height in pixels (0 is taken as 1).
    pub size: (u32, u32),
    /// How frames reach the screen (`AutoVsync`, `Fifo`, `Immediate`, ...).
    pub present_mode: wgpu::PresentMode,
    /// Usages past `RENDER_ATTACHMENT` (`COPY_SRC` to read a window back).
    pub extra_usage: wgpu::TextureUsages,
}

impl Default for SurfaceOptions {
    /// A 1x1 surface presented with vsync, for painting only.
    fn default() -> Self {
        Self {
            size: (1, 1),
            present_mode: wgpu::PresentMode::AutoVsync,
            extra_usage: wgpu::TextureUsages::empty(),
        }
    }
}

/// Why a window's surface cannot be drawn into.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SurfaceError {
    /// None of the surface's formats is one painterly paints into.
    #[error("the surface offers no 8-bit RGBA or BGRA format (it offers {0:?})")]
    NoFormat(Vec<wgpu::TextureFormat>),
    /// The surface cannot have a usage the options ask for.
    #[error("the surface cannot be used as {0:?} (it allows {1:?})")]
    Usage(wgpu::TextureUsages, wgpu::TextureUsages),
    /// Acquiring a frame failed in a way reconfiguring does not mend.
    #[error("the window's surface failed: {0}")]
    Acquire(String),
}

/// The format painterly paints a surface of `formats` in: the first that is one of
/// [`TARGET_FORMATS`] itself, else the first whose non-sRGB form is (painted through a view in
/// that form, so the picture's bytes are the same either way).
pub fn surface_format(
    formats: &[wgpu::TextureFormat],
) -> Result<wgpu::TextureFormat, SurfaceError> {
    let paints = |f: &wgpu::TextureFormat| TARGET_FORMATS.contains(&f.remove_srgb_suffix());
    formats
        .iter()
        .copied()
        .find(|f| TARGET_FORMATS.contains(f))
        .or_else(|| formats.iter().copied().find(paints))
        .ok_or_else(|| SurfaceError::NoFormat(formats.to_vec()))
}

/// A window's surface, configured for painterly.
pub struct WindowSurface<'w> {
    surface: wgpu::Surface<'w>,
    config: wgpu::SurfaceConfiguration,
}

/// One acquired frame of a [`WindowSurface`]: paint into [`SurfaceFrame::target`], then
/// [`SurfaceFrame::present`] it.
pub struct SurfaceFrame {
    /// The surface's texture.
    pub texture: wgpu::SurfaceTexture,
    /// Its view in the format painterly paints into.
    pub view: wgpu::TextureView,
    /// That format (the surface's, without its sRGB suffix).
    pub format: wgpu::TextureFormat,
}

impl SurfaceFrame {
    /// The frame as a target of [`super::Renderer::encode`] (or of a pass of the caller's).
    pub fn target(&self) -> Target<'_> {
        Target {
            view: &self.view,
            format: self.format,
            width: self.texture.texture.width(),
            height: self.texture.texture.height(),
        }
    }

    /// Shows the frame (after the caller submitted what draws it).
    pub fn present(self, queue: &wgpu::Queue) {
        queue.present(self.texture);
    }
}

impl<'w> WindowSurface<'w> {
    /// `surface` configured on `device` for `adapter`, in [`surface_format`]'s choice.
    pub fn new(
        surface: wgpu::Surface<'w>,
        adapter: &wgpu::Adapter,
        device: &wgpu::Device,
        options: SurfaceOptions,
    ) -> Result<Self, SurfaceError> {
        let caps = surface.get_capabilities(adapter);
        let format = surface_format(&caps.formats)?;
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | options.extra_usage;
        if !caps.usages.contains(usage) {
            return Err(SurfaceError::Usage(usage, caps.usages));
        }
        let config = wgpu::SurfaceConfiguration {
            usage,
            format,
            width: options.size.0.max(1),
            height: options.size.1.max(1),
            present_mode: options.present_mode,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes[0],
            // painterly paints display values into a non-sRGB view of an sRGB surface.
            view_formats: if format.is_srgb() {
                vec![format.remove_srgb_suffix()]
            } else {
                vec![]
            },
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(device, &config);
        Ok(Self { surface, config })
    }

    /// The configuration in force.
    pub fn config(&self) -> &wgpu::SurfaceConfiguration {
        &self.config
    }

    /// The surface's texture format (a caller's own passes into the same frame use it).
    pub fn format(&self) -> wgpu::TextureFormat {
        self.config.format
    }

    /// The size in pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.config.width, self.config.height)
    }

    /// Resizes the surface (a window of no area keeps the last size until it has one).
    pub fn resize(&mut self, device: &wgpu::Device, width: u32, height: u32) {
        if width > 0 && height > 0 {
            (self.config.width, self.config.height) = (width, height);
            self.surface.configure(device, &self.config);
        }
    }

    /// Presents with `mode` from the next frame on.
    pub fn set_present_mode(&mut self, device: &wgpu::Device, mode: wgpu::PresentMode) {
        self.config.present_mode = mode;
        self.surface.configure(device, &self.config);
    }

    /// The next frame to paint, or `None` where there is none this time (the surface was out of
    /// date and is configured again, or the window is hidden or timed out): skip the frame.
    pub fn acquire(&self, device: &wgpu::Device) -> Result<Option<SurfaceFrame>, SurfaceError> {
        let texture = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface.configure(device, &self.config);
                return Ok(None);
            }
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Ok(None);
            }
            other => return Err(SurfaceError::Acquire(format!("{other:?}"))),
        };
        let format = self.config.format.remove_srgb_suffix();
        let view = texture.texture.create_view(&wgpu::TextureViewDescriptor {
            label: Some("painterly.surface"),
            format: Some(format),
            ..Default::default()
        });
        Ok(Some(SurfaceFrame {
            texture,
            view,
            format,
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wgpu::TextureFormat as F;

    #[test]
    fn the_surface_format_is_one_painterly_paints_into() {
        // A plain format first, whatever the order.
        assert_eq!(
            surface_format(&[F::Bgra8UnormSrgb, F::Bgra8Unorm]),
            Ok(F::Bgra8Unorm)
        );
        // An sRGB one, painted through its non-sRGB view, where it is the only one.
        assert_eq!(
            surface_format(&[F::Rgba16Float, F::Rgba8UnormSrgb]),
            Ok(F::Rgba8UnormSrgb)
        );
        assert_eq!(
            surface_format(&[F::Rgba16Float, F::Rgb10a2Unorm]),
            Err(SurfaceError::NoFormat(vec![
                F::Rgba16Float,
                F::Rgb10a2Unorm
            ]))
        );
    }
}
