//! painterly in the browser: the default scene (the knot of `scenes/knot.toml`) painted on the
//! page's WebGPU device through painterly's embedding API, with mouse orbit and zoom, a few live
//! controls, an overlay of strokes drawn and frame time, and a file picker (or drop) for an OBJ
//! or glTF model of your own.
//!
//! The page (`web/index.html`) holds the canvas and the controls; this module finds them by id.
//! Query parameters set the start: `width` and `height` (the canvas in pixels; default 960 x
//! 600), `cell`, `size`, `anchor` (`screen` or `surface`) and `layers`. The page writes what it
//! did into `#report` as JSON (adapter, frames, frame time, strokes drawn, the last error), for
//! people and for the browser test (`tests/browser.rs`).

use std::cell::RefCell;
use std::rc::Rc;

use painterly::render::surface::{SurfaceOptions, WindowSurface};
use painterly::render::{Frame, MeshHandle, Object};
use painterly::scene::camera::OrbitCamera;
use painterly::scene::mesh::{LoadedModel, parse_model};
use painterly::settings::effects::{Anchor, Effect};
use painterly::settings::params::Param;
use painterly::settings::scene_file::SceneSpec;
use painterly::{RenderSettings, Renderer};
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::{HtmlCanvasElement, HtmlInputElement, HtmlSelectElement};

/// The effects the page offers as check boxes, each the element whose id is its name
/// ([`Effect::name`]).
const EFFECT_BOXES: [Effect; 6] = [
    Effect::Underpainting,
    Effect::TangentAlign,
    Effect::DepthScale,
    Effect::ColorVariance,
    Effect::Impasto,
    Effect::Canvas,
];

/// Milliseconds between two updates of the overlay and the report (the frame time is the mean
/// over them).
const REPORT_MS: f64 = 500.0;

thread_local! {
    /// Errors the device raised outside any error scope (its uncaptured-error handler must be
    /// `Send + Sync`, so it reaches the page through this rather than through the app).
    static DEVICE_ERRORS: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
}

/// Everything one page holds.
struct App {
    /// Kept for the page's lifetime: the browser invalidates the device and canvas context of
    /// a dropped instance.
    _instance: wgpu::Instance,
    canvas: HtmlCanvasElement,
    surface: WindowSurface<'static>,
    device: wgpu::Device,
    queue: wgpu::Queue,
    adapter: String,
    renderer: Renderer,
    /// The model's objects (a glTF file's mesh nodes each one).
    meshes: Vec<MeshHandle>,
    model_name: String,
    camera: OrbitCamera,
    settings: RenderSettings,
    drag: Option<(f64, f64)>,
    /// Strokes drawn, read back from the indirect draw arguments a frame or two late.
    strokes: Rc<RefCell<Option<u32>>>,
    readback: wgpu::Buffer,
    readback_busy: Rc<RefCell<bool>>,
    frames: u32,
    /// performance.now() at the last report, and the frames since.
    window_start: f64,
    window_frames: u32,
    frame_ms: Option<f64>,
    error: Option<String>,
}

fn window() -> web_sys::Window {
    web_sys::window().expect("a page has a window")
}

fn document() -> web_sys::Document {
    window().document().expect("a page has a document")
}

fn element<T: JsCast>(id: &str) -> Result<T, String> {
    document()
        .get_element_by_id(id)
        .ok_or_else(|| format!("the page has no element #{id}"))?
        .dyn_into::<T>()
        .map_err(|_| format!("#{id} is not the kind of element painterly expects"))
}

fn now_ms() -> f64 {
    window().performance().map(|p| p.now()).unwrap_or(0.0)
}

/// Shows `message` in the page's error box (empty hides it).
fn show_error(message: &str) {
    if let Some(e) = document().get_element_by_id("error") {
        e.set_text_content(Some(message));
        let _ = e.set_attribute("class", if message.is_empty() { "hidden" } else { "" });
    }
    if !message.is_empty() {
        web_sys::console::error_1(&message.into());
    }
}

/// The query parameter `name`, parsed.
fn query<T: std::str::FromStr>(name: &str) -> Option<T> {
    let search = window().location().search().ok()?;
    let params = web_sys::UrlSearchParams::new_with_str(&search).ok()?;
    params.get(name)?.parse().ok()
}

/// The page's entry point.
#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        show_error(&format!("painterly stopped: {info}"));
    }));
    wasm_bindgen_futures::spawn_local(async {
        match App::new().await {
            Ok(app) => {
                let app = Rc::new(RefCell::new(app));
                if let Err(e) = listen(&app) {
                    show_error(&e);
                }
                animate(app);
            }
            Err(e) => {
                show_error(&e);
                write_report(&format!(
                    "{{\"ready\": false, \"error\": {}}}",
                    json_string(&e)
                ));
            }
        }
    });
}

impl App {
    async fn new() -> Result<Self, String> {
        let width = query("width").unwrap_or(960u32).clamp(1, 8192);
        let height = query("height").unwrap_or(600u32).clamp(1, 8192);
        let canvas: HtmlCanvasElement = element("view")?;
        canvas.set_width(width);
        canvas.set_height(height);

        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends: wgpu::Backends::BROWSER_WEBGPU,
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        });
        let surface = instance
            .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
            .map_err(|e| format!("this browser cannot paint into a WebGPU canvas: {e}"))?;
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                compatible_surface: Some(&surface),
                ..Default::default()
            })
            .await
            .map_err(|e| {
                format!(
                    "no WebGPU adapter ({e}): this page needs a browser with WebGPU enabled \
                     (Chrome or Edge 113+, Firefox 141+ on Windows, Safari 26+)"
                )
            })?;
        let info = adapter.get_info();
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("painterly-web.device"),
                // Every limit the adapter has: the stroke buffer grows with the density.
                required_limits: adapter.limits(),
                ..Default::default()
            })
            .await
            .map_err(|e| format!("the WebGPU adapter '{}' refused a device: {e}", info.name))?;
        device.set_device_lost_callback(|reason, message| {
            DEVICE_ERRORS.with(|errors| {
                errors.borrow_mut().push(format!(
                    "the WebGPU device was lost ({reason:?}): {message}"
                ))
            });
        });
        device.on_uncaptured_error(std::sync::Arc::new(|e: wgpu::Error| {
            DEVICE_ERRORS.with(|errors| errors.borrow_mut().push(e.to_string()));
        }));

        let surface = WindowSurface::new(
            surface,
            &adapter,
            &device,
            SurfaceOptions {
                size: (width, height),
                present_mode: wgpu::PresentMode::Fifo,
                ..Default::default()
            },
        )
        .map_err(|e| format!("the canvas: {e}"))?;

        // The default scene, as `painterly render` draws it with no arguments.
        let spec = SceneSpec::builtin("knot").map_err(|e| format!("{e:#}"))?;
        let mut settings = spec.settings.clone();
        (settings.width, settings.height) = (width, height);
        // The sliders' query values, each clamped into its row's range.
        for (id, p) in sliders() {
            if let Some(v) = query::<f64>(id) {
                p.set(&mut settings, p.clamp(v))
                    .map_err(|e| e.to_string())?;
            }
        }
        configure_sliders()?;
        if let Some(anchor) = query::<String>("anchor") {
            settings.anchor = anchor_named(&anchor)?;
        }
        let (scene, _) = spec.build().map_err(|e| format!("{e:#}"))?;
        let renderer = Renderer::new(&device, &queue);
        let mesh = renderer
            .upload_mesh(&scene.mesh)
            .map_err(|e| format!("{e:#}"))?;
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("painterly-web.draw_args_readback"),
            size: size_of::<painterly::frame::types::DrawArgs>() as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Ok(Self {
            _instance: instance,
            canvas,
            surface,
            device,
            queue,
            // wgpu's WebGPU backend leaves the adapter's name empty (the browser hides it).
            adapter: if info.name.is_empty() {
                "WebGPU".to_string()
            } else {
                format!("{} (WebGPU)", info.name)
            },
            renderer,
            meshes: vec![mesh],
            model_name: "built-in knot".into(),
            camera: scene.camera,
            settings,
            drag: None,
            strokes: Rc::new(RefCell::new(None)),
            readback,
            readback_busy: Rc::new(RefCell::new(false)),
            frames: 0,
            window_start: now_ms(),
            window_frames: 0,
            frame_ms: None,
            error: None,
        })
    }

    /// Paints one frame into the canvas; errors go to the page.
    fn draw(&mut self) {
        let result = self.try_draw();
        let device_errors: Vec<String> =
            DEVICE_ERRORS.with(|errors| errors.borrow_mut().drain(..).collect());
        let error = match (result, device_errors.first()) {
            (Err(e), _) => Some(e),
            (Ok(()), Some(e)) => Some(format!("WebGPU error: {e}")),
            (Ok(()), None) => None,
        };
        if let Some(e) = error {
            show_error(&e);
            self.error = Some(e);
        }
        self.frames += 1;
        self.window_frames += 1;
        let t = now_ms();
        if t - self.window_start >= REPORT_MS {
            self.frame_ms = Some((t - self.window_start) / self.window_frames as f64);
            (self.window_start, self.window_frames) = (t, 0);
            self.report();
        }
    }

    fn try_draw(&mut self) -> Result<(), String> {
        let Some(frame) = self
            .surface
            .acquire(&self.device)
            .map_err(|e| e.to_string())?
        else {
            return Ok(());
        };
        let target = frame.target();
        // An animated model plays its first clip over and over, on the page's clock.
        let duration = self
            .meshes
            .iter()
            .filter_map(|m| m.rig().map(|r| r.duration()))
            .fold(0.0f32, f32::max);
        let time = if duration > 0.0 {
            ((now_ms() / 1000.0) as f32).rem_euclid(duration)
        } else {
            0.0
        };
        let objects: Vec<Object> = self
            .meshes
            .iter()
            .map(|m| Object::new(m).at_time(time))
            .collect();
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("painterly-web.frame"),
            });
        let info = self
            .renderer
            .encode(
                &mut encoder,
                &target,
                &Frame::orbit(&objects, &self.camera, &self.settings),
            )
            .map_err(|e| format!("{e:#}"))?;
        let read = info
            .draw_args
            .as_ref()
            .filter(|_| !*self.readback_busy.borrow());
        if let Some(args) = read {
            encoder.copy_buffer_to_buffer(args, 0, &self.readback, 0, self.readback.size());
        }
        self.queue.submit([encoder.finish()]);
        if read.is_some() {
            *self.readback_busy.borrow_mut() = true;
            let (buffer, strokes, busy) = (
                self.readback.clone(),
                self.strokes.clone(),
                self.readback_busy.clone(),
            );
            self.readback
                .map_async(wgpu::MapMode::Read, .., move |result| {
                    if result.is_ok() {
                        if let Ok(view) = buffer.slice(..).get_mapped_range() {
                            let args: painterly::frame::types::DrawArgs =
                                bytemuck::pod_read_unaligned(&view);
                            *strokes.borrow_mut() = Some(args.instance_count);
                        }
                        buffer.unmap();
                    }
                    *busy.borrow_mut() = false;
                });
        } else if info.draw_args.is_none() {
            *self.strokes.borrow_mut() = None;
        }
        frame.present(&self.queue);
        Ok(())
    }

    /// The overlay line and the JSON report.
    fn report(&self) {
        let strokes = *self.strokes.borrow();
        let ms = self.frame_ms.unwrap_or(0.0);
        let overlay = format!(
            "{} · {} strokes · {:.1} ms a frame ({:.1} fps) · {}x{} · {}",
            self.model_name,
            strokes.map_or("?".to_string(), |n| n.to_string()),
            ms,
            1000.0 / ms.max(1e-9),
            self.surface.size().0,
            self.surface.size().1,
            self.adapter
        );
        if let Some(e) = document().get_element_by_id("overlay") {
            e.set_text_content(Some(&overlay));
        }
        write_report(&format!(
            "{{\"ready\": true, \"adapter\": {}, \"model\": {}, \"width\": {}, \"height\": {}, \
             \"cell\": {}, \"frames\": {}, \"frame_ms\": {:.3}, \"strokes\": {}, \"error\": {}, \
             \"controls\": {}}}",
            json_string(&self.adapter),
            json_string(&self.model_name),
            self.surface.size().0,
            self.surface.size().1,
            self.settings.cell,
            self.frames,
            ms,
            strokes.map_or("null".to_string(), |n| n.to_string()),
            self.error
                .as_deref()
                .map_or("null".to_string(), json_string),
            controls_json(),
        ));
    }

    /// Replaces the model with the file `name`'s `bytes`; a file that does not load leaves the
    /// current model and says why on the page.
    fn load(&mut self, name: &str, bytes: &[u8]) -> Result<(), String> {
        let model: LoadedModel =
            parse_model(bytes, name).map_err(|e| format!("{name} cannot be loaded: {e}"))?;
        let directions = self.settings.effects.mesh_directions();
        let mut meshes = Vec::new();
        let mut bounds: Option<painterly::scene::mesh::Bounds> = None;
        for mesh in model.objects() {
            let prepared = mesh
                .prepare_with(directions)
                .map_err(|e| format!("{name} cannot be rendered: {e:#}"))?;
            bounds = Some(match bounds {
                Some(b) => b.union(&prepared.bounds),
                None => prepared.bounds,
            });
            meshes.push(
                self.renderer
                    .upload_mesh(&prepared)
                    .map_err(|e| format!("{name} cannot be uploaded: {e:#}"))?,
            );
        }
        let bounds = bounds.ok_or_else(|| format!("{name} has no triangles"))?;
        let (width, height) = self.surface.size();
        let aspect = width as f32 / height as f32;
        self.camera = OrbitCamera::fit(
            &bounds,
            self.camera.yaw_deg,
            self.camera.pitch_deg,
            35.0,
            aspect,
        );
        self.meshes = meshes;
        self.model_name = name.to_string();
        self.error = None;
        show_error("");
        Ok(())
    }

    /// Reads every control into the settings.
    fn read_controls(&mut self) -> Result<(), String> {
        let number = |id: &str| -> Result<f64, String> {
            element::<HtmlInputElement>(id).map(|e| e.value_as_number())
        };
        for (id, p) in sliders() {
            p.set(&mut self.settings, p.clamp(number(id)?))
                .map_err(|e| e.to_string())?;
        }
        self.settings.anchor = anchor_named(&element::<HtmlSelectElement>("anchor")?.value())?;
        for effect in EFFECT_BOXES {
            let on = element::<HtmlInputElement>(effect.name())?.checked();
            self.settings.effects.set(effect, on);
        }
        Ok(())
    }

    /// Sets every control from the settings (the start, from the query).
    fn write_controls(&self) -> Result<(), String> {
        let set = |id: &str, v: f64| -> Result<(), String> {
            element::<HtmlInputElement>(id).map(|e| e.set_value_as_number(v))
        };
        for (id, p) in sliders() {
            set(id, p.get(&self.settings))?;
        }
        element::<HtmlSelectElement>("anchor")?.set_value(match self.settings.anchor {
            Anchor::Surface => "surface",
            _ => "screen",
        });
        for effect in EFFECT_BOXES {
            element::<HtmlInputElement>(effect.name())?
                .set_checked(self.settings.effects.get(effect));
        }
        Ok(())
    }
}

/// The page's sliders: each input's id and the parameter row (settings/params.rs) it sets.
/// index.html names the row in each slider's `data-param`; the page takes the slider's range,
/// step and default from that row, and clamps what it sets into the range.
const SLIDERS: [(&str, &str); 3] = [
    ("cell", "strokes.cell"),
    ("size", "brush.size"),
    ("layers", "strokes.layers"),
];

fn sliders() -> impl Iterator<Item = (&'static str, &'static Param)> {
    SLIDERS.iter().map(|&(id, key)| (id, Param::by_key(key)))
}

/// Gives each slider its row's range and step (whole numbers step by 1), checking that the
/// page's `data-param` names the same row.
fn configure_sliders() -> Result<(), String> {
    for (id, p) in sliders() {
        let e: HtmlInputElement = element(id)?;
        let named = e.get_attribute("data-param").unwrap_or_default();
        if named != p.key {
            return Err(format!(
                "the page's slider #{id} names '{named}', the page's code {}",
                p.key
            ));
        }
        e.set_min(&p.min.to_string());
        e.set_max(&p.max.to_string());
        e.set_step(if p.integer { "1" } else { "any" });
        e.set_default_value(&p.default.to_string());
    }
    Ok(())
}

/// The sliders as the page set them, for the report: `[{"id", "key", "min", "max", "step",
/// "default"}, ...]` read back from the page's elements.
fn controls_json() -> String {
    let rows: Vec<String> = sliders()
        .filter_map(|(id, p)| {
            let e: HtmlInputElement = element(id).ok()?;
            let attr = |name: &str| json_string(&e.get_attribute(name).unwrap_or_default());
            Some(format!(
                "{{\"id\": {}, \"key\": {}, \"min\": {}, \"max\": {}, \"step\": {}, \"default\": {}}}",
                json_string(id),
                json_string(p.key),
                attr("min"),
                attr("max"),
                attr("step"),
                attr("value"),
            ))
        })
        .collect();
    format!("[{}]", rows.join(", "))
}

fn anchor_named(name: &str) -> Result<Anchor, String> {
    match name {
        "screen" => Ok(Anchor::Screen),
        "surface" => Ok(Anchor::Surface),
        other => Err(format!("no anchor '{other}': screen or surface")),
    }
}

fn json_string(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

fn write_report(json: &str) {
    if let Some(e) = document().get_element_by_id("report") {
        e.set_text_content(Some(json));
    }
}

/// The animation-frame callback, which requests itself again.
type Tick = Rc<RefCell<Option<Closure<dyn FnMut()>>>>;

/// Requests frames from the browser, one at a time, forever.
fn animate(app: Rc<RefCell<App>>) {
    let tick: Tick = Rc::new(RefCell::new(None));
    let again = tick.clone();
    *tick.borrow_mut() = Some(Closure::new(move || {
        app.borrow_mut().draw();
        if let Some(f) = again.borrow().as_ref() {
            let _ = window().request_animation_frame(f.as_ref().unchecked_ref());
        }
    }));
    if let Some(f) = tick.borrow().as_ref() {
        let _ = window().request_animation_frame(f.as_ref().unchecked_ref());
    }
}

/// Adds `handler` for `event` on `target`, for the page's lifetime.
fn on<E: JsCast + wasm_bindgen::convert::FromWasmAbi + 'static>(
    target: &web_sys::EventTarget,
    event: &str,
    handler: impl FnMut(E) + 'static,
) -> Result<(), String> {
    let closure = Closure::<dyn FnMut(E)>::new(handler);
    target
        .add_event_listener_with_callback(event, closure.as_ref().unchecked_ref())
        .map_err(|_| format!("cannot listen for {event}"))?;
    closure.forget();
    Ok(())
}

/// Reads a dropped or picked file and loads it into the app.
fn load_file(app: Rc<RefCell<App>>, file: web_sys::File) {
    wasm_bindgen_futures::spawn_local(async move {
        let name = file.name();
        let result = match wasm_bindgen_futures::JsFuture::from(file.array_buffer()).await {
            Ok(buffer) => {
                let bytes = js_sys::Uint8Array::new(&buffer).to_vec();
                app.borrow_mut().load(&name, &bytes)
            }
            Err(_) => Err(format!("{name} cannot be read")),
        };
        if let Err(e) = result {
            show_error(&e);
            app.borrow_mut().error = Some(e);
        }
        app.borrow().report();
    });
}

/// Mouse orbit and zoom on the canvas, the controls, the file picker and dropping a file.
fn listen(app: &Rc<RefCell<App>>) -> Result<(), String> {
    app.borrow().write_controls()?;
    let canvas: web_sys::EventTarget = app.borrow().canvas.clone().into();
    let a = app.clone();
    on(&canvas, "mousedown", move |e: web_sys::MouseEvent| {
        a.borrow_mut().drag = Some((e.client_x() as f64, e.client_y() as f64));
    })?;
    let a = app.clone();
    on(
        &window().into(),
        "mouseup",
        move |_: web_sys::MouseEvent| {
            a.borrow_mut().drag = None;
        },
    )?;
    let a = app.clone();
    on(
        &window().into(),
        "mousemove",
        move |e: web_sys::MouseEvent| {
            let mut app = a.borrow_mut();
            let (x, y) = (e.client_x() as f64, e.client_y() as f64);
            if let Some((x0, y0)) = app.drag {
                app.camera.yaw_deg -= 0.3 * (x - x0) as f32;
                app.camera.pitch_deg =
                    (app.camera.pitch_deg + 0.3 * (y - y0) as f32).clamp(-89.0, 89.0);
                app.drag = Some((x, y));
            }
        },
    )?;
    let a = app.clone();
    on(&canvas, "wheel", move |e: web_sys::WheelEvent| {
        e.prevent_default();
        let lines = (e.delta_y() / 100.0) as f32;
        a.borrow_mut().camera.distance *= 1.1f32.powf(lines);
    })?;
    let mut ids: Vec<&str> = vec!["cell", "size", "layers", "anchor"];
    ids.extend(EFFECT_BOXES.iter().map(|e| e.name()));
    for id in ids {
        let a = app.clone();
        let target: web_sys::EventTarget = element::<web_sys::Element>(id)?.into();
        on(&target, "input", move |_: web_sys::Event| {
            if let Err(e) = a.borrow_mut().read_controls() {
                show_error(&e);
            }
        })?;
    }
    let a = app.clone();
    let picker: HtmlInputElement = element("file")?;
    let picked = picker.clone();
    on(&picker.into(), "change", move |_: web_sys::Event| {
        if let Some(file) = picked.files().and_then(|f| f.get(0)) {
            load_file(a.clone(), file);
        }
    })?;
    on(&canvas, "dragover", |e: web_sys::DragEvent| {
        e.prevent_default()
    })?;
    let a = app.clone();
    on(&canvas, "drop", move |e: web_sys::DragEvent| {
        e.prevent_default();
        let file = e
            .data_transfer()
            .and_then(|d| d.files())
            .and_then(|f| f.get(0));
        if let Some(file) = file {
            load_file(a.clone(), file);
        }
    })?;
    Ok(())
}
