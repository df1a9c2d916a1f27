//! Device and adapter choice, readback, timestamp timing.

mod readback;
mod timing;

pub use readback::{read_buffer, read_buffer_at, read_rgba8, read_texture, read_texture_level};
pub use timing::{PassTimer, Timings};

use crate::frame::layout::DeviceLimits;

/// Why no GPU could be used.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    #[error(
        "no GPU adapter found ({0}). Install a GPU driver with Vulkan support, or Mesa's software \
         Vulkan driver (Debian/Ubuntu: `apt-get install mesa-vulkan-drivers`); WGPU_BACKEND=vulkan|gl \
         selects a backend"
    )]
    /// No adapter (the reason wgpu gave).
    NoAdapter(String),
    #[error("the GPU adapter '{adapter}' refused a device: {reason}")]
    /// The adapter refused a device.
    NoDevice {
        /// The adapter's name.
        adapter: String,
        /// What went wrong.
        reason: String,
    },
    /// Any other wgpu failure.
    #[error("GPU error: {0}")]
    Wgpu(String),
}

/// A device and its queue, and what the device can do: painterly's own choice of adapter
/// ([`Gpu::new`]) or a caller's device ([`Gpu::from_device`]).
#[derive(Clone)]
pub struct Gpu {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// The adapter behind the device.
    pub info: wgpu::AdapterInfo,
    /// Whether passes carry timestamp queries.
    pub timestamps: bool,
    /// The limits the device was created with.
    pub limits: DeviceLimits,
    /// On a device painterly made: the first error no error scope caught, or the device's
    /// loss, as a message ([`Gpu::take_error`]). wgpu's default handler would panic instead.
    escaped: std::sync::Arc<std::sync::Mutex<Option<String>>>,
}

impl Gpu {
    /// The adapter wgpu prefers (WGPU_BACKEND and WGPU_ADAPTER_NAME are honoured), with every
    /// limit the adapter offers, so the stroke buffer can grow past the default 128 MiB binding.
    pub fn new() -> Result<Self, GpuError> {
        pollster::block_on(Self::new_async())
    }

    async fn new_async() -> Result<Self, GpuError> {
        let descriptor = wgpu::InstanceDescriptor::new_without_display_handle_from_env;
        if wgpu::Backends::from_env().is_none() {
            // Vulkan, Metal or DX12 first, GL only if none of them has an adapter: merely
            // creating the GL backend probes EGL's Wayland platform, which prints
            // "error: XDG_RUNTIME_DIR is invalid or not set" where that variable is unset (CI,
            // containers) on a run that then succeeds on Vulkan.
            let primary = wgpu::InstanceDescriptor {
                backends: wgpu::Backends::PRIMARY,
                ..descriptor()
            };
            if let Ok((_, gpu)) = Self::request(&wgpu::Instance::new(primary), None).await {
                return Ok(gpu);
            }
        }
        Ok(Self::request(&wgpu::Instance::new(descriptor()), None)
            .await?
            .1)
    }

    /// An adapter of one of `backends` (`wgpu::Backends::VULKAN`, `GL`, ...), whatever
    /// WGPU_BACKEND says: for a front end that lets its user choose (the Python package's
    /// `Renderer(backend=...)`).
    pub fn with_backends(backends: wgpu::Backends) -> Result<Self, GpuError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends,
            ..wgpu::InstanceDescriptor::new_without_display_handle_from_env()
        });
        Ok(pollster::block_on(Self::request(&instance, None))?.1)
    }

    /// A caller's device and queue (cheap handles, cloned): its features decide whether passes
    /// are timed, its limits (those it was created with) size the frame's buffers.
    pub fn from_device(device: &wgpu::Device, queue: &wgpu::Queue) -> Self {
        let limits = device.limits();
        Self {
            info: device.adapter_info(),
            timestamps: device.features().contains(wgpu::Features::TIMESTAMP_QUERY),
            limits: DeviceLimits::from_wgpu(&limits),
            device: device.clone(),
            queue: queue.clone(),
            // The caller's device keeps the caller's error handlers.
            escaped: Default::default(),
        }
    }

    /// As [`Gpu::new`], on `instance`, with an adapter that can present to `surface` if given;
    /// the adapter is returned too (a surface's capabilities need it).
    pub async fn request(
        instance: &wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<(wgpu::Adapter, Self), GpuError> {
        let options = wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            compatible_surface: surface,
            ..Default::default()
        };
        let adapter = instance
            .request_adapter(&options)
            .await
            .map_err(|e| GpuError::NoAdapter(e.to_string()))?;
        let info = adapter.get_info();
        // Timestamps where the adapter has them; indirect draws from a first instance past 0
        // (an OpenRaster file's stroke layer per coarse-to-fine layer) where it has those.
        let required_features = adapter.features()
            & (wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::INDIRECT_FIRST_INSTANCE);
        let required_limits = adapter.limits();
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("painterly.device"),
                required_features,
                required_limits: required_limits.clone(),
                ..Default::default()
            })
            .await
            .map_err(|e| GpuError::NoDevice {
                adapter: info.name.clone(),
                reason: e.to_string(),
            })?;
        let escaped: std::sync::Arc<std::sync::Mutex<Option<String>>> = Default::default();
        let keep = |slot: &std::sync::Arc<std::sync::Mutex<Option<String>>>, message: String| {
            log::error!("{message}");
            let mut first = slot.lock().unwrap_or_else(|e| e.into_inner());
            first.get_or_insert(message);
        };
        let (slot, backend, name) = (escaped.clone(), info.backend, info.name.clone());
        device.on_uncaptured_error(std::sync::Arc::new(move |e: wgpu::Error| {
            keep(
                &slot,
                format!(
                    "GPU error: {} (on the {backend:?} backend, {name})",
                    innermost_cause(&e).trim()
                ),
            );
        }));
        let (slot, backend, name) = (escaped.clone(), info.backend, info.name.clone());
        device.set_device_lost_callback(move |reason, message| {
            // Dropping the device at exit is a loss too, and no error.
            if reason != wgpu::DeviceLostReason::Destroyed {
                keep(
                    &slot,
                    format!("the GPU device was lost ({reason:?}: {message}) on the {backend:?} backend, {name}"),
                );
            }
        });
        let gpu = Self {
            device,
            queue,
            info,
            timestamps: required_features.contains(wgpu::Features::TIMESTAMP_QUERY),
            limits: DeviceLimits::from_wgpu(&required_limits),
            escaped,
        };
        Ok((adapter, gpu))
    }

    /// Runs `make` (pipeline creation) inside validation and internal error scopes: an error
    /// this backend raises there (a shader it cannot translate) is returned, naming the
    /// backend, the adapter and `what` was being built, instead of reaching wgpu's default
    /// handler, which panics.
    ///
    /// In a browser (wasm32) an error scope resolves only once control returns to the page's
    /// event loop, so nothing can wait for one here: `make` runs unscoped and its errors reach
    /// the device's uncaptured-error handler, which the embedding page installs.
    pub fn checked<V>(&self, what: &str, make: impl FnOnce() -> V) -> anyhow::Result<V> {
        #[cfg(target_arch = "wasm32")]
        {
            let _ = what;
            return Ok(make());
        }
        #[cfg(not(target_arch = "wasm32"))]
        self.checked_native(what, make)
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn checked_native<V>(&self, what: &str, make: impl FnOnce() -> V) -> anyhow::Result<V> {
        let validation = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let internal = self.device.push_error_scope(wgpu::ErrorFilter::Internal);
        let v = make();
        let internal = pollster::block_on(internal.pop());
        let validation = pollster::block_on(validation.pop());
        let Some(e) = internal.or(validation) else {
            return Ok(v);
        };
        let cause = innermost_cause(&e);
        anyhow::bail!(
            "the {:?} backend ({}) cannot build {what}: {}; --pipeline vertex needs no compute \
             shaders, or choose another backend with WGPU_BACKEND (vulkan, metal, dx12, gl)",
            self.info.backend,
            self.info.name,
            cause.trim()
        )
    }

    /// The `what` of a validation or out-of-memory error a frame's scope caught, with the
    /// backend named.
    pub fn describe_error(&self, e: &wgpu::Error) -> String {
        format!(
            "{} (on the {:?} backend, {})",
            innermost_cause(e).trim(),
            self.info.backend,
            self.info.name
        )
    }

    /// The first error that escaped every error scope, or the device's loss, since the last
    /// call (on a device painterly made; a caller's device keeps the caller's handlers).
    pub fn take_error(&self) -> Option<String> {
        self.escaped
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .take()
    }

    /// One line naming the adapter, its backend and driver.
    pub fn describe(&self) -> String {
        let i = &self.info;
        format!(
            "{} ({:?}, {:?}, driver {} {})",
            i.name, i.backend, i.device_type, i.driver, i.driver_info
        )
    }

    /// Waits until all submitted work is done.
    pub fn wait(&self) -> Result<(), GpuError> {
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map(|_| ())
            .map_err(|e| GpuError::Wgpu(e.to_string()))
    }
}

/// The innermost cause of a wgpu error, which says what failed ("Internal error: WGSL
/// `textureLoad` from depth textures is not supported in GLSL"); the outer ones only wrap it
/// ("Validation Error").
fn innermost_cause(e: &wgpu::Error) -> String {
    let mut cause = e.to_string();
    let mut source = std::error::Error::source(e);
    while let Some(s) = source {
        let text = s.to_string();
        if !text.trim().is_empty() {
            cause = text;
        }
        source = s.source();
    }
    cause
}
