//! The desktop window's platform code: starting the egui viewer in a native window, and
//! [`Files`] — opening a path, dropping a file, saving PNGs and recording with the offscreen
//! recorder on the window's own device. The browser page is the `web` module (wasm32 only).

use crate::app::{Launch, ViewerApp};
use crate::scene::Scene;

/// A loaded scenario file (name, text), or why it could not be read.
pub type Loaded = Result<(String, String), String>;

mod native {
    use super::{Launch, Loaded, Scene, ViewerApp};
    use crate::camera::Camera;
    use crate::offscreen::{Movie, Offscreen, save_png};
    use std::path::{Path, PathBuf};

    /// Desktop files: a path to open, PNG shots and recordings in the working folder.
    pub struct Files {
        path: String,
        shots: usize,
        recording: Option<(Offscreen, Movie)>,
    }

    fn read(path: &Path) -> Loaded {
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        std::fs::read_to_string(path)
            .map(|t| (name, t))
            .map_err(|e| format!("{}: {e}", path.display()))
    }

    impl Files {
        /// The hint under the scenario menu.
        pub const DROP_HINT: &'static str = "or drop a scenario TOML file on the window";

        /// Files for the app being created.
        #[must_use]
        pub fn new(_cc: &eframe::CreationContext<'_>) -> Self {
            Self {
                path: String::new(),
                shots: 0,
                recording: None,
            }
        }

        /// A file dropped on the window this frame.
        pub fn take_dropped(&mut self, ctx: &egui::Context) -> Option<Loaded> {
            let dropped = ctx.input(|i| i.raw.dropped_files.first().cloned())?;
            Some(read(dropped.path()))
        }

        /// The "open a file" row: a path and a button.
        pub fn open_ui(&mut self, ui: &mut egui::Ui) -> Option<Loaded> {
            let mut open = false;
            ui.horizontal(|ui| {
                let r = ui.add(
                    egui::TextEdit::singleline(&mut self.path)
                        .hint_text("path/to/scenario.toml")
                        .desired_width(170.0),
                );
                open = ui.button("open").clicked()
                    || (r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)));
            });
            (open && !self.path.trim().is_empty()).then(|| read(Path::new(self.path.trim())))
        }

        /// "Save PNG" and "record"; while recording, adds this frame. Returns a note to show.
        pub fn record_ui(
            &mut self,
            ui: &mut egui::Ui,
            frame: &mut eframe::Frame,
            scene: &Scene,
            camera: Option<Camera>,
            canvas: [u32; 2],
        ) -> Option<String> {
            let mut note = None;
            let camera = camera?;
            let rs = frame.wgpu_render_state()?;
            let offscreen = || {
                let info = rs.adapter.get_info();
                Offscreen::with_device(
                    rs.device.clone(),
                    rs.queue.clone(),
                    canvas,
                    format!("{} ({:?})", info.name, info.backend),
                )
            };
            ui.horizontal(|ui| {
                if ui.button("save PNG").clicked() {
                    let path = PathBuf::from(format!("snet-shot-{:03}.png", self.shots));
                    self.shots += 1;
                    let r = offscreen()
                        .and_then(|mut o| o.render(scene, &camera))
                        .and_then(|img| save_png(&img, &path));
                    note = Some(match r {
                        Ok(()) => format!("saved {}", path.display()),
                        Err(e) => e.to_string(),
                    });
                }
                let recording = self.recording.is_some();
                if ui
                    .button(if recording {
                        "stop recording"
                    } else {
                        "record"
                    })
                    .clicked()
                {
                    if let Some((_, m)) = self.recording.take() {
                        note = Some(format!(
                            "{} frames and run.gif in {}",
                            m.frames(),
                            m.dir().display()
                        ));
                    } else {
                        let dir = (0..)
                            .map(|k| PathBuf::from(format!("snet-recording-{k:03}")))
                            .find(|d| !d.exists())
                            .unwrap_or_else(|| PathBuf::from("snet-recording"));
                        match offscreen()
                            .and_then(|o| Movie::create(&dir, 40, true).map(|m| (o, m)))
                        {
                            Ok(r) => self.recording = Some(r),
                            Err(e) => note = Some(e.to_string()),
                        }
                    }
                }
            });
            if let Some((o, m)) = self.recording.as_mut()
                && let Err(e) = o
                    .render(scene, &camera)
                    .and_then(|img| m.push(&img).map(|_| ()))
            {
                self.recording = None;
                note = Some(e.to_string());
            }
            note
        }
    }

    /// Runs the desktop viewer until its window closes.
    pub fn run(launch: Launch) -> eframe::Result {
        let title = launch.scenario.as_ref().map_or_else(
            || "snet viewer".to_string(),
            |(f, _)| format!("snet viewer — {f}"),
        );
        let options = eframe::NativeOptions {
            viewport: egui::ViewportBuilder::default()
                .with_title(title.clone())
                .with_inner_size([1100.0, 720.0])
                .with_drag_and_drop(true),
            renderer: eframe::Renderer::Wgpu,
            ..eframe::NativeOptions::default()
        };
        eframe::run_native(
            &title,
            options,
            Box::new(move |cc| Ok(Box::new(ViewerApp::new(cc, launch)))),
        )
    }
}

pub use native::{Files, run};
