//! The viewer's panel and overlay: the parameter sliders (one per row of the parameter
//! table), the effect switches and choices, and the overlay's fps, strokes and pass times.

use super::*;

/// The overlay's text, made again at most every [`Overlay::EVERY`] (or when the status
/// changes): between, the panel layer stays as drawn.
#[derive(Default)]
pub(super) struct Overlay {
    text: String,
    status: String,
    made: Option<Instant>,
}

impl Overlay {
    /// How long the overlay's figures stay up: long enough to read, and egui draws the panel
    /// again only this often while nothing else changes.
    const EVERY: std::time::Duration = std::time::Duration::from_millis(500);

    pub(super) fn text(
        &mut self,
        fps: f64,
        strokes: u32,
        timings: Option<&Timings>,
        status: &str,
    ) -> &str {
        let due = self.made.is_none_or(|t| t.elapsed() >= Self::EVERY);
        if due || status != self.status {
            self.text = overlay_text(fps, strokes, timings, status);
            self.status = status.to_string();
            self.made = Some(Instant::now());
        }
        &self.text
    }
}

fn overlay_text(fps: f64, strokes: u32, timings: Option<&Timings>, status: &str) -> String {
    let mut t = format!("{fps:.1} fps\n{strokes} strokes drawn\n");
    match timings {
        Some(Timings::Gpu(passes)) => {
            for (name, ms) in passes {
                t.push_str(&format!("{name}: {ms:.2} ms\n"));
            }
            t.push_str(&format!(
                "GPU total: {:.2} ms",
                timings.map_or(0.0, Timings::total_ms)
            ));
        }
        Some(Timings::Wall(ms)) => t.push_str(&format!("frame (wall): {ms:.2} ms")),
        None => {}
    }
    if !status.is_empty() {
        t.push_str(&format!("\n{status}"));
    }
    t
}

/// What the panel edits in one frame.
pub(super) struct UiState {
    pub settings: RenderSettings,
    pub panel: bool,
    pub vsync: bool,
    pub screenshot: bool,
    pub reset: bool,
}

/// A slider over a parameter's whole valid range (logarithmic where it spans two decades).
fn param_slider(ui: &mut egui::Ui, s: &mut RenderSettings, p: &Param, label: &str) {
    let mut v = p.get(s);
    let mut slider = egui::Slider::new(&mut v, p.min..=p.max)
        .text(label)
        .logarithmic(p.min > 0.0 && p.max / p.min >= 100.0);
    if p.integer {
        slider = slider.integer();
    }
    if ui.add(slider).on_hover_text(p.doc).changed() {
        // The slider stays inside the range; a whole number where one is needed.
        let _ = p.set(s, if p.integer { v.round() } else { v });
    }
}

pub(super) fn draw_ui(ui: &mut egui::Ui, s: &mut UiState, overlay: &str) {
    egui::Area::new(egui::Id::unique("painterly.overlay"))
        .anchor(egui::Align2::RIGHT_TOP, [-10.0, 10.0])
        .show(ui.ctx(), |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                ui.monospace(overlay);
            });
        });
    if !s.panel {
        return;
    }
    egui::Panel::left("painterly.panel").show(ui, |ui| {
        let st = &mut s.settings;
        ui.heading("painterly");
        ui.label("Strokes");
        for (key, label) in [
            ("strokes.cell", "cell (density)"),
            ("brush.size", "brush size"),
            ("brush.width", "brush width"),
            ("strokes.size_variance", "size variance"),
            ("strokes.angle_variance", "angle variance"),
            ("strokes.color_variance", "colour variance"),
        ] {
            param_slider(ui, st, Param::by_key(key), label);
        }
        egui::ComboBox::from_label("brush")
            .selected_text(st.brush.name())
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut st.brush, BrushKind::Bristle, "bristle");
                ui.selectable_value(&mut st.brush, BrushKind::Flat, "flat");
                ui.selectable_value(&mut st.brush, BrushKind::Splatter, "splatter");
            });
        ui.separator();
        ui.label("Effects (off: not built)");
        for (effect, name) in [
            (Effect::TangentAlign, "tangent align"),
            (Effect::DepthScale, "depth scale"),
            (Effect::ColorVariance, "colour variance"),
            (Effect::Highlight, "highlight"),
            (Effect::Underpainting, "underpainting"),
            (Effect::LodFade, "LOD fade (surface)"),
            (Effect::StrokeOcclusion, "stroke occlusion (surface)"),
            (Effect::VertexColor, "vertex colours"),
            (Effect::Texture, "textures"),
            (Effect::Impasto, "impasto"),
            (Effect::Canvas, "canvas"),
            (Effect::Shadows, "shadows"),
        ] {
            let e = &mut st.effects;
            let mut on = e.get(effect);
            if ui.checkbox(&mut on, name).changed() {
                e.set(effect, on);
            }
        }
        egui::ComboBox::from_label("anchor")
            .selected_text(format!("{:?}", st.anchor).to_lowercase())
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut st.anchor, Anchor::Screen, "screen");
                ui.selectable_value(&mut st.anchor, Anchor::Surface, "surface");
            });
        egui::ComboBox::from_label("direction")
            .selected_text(format!("{:?}", st.effects.direction).to_lowercase())
            .show_ui(ui, |ui| {
                for d in [
                    DirectionSource::Auto,
                    DirectionSource::Uv,
                    DirectionSource::Surface,
                    DirectionSource::Image,
                    DirectionSource::Fixed,
                ] {
                    ui.selectable_value(
                        &mut st.effects.direction,
                        d,
                        format!("{d:?}").to_lowercase(),
                    );
                }
            });
        ui.separator();
        ui.label("Pipeline");
        ui.radio_value(
            &mut st.pipeline,
            Pipeline::Compute,
            "compute (GPU-generated)",
        );
        ui.radio_value(
            &mut st.pipeline,
            Pipeline::Vertex,
            "vertex (the seed's grid)",
        );
        ui.separator();
        ui.checkbox(&mut s.vsync, "vsync");
        ui.horizontal(|ui| {
            s.screenshot = ui.button("screenshot (P)").clicked();
            s.reset = ui.button("reset view (R)").clicked();
        });
        ui.small("drag: orbit, right drag: pan, wheel: zoom; H hides this panel");
    });
}
