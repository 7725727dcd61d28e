//! §5.2 in `snet reproduce`: three robots surround the source, with the S-Net
//! (`surround-snet`) and without (`surround-onboard`), against the number of s-elements, the
//! broadcast range and the noise variance (the thesis's sweeps, figures 5.22–5.27), and five
//! S-Net robots clean and at noise variance 10 (`5.2-snet5-…`, snet's extension), seeds
//! `1..=N` per point.
//!
//! Output in the reproduce folder: `thesis-5.2.csv` (one row per run: robots done, the time
//! the last robot finished, mean distance and final distance per robot, the evenness of the
//! final polygon and the robots' radio), `thesis-5.2-summary.json` (per point: runs,
//! successes — every robot done and the polygon's sides equal within 10 % —, how many of
//! those also surround the source ([`AROUND`]), and means with 90 % Student-t intervals), line charts per mode and swept parameter of time, distance and
//! final distance, and seed 1's traces of both modes.

use crate::rows::{self, r4};
use crate::runner::{pairs, run_points, sweep_points, trace_plot};
use crate::summaries::{Estimate, estimate, estimate_all};
use anyhow::Result;
use serde::{Deserialize, Serialize};
use snet_sim::scenario::Scenario;
use std::path::Path;

/// A surround succeeds when every robot is done and the polygon's sides are equal within
/// this share of their mean (the §5.2 "evenly" of the integration tests).
pub const EVEN: f64 = 0.10;

/// A run also *surrounds the source* when, seen from the source, the largest angular gap
/// between robots exceeds the smallest by at most this share of an even gap (2π/N): an
/// equilateral triangle off to one side of the source is even but does not surround it.
pub const AROUND: f64 = 0.5;

const MODES: [(&str, &str, &str); 2] = [
    (
        "snet",
        "scenarios/thesis-5.2-snet.toml",
        crate::shipped::THESIS_5_2_SNET,
    ),
    (
        "onboard",
        "scenarios/thesis-5.2-onboard.toml",
        crate::shipped::THESIS_5_2_ONBOARD,
    ),
];

/// Five S-Net robots (snet's extension, a regular pentagon; issue 22's 5-robot row), clean and
/// at the thesis's noise level 10: the time-against-limit table only (no figure, no claim).
const TEAM_5: [(&str, &str, &str); 1] = [(
    "snet5",
    "scenarios/thesis-5.2-snet-5.toml",
    crate::shipped::THESIS_5_2_SNET_5,
)];

/// [`TEAM_5`]'s points.
const TEAM_5_SWEEP: [(&str, &[f64]); 1] = [("selements.noise_variance", &[0.0, 10.0])];

/// The thesis's §5.2 sweeps: s-elements 100–300, range 1–2.5 m, noise variance 0–25.
const SWEEPS: [(&str, &[f64]); 3] = [
    ("selements.count", &[100.0, 150.0, 200.0, 250.0, 300.0]),
    ("selements.broadcast_range", &[1.0, 1.5, 2.0, 2.5]),
    (
        "selements.noise_variance",
        &[0.0, 5.0, 10.0, 15.0, 20.0, 25.0],
    ),
];

/// `--quick`: fewer points, still every claim's (the ends and the thesis's noise level 10).
const QUICK_SWEEPS: [(&str, &[f64]); 3] = [
    ("selements.count", &[100.0, 300.0]),
    ("selements.broadcast_range", &[1.0, 2.0, 2.5]),
    ("selements.noise_variance", &[0.0, 10.0, 25.0]),
];

/// One run of `thesis-5.2.csv`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct SurroundRow {
    config: String,
    seed: u64,
    robots: usize,
    done: usize,
    /// When the last robot finished (the time limit if one did not), s.
    time_s: f64,
    /// The run's physical limit: the longest start → final vertex drive, s.
    limit_s: Option<f64>,
    /// `time_s / limit_s`.
    time_over_limit: Option<f64>,
    /// Mean distance travelled per robot, m.
    distance_m: f64,
    /// Mean final distance to the source per robot, m.
    final_distance_m: f64,
    side_spread: f64,
    angle_spread: f64,
    mean_side_m: f64,
    /// The polygon encloses the source…
    encloses_source: bool,
    /// …and the hottest s-element (runs with s-elements).
    encloses_hottest: Option<bool>,
    /// The angular gaps seen from the hottest s-element, as `angle_spread` from the source.
    angle_spread_hottest: Option<f64>,
    crew_messages: u64,
    messages: u64,
    bits: u64,
}

impl rows::Row for SurroundRow {
    fn config(&self) -> &str {
        &self.config
    }
    fn seed(&self) -> u64 {
        self.seed
    }
}

impl SurroundRow {
    /// All robots done and the polygon even ([`EVEN`]).
    fn even(&self) -> bool {
        self.done == self.robots && self.side_spread <= EVEN
    }
}

/// One run's row.
fn run_row(config: &str, s: &Scenario) -> Result<SurroundRow> {
    let mut sim = crate::io::simulation(s)?;
    let robots = sim.run()?;
    let run = sim.run_metrics();
    let n = robots.len().max(1) as f64;
    let e = run.evenness.unwrap_or_default();
    let h = run.around_hottest;
    let r5 = |x: f64| (x * 1e5).round() / 1e5;
    let time = robots.iter().map(|m| m.time).fold(0.0, f64::max);
    Ok(SurroundRow {
        config: config.to_string(),
        seed: s.seed,
        robots: robots.len(),
        done: robots.iter().filter(|m| m.finished).count(),
        time_s: r4(time),
        limit_s: run.limit.map(r4),
        time_over_limit: run.limit.filter(|l| *l > 0.0).map(|l| r4(time / l)),
        distance_m: r4(robots.iter().map(|m| m.distance).sum::<f64>() / n),
        final_distance_m: r4(robots.iter().map(|m| m.final_distance).sum::<f64>() / n),
        side_spread: r5(e.side_spread),
        angle_spread: r5(e.angle_spread),
        mean_side_m: r4(e.mean_side),
        encloses_source: e.encloses,
        encloses_hottest: h.map(|h| h.encloses),
        angle_spread_hottest: h.map(|h| r5(h.angle_spread)),
        crew_messages: run.crew_radio.sent,
        messages: robots.iter().map(|r| r.messages).sum(),
        bits: robots.iter().map(|r| r.bits).sum(),
    })
}

/// Per point: the estimates of `thesis-5.2-summary.json`.
#[derive(Serialize)]
pub(crate) struct PointSummary {
    pub(crate) config: String,
    pub(crate) runs: usize,
    pub(crate) successes: usize,
    pub(crate) surrounding: usize,
    /// Runs even and enclosing the hottest s-element (§4.2's "surround the s-element with
    /// the highest temperature").
    pub(crate) around_hottest: usize,
    pub(crate) time_s: Estimate,
    /// The runs' physical limits ([`snet_sim::limit`]) and `time / limit` per run.
    pub(crate) limit_s: Option<Estimate>,
    pub(crate) time_over_limit: Option<Estimate>,
    pub(crate) distance_m: Estimate,
    pub(crate) final_distance_m: Estimate,
    pub(crate) side_spread: Estimate,
    pub(crate) angle_spread: Estimate,
}

fn summarise(rows: &[SurroundRow], config: &str) -> Result<PointSummary> {
    let col = |f: fn(&SurroundRow) -> f64| -> Vec<f64> { rows.iter().map(f).collect() };
    Ok(PointSummary {
        config: config.to_string(),
        runs: rows.len(),
        successes: rows.iter().filter(|r| r.even()).count(),
        surrounding: rows
            .iter()
            .filter(|r| r.even() && r.angle_spread <= AROUND)
            .count(),
        around_hottest: rows
            .iter()
            .filter(|r| r.even() && r.encloses_hottest == Some(true))
            .count(),
        time_s: estimate(&col(|r| r.time_s))?,
        limit_s: estimate_all(&rows.iter().map(|r| r.limit_s).collect::<Vec<_>>())?,
        time_over_limit: estimate_all(&rows.iter().map(|r| r.time_over_limit).collect::<Vec<_>>())?,
        distance_m: estimate(&col(|r| r.distance_m))?,
        final_distance_m: estimate(&col(|r| r.final_distance_m))?,
        side_spread: estimate(&col(|r| r.side_spread))?,
        angle_spread: estimate(&col(|r| r.angle_spread))?,
    })
}

/// Runs every missing `(point, seed)`, then writes the summary, the figures and the traces.
pub fn reproduce(seeds: u64, quick: bool, out: &Path) -> Result<Vec<PointSummary>> {
    let sweeps = if quick { &QUICK_SWEEPS } else { &SWEEPS };
    let csv = out.join("thesis-5.2.csv");
    let mut points = sweep_points("5.2", &MODES, sweeps)?;
    points.extend(sweep_points("5.2", &TEAM_5, &TEAM_5_SWEEP)?);
    run_points(&pairs(&points), seeds, &csv, |config, s| {
        Ok(vec![run_row(config, s)?])
    })?;
    let all = rows::read_all::<SurroundRow>(&csv, seeds)?;
    let mut summaries = Vec::new();
    for p in &points {
        summaries.push(summarise(rows::of(&all, &p.config), &p.config)?);
    }
    let mut figures = 0;
    type Pick = fn(&PointSummary) -> &Estimate;
    let measures: [(&str, &str, Pick); 3] = [
        ("time", "time (s)", |s| &s.time_s),
        ("distance", "distance travelled per robot (m)", |s| {
            &s.distance_m
        }),
        ("final-distance", "final distance to the source (m)", |s| {
            &s.final_distance_m
        }),
    ];
    for &(param, _) in sweeps {
        for (what, y_label, pick) in measures {
            let series: Vec<crate::plots::Series<'_>> = MODES
                .iter()
                .map(|(mode, _, _)| crate::plots::Series {
                    name: if *mode == "snet" {
                        "with the S-Net"
                    } else {
                        "on-board sensors"
                    },
                    points: points
                        .iter()
                        .zip(&summaries)
                        .filter(|(p, _)| p.mode == *mode && p.param == param)
                        .map(|(p, s)| crate::plots::Point {
                            x: p.value,
                            mean: pick(s).mean,
                            low: pick(s).ci90_low,
                            high: pick(s).ci90_high,
                        })
                        .collect(),
                })
                .collect();
            crate::plots::line(
                &out.join(format!("thesis-5.2-{param}-{what}")),
                &format!("§5.2 surround: {what} vs {param} (mean, 90 % interval, {seeds} seeds)"),
                param,
                y_label,
                &series,
            )?;
            figures += 2;
        }
    }
    for (mode, file, text) in MODES {
        let mut s = Scenario::from_toml(file, text)?;
        s.seed = 1;
        trace_plot(
            &s,
            &format!("§5.2 {mode}, seed 1"),
            &out.join(format!("thesis-5.2-{mode}-trace")),
        )?;
        figures += 2;
    }
    let json = out.join("thesis-5.2-summary.json");
    crate::io::write_json(&json, &summaries)?;
    for s in &summaries {
        crate::io::say(&format!(
            "{:<44} {:>2}/{} even {:>2}/{} around {:>2}/{} round hottest  time {:6.2} s [{:.2}, {:.2}] = {:.2}x limit  final {:.3} m  sides ±{:.3}\n",
            s.config,
            s.successes,
            s.runs,
            s.surrounding,
            s.runs,
            s.around_hottest,
            s.runs,
            s.time_s.mean,
            s.time_s.ci90_low,
            s.time_s.ci90_high,
            s.time_over_limit.as_ref().map_or(f64::NAN, |e| e.mean),
            s.final_distance_m.mean,
            s.side_spread.mean
        ))?;
    }
    eprintln!(
        "wrote {}, {} and {figures} figures",
        csv.display(),
        json.display()
    );
    Ok(summaries)
}
