//! Factorial campaigns as data: the design (factors over scenario paths, replications, master
//! seed), the run ids and seeds, and the reduction of one run to the row that `runs.csv` holds.
//! No I/O: `snet sweep` (snet-cli) writes these rows to files, the Python package (snet-py)
//! returns them as a DataFrame; both call [`run`] for a run and [`Design`] for the runs.
//!
//! Cells are the full factorial, the first factor varying slowest; run `r` of cell `c` has id
//! `c·R + r` and seed [`run_seed`]`(master, r)`: every cell sees the same random streams at a
//! replication (common random numbers).

use crate::registry::Registry;
use crate::scenario::{Scenario, ScenarioIssue};
use crate::sim::{SimError, Simulation};
use serde::{Deserialize, Serialize};

/// One factor: a scenario path ([`Scenario::with_number`]) and its values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Factor {
    /// The TOML path.
    pub path: String,
    /// Its values, in order.
    pub values: Vec<f64>,
}

/// The prefix of a factor's column whose path is also a key or metric column's name.
pub const FACTOR_PREFIX: &str = "vary.";

impl Factor {
    /// Its column in `runs` and `summary` tables: the path, or [`FACTOR_PREFIX`] + the path
    /// where the path is also the name of a key column or a metric (`--vary time_limit=…`
    /// beside the `time_limit` count of robots stopped by the time limit).
    #[must_use]
    pub fn column(&self) -> String {
        if KEY_COLUMNS.contains(&self.path.as_str()) || METRICS.contains(&self.path.as_str()) {
            format!("{FACTOR_PREFIX}{}", self.path)
        } else {
            self.path.clone()
        }
    }
}

/// The seed of replication `r` under `master` (SplitMix64 of both): the same for every cell.
#[must_use]
pub fn run_seed(master: u64, r: u64) -> u64 {
    let mut z = master ^ r.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// What a campaign runs; equal designs make mergeable shards.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Design {
    /// The base scenario's name.
    pub scenario: String,
    /// FNV-1a 64 of its canonical TOML.
    pub scenario_hash: String,
    /// The snet version that ran it.
    pub snet_version: String,
    /// The master seed of the run seeds.
    pub master_seed: u64,
    /// Replications per cell.
    pub replications: u64,
    /// The factors, slowest first.
    pub factors: Vec<Factor>,
    /// Cells × replications.
    pub runs: u64,
}

impl Design {
    /// The design of `base` over `factors` with `replications` per cell (`master_seed`: the
    /// base scenario's seed when `None`); the error is the base's TOML that cannot be written.
    pub fn new(
        base: &Scenario,
        factors: Vec<Factor>,
        replications: u64,
        master_seed: Option<u64>,
    ) -> Result<Self, toml::ser::Error> {
        let mut d = Self {
            scenario: base.name.clone(),
            scenario_hash: scenario_hash(base)?,
            snet_version: env!("CARGO_PKG_VERSION").to_string(),
            master_seed: master_seed.unwrap_or(base.seed),
            replications,
            factors,
            runs: 0,
        };
        d.runs = d.cells() * replications;
        Ok(d)
    }

    /// The number of cells (the product of the factors' value counts; 1 without factors).
    #[must_use]
    pub fn cells(&self) -> u64 {
        self.factors.iter().map(|f| f.values.len() as u64).product()
    }

    /// The values of cell `c`, one per factor.
    #[must_use]
    pub fn cell_values(&self, c: u64) -> Vec<f64> {
        let mut rest = c;
        let mut out = vec![0.0; self.factors.len()];
        for (k, f) in self.factors.iter().enumerate().rev() {
            let n = f.values.len() as u64;
            out[k] = f.values[(rest % n) as usize];
            rest /= n;
        }
        out
    }

    /// Run `run`'s identity: its cell, replication and seed.
    #[must_use]
    pub fn key(&self, run: u64) -> RunKey {
        let r = self.replications.max(1);
        RunKey {
            run,
            cell: run / r,
            replication: run % r,
            seed: run_seed(self.master_seed, run % r),
        }
    }

    /// Every cell's scenario (`base` with the cell's values set), each validated against
    /// `registry`; the error names the factor's path and the reason.
    pub fn cell_scenarios(
        &self,
        base: &Scenario,
        registry: &Registry,
    ) -> Result<Vec<Scenario>, ScenarioIssue> {
        (0..self.cells())
            .map(|c| {
                let mut s = base.clone();
                for (f, v) in self.factors.iter().zip(self.cell_values(c)) {
                    s = s.with_number(&f.path, v, registry)?;
                }
                Ok(s)
            })
            .collect()
    }
}

/// The scenario hash of `design.json` and `metrics.json`: FNV-1a 64
/// ([`crate::digest::fnv1a`]) of the canonical TOML, as 16 hex digits.
pub fn scenario_hash(s: &Scenario) -> Result<String, toml::ser::Error> {
    Ok(format!(
        "{:016x}",
        crate::digest::fnv1a(s.to_toml()?.as_bytes())
    ))
}

/// A run's identity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct RunKey {
    /// Run id: `cell · replications + replication`.
    pub run: u64,
    /// Cell index.
    pub cell: u64,
    /// Replication index.
    pub replication: u64,
    /// The run's seed.
    pub seed: u64,
}

/// The key columns of a row, before the factors' paths and [`METRICS`].
pub const KEY_COLUMNS: [&str; 4] = ["run", "cell", "replication", "seed"];

/// A run's metrics: the one row type of a campaign (`runs.csv` is written from and read into
/// it by column name).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// Robots in the run.
    pub robots: u64,
    /// Robots done ([`crate::metrics::Outcome::Done`]).
    pub done: u64,
    /// Robots that succeeded (done within the success radius of a source).
    pub successes: u64,
    /// Robots still working at the time limit.
    pub time_limit: u64,
    /// Robots that gave up.
    pub lost: u64,
    /// Robots waiting for a radio that did not answer.
    pub lost_contact: u64,
    /// When the last robot finished (the time limit if one did not), s.
    pub time_s: f64,
    /// The run's physical limit, s ([`crate::limit`]): the largest of its robots'.
    pub limit_s: Option<f64>,
    /// `time_s / limit_s`.
    pub time_over_limit: Option<f64>,
    /// Mean time per robot, s.
    pub mean_time_s: f64,
    /// Mean distance travelled per robot, m.
    pub distance_m: f64,
    /// Mean final distance per robot, m.
    pub final_distance_m: f64,
    /// Contact onsets, all robots.
    pub collisions: u64,
    /// Radio messages, every channel.
    pub messages: u64,
    /// Radio bits, every channel.
    pub bits: u64,
    /// Motion and radio energy, J.
    pub energy_j: f64,
    /// The final polygon's side spread (runs of ≥ 3 robots).
    pub side_spread: Option<f64>,
    /// The angular spread seen from the source (runs of ≥ 3 robots).
    pub angle_spread: Option<f64>,
    /// Mean time per robot moving, s ([`crate::metrics::TimeSplit`]).
    pub moving_s: f64,
    /// Mean time per robot turning on the spot, s.
    pub turning_s: f64,
    /// Mean time per robot waiting for radio answers, s.
    pub waiting_s: f64,
    /// Mean time per robot exploring, s.
    pub exploring_s: f64,
    /// Mean time per robot standing otherwise, s.
    pub idle_s: f64,
    /// 1 when every robot is done and the final polygon's sides are equal within
    /// [`crate::metrics::EVEN`] of their mean, else 0 (runs of ≥ 3 robots; the mean over runs
    /// is the share of even surrounds).
    pub even: Option<f64>,
    /// 1 when the run is even and the robots' angular gaps seen from the source are equal
    /// within [`crate::metrics::AROUND`] of an even gap (they surround it), else 0.
    pub surrounds: Option<f64>,
    /// 1 when the run is even and its polygon encloses the hottest s-element (§4.2), else 0
    /// (runs of ≥ 3 robots with s-elements).
    pub encircles_hottest: Option<f64>,
}

/// The metric columns, as [`RunResult`]'s serde field names (a test checks they agree).
pub const METRICS: [&str; 26] = [
    "robots",
    "done",
    "successes",
    "time_limit",
    "lost",
    "lost_contact",
    "time_s",
    "limit_s",
    "time_over_limit",
    "mean_time_s",
    "distance_m",
    "final_distance_m",
    "collisions",
    "messages",
    "bits",
    "energy_j",
    "side_spread",
    "angle_spread",
    "moving_s",
    "turning_s",
    "waiting_s",
    "exploring_s",
    "idle_s",
    "even",
    "surrounds",
    "encircles_hottest",
];

/// Whether metric `METRICS[k]` is a count (an integer column); the others are reals.
#[must_use]
pub fn metric_is_count(k: usize) -> bool {
    matches!(k, 0..=5 | 12..=14)
}

impl RunResult {
    /// The row of a finished simulation.
    #[must_use]
    pub fn of(sim: &Simulation) -> Self {
        use crate::metrics::Outcome;
        let robots = sim.robot_metrics();
        let run = sim.run_metrics();
        let n = robots.len().max(1) as f64;
        let count = |o: Outcome| robots.iter().filter(|m| m.outcome == o).count() as u64;
        let mean = |f: &dyn Fn(&crate::metrics::RobotMetrics) -> f64| {
            robots.iter().map(f).sum::<f64>() / n
        };
        let time_s = robots.iter().map(|m| m.time).fold(0.0, f64::max);
        let all_done = count(Outcome::Done) == robots.len() as u64;
        let even = run
            .evenness
            .map(|e| all_done && e.side_spread <= crate::metrics::EVEN);
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        Self {
            robots: robots.len() as u64,
            done: count(Outcome::Done),
            successes: robots.iter().filter(|m| m.success()).count() as u64,
            time_limit: count(Outcome::TimeLimit),
            lost: count(Outcome::Lost),
            lost_contact: count(Outcome::LostContact),
            time_s,
            limit_s: run.limit,
            time_over_limit: run.limit.filter(|l| *l > 0.0).map(|l| time_s / l),
            mean_time_s: mean(&|m| m.time),
            distance_m: mean(&|m| m.distance),
            final_distance_m: mean(&|m| m.final_distance),
            collisions: robots.iter().map(|m| m.collisions).sum(),
            messages: run.radio.sent,
            bits: run.radio.bits,
            energy_j: run.energy,
            side_spread: run.evenness.map(|e| e.side_spread),
            angle_spread: run.evenness.map(|e| e.angle_spread),
            moving_s: mean(&|m| m.split.moving),
            turning_s: mean(&|m| m.split.turning),
            waiting_s: mean(&|m| m.split.waiting),
            exploring_s: mean(&|m| m.split.exploring),
            idle_s: mean(&|m| m.split.idle),
            even: even.map(flag),
            surrounds: even
                .zip(run.evenness)
                .map(|(ok, e)| flag(ok && e.angle_spread <= crate::metrics::AROUND)),
            encircles_hottest: even
                .zip(run.around_hottest)
                .map(|(ok, h)| flag(ok && h.encloses)),
        }
    }

    /// The value of metric `METRICS[k]` (`None` where the run has none or `k` is out of range).
    #[must_use]
    pub fn metric_at(&self, k: usize) -> Option<f64> {
        self.measures().get(k).copied().flatten()
    }

    /// Every metric, in the order of [`METRICS`].
    #[must_use]
    pub fn measures(&self) -> [Option<f64>; 26] {
        let f = |x: u64| Some(x as f64);
        [
            f(self.robots),
            f(self.done),
            f(self.successes),
            f(self.time_limit),
            f(self.lost),
            f(self.lost_contact),
            Some(self.time_s),
            self.limit_s,
            self.time_over_limit,
            Some(self.mean_time_s),
            Some(self.distance_m),
            Some(self.final_distance_m),
            f(self.collisions),
            f(self.messages),
            f(self.bits),
            Some(self.energy_j),
            self.side_spread,
            self.angle_spread,
            Some(self.moving_s),
            Some(self.turning_s),
            Some(self.waiting_s),
            Some(self.exploring_s),
            Some(self.idle_s),
            self.even,
            self.surrounds,
            self.encircles_hottest,
        ]
    }
}

/// Runs `sim` to its end and reduces it to its row: the one run-and-reduce of every campaign
/// (the caller builds the simulation: its registry, its threads).
pub fn run(mut sim: Simulation) -> Result<RunResult, SimError> {
    sim.run()?;
    Ok(RunResult::of(&sim))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_factor_column_is_its_path_unless_a_key_or_metric_has_the_name() {
        let f = |p: &str| Factor {
            path: p.into(),
            values: vec![1.0],
        };
        assert_eq!(f("selements.count").column(), "selements.count");
        assert_eq!(f("time_limit").column(), "vary.time_limit");
        assert_eq!(f("seed").column(), "vary.seed");
        assert_eq!(f("robots[0].max_speed").column(), "robots[0].max_speed");
    }

    #[test]
    fn cells_enumerate_the_factorial_slowest_first() {
        let d = Design {
            scenario: "s".into(),
            scenario_hash: String::new(),
            snet_version: String::new(),
            master_seed: 1,
            replications: 2,
            factors: vec![
                Factor {
                    path: "a".into(),
                    values: vec![1.0, 2.0],
                },
                Factor {
                    path: "b".into(),
                    values: vec![10.0, 20.0, 30.0],
                },
            ],
            runs: 12,
        };
        assert_eq!(d.cells(), 6);
        assert_eq!(d.cell_values(0), vec![1.0, 10.0]);
        assert_eq!(d.cell_values(2), vec![1.0, 30.0]);
        assert_eq!(d.cell_values(3), vec![2.0, 10.0]);
        let k = d.key(7);
        assert_eq!((k.cell, k.replication, k.seed), (3, 1, run_seed(1, 1)));
        // Common random numbers: the seed depends on the replication only.
        assert_ne!(run_seed(1, 0), run_seed(1, 1));
        assert_ne!(run_seed(1, 0), run_seed(2, 0));
    }

    #[test]
    fn fnv_matches_the_published_vectors() {
        // FNV-1a 64 test vectors (Fowler, Noll, Vo): "" and "a", as the hash prints them.
        let hex = |b: &[u8]| format!("{:016x}", crate::digest::fnv1a(b));
        assert_eq!(hex(b""), "cbf29ce484222325");
        assert_eq!(hex(b"a"), "af63dc4c8601ec8c");
    }

    #[test]
    fn count_columns_are_the_integer_fields() {
        let names: Vec<&str> = (0..METRICS.len())
            .filter(|&k| metric_is_count(k))
            .map(|k| METRICS[k])
            .collect();
        assert_eq!(
            names,
            [
                "robots",
                "done",
                "successes",
                "time_limit",
                "lost",
                "lost_contact",
                "collisions",
                "messages",
                "bits"
            ]
        );
    }
}
