//! GPU errors reach the caller as errors: one that escapes every error scope on a device
//! painterly made is kept (wgpu's default handler would panic) and the next frame fails with it.

use painterly::gpu::Gpu;
use painterly::settings::scene_file::SceneSpec;
use painterly::{Readback, Renderer};

#[test]
fn an_error_outside_any_scope_is_kept_and_fails_the_next_frame() {
    let gpu = Gpu::new().expect("a GPU adapter (install mesa-vulkan-drivers)");
    assert_eq!(gpu.take_error(), None);
    // A mappable storage buffer is invalid without MAPPABLE_PRIMARY_BUFFERS.
    let _bad = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("test.invalid"),
        size: 16,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::STORAGE,
        mapped_at_creation: false,
    });
    let message = gpu.take_error().expect("the error was kept");
    assert!(message.starts_with("GPU error: "), "{message}");
    assert!(message.contains("backend"), "{message}");
    assert_eq!(gpu.take_error(), None, "taken once");

    // The same kind of error between frames: the next frame reports it.
    let renderer = Renderer::from_gpu(gpu);
    let spec = SceneSpec::builtin("torus").unwrap();
    let mut s = spec.settings.clone();
    (s.width, s.height) = (64, 36);
    let scene = spec.build().unwrap().0;
    assert!(renderer.render(&scene, &s, Readback::NONE).is_ok());
    let _bad = renderer.gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("test.invalid"),
        size: 16,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::STORAGE,
        mapped_at_creation: false,
    });
    let Err(e) = renderer.render(&scene, &s, Readback::NONE) else {
        panic!("the frame after an escaped error succeeded");
    };
    assert!(format!("{e:#}").contains("GPU error"), "{e:#}");
    assert!(renderer.render(&scene, &s, Readback::NONE).is_ok());
}
