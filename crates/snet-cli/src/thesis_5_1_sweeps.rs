//! §5.1 sweeps in `snet reproduce`: the S-Net robot (noise-free) against the number of
//! s-elements (the thesis's figs 5.3–5.5) and against the radio, `radio.bandwidth` and
//! `radio.period`, which the thesis does not give: how much of the S-Net robot's time is the
//! radio. Every run's time is split into moving, turning, waiting for radio answers and
//! exploring ([`snet_sim::metrics::TimeSplit`]).
//!
//! Output in the reproduce folder: `thesis-5.1-sweeps.csv` (one row per robot and run,
//! [`RobotRow`]), `thesis-5.1-sweeps-summary.json` (per point: runs, successes, means with
//! 90 % intervals of time, distance, final distance, each part of the time, and the s-cliques
//! formed) and per swept parameter a line chart of the time and its parts.

use crate::rows::{self, RobotRow};
use crate::runner::{pairs, robot_rows, run_points, sweep_points};
use crate::summaries::{Estimate, estimate, estimate_all};
use anyhow::Result;
use serde::Serialize;
use std::path::Path;

const MODES: [(&str, &str, &str); 1] = [(
    "snet",
    "scenarios/thesis-5.1-snet.toml",
    crate::shipped::THESIS_5_1_SNET,
)];

/// The thesis's s-element sweep (100–300) and snet's radio sweeps around the shipped 9600
/// bit/s and 0.01 s (§2.2: "renewed every hundredth of second").
const SWEEPS: [(&str, &[f64]); 3] = [
    ("selements.count", &[100.0, 150.0, 200.0, 250.0, 300.0]),
    (
        "radio.bandwidth",
        &[1200.0, 2400.0, 4800.0, 9600.0, 19200.0, 38400.0],
    ),
    ("radio.period", &[0.01, 0.02, 0.05, 0.1, 0.2]),
];

/// `--quick`: the ends of each sweep and the shipped value.
const QUICK_SWEEPS: [(&str, &[f64]); 3] = [
    ("selements.count", &[100.0, 300.0]),
    ("radio.bandwidth", &[1200.0, 9600.0, 38400.0]),
    ("radio.period", &[0.01, 0.1]),
];

/// Per point: the estimates of `thesis-5.1-sweeps-summary.json`.
#[derive(Serialize)]
pub(crate) struct SweepSummary {
    pub(crate) config: String,
    pub(crate) param: &'static str,
    pub(crate) value: f64,
    pub(crate) runs: usize,
    pub(crate) successes: usize,
    pub(crate) time_s: Estimate,
    /// The robots' physical limit ([`snet_sim::limit`]) and `time / limit` per robot and run.
    pub(crate) limit_s: Option<Estimate>,
    pub(crate) time_over_limit: Option<Estimate>,
    pub(crate) distance_m: Estimate,
    pub(crate) final_distance_m: Estimate,
    pub(crate) moving_s: Estimate,
    pub(crate) turning_s: Estimate,
    pub(crate) waiting_s: Estimate,
    pub(crate) exploring_s: Estimate,
    pub(crate) cliques: Estimate,
}

fn summarise(rows: &[RobotRow], p: &crate::runner::SweepPoint) -> Result<SweepSummary> {
    let col = |f: fn(&RobotRow) -> f64| -> Vec<f64> { rows.iter().map(f).collect() };
    Ok(SweepSummary {
        config: p.config.clone(),
        param: p.param,
        value: p.value,
        runs: rows.len(),
        successes: rows.iter().filter(|r| r.success == 1).count(),
        time_s: estimate(&col(|r| r.time_s))?,
        limit_s: estimate_all(&rows.iter().map(|r| r.limit_s).collect::<Vec<_>>())?,
        time_over_limit: estimate_all(&rows.iter().map(|r| r.time_over_limit).collect::<Vec<_>>())?,
        distance_m: estimate(&col(|r| r.distance_m))?,
        final_distance_m: estimate(&col(|r| r.final_distance_m))?,
        moving_s: estimate(&col(|r| r.moving_s))?,
        turning_s: estimate(&col(|r| r.turning_s))?,
        waiting_s: estimate(&col(|r| r.waiting_s))?,
        exploring_s: estimate(&col(|r| r.exploring_s))?,
        cliques: estimate(&col(|r| r.cliques as f64))?,
    })
}

/// The x-axis label of a swept parameter, with its unit.
fn axis(param: &str) -> &'static str {
    match param {
        "selements.count" => "number of s-elements",
        "radio.bandwidth" => "radio bandwidth (bit/s)",
        "radio.period" => "radio period (s)",
        _ => "value",
    }
}

/// Runs every missing `(point, seed)`, then writes the summary and the figures.
pub fn reproduce(seeds: u64, quick: bool, out: &Path) -> Result<Vec<SweepSummary>> {
    let sweeps = if quick { &QUICK_SWEEPS } else { &SWEEPS };
    let csv = out.join("thesis-5.1-sweeps.csv");
    let points = sweep_points("5.1", &MODES, sweeps)?;
    run_points(&pairs(&points), seeds, &csv, robot_rows)?;
    let mut summaries = Vec::new();
    let all = rows::read_all::<RobotRow>(&csv, seeds)?;
    for p in &points {
        summaries.push(summarise(rows::of(&all, &p.config), p)?);
    }
    type Pick = fn(&SweepSummary) -> &Estimate;
    let parts: [(&str, Pick); 5] = [
        ("total time", |s| &s.time_s),
        ("moving", |s| &s.moving_s),
        ("turning", |s| &s.turning_s),
        ("waiting for radio answers", |s| &s.waiting_s),
        ("exploring", |s| &s.exploring_s),
    ];
    let mut figures = 0;
    for &(param, _) in sweeps {
        let series: Vec<crate::plots::Series<'_>> = parts
            .iter()
            .map(|&(name, pick)| crate::plots::Series {
                name,
                points: summaries
                    .iter()
                    .filter(|s| s.param == param)
                    .map(|s| crate::plots::Point {
                        x: s.value,
                        mean: pick(s).mean,
                        low: pick(s).ci90_low,
                        high: pick(s).ci90_high,
                    })
                    .collect(),
            })
            .collect();
        crate::plots::line(
            &out.join(format!("thesis-5.1-{param}-time-split")),
            &format!("§5.1 S-Net robot: time and its parts vs {param} ({seeds} seeds)"),
            axis(param),
            "time (s), mean and 90 % interval",
            &series,
        )?;
        figures += 2;
    }
    let json = out.join("thesis-5.1-sweeps-summary.json");
    crate::io::write_json(&json, &summaries)?;
    for s in &summaries {
        crate::io::say(&format!(
            "{:<34} {:>2}/{} succeed  time {:5.2} s = moving {:.2} + turning {:.2} + waiting {:.2} + exploring {:.2}  distance {:.2} m  final {:.3} m  cliques {:.1}\n",
            s.config,
            s.successes,
            s.runs,
            s.time_s.mean,
            s.moving_s.mean,
            s.turning_s.mean,
            s.waiting_s.mean,
            s.exploring_s.mean,
            s.distance_m.mean,
            s.final_distance_m.mean,
            s.cliques.mean
        ))?;
    }
    eprintln!(
        "wrote {}, {} and {figures} figures",
        csv.display(),
        json.display()
    );
    Ok(summaries)
}
