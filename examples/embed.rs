//! painterly inside a program that owns its window, device, surface and frame loop: painterly
//! paints into the program's own surface texture through the embedding API. Drag with the left
//! mouse button to orbit; the wheel zooms.
//!
//! `cargo run --release --example embed [-- --frames N]` (with `--frames`, it exits after N
//! frames and prints the frame rate).

use std::sync::Arc;
use std::time::Instant;

use painterly::render::surface::{SurfaceOptions, WindowSurface};
use painterly::render::{Frame, MeshHandle, Object};
use painterly::scene::camera::OrbitCamera;
use painterly::scene::mesh::shapes::Builtin;
use painterly::{RenderSettings, Renderer};
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::window::{Window, WindowId};

/// What the program keeps per window: its own wgpu objects, and painterly's renderer on them.
struct Gfx {
    window: Arc<Window>,
    surface: WindowSurface<'static>,
    device: wgpu::Device,
    queue: wgpu::Queue,
    renderer: Renderer,
    mesh: MeshHandle,
}

struct App {
    gfx: Option<Gfx>,
    camera: OrbitCamera,
    settings: RenderSettings,
    drag: bool,
    cursor: Option<(f64, f64)>,
    frames_left: Option<u32>,
    drawn: u32,
    start: Option<Instant>,
    error: Option<anyhow::Error>,
}

impl App {
    fn init(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<Gfx> {
        let window = Arc::new(
            event_loop.create_window(
                Window::default_attributes()
                    .with_title("painterly embedded")
                    .with_inner_size(winit::dpi::PhysicalSize::new(960, 600)),
            )?,
        );
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle_from_env(
                Box::new(event_loop.owned_display_handle()),
            ));
        let surface = instance.create_surface(window.clone())?;
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            compatible_surface: Some(&surface),
            ..Default::default()
        }))?;
        // The program's own device; every limit the adapter has lets painterly's stroke buffer
        // grow past the default 128 MiB binding.
        let (device, queue) =
            pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
                label: Some("embed.device"),
                required_limits: adapter.limits(),
                ..Default::default()
            }))?;
        // A format painterly paints into, directly or through a non-sRGB view.
        let size = window.inner_size();
        let surface = WindowSurface::new(
            surface,
            &adapter,
            &device,
            SurfaceOptions {
                size: (size.width, size.height),
                ..Default::default()
            },
        )?;

        let renderer = Renderer::new(&device, &queue);
        let mesh = renderer.upload_mesh(&Builtin::Knot.mesh().prepare()?)?;
        self.camera = OrbitCamera::fit(&mesh.bounds(), 0.0, 20.0, 35.0, 1.6);
        Ok(Gfx {
            window,
            surface,
            device,
            queue,
            renderer,
            mesh,
        })
    }

    fn draw(&mut self) -> anyhow::Result<()> {
        let Some(g) = &self.gfx else { return Ok(()) };
        let Some(frame) = g.surface.acquire(&g.device)? else {
            return Ok(());
        };
        let target = frame.target();
        let objects = [Object::new(&g.mesh)];
        let aspect = target.width as f32 / target.height as f32;
        let mut encoder = g.device.create_command_encoder(&Default::default());
        // The program's own passes would go here, before or after painterly's.
        g.renderer.encode(
            &mut encoder,
            &target,
            &Frame {
                camera: self.camera.camera(aspect),
                objects: &objects,
                settings: &self.settings,
            },
        )?;
        g.queue.submit([encoder.finish()]);
        g.window.pre_present_notify();
        frame.present(&g.queue);
        self.drawn += 1;
        Ok(())
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_none() {
            match self.init(event_loop) {
                Ok(g) => self.gfx = Some(g),
                Err(e) => {
                    self.error = Some(e);
                    event_loop.exit();
                }
            }
            self.start = Some(Instant::now());
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) if size.width > 0 && size.height > 0 => {
                if let Some(g) = &mut self.gfx {
                    g.surface.resize(&g.device, size.width, size.height);
                }
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.draw() {
                    self.error = Some(e);
                    event_loop.exit();
                }
                if let Some(n) = &mut self.frames_left {
                    *n = n.saturating_sub(1);
                    if *n == 0 {
                        event_loop.exit();
                    }
                }
            }
            WindowEvent::MouseInput {
                state,
                button: MouseButton::Left,
                ..
            } => {
                self.drag = state == ElementState::Pressed;
            }
            WindowEvent::CursorMoved { position, .. } => {
                if let (true, Some((x, y))) = (self.drag, self.cursor) {
                    self.camera.yaw_deg -= 0.3 * (position.x - x) as f32;
                    self.camera.pitch_deg =
                        (self.camera.pitch_deg + 0.3 * (position.y - y) as f32).clamp(-89.0, 89.0);
                }
                self.cursor = Some((position.x, position.y));
            }
            WindowEvent::MouseWheel { delta, .. } => {
                let lines = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                self.camera.distance *= 0.9f32.powf(lines);
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, _: &ActiveEventLoop) {
        if let Some(g) = &self.gfx {
            g.window.request_redraw();
        }
    }
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let frames_left = match args.iter().position(|a| a == "--frames") {
        Some(i) => Some(
            args.get(i + 1)
                .and_then(|n| n.parse().ok())
                .ok_or_else(|| anyhow::anyhow!("--frames needs a number of frames"))?,
        ),
        None => None,
    };
    let mut app = App {
        gfx: None,
        // Fitted to the mesh once it is uploaded.
        camera: OrbitCamera {
            target: glam::Vec3::ZERO,
            distance: 1.0,
            yaw_deg: 0.0,
            pitch_deg: 0.0,
            fov_y_deg: 35.0,
            radius: 1.0,
        },
        settings: RenderSettings::default(),
        drag: false,
        cursor: None,
        frames_left,
        drawn: 0,
        start: None,
        error: None,
    };
    EventLoop::new()?.run_app(&mut app)?;
    if let Some(e) = app.error {
        return Err(e);
    }
    if let Some(start) = app.start {
        let s = start.elapsed().as_secs_f64();
        println!(
            "{} frames in {s:.2} s ({:.1} fps)",
            app.drawn,
            app.drawn as f64 / s
        );
    }
    Ok(())
}
