//! The interactive viewer: egui through eframe's wgpu backend, the scene drawn by
//! [`crate::scene::renderer::SceneRenderer`] inside an egui paint callback. State and stepping
//! live here; the side panel is `controls`, the world view `canvas`. Platform specifics
//! (native window, browser canvas, files) are in [`crate::platform`].

mod canvas;
mod controls;

use crate::camera::Camera;
use crate::palette::Layer;
use crate::player::Player;
use crate::scene::build::Options;
use crate::scene::renderer::SceneRenderer;
use std::sync::Arc;

/// Simulated seconds per real second that the speed menu offers (×¼ … ×64).
pub const SPEEDS: [f64; 9] = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0];
/// Most simulation steps per drawn frame (the UI stays responsive at ×64 on big scenarios).
pub const MAX_STEPS_PER_FRAME: usize = 4000;
/// The longest real frame time counted towards simulated time, s (a stalled frame does not
/// make the run jump).
const MAX_FRAME_DT: f64 = 0.1;

/// What the viewer starts with.
#[derive(Clone, Debug)]
pub struct Launch {
    /// Scenario file name (for errors and the title) and its TOML text.
    pub scenario: Option<(String, String)>,
    /// Seed (the scenario's own when `None`).
    pub seed: Option<u64>,
    /// The s-elements' layer.
    pub layer: Layer,
    /// Index into [`SPEEDS`].
    pub speed: usize,
    /// Start playing.
    pub play: bool,
    /// Close the window after this many seconds (tests and scripted screenshots).
    pub quit_after: Option<f64>,
}

impl Default for Launch {
    fn default() -> Self {
        Self {
            scenario: None,
            seed: None,
            layer: Layer::Clique,
            speed: 2,
            play: true,
            quit_after: None,
        }
    }
}

/// A line of status for automation (the web page shows it in its DOM for the browser test).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Status {
    /// Frames drawn.
    pub frames: u64,
    /// Simulated time, s.
    pub time: f64,
    /// Steps taken.
    pub step: u64,
    /// The scenario's file.
    pub file: String,
    /// The error shown, if any.
    pub error: Option<String>,
}

/// Called with every frame's [`Status`] (the web page writes it into its DOM).
pub type StatusHook = Box<dyn FnMut(&Status)>;

/// The viewer's state.
pub struct ViewerApp {
    player: Option<Player>,
    error: Option<String>,
    seed: u64,
    playing: bool,
    speed: usize,
    options: Options,
    camera: Option<Camera>,
    /// Canvas size in points, last frame.
    canvas: [u32; 2],
    frames: u64,
    quit_after: Option<f64>,
    status_hook: Option<StatusHook>,
    /// Platform services: opening, dropping, saving files.
    files: crate::platform::Files,
    /// A line telling what the last save or recording did.
    note: Option<String>,
    /// The scene of the last frame (saved as PNG, recorded).
    scene: Arc<crate::scene::Scene>,
    /// Builds each frame's scene, keeping the isotherms while the sources stay.
    builder: crate::scene::build::SceneBuilder,
    /// The metrics panel's lines, remade a few times a second.
    metrics: controls::MetricsText,
}

impl ViewerApp {
    /// The viewer in the creation context `cc` (its wgpu render state gets the renderer).
    pub fn new(
        cc: &eframe::CreationContext<'_>,
        launch: Launch,
        status_hook: Option<StatusHook>,
    ) -> Self {
        if let Some(rs) = cc.wgpu_render_state.as_ref() {
            let renderer = SceneRenderer::new(&rs.device, rs.target_format);
            rs.renderer.write().callback_resources.insert(renderer);
        }
        let mut app = Self {
            player: None,
            error: None,
            seed: launch.seed.unwrap_or(1),
            playing: launch.play,
            speed: launch.speed.min(SPEEDS.len() - 1),
            options: Options {
                layer: launch.layer,
                ..Options::default()
            },
            camera: None,
            canvas: [1, 1],
            frames: 0,
            quit_after: launch.quit_after,
            status_hook,
            files: crate::platform::Files::new(cc),
            note: None,
            scene: Arc::default(),
            builder: crate::scene::build::SceneBuilder::default(),
            metrics: controls::MetricsText::default(),
        };
        if let Some((file, text)) = launch.scenario {
            app.load(&file, &text, launch.seed);
        }
        app
    }

    /// Loads scenario `text` (named `file`); an error is shown, the old run kept.
    fn load(&mut self, file: &str, text: &str, seed: Option<u64>) {
        match Player::from_toml(file, text, seed) {
            Ok(p) => {
                self.seed = p.seed();
                self.player = Some(p);
                self.error = None;
                self.camera = None;
                self.metrics = controls::MetricsText::default();
                self.builder = crate::scene::build::SceneBuilder::default();
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    fn restart(&mut self) {
        self.metrics = controls::MetricsText::default();
        if let Some(p) = self.player.as_mut()
            && let Err(e) = p.restart(self.seed)
        {
            self.error = Some(e.to_string());
        }
    }

    /// Advances the run by this frame's share of simulated time.
    fn advance(&mut self, dt: f64) {
        let Some(p) = self.player.as_mut() else {
            return;
        };
        if !self.playing || p.over() {
            return;
        }
        let seconds = SPEEDS[self.speed] * dt.clamp(0.0, MAX_FRAME_DT);
        if let Err(e) = p.advance(seconds, MAX_STEPS_PER_FRAME) {
            self.error = Some(e.to_string());
            self.playing = false;
        }
    }

    fn single_step(&mut self) {
        self.playing = false;
        if let Some(p) = self.player.as_mut()
            && let Err(e) = p.step()
        {
            self.error = Some(e.to_string());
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
        if space {
            self.playing = !self.playing;
        }
        if step {
            self.single_step();
        }
        if fit {
            self.camera = None;
        }
        if faster {
            self.speed = (self.speed + 1).min(SPEEDS.len() - 1);
        }
        if slower {
            self.speed = self.speed.saturating_sub(1);
        }
        if quit {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }

    fn status(&self) -> Status {
        Status {
            frames: self.frames,
            time: self.player.as_ref().map_or(0.0, |p| p.snapshot().time),
            step: self.player.as_ref().map_or(0, |p| p.snapshot().step),
            file: self
                .player
                .as_ref()
                .map(|p| p.file().to_string())
                .unwrap_or_default(),
            error: self.error.clone(),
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
            Some(Ok((file, text))) => self.load(&file, &text, None),
            Some(Err(e)) => self.error = Some(e),
            None => {}
        }
        self.advance(dt);
        controls::panel(self, ui, frame);
        canvas::central(self, ui);
        self.frames += 1;
        let status = self.status();
        if let Some(hook) = self.status_hook.as_mut() {
            hook(&status);
        }
        if self.playing {
            ctx.request_repaint();
        }
    }
}
