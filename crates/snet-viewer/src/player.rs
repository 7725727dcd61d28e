//! [`Player`]: one running simulation as a viewer holds it: the scenario and seed, the
//! simulation, the robots' trails and the messages of the last moments, stepped by simulated
//! time. The desktop window, the web page and `snet render` all play through it.

use crate::trails::Trails;
use snet_sim::scenario::Scenario;
use snet_sim::sim::{SimError, Simulation};
use snet_sim::snapshot::{MessageSnap, Snapshot};
use std::collections::VecDeque;

/// Why a scenario cannot be played.
#[derive(Debug, thiserror::Error)]
pub enum PlayError {
    /// The file does not parse or validate (the message names the file, field and reason).
    #[error(transparent)]
    Scenario(#[from] snet_sim::scenario::ScenarioError),
    /// The simulation could not be built or stepped.
    #[error("{file}: {source}")]
    Sim {
        /// The scenario's file name.
        file: String,
        /// What went wrong.
        source: SimError,
    },
}

/// How long messages stay drawn after their radio period, s of simulated time.
pub const MESSAGE_LINGER: f64 = 0.05;
/// Trail points kept per robot.
pub const TRAIL_POINTS: usize = 400;

/// A simulation being watched.
pub struct Player {
    file: String,
    scenario: Scenario,
    sim: Simulation,
    trails: Trails,
    recent: VecDeque<(f64, Vec<MessageSnap>)>,
    snapshot: Snapshot,
}

impl Player {
    /// Parses and validates `text` (named `file` in errors) and builds its simulation with
    /// `seed` (the scenario's own seed when `None`).
    pub fn from_toml(file: &str, text: &str, seed: Option<u64>) -> Result<Self, PlayError> {
        let mut scenario = Scenario::from_toml(file, text)?;
        if let Some(s) = seed {
            scenario.seed = s;
        }
        Self::new(file, scenario)
    }

    /// Plays `scenario` (named `file` in errors).
    pub fn new(file: &str, scenario: Scenario) -> Result<Self, PlayError> {
        let sim = Simulation::new(&scenario).map_err(|source| PlayError::Sim {
            file: file.to_string(),
            source,
        })?;
        let snapshot = sim.snapshot();
        let mut trails = Trails::new(TRAIL_POINTS);
        trails.push(&snapshot);
        Ok(Self {
            file: file.to_string(),
            scenario,
            sim,
            trails,
            recent: VecDeque::new(),
            snapshot,
        })
    }

    /// The same scenario from the start with `seed`.
    pub fn restart(&mut self, seed: u64) -> Result<(), PlayError> {
        let mut s = self.scenario.clone();
        s.seed = seed;
        *self = Self::new(&self.file, s)?;
        Ok(())
    }

    /// One step; a finished run stays where it is.
    pub fn step(&mut self) -> Result<(), PlayError> {
        self.steps(1).map(|_| ())
    }

    /// Up to `n` steps (fewer when the run ends); returns the steps taken. Between steps only
    /// the moving parts are looked at (robots for the trails, messages); the full snapshot,
    /// O(s-elements), is taken once at the end.
    pub fn steps(&mut self, n: usize) -> Result<usize, PlayError> {
        self.run(n, f64::INFINITY)
    }

    /// Steps until simulated time `until` or `max` steps, whichever comes first.
    fn run(&mut self, max: usize, until: f64) -> Result<usize, PlayError> {
        let mut taken = 0;
        while taken < max && !self.sim.over() && self.sim.time() < until - 1e-12 {
            self.step_moving()?;
            taken += 1;
        }
        if taken > 0 {
            self.refresh();
        }
        Ok(taken)
    }

    fn step_moving(&mut self) -> Result<(), PlayError> {
        self.sim.step().map_err(|source| PlayError::Sim {
            file: self.file.clone(),
            source,
        })?;
        let moving = self.sim.snapshot_moving();
        self.trails.push(&moving);
        let now = moving.time;
        if !moving.messages.is_empty() {
            self.recent.push_back((now, moving.messages));
        }
        while self
            .recent
            .front()
            .is_some_and(|(t, _)| *t < now - MESSAGE_LINGER)
        {
            self.recent.pop_front();
        }
        Ok(())
    }

    /// The full snapshot of now (its messages are in `recent` already).
    fn refresh(&mut self) {
        self.snapshot = self.sim.snapshot();
        self.snapshot.messages = Vec::new();
    }

    /// Steps until `seconds` more of simulated time have passed or `max_steps` were taken;
    /// returns the steps taken.
    pub fn advance(&mut self, seconds: f64, max_steps: usize) -> Result<usize, PlayError> {
        self.run(max_steps, self.snapshot.time + seconds)
    }

    /// The latest snapshot (its `messages` moved into [`Player::recent_messages`]).
    #[must_use]
    pub fn snapshot(&self) -> &Snapshot {
        &self.snapshot
    }

    /// Messages received in the last [`MESSAGE_LINGER`] seconds.
    #[must_use]
    pub fn recent_messages(&self) -> Vec<MessageSnap> {
        self.recent
            .iter()
            .flat_map(|(_, m)| m.iter().copied())
            .collect()
    }

    /// The robots' trails.
    #[must_use]
    pub fn trails(&self) -> &Trails {
        &self.trails
    }

    /// The run is over (every robot done, or the time limit).
    #[must_use]
    pub fn over(&self) -> bool {
        self.sim.over()
    }

    /// The simulation (for metrics).
    #[must_use]
    pub fn simulation(&self) -> &Simulation {
        &self.sim
    }

    /// The scenario's file name.
    #[must_use]
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The seed being played.
    #[must_use]
    pub fn seed(&self) -> u64 {
        self.scenario.seed
    }

    /// The scenario's time step, s.
    #[must_use]
    pub fn time_step(&self) -> f64 {
        self.scenario.time_step
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shipped(name: &str) -> Player {
        let text = crate::scenarios::shipped(name).unwrap_or_else(|| panic!("{name}"));
        Player::from_toml(name, text, Some(1)).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn advancing_by_time_takes_the_steps_of_that_time() {
        let mut p = shipped("thesis-5.1-snet.toml");
        let dt = p.time_step();
        let n = p.advance(10.0 * dt, 1000).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(n, 10);
        assert!((p.snapshot().time - 10.0 * dt).abs() < 1e-9);
        assert_eq!(p.advance(1.0, 3).unwrap_or_else(|e| panic!("{e}")), 3);
    }

    /// A restart with the same seed replays the same snapshots.
    #[test]
    fn a_restart_replays_the_run() {
        let mut p = shipped("thesis-5.1-snet.toml");
        p.advance(0.5, 10_000).unwrap_or_else(|e| panic!("{e}"));
        let first = p.snapshot().clone();
        p.restart(1).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(p.snapshot().time, 0.0);
        p.advance(0.5, 10_000).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(p.snapshot(), &first);
    }

    /// Advancing many steps at once (moving parts between, one full snapshot at the end)
    /// leaves the same snapshot, trails and messages as stepping one at a time.
    #[test]
    fn advancing_at_once_equals_stepping_one_by_one() {
        // §5.2's robots talk to the s-elements and to each other all the time.
        let mut a = shipped("thesis-5.2-snet.toml");
        let mut b = shipped("thesis-5.2-snet.toml");
        assert_eq!(a.advance(0.6, 10_000).unwrap_or_else(|e| panic!("{e}")), 60);
        let mut heard = 0;
        for _ in 0..60 {
            b.step().unwrap_or_else(|e| panic!("{e}"));
            heard += b.recent_messages().len();
        }
        assert!(heard > 0, "no messages in 60 steps");
        assert_eq!(a.snapshot(), b.snapshot());
        assert!(!a.snapshot().selements.is_empty());
        let mut full = a.simulation().snapshot();
        full.messages.clear();
        assert_eq!(a.snapshot(), &full);
        assert_eq!(a.recent_messages(), b.recent_messages());
        for i in 0..a.trails().robots() {
            assert!(a.trails().of(i).eq(b.trails().of(i)), "robot {i}'s trail");
        }
    }

    /// A bad file is an error naming the file and the field, not a panic.
    #[test]
    fn a_bad_scenario_is_an_error_that_names_its_field() {
        let text = crate::scenarios::shipped("thesis-5.1-snet.toml")
            .unwrap_or_default()
            .replace("time_step", "time_stp");
        let e = Player::from_toml("bad.toml", &text, None)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(e.contains("bad.toml") && e.contains("time_st"), "{e}");
    }
}
