//! The only platform-specific code: starting the viewer in a native window or on a browser
//! canvas, and [`Files`] — opening, dropping, saving and recording, which differ between a
//! desktop (paths, the offscreen recorder on the window's own device) and a web page (dropped
//! files read asynchronously; no file system to save into).

use crate::app::{Launch, ViewerApp};
use crate::scene::Scene;

/// A loaded scenario file (name, text), or why it could not be read.
pub type Loaded = Result<(String, String), String>;

#[cfg(not(target_arch = "wasm32"))]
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
        let hook: Option<crate::app::StatusHook> = None;
        eframe::run_native(
            &title,
            options,
            Box::new(move |cc| Ok(Box::new(ViewerApp::new(cc, launch, hook)))),
        )
    }
}

#[cfg(not(target_arch = "wasm32"))]
pub use native::{Files, run};

#[cfg(target_arch = "wasm32")]
mod web {
    use super::{Launch, Loaded, Scene, ViewerApp};
    use crate::app::Status;
    use crate::camera::Camera;
    use std::cell::RefCell;
    use std::rc::Rc;
    use wasm_bindgen::prelude::*;

    /// Web files: dropped files are read asynchronously and picked up next frame.
    pub struct Files {
        pending: Rc<RefCell<Option<Loaded>>>,
    }

    impl Files {
        /// The hint under the scenario menu.
        pub const DROP_HINT: &'static str = "or drop a scenario TOML file on the page";

        /// Files for the app being created.
        #[must_use]
        pub fn new(_cc: &eframe::CreationContext<'_>) -> Self {
            Self {
                pending: Rc::new(RefCell::new(None)),
            }
        }

        /// A file dropped on the page (read in the background; returned once read).
        pub fn take_dropped(&mut self, ctx: &egui::Context) -> Option<Loaded> {
            if let Some(file) = ctx.input(|i| i.raw.dropped_files.first().cloned()) {
                let pending = Rc::clone(&self.pending);
                let ctx = ctx.clone();
                wasm_bindgen_futures::spawn_local(async move {
                    let name = file.path().display().to_string();
                    let r = file
                        .bytes_async()
                        .await
                        .and_then(|b| String::from_utf8(b).map_err(|e| e.to_string()))
                        .map(|t| (name.clone(), t))
                        .map_err(|e| format!("{name}: {e}"));
                    *pending.borrow_mut() = Some(r);
                    ctx.request_repaint();
                });
            }
            self.pending.borrow_mut().take()
        }

        /// No file system to open from on the web: dropping is the way.
        pub fn open_ui(&mut self, _ui: &mut egui::Ui) -> Option<Loaded> {
            None
        }

        /// Saving and recording are desktop features (`snet render` makes movies headless).
        pub fn record_ui(
            &mut self,
            ui: &mut egui::Ui,
            _frame: &mut eframe::Frame,
            _scene: &Scene,
            _camera: Option<Camera>,
            _canvas: [u32; 2],
        ) -> Option<String> {
            ui.label("PNG and GIF recording: desktop viewer or `snet render`");
            None
        }
    }

    fn set_text(id: &str, text: &str) {
        if let Some(el) = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| d.get_element_by_id(id))
        {
            el.set_text_content(Some(text));
        }
    }

    fn now_ms() -> f64 {
        web_sys::window()
            .and_then(|w| w.performance())
            .map_or(0.0, |p| p.now())
    }

    /// Starts the viewer on the canvas `canvas_id`, playing the shipped scenario `scenario`.
    /// Writes into the page: `#digest` the golden trajectory digest computed here
    /// ([`snet_sim::digest::golden`]), `#first-frame` the milliseconds from navigation start to
    /// the first frame, `#status` the simulated time and step of each frame.
    #[wasm_bindgen]
    pub async fn start(canvas_id: String, scenario: String) -> Result<(), JsValue> {
        let golden = crate::scenarios::shipped("thesis-5.1-onboard.toml")
            .ok_or_else(|| JsValue::from_str("thesis-5.1-onboard.toml is not compiled in"))
            .and_then(|t| {
                snet_sim::scenario::Scenario::from_toml("thesis-5.1-onboard.toml", t)
                    .map_err(|e| JsValue::from_str(&e.to_string()))
            })
            .and_then(|s| {
                snet_sim::digest::golden(&s).map_err(|e| JsValue::from_str(&e.to_string()))
            })?;
        set_text("digest", &format!("{} {:#018x}", golden.0, golden.1));
        let document = web_sys::window()
            .and_then(|w| w.document())
            .ok_or_else(|| JsValue::from_str("no document"))?;
        let canvas = document
            .get_element_by_id(&canvas_id)
            .ok_or_else(|| JsValue::from_str(&format!("no element #{canvas_id}")))?
            .dyn_into::<web_sys::HtmlCanvasElement>()?;
        let launch = Launch {
            scenario: crate::scenarios::shipped(&scenario)
                .map(|t| (scenario.clone(), t.to_string())),
            ..Launch::default()
        };
        let mut first = true;
        let hook: crate::app::StatusHook = Box::new(move |s: &Status| {
            if first {
                first = false;
                set_text("first-frame", &format!("{:.0}", now_ms()));
            }
            let error = s.error.as_deref().unwrap_or("none");
            set_text(
                "status",
                &format!(
                    "frames {} time {:.3} step {} file {} error {error}",
                    s.frames, s.time, s.step, s.file
                ),
            );
        });
        eframe::WebRunner::new()
            .start(
                canvas,
                eframe::WebOptions::default(),
                Box::new(move |cc| Ok(Box::new(ViewerApp::new(cc, launch, Some(hook))))),
            )
            .await
    }
}

#[cfg(target_arch = "wasm32")]
pub use web::{Files, start};
