//! A run drawn offscreen, frame by frame (native only): what `snet render` does. The
//! simulation steps through a [`Player`]; every `every` steps the scene is built, drawn on the
//! adapter `WGPU_BACKEND` selects (the software one on a machine without a GPU) and written as
//! a numbered PNG and a frame of the GIF.

use crate::camera::Camera;
use crate::offscreen::{Movie, Offscreen, RenderError};
use crate::player::{PlayError, Player};
use crate::scene::build::{Options, SceneBuilder};
use std::path::Path;
use std::time::Instant;

/// What to record.
#[derive(Clone, Copy, Debug)]
pub struct Recording {
    /// Frame size, px.
    pub size: [u32; 2],
    /// Steps between frames.
    pub every: usize,
    /// At most this many frames.
    pub max_frames: usize,
    /// Also write `run.gif`.
    pub gif: bool,
    /// What to draw.
    pub options: Options,
}

/// Why a recording failed.
#[derive(Debug, thiserror::Error)]
pub enum MovieError {
    /// The run failed.
    #[error(transparent)]
    Play(#[from] PlayError),
    /// Drawing or writing failed.
    #[error(transparent)]
    Render(#[from] RenderError),
}

/// What a recording took.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// Frames written.
    pub frames: usize,
    /// Simulated time at the last frame, s.
    pub sim_time: f64,
    /// Wall time spent building scenes and drawing them (rendering and reading back), s.
    pub draw_seconds: f64,
    /// Wall time spent writing PNG and GIF frames, s.
    pub write_seconds: f64,
    /// Wall time stepping the simulation, s.
    pub step_seconds: f64,
    /// The adapter.
    pub adapter: String,
}

impl Report {
    /// Frames drawn per second of drawing (scene building, rendering, readback).
    #[must_use]
    pub fn draw_fps(&self) -> f64 {
        self.frames as f64 / self.draw_seconds.max(1e-9)
    }
}

/// Records `player`'s run into `dir`; `progress` hears of each frame written.
pub fn record(
    player: &mut Player,
    dir: &Path,
    rec: &Recording,
    mut progress: impl FnMut(usize, f64),
) -> Result<Report, MovieError> {
    let mut target = Offscreen::new(rec.size)?;
    let delay = (1000.0 * player.time_step() * rec.every.max(1) as f64)
        .round()
        .max(20.0) as u32;
    let mut movie = Movie::create(dir, delay, rec.gif)?;
    let world = player.snapshot().world;
    let camera = Camera::fit(world.0, world.1, rec.size);
    let mut report = Report {
        frames: 0,
        sim_time: 0.0,
        draw_seconds: 0.0,
        write_seconds: 0.0,
        step_seconds: 0.0,
        adapter: target.adapter().to_string(),
    };
    let mut builder = SceneBuilder::default();
    loop {
        let t0 = Instant::now();
        let scene = builder.build(
            player.snapshot(),
            player.trails(),
            &player.recent_messages(),
            &rec.options,
        );
        let image = target.render(&scene, &camera)?;
        let t1 = Instant::now();
        movie.push(&image)?;
        let t2 = Instant::now();
        report.draw_seconds += (t1 - t0).as_secs_f64();
        report.write_seconds += (t2 - t1).as_secs_f64();
        report.frames = movie.frames();
        report.sim_time = player.snapshot().time;
        progress(report.frames, report.sim_time);
        if player.over() || report.frames >= rec.max_frames {
            break;
        }
        player.steps(rec.every.max(1))?;
        report.step_seconds += t2.elapsed().as_secs_f64();
    }
    Ok(report)
}
