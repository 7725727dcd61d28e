//! The side panel: scenario and seed, play controls and speed, layers and toggles, the legend,
//! the live metrics, saving and recording.

use super::ViewerApp;
use crate::palette::{self, Layer};
use crate::scenarios::SHIPPED;
use crate::session::SPEEDS;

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
        .session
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
        app.session.load(&name, &text, None);
    }
    match app.files.open_ui(ui) {
        Some(Ok((file, text))) => app.session.load(&file, &text, None),
        Some(Err(e)) => app.session.error = Some(e),
        None => {}
    }
    ui.label(crate::platform::Files::DROP_HINT);
    ui.horizontal(|ui| {
        ui.label("seed");
        ui.add(egui::DragValue::new(&mut app.session.seed));
        if ui.button("restart").clicked() {
            app.session.restart();
        }
    });
    if let Some(e) = &app.session.error {
        ui.colored_label(egui::Color32::from_rgb(200, 30, 30), e);
    }
}

fn play(app: &mut ViewerApp, ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        let label = if app.session.playing { "pause" } else { "play" };
        if ui.button(label).on_hover_text("space").clicked() {
            app.session.playing = !app.session.playing;
        }
        if ui.button("step").on_hover_text("right arrow").clicked() {
            app.session.single_step();
        }
        if ui.button("fit").on_hover_text("F").clicked() {
            app.session.camera = None;
        }
    });
    ui.horizontal(|ui| {
        ui.label("speed");
        egui::ComboBox::from_id_salt("speed")
            .selected_text(format!("×{}", SPEEDS[app.session.speed]))
            .show_ui(ui, |ui| {
                for (i, s) in SPEEDS.iter().enumerate() {
                    ui.selectable_value(&mut app.session.speed, i, format!("×{s}"));
                }
            });
    });
    if let Some(clock) = app.session.clock() {
        ui.label(clock);
    }
}

fn layers(app: &mut ViewerApp, ui: &mut egui::Ui) {
    ui.label("s-elements coloured by");
    ui.horizontal_wrapped(|ui| {
        for l in Layer::ALL {
            ui.selectable_value(&mut app.session.options.layer, l, l.name());
        }
    });
    for (_, label, on) in app.session.options.toggles() {
        ui.checkbox(on, label);
    }
}

fn legend(app: &ViewerApp, ui: &mut egui::Ui) {
    let layer = app.session.options.layer;
    ui.label(layer.legend());
    let snap = app.session.player.as_ref().map(|p| p.snapshot());
    for (colour, text) in palette::legend(layer, snap) {
        swatch(ui, colour, &text);
    }
}

fn metrics(app: &mut ViewerApp, ui: &mut egui::Ui) {
    let now = ui.ctx().input(|i| i.time);
    let few = app
        .session
        .player
        .as_ref()
        .is_some_and(|p| p.snapshot().robots.len() <= 8);
    let m = app.session.metrics(now);
    for line in &m.lines {
        ui.label(line);
    }
    if m.robots.is_empty() {
        return;
    }
    egui::CollapsingHeader::new("robots")
        .default_open(few)
        .show(ui, |ui| {
            for (id, text) in &m.robots {
                swatch(ui, palette::robot(*id), text);
            }
        });
}

fn record(app: &mut ViewerApp, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
    let note = app
        .files
        .record_ui(ui, frame, &app.scene, app.session.camera, app.canvas);
    if let Some(n) = note {
        app.note = Some(n);
    }
    if let Some(n) = &app.note {
        ui.label(n);
    }
}
