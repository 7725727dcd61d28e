//! §5.3 in `snet reproduce`: robots shuttle between Home and the source, with the S-Net
//! (`back-and-forth-snet`, on its stripes: mode `snet` on the analytic stripes, `snet-rd` on
//! stripes grown by reaction–diffusion over the radio) and without
//! (`back-and-forth-onboard`), each for 1–10 robots × 1–10 round trips (issue 22: both stripe
//! kinds on the whole grid), `--seeds` layouts per cell (default [`REPLICATIONS`], the
//! thesis's twelve; the stochastic part is the s-element layout), and the §5.3 cost model on
//! the results.
//!
//! Output in the reproduce folder: `thesis-5.3.csv` (one row per run), the thesis's four
//! tables (time and distance per robot, each mode) as `thesis-5.3-{time,distance}-{mode}.csv`
//! and together in `thesis-5.3-tables.md`, `thesis-5.3-summary.json` (per cell: runs, robots
//! done and lost, means), the traces of 2 robots × 2 trips (figs 5.35–5.36) and of the noise
//! runs (figs 5.41–5.42: S-Net at noise variance 10, on board at 0.5), and the cost curves
//! (figs 5.43–5.44) `thesis-5.3-cost-{linear,quadratic}`.

use crate::rows::{self, r4};
use crate::runner::trace_plot;
use crate::summaries::{Estimate, estimate, estimate_all};
use anyhow::{Context, Result};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use snet_core::cost::{CostModel, Exponent, Outcome};
use snet_sim::scenario::Scenario;
use std::fmt::Write as _;
use std::path::Path;

/// Layouts per cell (§5.3: "the mean of twelve simulation experiments").
pub const REPLICATIONS: u64 = 12;

const MODES: [(&str, &str, &str); 3] = [
    (
        "snet",
        "scenarios/thesis-5.3-snet.toml",
        crate::shipped::THESIS_5_3_SNET,
    ),
    (
        "snet-rd",
        "scenarios/thesis-5.3-snet-rd.toml",
        crate::shipped::THESIS_5_3_SNET_RD,
    ),
    (
        "onboard",
        "scenarios/thesis-5.3-onboard.toml",
        crate::shipped::THESIS_5_3_ONBOARD,
    ),
];

/// Unit costs of the cost model: only `C_s-el` matters (both systems have the same robots),
/// so coefficients are given in units of `C_s-el` per s² (k = 2: per s²·m²).
const SELEMENT_COST: f64 = 1.0;
const ROBOT_COST: f64 = 100.0;

/// One run of `thesis-5.3.csv`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct ShuttleRow {
    config: String,
    seed: u64,
    mode: String,
    robots: u32,
    trips: u32,
    /// Robots that completed the requested trips.
    done: u32,
    /// Robots that lost control (no visit and no return Home for `lost_after`).
    lost: u32,
    /// Mean time per robot (the time limit for a robot not done), s.
    time_s: f64,
    /// Mean physical limit per robot: its round trips driven straight, with the half turns, s.
    limit_s: Option<f64>,
    /// `time_s / limit_s`.
    time_over_limit: Option<f64>,
    /// Mean distance per robot, m.
    distance_m: f64,
    /// Robot–robot contact onsets, all robots.
    robot_contacts: u64,
    /// All contact onsets (robots, walls, obstacles).
    collisions: u64,
    /// Source visits, all robots.
    visits: u64,
    /// The farthest any visit was from the source ([`snet_sim::metrics::RobotMetrics::visit_miss`]), m.
    visit_miss_m: Option<f64>,
    /// The farthest any return Home was from Home ([`snet_sim::metrics::RobotMetrics::home_miss`]), m.
    home_miss_m: Option<f64>,
    /// S-elements of the run (0 without the S-Net).
    selements: u32,
    messages: u64,
    bits: u64,
    energy_j: f64,
}

impl rows::Row for ShuttleRow {
    fn config(&self) -> &str {
        &self.config
    }
    fn seed(&self) -> u64 {
        self.seed
    }
}

/// One run of a cell; `grown`: its layout's reaction–diffusion stripes from an earlier run
/// (the same run either way, [`snet_sim::rd_stripes::grow`]).
fn run(
    config: &str,
    mode: &str,
    s: &Scenario,
    grown: Option<&snet_sim::rd_stripes::Grown>,
) -> Result<ShuttleRow> {
    let registry = snet_sim::registry::Registry::builtin();
    let mut sim = crate::io::simulation_reusing(s, &registry, grown)?;
    let robots = sim.run()?;
    let run = sim.run_metrics();
    let n = robots.len().max(1) as f64;
    let count = |o: snet_sim::metrics::Outcome| robots.iter().filter(|m| m.outcome == o).count();
    let time = robots.iter().map(|m| m.time).sum::<f64>() / n;
    let limit = robots
        .iter()
        .map(|m| m.limit)
        .sum::<Option<f64>>()
        .map(|l| l / n);
    Ok(ShuttleRow {
        config: config.to_string(),
        seed: s.seed,
        mode: mode.to_string(),
        robots: robots.len() as u32,
        trips: s.robots[0].params.get("trips").copied().unwrap_or(1.0) as u32,
        done: count(snet_sim::metrics::Outcome::Done) as u32,
        lost: count(snet_sim::metrics::Outcome::Lost) as u32,
        time_s: r4(time),
        limit_s: limit.map(r4),
        time_over_limit: limit.filter(|l| *l > 0.0).map(|l| r4(time / l)),
        distance_m: r4(robots.iter().map(|m| m.distance).sum::<f64>() / n),
        robot_contacts: robots.iter().map(|m| m.robot_contacts).sum(),
        collisions: robots.iter().map(|m| m.collisions).sum(),
        visits: robots.iter().map(|m| u64::from(m.visits)).sum(),
        visit_miss_m: robots
            .iter()
            .filter_map(|m| m.visit_miss)
            .reduce(f64::max)
            .map(r4),
        home_miss_m: robots
            .iter()
            .filter_map(|m| m.home_miss)
            .reduce(f64::max)
            .map(r4),
        selements: s.selements.as_ref().and_then(|e| e.count).unwrap_or(0),
        messages: run.radio.sent,
        bits: run.radio.bits,
        energy_j: r4(run.energy),
    })
}

/// One cell: a mode, a robot count and a trip count.
struct Cell {
    mode: &'static str,
    robots: u32,
    trips: u32,
    config: String,
    scenario: Scenario,
}

/// Per cell: the estimates of `thesis-5.3-summary.json`.
#[derive(Serialize)]
pub(crate) struct CellSummary {
    pub(crate) mode: &'static str,
    pub(crate) robots: u32,
    pub(crate) trips: u32,
    pub(crate) runs: usize,
    /// Robots done over all runs, and robots in all runs.
    pub(crate) done: u32,
    pub(crate) robot_runs: u32,
    pub(crate) lost: u32,
    pub(crate) robot_contacts_per_robot: f64,
    pub(crate) time_s: Estimate,
    /// The runs' mean physical limit per robot ([`snet_sim::limit`]) and `time / limit`.
    pub(crate) limit_s: Option<Estimate>,
    pub(crate) time_over_limit: Option<Estimate>,
    pub(crate) distance_m: Estimate,
    pub(crate) selements: u32,
}

/// The whole §5.3 result for the report.
pub(crate) struct Shuttle {
    pub(crate) cells: Vec<CellSummary>,
    /// Per exponent: `(coefficient, share of cells the S-Net wins)`.
    pub(crate) cost: Vec<(&'static str, Vec<(f64, f64)>)>,
    pub(crate) robots: Vec<u32>,
    pub(crate) trips: Vec<u32>,
}

impl Shuttle {
    pub(crate) fn cell(&self, mode: &str, robots: u32, trips: u32) -> Option<&CellSummary> {
        self.cells
            .iter()
            .find(|c| c.mode == mode && c.robots == robots && c.trips == trips)
    }
}

fn cells(robots: &[u32], trips: &[u32]) -> Result<Vec<Cell>> {
    let mut out = Vec::new();
    for (mode, file, text) in MODES {
        let base = Scenario::from_toml(file, text)?;
        for &n in robots {
            for &k in trips {
                let mut s = base.clone();
                s.robots[0].count = n;
                s.robots[0].params.insert("trips".into(), f64::from(k));
                out.push(Cell {
                    mode,
                    robots: n,
                    trips: k,
                    config: format!("5.3-{mode}-robots={n}-trips={k}"),
                    scenario: s,
                });
            }
        }
    }
    Ok(out)
}

/// The Markdown table of `pick` per robot count (rows) and trip count (columns).
fn table(s: &Shuttle, mode: &str, title: &str, pick: fn(&CellSummary) -> f64) -> (String, String) {
    // The robot and trip counts this mode has cells for.
    let has = |n: u32, k: u32| s.cell(mode, n, k).is_some();
    let robots: Vec<u32> = s
        .robots
        .iter()
        .copied()
        .filter(|&n| s.trips.iter().any(|&k| has(n, k)))
        .collect();
    let trips: Vec<u32> = s
        .trips
        .iter()
        .copied()
        .filter(|&k| s.robots.iter().any(|&n| has(n, k)))
        .collect();
    let mut md = format!("### {title}\n\n| robots \\ trips |");
    let mut csv = String::from("robots");
    for k in &trips {
        let _ = write!(md, " {k} |");
        let _ = write!(csv, ",{k}");
    }
    md.push_str("\n|---|");
    md.push_str(&"---|".repeat(trips.len()));
    md.push('\n');
    csv.push('\n');
    for &n in &robots {
        let _ = write!(md, "| {n} |");
        let _ = write!(csv, "{n}");
        for &k in &trips {
            let v = s.cell(mode, n, k).map_or(f64::NAN, pick);
            let _ = write!(md, " {v:.2} |");
            let _ = write!(csv, ",{v:.4}");
        }
        md.push('\n');
        csv.push('\n');
    }
    (md, csv)
}

/// Runs every missing run (the seeds of one cell in parallel, appended in seed order), then
/// writes the tables, figures and cost curves.
pub fn reproduce(seeds: u64, quick: bool, out: &Path) -> Result<Shuttle> {
    let reps = seeds;
    let (robots, trips): (Vec<u32>, Vec<u32>) = if quick {
        (vec![1, 3], vec![1, 3])
    } else {
        ((1..=10).collect(), (1..=10).collect())
    };
    let csv = out.join("thesis-5.3.csv");
    let all = cells(&robots, &trips)?;
    let started = std::time::Instant::now();
    // Each layout's RD stripes grown once (a team of one, seeds in parallel), reused by every
    // `snet-rd` cell of that layout.
    let grown: Vec<Option<snet_sim::rd_stripes::Grown>> =
        match all.iter().find(|c| c.mode == "snet-rd") {
            Some(c) => (1..=reps)
                .into_par_iter()
                .map(|seed| -> Result<Option<snet_sim::rd_stripes::Grown>> {
                    let mut s = c.scenario.clone();
                    s.seed = seed;
                    s.robots[0].count = 1;
                    let sim = crate::io::simulation(&s)?;
                    Ok(sim.stripes().and_then(|p| p.grown.clone()))
                })
                .collect::<Result<_>>()?,
            None => Vec::new(),
        };
    // The one runner of the reproduce parts: each cell's missing seeds in parallel, appended
    // in seed order; a cell's mode by its configuration.
    let mode_of: std::collections::BTreeMap<&str, &'static str> =
        all.iter().map(|c| (c.config.as_str(), c.mode)).collect();
    let points: Vec<(&str, &Scenario)> = all
        .iter()
        .map(|c| (c.config.as_str(), &c.scenario))
        .collect();
    crate::runner::run_points(&points, reps, &csv, |config, s| {
        let mode = mode_of.get(config).copied().unwrap_or_default();
        let reuse = if mode == "snet-rd" {
            usize::try_from(s.seed.saturating_sub(1))
                .ok()
                .and_then(|k| grown.get(k))
                .and_then(Option::as_ref)
        } else {
            None
        };
        Ok(vec![run(config, mode, s, reuse)?])
    })?;
    eprintln!(
        "§5.3: {} runs in {:.1} s",
        all.len() as u64 * reps,
        started.elapsed().as_secs_f64()
    );
    let mut summaries = Vec::new();
    let by_config = rows::read_all::<ShuttleRow>(&csv, reps)?;
    for c in &all {
        let rs = rows::of(&by_config, &c.config);
        let col = |f: fn(&ShuttleRow) -> f64| -> Vec<f64> { rs.iter().map(f).collect() };
        let robot_runs: u32 = rs.iter().map(|r| r.robots).sum();
        summaries.push(CellSummary {
            mode: c.mode,
            robots: c.robots,
            trips: c.trips,
            runs: rs.len(),
            done: rs.iter().map(|r| r.done).sum(),
            robot_runs,
            lost: rs.iter().map(|r| r.lost).sum(),
            robot_contacts_per_robot: rs.iter().map(|r| r.robot_contacts as f64).sum::<f64>()
                / f64::from(robot_runs.max(1)),
            time_s: estimate(&col(|r| r.time_s))?,
            limit_s: estimate_all(&rs.iter().map(|r| r.limit_s).collect::<Vec<_>>())?,
            time_over_limit: estimate_all(
                &rs.iter().map(|r| r.time_over_limit).collect::<Vec<_>>(),
            )?,
            distance_m: estimate(&col(|r| r.distance_m))?,
            selements: rs.first().map_or(0, |r| r.selements),
        });
    }
    // The cost model over the cells both modes have.
    let pairs: Vec<(Outcome, Outcome)> = summaries
        .iter()
        .filter(|c| c.mode == "snet")
        .filter_map(|a| {
            let b = summaries
                .iter()
                .find(|b| b.mode == "onboard" && b.robots == a.robots && b.trips == a.trips)?;
            let o = |c: &CellSummary| Outcome {
                robots: c.robots,
                selements: c.selements,
                time: c.time_s.mean,
                distance: c.distance_m.mean,
            };
            Some((o(a), o(b)))
        })
        .collect();
    let (a, b): (Vec<Outcome>, Vec<Outcome>) = pairs.into_iter().unzip();
    let coefficients: Vec<f64> = (-12..=16).map(|e| 10f64.powf(f64::from(e) / 4.0)).collect();
    let mut cost = Vec::new();
    for (name, k) in [
        ("linear", Exponent::Linear),
        ("quadratic", Exponent::Quadratic),
    ] {
        let model = CostModel::new(ROBOT_COST, SELEMENT_COST, 1.0, 1.0, k)?;
        let curve = model.share_curve(&coefficients, &a, &b)?;
        crate::plots::line(
            &out.join(format!("thesis-5.3-cost-{name}")),
            &format!(
                "§5.3 cost, {name} (k = {}): share of cells where the S-Net is cheaper",
                if name == "linear" { 1 } else { 2 }
            ),
            "log10 of the coefficient a_t = a_d (units of C_s-el)",
            "share of cells the S-Net wins",
            &[crate::plots::Series {
                name: "S-Net cheaper",
                points: curve
                    .iter()
                    .map(|&(c, share)| crate::plots::Point {
                        x: c.log10(),
                        mean: share,
                        low: share,
                        high: share,
                    })
                    .collect(),
            }],
        )?;
        cost.push((name, curve));
    }
    let shuttle = Shuttle {
        cells: summaries,
        cost,
        robots,
        trips,
    };
    // The four tables.
    let mut md = String::from("# §5.3 tables: mean per robot over the layouts of each cell\n\n");
    for (mode, label) in [
        ("onboard", "without the S-Net"),
        ("snet", "with the S-Net"),
        (
            "snet-rd",
            "with the S-Net on stripes grown by reaction–diffusion",
        ),
    ] {
        for (what, pick) in [
            (
                "time",
                (|c: &CellSummary| c.time_s.mean) as fn(&CellSummary) -> f64,
            ),
            ("distance", |c: &CellSummary| c.distance_m.mean),
        ] {
            let unit = if what == "time" { "s" } else { "m" };
            let (t, c) = table(
                &shuttle,
                mode,
                &format!("{what} per robot ({unit}), {label}"),
                pick,
            );
            md.push_str(&t);
            md.push('\n');
            let p = out.join(format!("thesis-5.3-{what}-{mode}.csv"));
            std::fs::write(&p, c).with_context(|| format!("{}: cannot write", p.display()))?;
        }
    }
    let p = out.join("thesis-5.3-tables.md");
    std::fs::write(&p, md).with_context(|| format!("{}: cannot write", p.display()))?;
    let json = out.join("thesis-5.3-summary.json");
    crate::io::write_json(&json, &shuttle.cells)?;
    // Traces: 2 robots × 2 trips, clean and noisy.
    for (mode, file, text) in MODES {
        for (tag, variance) in [
            ("", 0.0),
            ("-noise", if mode == "snet" { 10.0 } else { 0.5 }),
        ] {
            let mut s = Scenario::from_toml(file, text)?;
            s.seed = 1;
            s.robots[0].count = 2;
            s.robots[0].params.insert("trips".into(), 2.0);
            match s.selements.as_mut() {
                Some(e) => e.noise_variance = variance,
                // The robots' on-board sensors take the noise of the scenario's s-element
                // section (as in §5.1); the on-board file has none, so the noisy trace gets
                // one s-element that nobody talks to.
                None if variance > 0.0 => {
                    s.selements = Some(snet_sim::scenario::SelementSpec {
                        noise_variance: variance,
                        ..snet_sim::scenario::SelementSpec::random(1, 0.5)
                    });
                }
                None => {}
            }
            let title =
                format!("§5.3 {mode}, 2 robots × 2 trips, noise variance {variance}, seed 1");
            trace_plot(
                &s,
                &title,
                &out.join(format!("thesis-5.3-{mode}{tag}-trace")),
            )?;
        }
    }
    for c in shuttle
        .cells
        .iter()
        .filter(|c| [1, 3, 5, 10].contains(&c.robots) && [1, 5, 10].contains(&c.trips))
    {
        crate::io::say(&format!(
            "5.3 {:<8} robots {:>2} trips {:>2}: {:>3}/{:<3} done, {} lost, time {:7.2} s ({:.2}x its limit), distance {:7.1} m, contacts/robot {:.2}\n",
            c.mode,
            c.robots,
            c.trips,
            c.done,
            c.robot_runs,
            c.lost,
            c.time_s.mean,
            c.time_over_limit.as_ref().map_or(f64::NAN, |e| e.mean),
            c.distance_m.mean,
            c.robot_contacts_per_robot
        ))?;
    }
    eprintln!(
        "wrote {}, {} and the §5.3 tables and figures",
        csv.display(),
        json.display()
    );
    Ok(shuttle)
}
