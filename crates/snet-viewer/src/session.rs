//! [`Session`]: what a viewer holds between frames, whatever draws its controls — the player,
//! the seed, play and speed, the drawing options, the camera, the error shown and the live
//! metrics' lines. The desktop window (egui, `app`) and the web page (HTML controls, `web`)
//! both drive one `Session`: loading, restarting, stepping by real time, the status line and
//! the metrics are written once, here.

use crate::camera::Camera;
use crate::palette::Layer;
use crate::player::Player;
use crate::scene::Scene;
use crate::scene::build::{Options, SceneBuilder};

/// Simulated seconds per real second that the speed menu offers (×¼ … ×64).
pub const SPEEDS: [f64; 9] = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0];
/// Most simulation steps per drawn frame (the UI stays responsive at ×64 on big scenarios).
pub const MAX_STEPS_PER_FRAME: usize = 4000;
/// The longest real frame time counted towards simulated time, s (a stalled frame does not
/// make the run jump).
const MAX_FRAME_DT: f64 = 0.1;
/// Least wall-clock time between two remakes of the metrics' lines while playing, s (they
/// read every radio's counters: O(agents)).
const METRICS_EVERY: f64 = 0.25;
/// Robots listed in the metrics.
const METRICS_ROBOTS: usize = 64;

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

impl Status {
    /// The line the web page writes into `#status` (read by the browser test).
    #[must_use]
    pub fn line(&self) -> String {
        let error = self.error.as_deref().unwrap_or("none");
        format!(
            "frames {} time {:.3} step {} file {} error {error}",
            self.frames, self.time, self.step, self.file
        )
    }
}

/// The live metrics as lines of text.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MetricsText {
    /// (step, wall time in s) they were made at.
    made: Option<(u64, f64)>,
    /// S-elements, s-cliques and robots; messages and bits; energy.
    pub lines: Vec<String>,
    /// The first robots: id and "id behaviour: distance, task".
    pub robots: Vec<(u32, String)>,
}

/// A viewer's state between frames.
pub struct Session {
    /// The run being watched.
    pub player: Option<Player>,
    /// The error shown (a scenario that does not load, a step that failed).
    pub error: Option<String>,
    /// The seed a restart uses.
    pub seed: u64,
    /// Playing (or paused).
    pub playing: bool,
    /// Index into [`SPEEDS`].
    pub speed: usize,
    /// What to draw.
    pub options: Options,
    /// The view; `None` fits the world at the next frame.
    pub camera: Option<Camera>,
    /// Frames drawn.
    pub frames: u64,
    builder: SceneBuilder,
    metrics: MetricsText,
}

impl Session {
    /// A session started as `launch` says (its scenario loaded; an error is kept to show).
    #[must_use]
    pub fn new(launch: &Launch) -> Self {
        let mut s = Self {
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
            frames: 0,
            builder: SceneBuilder::default(),
            metrics: MetricsText::default(),
        };
        if let Some((file, text)) = &launch.scenario {
            s.load(file, text, launch.seed);
        }
        s
    }

    /// Loads scenario `text` (named `file`); an error is shown, the old run kept.
    pub fn load(&mut self, file: &str, text: &str, seed: Option<u64>) {
        match Player::from_toml(file, text, seed) {
            Ok(p) => {
                self.seed = p.seed();
                self.player = Some(p);
                self.error = None;
                self.camera = None;
                self.metrics = MetricsText::default();
                self.builder = SceneBuilder::default();
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// The same scenario from the start with [`Session::seed`].
    pub fn restart(&mut self) {
        self.metrics = MetricsText::default();
        if let Some(p) = self.player.as_mut()
            && let Err(e) = p.restart(self.seed)
        {
            self.error = Some(e.to_string());
        }
    }

    /// Advances the run by `dt` real seconds' share of simulated time (at the chosen speed).
    pub fn advance(&mut self, dt: f64) {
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

    /// Pauses and takes one step.
    pub fn single_step(&mut self) {
        self.playing = false;
        if let Some(p) = self.player.as_mut()
            && let Err(e) = p.step()
        {
            self.error = Some(e.to_string());
        }
    }

    /// One speed up (at most the last of [`SPEEDS`]).
    pub fn faster(&mut self) {
        self.speed = (self.speed + 1).min(SPEEDS.len() - 1);
    }

    /// One speed down.
    pub fn slower(&mut self) {
        self.speed = self.speed.saturating_sub(1);
    }

    /// The camera for a canvas of `size` px (fitted to the world when there is none yet);
    /// `None` without a run.
    pub fn camera_for(&mut self, size: [u32; 2]) -> Option<&mut Camera> {
        let world = self.player.as_ref()?.snapshot().world;
        Some(
            self.camera
                .get_or_insert_with(|| Camera::fit(world.0, world.1, size)),
        )
    }

    /// This frame's scene (`None` without a run).
    pub fn scene(&mut self) -> Option<Scene> {
        let p = self.player.as_ref()?;
        Some(self.builder.build(
            p.snapshot(),
            p.trails(),
            &p.recent_messages(),
            &self.options,
        ))
    }

    /// The status line's values.
    #[must_use]
    pub fn status(&self) -> Status {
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

    /// "t = … s, step …" under the play controls.
    #[must_use]
    pub fn clock(&self) -> Option<String> {
        let p = self.player.as_ref()?;
        let s = p.snapshot();
        let state = if p.over() { "  (over)" } else { "" };
        Some(format!("t = {:.2} s, step {}{state}", s.time, s.step))
    }

    /// The metrics' lines, remade at most every `METRICS_EVERY` (0.25) wall-clock seconds while
    /// playing (`now`, s), at once when paused, stepped or restarted.
    pub fn metrics(&mut self, now: f64) -> &MetricsText {
        let Some(p) = &self.player else {
            self.metrics = MetricsText::default();
            return &self.metrics;
        };
        let s = p.snapshot();
        let stale = self.metrics.made.is_none_or(|(step, at)| {
            step != s.step && (now - at >= METRICS_EVERY || !self.playing || s.step < step)
        });
        if stale {
            let sim = p.simulation();
            let run = sim.run_metrics();
            let radio = [
                s.radio.formation,
                s.radio.service,
                s.radio.crew,
                s.radio.eikonal,
            ];
            let sent: u64 = radio.iter().map(|c| c.sent).sum();
            let bits: u64 = radio.iter().map(|c| c.bits).sum();
            self.metrics = MetricsText {
                made: Some((s.step, now)),
                lines: vec![
                    format!(
                        "{} s-elements, {} s-cliques, {} robots",
                        s.selements.len(),
                        s.cliques.len(),
                        s.robots.len()
                    ),
                    format!("messages {sent}, bits {bits}"),
                    format!(
                        "energy {:.2} J (motion {:.2} J)",
                        run.energy, run.motion_energy
                    ),
                ],
                robots: s
                    .robots
                    .iter()
                    .zip(sim.robot_metrics())
                    .take(METRICS_ROBOTS)
                    .map(|(r, m)| {
                        (
                            r.id,
                            format!("{} {}: {:.2} m, {}", r.id, r.behaviour, m.distance, r.task),
                        )
                    })
                    .collect(),
            };
        }
        &self.metrics
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn launch(name: &str) -> Launch {
        Launch {
            scenario: crate::scenarios::shipped(name).map(|t| (name.to_string(), t.to_string())),
            ..Launch::default()
        }
    }

    /// Real time becomes simulated time at the chosen speed, a stalled frame counts
    /// [`MAX_FRAME_DT`] only, and a paused session does not move.
    #[test]
    fn real_time_drives_the_run_at_the_chosen_speed() {
        let mut s = Session::new(&launch("thesis-5.1-onboard.toml"));
        assert!(s.error.is_none(), "{:?}", s.error);
        let dt = s.player.as_ref().map_or(1.0, Player::time_step);
        s.speed = 2; // ×1
        s.advance(0.05);
        let t1 = s.status().time;
        assert!((t1 - 0.05).abs() <= dt + 1e-9, "{t1}");
        s.faster(); // ×2
        s.advance(5.0); // stalled: counts 0.1 s
        let t2 = s.status().time;
        assert!((t2 - t1 - 0.2).abs() <= dt + 1e-9, "{t1} → {t2}");
        s.playing = false;
        s.advance(0.05);
        assert!((s.status().time - t2).abs() < 1e-12);
        s.single_step();
        assert!((s.status().time - t2 - dt).abs() < 1e-9);
        s.restart();
        assert!(s.status().time.abs() < 1e-12);
    }

    /// A scenario that does not load is shown as an error and keeps the old run.
    #[test]
    fn a_bad_scenario_keeps_the_old_run_and_names_the_field() {
        let mut s = Session::new(&launch("thesis-5.1-onboard.toml"));
        s.load("bad.toml", "seed = \"one\"", None);
        let e = s.error.clone().unwrap_or_default();
        assert!(e.contains("bad.toml") && e.contains("seed"), "{e}");
        assert_eq!(s.status().file, "thesis-5.1-onboard.toml");
        assert!(s.scene().is_some());
        let m = s.metrics(0.0).lines.clone();
        assert!(m[0].contains("robots"), "{m:?}");
        assert!(s.status().line().contains("error bad.toml"));
    }
}
