//! `painterly view`: a window to turn the model in while the strokes follow, with a live
//! parameter panel (egui), an overlay of fps, strokes and per-pass GPU time, screenshots and a
//! vsync switch. Each frame is the headless renderer's frame ([`Renderer::render_frame`] of the mesh
//! uploaded once, nothing read
//! back), drawn onto the window by the blit pass, with egui on top.
//!
//! Mouse: left drag orbits, right or middle drag pans, the wheel zooms. Keys: arrows orbit,
//! shift + arrows pan, `+`/`-` zoom, `R` resets the view, `P` writes a screenshot, `V` switches
//! vsync, `H` hides the panel, `Esc` quits. A screenshot is the painted picture without the
//! panel or the overlay, the same bytes `painterly render` writes for the same view.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use anyhow::{Context, Result};
use glam::Vec3;
use winit::application::ApplicationHandler;
use winit::dpi::{PhysicalPosition, PhysicalSize};
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key, ModifiersState, NamedKey};
use winit::window::{Window, WindowId};

use crate::gpu::{Gpu, Timings, read_texture};
use crate::render::Readback;
use crate::render::Renderer;
use crate::render::blit::BlitPass;
use crate::render::surface::{SurfaceError, SurfaceOptions, WindowSurface};
use crate::render::{Frame, MeshHandle};
use crate::scene::Scene;
use crate::scene::brush::BrushKind;
use crate::scene::camera::OrbitCamera;
use crate::settings::Pipeline;
use crate::settings::RenderSettings;
use crate::settings::effects::{Anchor, DirectionSource, Effect};
use crate::settings::params::Param;
use crate::settings::scene_file::SceneSpec;

mod panel;
use panel::{Overlay, UiState, draw_ui};

/// How the viewer runs.
#[derive(Clone, Debug, Default)]
pub struct ViewOptions {
    /// Render this many frames, then exit (writing `screenshot` if given).
    pub frames: Option<u32>,
    /// Where `P` (or the end of `frames`) writes the picture.
    pub screenshot: Option<PathBuf>,
    /// Present with vsync.
    pub vsync: bool,
    /// At the end of `frames`, also write the whole window (picture, panel and overlay) here.
    pub window_screenshot: Option<PathBuf>,
    /// Window sizes to request, one per frame from the first (for the resize test; 0x0 is
    /// what a minimised window reports).
    pub resizes: Vec<(u32, u32)>,
}

/// Opens the window and runs until it is closed (or `frames` are done).
/// Largest window side asked for (X11 sizes are 16-bit; GPUs rarely draw more than this).
pub const MAX_WINDOW_SIDE: u32 = 16384;

/// Opens the window and runs until it is closed (or `options.frames` are done).
pub fn run(spec: SceneSpec, options: ViewOptions) -> Result<()> {
    let (w, h) = (spec.settings.width, spec.settings.height);
    if !(1..=MAX_WINDOW_SIDE).contains(&w) || !(1..=MAX_WINDOW_SIDE).contains(&h) {
        anyhow::bail!(
            "a {w}x{h} window is impossible: --width and --height must be within 1..={MAX_WINDOW_SIDE} for the viewer"
        );
    }
    let (scene, name) = spec.build()?;
    let event_loop = EventLoop::new().context(
        "cannot open a window: no display was found (set DISPLAY or WAYLAND_DISPLAY, or run under xvfb-run)",
    )?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let mut app = App {
        home: scene.camera,
        settings: spec.settings.clone(),
        directions: spec.settings.effects.mesh_directions(),
        spec,
        name,
        scene,
        mesh: None,
        others: Vec::new(),
        options,
        gfx: None,
        drag: None,
        cursor: None,
        modifiers: ModifiersState::empty(),
        frames: 0,
        ticks: 0,
        fps: 0.0,
        last_frame: None,
        clock: Instant::now(),
        timings: None,
        strokes: 0,
        canvas: None,
        status: String::new(),
        overlay: Overlay::default(),
        panel: true,
        result: Ok(()),
    };
    let start = Instant::now();
    event_loop
        .run_app(&mut app)
        .context("the window's event loop failed")?;
    let seconds = start.elapsed().as_secs_f64();
    if app.result.is_ok() && app.frames > 0 {
        println!(
            "{} frames in {seconds:.2} s ({:.1} fps, window opening included)",
            app.frames,
            app.frames as f64 / seconds
        );
    }
    app.result
}

struct Gfx {
    window: Arc<Window>,
    surface: WindowSurface<'static>,
    renderer: Renderer,
    blit: BlitPass,
    egui: egui::Context,
    egui_state: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
    /// The panel and overlay as last drawn, kept until they change.
    panel: Option<PanelLayer>,
}

impl Gfx {
    /// Draws egui's `jobs` into the panel layer (made anew at a new window size) unless it
    /// holds them already; returns egui's extra command buffers, to submit before `encoder`.
    fn draw_panel(
        &mut self,
        encoder: &mut wgpu::CommandEncoder,
        jobs: Vec<egui::ClippedPrimitive>,
        pixels_per_point: f32,
        textures: &egui::TexturesDelta,
    ) -> Vec<wgpu::CommandBuffer> {
        let size = <[u32; 2]>::from(self.surface.size());
        let fresh = textures.set.is_empty()
            && self
                .panel
                .as_ref()
                .is_some_and(|l| l.holds(&jobs, pixels_per_point, size));
        if fresh {
            return Vec::new();
        }
        let (device, queue) = (&self.renderer.gpu.device, &self.renderer.gpu.queue);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: size,
            pixels_per_point,
        };
        for (id, deltas) in &textures.set {
            for delta in deltas {
                self.egui_renderer.update_texture(device, queue, *id, delta);
            }
        }
        let extra = self
            .egui_renderer
            .update_buffers(device, queue, encoder, &jobs, &screen);
        let layer = match self.panel.take() {
            Some(l) if [l.texture.width(), l.texture.height()] == size => l,
            _ => {
                let texture = crate::render::core::bindings::texture_2d(
                    device,
                    "painterly.viewer.panel",
                    (size[0], size[1]),
                    self.surface.format(),
                    wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
                );
                let view = texture.create_view(&Default::default());
                PanelLayer {
                    texture,
                    view,
                    jobs: Vec::new(),
                    pixels_per_point,
                }
            }
        };
        let pass = crate::render::core::bindings::fullscreen_pass(
            encoder,
            "painterly.viewer.egui",
            &layer.view,
            None,
        );
        self.egui_renderer
            .render(&mut pass.forget_lifetime(), &jobs, &screen);
        self.panel = Some(PanelLayer {
            jobs,
            pixels_per_point,
            ..layer
        });
        extra
    }
}

/// The panel and the overlay drawn into a texture of the window's size and format
/// (premultiplied, transparent around them), and what was drawn: the blit puts it over each
/// frame's picture, and egui draws it again only when its triangles or textures change (on
/// llvmpipe egui's pass cost about 22 ms of a 1280x720 frame).
struct PanelLayer {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    jobs: Vec<egui::ClippedPrimitive>,
    pixels_per_point: f32,
}

impl PanelLayer {
    /// Whether it holds `jobs` at this size and scale already.
    fn holds(
        &self,
        jobs: &[egui::ClippedPrimitive],
        pixels_per_point: f32,
        size: [u32; 2],
    ) -> bool {
        use egui::epaint::Primitive;
        let same = |a: &egui::ClippedPrimitive, b: &egui::ClippedPrimitive| {
            a.clip_rect == b.clip_rect
                && match (&a.primitive, &b.primitive) {
                    (Primitive::Mesh(x), Primitive::Mesh(y)) => x == y,
                    _ => false,
                }
        };
        self.pixels_per_point == pixels_per_point
            && [self.texture.width(), self.texture.height()] == size
            && self.jobs.len() == jobs.len()
            && self.jobs.iter().zip(jobs).all(|(a, b)| same(a, b))
    }
}

struct App {
    spec: SceneSpec,
    name: String,
    scene: Scene,
    /// The scene's mesh on the GPU, uploaded once per prepared mesh.
    mesh: Option<MeshHandle>,
    /// The scene's other objects, uploaded with the model.
    others: Vec<MeshHandle>,
    home: OrbitCamera,
    /// What the panel edits; width and height follow the window.
    settings: RenderSettings,
    /// The mesh directions the scene was prepared with.
    directions: Option<crate::scene::mesh::DirectionSource>,
    options: ViewOptions,
    gfx: Option<Gfx>,
    drag: Option<MouseButton>,
    cursor: Option<PhysicalPosition<f64>>,
    modifiers: ModifiersState,
    /// Frames drawn, and redraws asked for (drawn or not).
    frames: u32,
    ticks: u32,
    fps: f64,
    last_frame: Option<Instant>,
    /// When the window opened: an animated model plays from there.
    clock: Instant,
    timings: Option<Timings>,
    strokes: u32,
    /// The last painted picture (what a screenshot writes).
    canvas: Option<wgpu::Texture>,
    status: String,
    overlay: Overlay,
    panel: bool,
    result: Result<()>,
}

impl App {
    fn fail(&mut self, event_loop: &ActiveEventLoop, e: anyhow::Error) {
        self.result = Err(e);
        event_loop.exit();
    }

    fn init(&mut self, event_loop: &ActiveEventLoop) -> Result<Gfx> {
        let attributes = Window::default_attributes()
            .with_title(format!("painterly: {}", self.name))
            .with_inner_size(PhysicalSize::new(self.settings.width, self.settings.height));
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .context("cannot create a window")?,
        );
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle_from_env(
                Box::new(event_loop.owned_display_handle()),
            ));
        let surface = instance
            .create_surface(window.clone())
            .context("cannot draw into the window (no surface)")?;
        let (adapter, gpu) = pollster::block_on(Gpu::request(&instance, Some(&surface)))?;
        let size = window.inner_size();
        let extra_usage = match self.options.window_screenshot {
            Some(_) => wgpu::TextureUsages::COPY_SRC,
            None => wgpu::TextureUsages::empty(),
        };
        let options = SurfaceOptions {
            size: (size.width, size.height),
            present_mode: present_mode(self.options.vsync),
            extra_usage,
        };
        let surface = match WindowSurface::new(surface, &adapter, &gpu.device, options) {
            Err(SurfaceError::Usage(..)) => anyhow::bail!(
                "--window-screenshot: this window's surface cannot be read back (no COPY_SRC); use --screenshot for the picture alone"
            ),
            other => other?,
        };
        let format = surface.format();
        let egui = egui::Context::default();
        let egui_state = egui_winit::State::new(
            egui.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            Some(gpu.limits.max_texture_dimension_2d as usize),
        );
        let egui_renderer = egui_wgpu::Renderer::new(&gpu.device, format, Default::default());
        let blit = BlitPass::new(&gpu.device, format);
        eprintln!("adapter: {}", gpu.describe());
        Ok(Gfx {
            window,
            surface,
            renderer: Renderer::from_gpu(gpu)
                .with_seed_cache(crate::scene::mesh::seed_cache::SeedCache::user()),
            blit,
            egui,
            egui_state,
            egui_renderer,
            panel: None,
        })
    }

    /// Re-prepares the mesh when the panel changed which directions it needs.
    fn sync_scene(&mut self) -> Result<()> {
        let wanted = self.settings.effects.mesh_directions();
        if wanted != self.directions {
            let mut spec = self.spec.clone();
            spec.settings = self.settings.clone();
            let camera = self.scene.camera;
            self.scene = spec.build()?.0;
            self.scene.camera = camera;
            self.mesh = None;
            self.directions = wanted;
        }
        Ok(())
    }

    fn frame(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        let Some(gfx) = self.gfx.as_ref() else {
            return Ok(());
        };
        // An error of the last frame's window half (blit, UI, present), or a lost device.
        if let Some(e) = gfx.renderer.gpu.take_error() {
            anyhow::bail!("{e}");
        }
        // Scripted resizes advance on every redraw, drawn or not (a minimised window draws none).
        self.ticks += 1;
        if let Some(&(w, h)) = self.options.resizes.get(self.ticks as usize - 1) {
            let _ = gfx.window.request_inner_size(PhysicalSize::new(w, h));
        }
        let size = gfx.window.inner_size();
        if size.width == 0 || size.height == 0 {
            // Minimised: nothing to draw into.
            return Ok(());
        }
        self.settings.width = size.width;
        self.settings.height = size.height;
        self.sync_scene()?;
        // An animated model plays its first animation in a loop, in real time.
        if let Some(k) = &self.scene.mesh.skin {
            let d = k.rig.duration();
            if d > 0.0 {
                self.scene.time = self.clock.elapsed().as_secs_f32() % d;
            }
        }
        let frame = self.render_scene()?;
        let gfx = self.gfx.as_mut().expect("checked above");
        let Some(surface_frame) = gfx.surface.acquire(&gfx.renderer.gpu.device)? else {
            return Ok(());
        };
        let surface_texture = surface_frame.texture;
        // The blit writes the surface in its own format (decoding sRGB where it encodes it).
        let target = surface_texture
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        let mut encoder =
            gfx.renderer
                .gpu
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("painterly.viewer"),
                });
        // The panel and the overlay: drawn into the panel layer when they changed.
        let input = gfx.egui_state.take_egui_input(&gfx.window);
        let mut ui_state = UiState {
            settings: self.settings.clone(),
            panel: self.panel,
            vsync: self.options.vsync,
            screenshot: false,
            reset: false,
        };
        let overlay =
            self.overlay
                .text(self.fps, self.strokes, self.timings.as_ref(), &self.status);
        let output = gfx.egui.run_ui(input, |ui| {
            draw_ui(ui, &mut ui_state, overlay);
        });
        gfx.egui_state
            .handle_platform_output(&gfx.window, output.platform_output);
        let pixels_per_point = output.pixels_per_point;
        let jobs = gfx.egui.tessellate(output.shapes, pixels_per_point);
        let extra = gfx.draw_panel(&mut encoder, jobs, pixels_per_point, &output.textures_delta);
        let (device, queue) = (&gfx.renderer.gpu.device, &gfx.renderer.gpu.queue);
        let layer = gfx.panel.as_ref().expect("drawn above");
        gfx.blit
            .encode(device, &mut encoder, &frame.canvas, &layer.view, &target);
        queue.submit(extra.into_iter().chain([encoder.finish()]));
        let last = self.options.frames.is_some_and(|n| self.frames + 1 >= n);
        if let (true, Some(path)) = (last, &self.options.window_screenshot) {
            write_window(&gfx.renderer.gpu, &surface_texture.texture, path)?;
        }
        gfx.window.pre_present_notify();
        queue.present(surface_texture);
        for id in &output.textures_delta.free {
            gfx.egui_renderer.free_texture(id);
        }
        self.canvas = Some(frame.canvas);
        self.frames += 1;

        self.apply_panel(ui_state, event_loop)
    }

    /// The scene's frame, painted into the renderer's canvas (the meshes uploaded on first
    /// use), and the frame rate's running mean.
    fn render_scene(&mut self) -> Result<crate::render::FrameOutput> {
        let gfx = self.gfx.as_mut().context("no window yet")?;
        if self.mesh.is_none() {
            self.mesh = Some(gfx.renderer.upload_mesh(&self.scene.mesh)?);
            self.others = self
                .scene
                .others
                .iter()
                .map(|o| gfx.renderer.upload_mesh(&o.mesh))
                .collect::<Result<_, _>>()?;
        }
        let objects = crate::render::scene_objects(
            &self.scene,
            self.mesh.as_ref().expect("uploaded above"),
            &self.others,
        );
        // A file's light stays in the world as the view orbits.
        let lit = self.scene.lit(&self.settings, &self.scene.camera.view());
        let frame = gfx.renderer.render_frame(
            &Frame::orbit(&objects, &self.scene.camera, &lit),
            Readback::NONE,
        )?;
        self.strokes = frame.args.instance_count;
        self.timings = Some(frame.timings.clone());
        let now = Instant::now();
        if let Some(last) = self.last_frame {
            let dt = now.duration_since(last).as_secs_f64().max(1e-6);
            self.fps = if self.fps == 0.0 {
                1.0 / dt
            } else {
                0.9 * self.fps + 0.1 / dt
            };
        }
        self.last_frame = Some(now);

        Ok(frame)
    }

    /// What the panel changed, and the end of a scripted run.
    fn apply_panel(&mut self, mut ui_state: UiState, event_loop: &ActiveEventLoop) -> Result<()> {
        if ui_state.vsync != self.options.vsync {
            self.set_vsync(ui_state.vsync);
        }
        self.panel = ui_state.panel;
        if ui_state.reset {
            self.scene.camera = self.home;
        }
        ui_state.settings.width = self.settings.width;
        ui_state.settings.height = self.settings.height;
        if ui_state.settings.check().is_ok() {
            self.settings = ui_state.settings;
        }
        if ui_state.screenshot {
            self.screenshot()?;
        }
        if let Some(n) = self.options.frames
            && self.frames >= n
        {
            if self.options.screenshot.is_some() {
                self.screenshot()?;
            }
            event_loop.exit();
        }
        Ok(())
    }

    fn set_vsync(&mut self, on: bool) {
        self.options.vsync = on;
        if let Some(gfx) = self.gfx.as_mut() {
            gfx.surface
                .set_present_mode(&gfx.renderer.gpu.device, present_mode(on));
        }
    }

    fn screenshot(&mut self) -> Result<()> {
        let (Some(gfx), Some(canvas)) = (self.gfx.as_ref(), self.canvas.as_ref()) else {
            return Ok(());
        };
        let path = self
            .options
            .screenshot
            .clone()
            .unwrap_or_else(|| PathBuf::from(format!("painterly-view-{:05}.png", self.frames)));
        let (w, h) = (canvas.width(), canvas.height());
        let pixels = read_texture(&gfx.renderer.gpu, canvas, wgpu::TextureAspect::All, 4)?;
        let image = image::RgbaImage::from_raw(w, h, pixels)
            .context("screenshot readback has the wrong size")?;
        crate::app::output::write_png(&image, &path)?;
        self.status = format!("wrote {}", path.display());
        println!("wrote {} ({w}x{h})", path.display());
        Ok(())
    }

    fn orbit(&mut self, dyaw: f32, dpitch: f32) {
        let c = &mut self.scene.camera;
        c.yaw_deg = (c.yaw_deg + dyaw).rem_euclid(360.0);
        c.pitch_deg = (c.pitch_deg + dpitch).clamp(-89.0, 89.0);
    }

    fn zoom(&mut self, factor: f32) {
        let c = &mut self.scene.camera;
        c.distance =
            (c.distance * factor).clamp(self.home.radius * 0.05, self.home.distance * 20.0);
    }

    /// Moves the target in the view plane by a share of the distance.
    fn pan(&mut self, right: f32, up: f32) {
        let c = &mut self.scene.camera;
        let view = c.view();
        let (r, u) = (
            Vec3::new(view.x_axis.x, view.y_axis.x, view.z_axis.x),
            Vec3::new(view.x_axis.y, view.y_axis.y, view.z_axis.y),
        );
        let step = c.distance;
        c.target += (r * right + u * up) * step;
        // The clip planes must still bracket the model.
        c.radius = self.home.radius + (c.target - self.home.target).length();
    }

    fn key(&mut self, key: &Key) -> Result<bool> {
        let shift = self.modifiers.shift_key();
        match key {
            Key::Named(NamedKey::ArrowLeft) if shift => self.pan(-0.05, 0.0),
            Key::Named(NamedKey::ArrowRight) if shift => self.pan(0.05, 0.0),
            Key::Named(NamedKey::ArrowUp) if shift => self.pan(0.0, 0.05),
            Key::Named(NamedKey::ArrowDown) if shift => self.pan(0.0, -0.05),
            Key::Named(NamedKey::ArrowLeft) => self.orbit(-5.0, 0.0),
            Key::Named(NamedKey::ArrowRight) => self.orbit(5.0, 0.0),
            Key::Named(NamedKey::ArrowUp) => self.orbit(0.0, 5.0),
            Key::Named(NamedKey::ArrowDown) => self.orbit(0.0, -5.0),
            Key::Named(NamedKey::Escape) => return Ok(true),
            Key::Character(c) => match c.as_str() {
                "+" | "=" => self.zoom(0.9),
                "-" => self.zoom(1.0 / 0.9),
                "r" | "R" => self.scene.camera = self.home,
                "p" | "P" => self.screenshot()?,
                "v" | "V" => self.set_vsync(!self.options.vsync),
                "h" | "H" => self.panel = !self.panel,
                _ => {}
            },
            _ => {}
        }
        Ok(false)
    }
}

fn present_mode(vsync: bool) -> wgpu::PresentMode {
    if vsync {
        wgpu::PresentMode::AutoVsync
    } else {
        wgpu::PresentMode::AutoNoVsync
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_some() {
            return;
        }
        match self.init(event_loop) {
            Ok(gfx) => {
                gfx.window.request_redraw();
                self.gfx = Some(gfx);
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        let consumed = match self.gfx.as_mut() {
            Some(gfx) => gfx.egui_state.on_window_event(&gfx.window, &event).consumed,
            None => return,
        };
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                let gfx = self.gfx.as_mut().expect("checked above");
                gfx.surface
                    .resize(&gfx.renderer.gpu.device, size.width, size.height);
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.frame(event_loop) {
                    self.fail(event_loop, e);
                }
            }
            WindowEvent::ModifiersChanged(m) => self.modifiers = m.state(),
            WindowEvent::KeyboardInput { event, .. }
                if !consumed && event.state == ElementState::Pressed =>
            {
                match self.key(&event.logical_key) {
                    Ok(true) => event_loop.exit(),
                    Ok(false) => {}
                    Err(e) => self.fail(event_loop, e),
                }
            }
            WindowEvent::MouseInput { state, button, .. } => {
                self.drag = (state == ElementState::Pressed && !consumed).then_some(button);
            }
            WindowEvent::CursorMoved { position, .. } => {
                if let (Some(button), Some(last)) = (self.drag, self.cursor) {
                    let (dx, dy) = ((position.x - last.x) as f32, (position.y - last.y) as f32);
                    match button {
                        MouseButton::Left => self.orbit(-0.3 * dx, 0.3 * dy),
                        _ => {
                            let h = self.settings.height.max(1) as f32;
                            self.pan(-dx / h, dy / h);
                        }
                    }
                }
                self.cursor = Some(position);
            }
            WindowEvent::MouseWheel { delta, .. } if !consumed => {
                let lines = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                self.zoom(0.9f32.powf(lines));
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, _: &ActiveEventLoop) {
        if let Some(gfx) = &self.gfx {
            gfx.window.request_redraw();
        }
    }
}

/// Writes the window's surface texture `t` to `path` as a PNG (BGRA swapped to RGBA).
fn write_window(gpu: &crate::gpu::Gpu, t: &wgpu::Texture, path: &std::path::Path) -> Result<()> {
    let mut pixels = read_texture(gpu, t, wgpu::TextureAspect::All, 4)?;
    if matches!(
        t.format(),
        wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
    ) {
        for p in pixels.chunks_exact_mut(4) {
            p.swap(0, 2);
        }
    }
    let image = image::RgbaImage::from_raw(t.width(), t.height(), pixels)
        .context("window readback has the wrong size")?;
    crate::app::output::write_png(&image, path)?;
    println!("wrote {} (the window)", path.display());
    Ok(())
}
