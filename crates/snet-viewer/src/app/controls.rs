//! The side panel: scenario and seed, play controls and speed, layers and toggles, the legend,
//! the live metrics, saving and recording.

use super::{SPEEDS, ViewerApp};
use crate::palette::{self, Colouring, Layer};
use crate::scenarios::SHIPPED;

fn swatch(ui: &mut egui::Ui, c: crate::scene::Rgba, text: &str) {
    ui.horizontal(|ui| {
        let (rect, _) = ui.allocate_exact_size(egui::vec2(12.0, 12.0), egui::Sense::hover());
        ui.painter().rect_filled(
            rect,
            2.0,
            egui::Color32::from_rgba_unmultiplied(c[0], c[1], c[2], c[3]),
        );
        ui.label(text);
    });
}

pub(super) fn panel(app: &mut ViewerApp, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
    egui::Panel::left("controls")
        .resizable(true)
        .default_size(270.0)
        .show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                scenario(app, ui);
                ui.separator();
                play(app, ui);
                ui.separator();
                layers(app, ui);
                ui.separator();
                legend(app, ui);
                ui.separator();
                metrics(app, ui);
                ui.separator();
                record(app, ui, frame);
            });
        });
}

fn scenario(app: &mut ViewerApp, ui: &mut egui::Ui) {
    ui.heading("snet viewer");
    let current = app
        .player
        .as_ref()
        .map_or_else(|| "(none)".to_string(), |p| p.file().to_string());
    let mut chosen = None;
    egui::ComboBox::from_label("scenario")
        .selected_text(current)
        .show_ui(ui, |ui| {
            for (name, text) in SHIPPED {
                if ui.selectable_label(false, *name).clicked() {
                    chosen = Some((name.to_string(), text.to_string()));
                }
            }
        });
    if let Some((name, text)) = chosen {
        app.load(&name, &text, None);
    }
    match app.files.open_ui(ui) {
        Some(Ok((file, text))) => app.load(&file, &text, None),
        Some(Err(e)) => app.error = Some(e),
        None => {}
    }
    ui.label(crate::platform::Files::DROP_HINT);
    ui.horizontal(|ui| {
        ui.label("seed");
        ui.add(egui::DragValue::new(&mut app.seed));
        if ui.button("restart").clicked() {
            app.restart();
        }
    });
    if let Some(e) = &app.error {
        ui.colored_label(egui::Color32::from_rgb(200, 30, 30), e);
    }
}

fn play(app: &mut ViewerApp, ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        let label = if app.playing { "pause" } else { "play" };
        if ui.button(label).on_hover_text("space").clicked() {
            app.playing = !app.playing;
        }
        if ui.button("step").on_hover_text("right arrow").clicked() {
            app.single_step();
        }
        if ui.button("fit").on_hover_text("F").clicked() {
            app.camera = None;
        }
    });
    ui.horizontal(|ui| {
        ui.label("speed");
        egui::ComboBox::from_id_salt("speed")
            .selected_text(format!("×{}", SPEEDS[app.speed]))
            .show_ui(ui, |ui| {
                for (i, s) in SPEEDS.iter().enumerate() {
                    ui.selectable_value(&mut app.speed, i, format!("×{s}"));
                }
            });
    });
    if let Some(p) = &app.player {
        let s = p.snapshot();
        let state = if p.over() { "  (over)" } else { "" };
        ui.label(format!("t = {:.2} s, step {}{state}", s.time, s.step));
    }
}

fn layers(app: &mut ViewerApp, ui: &mut egui::Ui) {
    ui.label("s-elements coloured by");
    ui.horizontal_wrapped(|ui| {
        for l in Layer::ALL {
            ui.selectable_value(&mut app.options.layer, l, l.name());
        }
    });
    let o = &mut app.options;
    ui.checkbox(&mut o.ranges, "s-clique ranges");
    ui.checkbox(&mut o.trails, "trails");
    ui.checkbox(&mut o.planned, "planned paths");
    ui.checkbox(&mut o.isotherms, "isotherms (eq. 2.1)");
    ui.checkbox(&mut o.arrival_contours, "contours of T");
    ui.checkbox(&mut o.messages, "messages in flight");
    ui.checkbox(&mut o.collisions, "collisions (shared medium)");
}

fn legend(app: &ViewerApp, ui: &mut egui::Ui) {
    let layer = app.options.layer;
    ui.label(layer.legend());
    if let Some(p) = &app.player {
        let c = Colouring::new(layer, p.snapshot());
        if let Some(r) = c.range() {
            for k in [0.0, 0.5, 1.0] {
                let [red, g, b] = snet_core::levels::ramp(k);
                let v = r.min + k * (r.max - r.min);
                swatch(ui, [red, g, b, 255], &format!("{v:.3}"));
            }
        }
    }
    if layer == Layer::Pattern {
        swatch(ui, palette::WHITE_BIT, "white");
        swatch(ui, palette::BLACK_BIT, "black");
    }
    swatch(ui, palette::RANGE, "s-clique origin's range");
    swatch(ui, palette::SOURCE, "source (area grows with intensity C)");
    swatch(ui, palette::OBSTACLE, "obstacle");
    swatch(ui, palette::MESSAGE, "message: sender to receiver");
}

/// The metrics panel's lines: made from the run's metrics (O(agents): every radio's counters)
/// at most four times a wall-clock second while playing, at once when paused or stepped.
#[derive(Clone, Debug, Default)]
pub(super) struct MetricsText {
    /// (step, wall time in s) they were made at.
    made: Option<(u64, f64)>,
    energy: String,
    robots: Vec<(u32, String)>,
}

fn metrics(app: &mut ViewerApp, ui: &mut egui::Ui) {
    let Some(p) = &app.player else {
        return;
    };
    let s = p.snapshot();
    let now = ui.ctx().input(|i| i.time);
    let stale = app.metrics.made.is_none_or(|(step, at)| {
        step != s.step && (now - at >= 0.25 || !app.playing || s.step < step)
    });
    if stale {
        let sim = p.simulation();
        let run = sim.run_metrics();
        app.metrics = MetricsText {
            made: Some((s.step, now)),
            energy: format!(
                "energy {:.2} J (motion {:.2} J)",
                run.energy, run.motion_energy
            ),
            robots: s
                .robots
                .iter()
                .zip(sim.robot_metrics())
                .take(64)
                .map(|(r, m)| {
                    (
                        r.id,
                        format!("{} {}: {:.2} m, {}", r.id, r.behaviour, m.distance, r.task),
                    )
                })
                .collect(),
        };
    }
    let radio = [
        s.radio.formation,
        s.radio.service,
        s.radio.crew,
        s.radio.eikonal,
    ];
    let sent: u64 = radio.iter().map(|c| c.sent).sum();
    let bits: u64 = radio.iter().map(|c| c.bits).sum();
    ui.label(format!(
        "{} s-elements, {} s-cliques, {} robots",
        s.selements.len(),
        s.cliques.len(),
        s.robots.len()
    ));
    ui.label(format!("messages {sent}, bits {bits}"));
    ui.label(&app.metrics.energy);
    egui::CollapsingHeader::new("robots")
        .default_open(s.robots.len() <= 8)
        .show(ui, |ui| {
            for (id, text) in &app.metrics.robots {
                swatch(ui, palette::robot(*id), text);
            }
        });
}

fn record(app: &mut ViewerApp, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
    let note = app
        .files
        .record_ui(ui, frame, &app.scene, app.camera, app.canvas);
    if let Some(n) = note {
        app.note = Some(n);
    }
    if let Some(n) = &app.note {
        ui.label(n);
    }
}
