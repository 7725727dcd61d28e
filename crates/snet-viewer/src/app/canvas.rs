//! The world view: the scene drawn through an egui paint callback, pan by dragging, zoom with
//! the wheel (or pinch) about the pointer.

use super::ViewerApp;
use crate::camera::Camera;
use crate::scene::Scene;
use crate::scene::renderer::SceneRenderer;
use std::sync::Arc;

/// The paint callback: uploads the scene in `prepare`, draws it in `paint`.
struct Draw {
    scene: Arc<Scene>,
    camera: Camera,
    size: [u32; 2],
}

impl egui_wgpu::CallbackTrait for Draw {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if let Some(r) = resources.get_mut::<SceneRenderer>() {
            r.prepare(device, queue, &self.scene, &self.camera, self.size);
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        if let Some(r) = resources.get::<SceneRenderer>() {
            r.paint(pass);
        }
    }
}

pub(super) fn central(app: &mut ViewerApp, ui: &mut egui::Ui) {
    egui::CentralPanel::no_frame().show(ui, |ui| {
        let rect = ui.max_rect();
        let size = [
            rect.width().max(1.0).round() as u32,
            rect.height().max(1.0).round() as u32,
        ];
        app.canvas = size;
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        let Some(camera) = app.session.camera_for(size) else {
            ui.painter()
                .rect_filled(rect, 0.0, egui::Color32::from_gray(240));
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "choose a scenario (or drop a TOML file here)",
                egui::FontId::proportional(18.0),
                egui::Color32::DARK_GRAY,
            );
            return;
        };
        if response.dragged() {
            let d = response.drag_delta();
            camera.pan([f64::from(d.x), f64::from(d.y)]);
        }
        if response.hovered() {
            let (scroll, zoom, pointer) = ui.input(|i| {
                (
                    i.smooth_scroll_delta.y,
                    i.zoom_delta(),
                    i.pointer.hover_pos(),
                )
            });
            let factor = f64::from(zoom) * (f64::from(scroll) / 300.0).exp();
            if let Some(pos) = pointer
                && (factor - 1.0).abs() > 1e-6
            {
                let px = [f64::from(pos.x - rect.min.x), f64::from(pos.y - rect.min.y)];
                camera.zoom_at(factor, px, size);
            }
        }
        let camera = *camera;
        let Some(scene) = app.session.scene() else {
            return;
        };
        let scene = Arc::new(scene);
        let [r, g, b, _] = scene.background;
        ui.painter()
            .rect_filled(rect, 0.0, egui::Color32::from_rgb(r, g, b));
        ui.painter().add(egui_wgpu::Callback::new_paint_callback(
            rect,
            Draw {
                scene: Arc::clone(&scene),
                camera,
                size,
            },
        ));
        app.scene = scene;
    });
}
