//! The interactive viewer: egui through eframe's wgpu backend, the scene drawn by
//! [`crate::scene::renderer::SceneRenderer`] inside an egui paint callback, on the desktop. The
//! state and its stepping are the [`Session`] (shared with the web page); the side panel is
//! `controls`, the world view `canvas`. The native window and files are in
//! [`crate::platform`].

mod canvas;
mod controls;

use crate::scene::renderer::SceneRenderer;
pub use crate::session::Launch;
use crate::session::Session;
use std::sync::Arc;

/// The viewer's state: the [`Session`] and what only the desktop window has.
pub struct ViewerApp {
    session: Session,
    /// Canvas size in points, last frame.
    canvas: [u32; 2],
    quit_after: Option<f64>,
    /// Platform services: opening, dropping, saving files.
    files: crate::platform::Files,
    /// A line telling what the last save or recording did.
    note: Option<String>,
    /// The scene of the last frame (saved as PNG, recorded).
    scene: Arc<crate::scene::Scene>,
}

impl ViewerApp {
    /// The viewer in the creation context `cc` (its wgpu render state gets the renderer).
    pub fn new(cc: &eframe::CreationContext<'_>, launch: Launch) -> Self {
        if let Some(rs) = cc.wgpu_render_state.as_ref() {
            let renderer = SceneRenderer::new(&rs.device, rs.target_format);
            rs.renderer.write().callback_resources.insert(renderer);
        }
        Self {
            session: Session::new(&launch),
            canvas: [1, 1],
            quit_after: launch.quit_after,
            files: crate::platform::Files::new(cc),
            note: None,
            scene: Arc::default(),
        }
    }

    fn keys(&mut self, ctx: &egui::Context) {
        use egui::{Key, Modifiers};
        let (space, step, fit, faster, slower, quit) = ctx.input_mut(|i| {
            (
                i.consume_key(Modifiers::NONE, Key::Space),
                i.consume_key(Modifiers::NONE, Key::ArrowRight),
                i.consume_key(Modifiers::NONE, Key::F),
                i.consume_key(Modifiers::NONE, Key::Plus)
                    || i.consume_key(Modifiers::NONE, Key::Equals),
                i.consume_key(Modifiers::NONE, Key::Minus),
                i.consume_key(Modifiers::COMMAND, Key::Q),
            )
        });
        let s = &mut self.session;
        if space {
            s.playing = !s.playing;
        }
        if step {
            s.single_step();
        }
        if fit {
            s.camera = None;
        }
        if faster {
            s.faster();
        }
        if slower {
            s.slower();
        }
        if quit {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }
}

impl eframe::App for ViewerApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        let (dt, now) = ctx.input(|i| (f64::from(i.stable_dt), i.time));
        if self.quit_after.is_some_and(|q| now >= q) {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        self.keys(&ctx);
        match self.files.take_dropped(&ctx) {
            Some(Ok((file, text))) => self.session.load(&file, &text, None),
            Some(Err(e)) => self.session.error = Some(e),
            None => {}
        }
        self.session.advance(dt);
        controls::panel(self, ui, frame);
        canvas::central(self, ui);
        self.session.frames += 1;
        if self.session.playing {
            ctx.request_repaint();
        }
    }
}
