//! Running scenario files and the thesis experiments.

use crate::rows::{self, RobotRow};
use anyhow::{Context, Result};
use serde::Serialize;
use snet_core::stats::Summary;
use snet_sim::scenario::Scenario;
use snet_sim::sim::Simulation;
use std::path::Path;

pub(crate) fn load(path: &Path) -> Result<Scenario> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| crate::InputError(format!("{}: cannot read: {e}", path.display())))?;
    Ok(Scenario::from_toml(&path.display().to_string(), &text)?)
}

/// One run of `s`: every robot's row under `config`.
pub(crate) fn robot_rows(config: &str, s: &Scenario) -> Result<Vec<RobotRow>> {
    let mut sim = Simulation::new(s).with_context(|| format!("scenario {:?}", s.name))?;
    let metrics = sim.run()?;
    let cliques = sim.snapshot().cliques.len();
    Ok(metrics
        .iter()
        .enumerate()
        .map(|(i, m)| RobotRow::of(config, s.seed, i, m, cliques))
        .collect())
}

/// Every robot's path (every 5th step) and the last [`Snapshot`] of a run of `s`.
///
/// [`Snapshot`]: snet_sim::snapshot::Snapshot
pub(crate) fn trace_data(
    s: &Scenario,
) -> Result<(Vec<Vec<[f64; 2]>>, snet_sim::snapshot::Snapshot)> {
    let mut sim = Simulation::new(s).with_context(|| format!("scenario {:?}", s.name))?;
    let mut paths: Vec<Vec<[f64; 2]>> = Vec::new();
    let mut k = 0u64;
    let mut record = |snap: &snet_sim::snapshot::Snapshot| {
        paths.resize(snap.robots.len(), Vec::new());
        for (path, r) in paths.iter_mut().zip(&snap.robots) {
            path.push(r.trail_point);
        }
    };
    loop {
        if k.is_multiple_of(5) {
            record(&sim.snapshot());
        }
        if sim.over() {
            break;
        }
        sim.step()?;
        k += 1;
    }
    let last = sim.snapshot();
    record(&last);
    Ok((paths, last))
}

/// A trace figure in the thesis's style with plotters: `stem.png` and `stem.svg`.
pub(crate) fn trace_plot(s: &Scenario, title: &str, stem: &Path) -> Result<()> {
    let (paths, last) = trace_data(s)?;
    let selements: Vec<[f64; 2]> = last.selements.iter().map(|e| e.position).collect();
    let bits: Option<Vec<bool>> = last.selements.iter().map(|e| e.pattern).collect();
    let origins: Vec<([f64; 2], f64)> =
        last.cliques.iter().map(|c| (c.position, c.range)).collect();
    let sources: Vec<[f64; 2]> = last.sources.iter().map(|x| x.position).collect();
    let obstacles: Vec<([f64; 2], f64)> =
        last.obstacles.iter().map(|o| (o.center, o.edge)).collect();
    crate::plots::trace(
        stem,
        &crate::plots::Trace {
            title,
            world: last.world,
            sources: &sources,
            obstacles: &obstacles,
            selements: &selements,
            bits: bits.as_deref().filter(|b| !b.is_empty()),
            origins: &origins,
            paths: &paths,
        },
    )
}

/// `snet run`: the scenario at `path` for each seed, rows into `out/<name>.csv`.
pub fn run_file(path: &Path, seeds: Option<Vec<u64>>, out: &Path) -> Result<()> {
    let scenario = load(path)?;
    let seeds = seeds.unwrap_or_else(|| vec![scenario.seed]);
    std::fs::create_dir_all(out).with_context(|| format!("{}: cannot create", out.display()))?;
    let csv = out.join(format!("{}.csv", scenario.name));
    let (done, mut f) = rows::open_resumable::<RobotRow>(&csv)?;
    crate::say(&format!("{}\n", rows::header::<RobotRow>()?))?;
    for seed in seeds {
        if done.contains(&(scenario.name.clone(), seed)) {
            eprintln!("{}: seed {seed} already done", csv.display());
            continue;
        }
        let mut s = scenario.clone();
        s.seed = seed;
        let robots = robot_rows(&s.name, &s)?;
        for l in rows::lines(&robots)? {
            crate::say(&format!("{l}\n"))?;
        }
        rows::append(&mut f, &csv, &robots)?;
    }
    eprintln!("wrote {}", csv.display());
    Ok(())
}

/// One configuration of §5.1: a shipped scenario and the s-elements' / on-board noise.
struct Config {
    name: &'static str,
    file: &'static str,
    text: &'static str,
    variance: f64,
}

const CONFIGS: [Config; 4] = [
    Config {
        name: "5.1-onboard-clean",
        file: "scenarios/thesis-5.1-onboard.toml",
        text: include_str!("../../../scenarios/thesis-5.1-onboard.toml"),
        variance: 0.0,
    },
    Config {
        name: "5.1-onboard-noise10",
        file: "scenarios/thesis-5.1-onboard.toml",
        text: include_str!("../../../scenarios/thesis-5.1-onboard.toml"),
        variance: 10.0,
    },
    Config {
        name: "5.1-snet-clean",
        file: "scenarios/thesis-5.1-snet.toml",
        text: include_str!("../../../scenarios/thesis-5.1-snet.toml"),
        variance: 0.0,
    },
    Config {
        name: "5.1-snet-noise10",
        file: "scenarios/thesis-5.1-snet.toml",
        text: include_str!("../../../scenarios/thesis-5.1-snet.toml"),
        variance: 10.0,
    },
];

/// Mean and 90 % interval of one measure.
#[derive(Serialize)]
pub(crate) struct Estimate {
    pub(crate) mean: f64,
    std_dev: f64,
    pub(crate) ci90_low: f64,
    pub(crate) ci90_high: f64,
}

#[derive(Serialize)]
pub(crate) struct ConfigSummary {
    pub(crate) config: String,
    pub(crate) runs: usize,
    pub(crate) successes: usize,
    pub(crate) time_s: Estimate,
    /// The physical limit of the robots' task ([`snet_sim::limit`]).
    pub(crate) limit_s: Option<Estimate>,
    /// Per robot and run `time / limit`.
    pub(crate) time_over_limit: Option<Estimate>,
    pub(crate) distance_m: Estimate,
    pub(crate) final_distance_m: Estimate,
    /// Where the robots' time went.
    pub(crate) split: Split,
}

/// The means of a configuration's time split ([`snet_sim::metrics::TimeSplit`]).
#[derive(Serialize)]
pub(crate) struct Split {
    pub(crate) moving_s: Estimate,
    pub(crate) turning_s: Estimate,
    pub(crate) waiting_s: Estimate,
    pub(crate) exploring_s: Estimate,
    pub(crate) idle_s: Estimate,
}

pub(crate) fn estimate(xs: &[f64]) -> Result<Estimate> {
    let s = Summary::of(xs)?;
    let (lo, hi) = if xs.len() >= 2 {
        let ci = s.confidence_interval(0.90)?;
        (ci.lower(), ci.upper())
    } else {
        (s.mean, s.mean)
    };
    // Fixed precision: the same runs give the same bytes.
    let r = |x: f64| (x * 1e6).round() / 1e6;
    Ok(Estimate {
        mean: r(s.mean),
        std_dev: r(s.std_dev()),
        ci90_low: r(lo),
        ci90_high: r(hi),
    })
}

/// The estimate of `xs` when every value is there (a limit: `None` where a task has none).
pub(crate) fn estimate_all(xs: &[Option<f64>]) -> Result<Option<Estimate>> {
    match xs.iter().copied().collect::<Option<Vec<f64>>>() {
        Some(v) if !v.is_empty() => Ok(Some(estimate(&v)?)),
        _ => Ok(None),
    }
}

/// Per configuration, the runs with seeds `1..=seeds` in the CSV at `csv`, summarised.
fn summarise(csv: &Path, configs: &[String], seeds: u64) -> Result<Vec<ConfigSummary>> {
    let all = rows::read_all::<RobotRow>(csv, seeds)?;
    let mut summaries = Vec::new();
    for c in configs {
        let rows = rows::of(&all, c);
        let col = |f: fn(&RobotRow) -> f64| -> Vec<f64> { rows.iter().map(f).collect() };
        summaries.push(ConfigSummary {
            config: c.clone(),
            runs: rows.len(),
            successes: rows.iter().filter(|r| r.success == 1).count(),
            time_s: estimate(&col(|r| r.time_s))?,
            limit_s: estimate_all(&rows.iter().map(|r| r.limit_s).collect::<Vec<_>>())?,
            time_over_limit: estimate_all(
                &rows.iter().map(|r| r.time_over_limit).collect::<Vec<_>>(),
            )?,
            distance_m: estimate(&col(|r| r.distance_m))?,
            final_distance_m: estimate(&col(|r| r.final_distance_m))?,
            split: Split {
                moving_s: estimate(&col(|r| r.moving_s))?,
                turning_s: estimate(&col(|r| r.turning_s))?,
                waiting_s: estimate(&col(|r| r.waiting_s))?,
                exploring_s: estimate(&col(|r| r.exploring_s))?,
                idle_s: estimate(&col(|r| r.idle_s))?,
            },
        });
    }
    Ok(summaries)
}

/// Progress of a batch of runs on stderr: a bar with the run under way and the time left when
/// stderr is a terminal, one `[k/total] run` line per run otherwise (logs, CI).
pub(crate) struct Progress {
    bar: Option<indicatif::ProgressBar>,
    total: u64,
}

impl Progress {
    pub(crate) fn new(total: u64) -> Self {
        use std::io::IsTerminal;
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = indicatif::ProgressBar::new(total);
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "{bar:30} {pos}/{len} runs, {per_sec}, {elapsed} elapsed, ~{eta} left: {msg}",
            ) {
                b.set_style(style);
            }
            b
        });
        Self { bar, total }
    }

    pub(crate) fn start(&self, k: u64, what: &str) {
        match &self.bar {
            Some(b) => b.set_message(what.to_string()),
            None => eprintln!("[{k}/{}] {what}", self.total),
        }
    }

    /// One more run done (or found done already).
    pub(crate) fn advance(&self) {
        if let Some(b) = &self.bar {
            b.inc(1);
        }
    }

    pub(crate) fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

/// Writes `value` as pretty JSON with a final newline to `path` (fixed field order: the same
/// values give the same bytes).
pub(crate) fn write_json<T: Serialize + ?Sized>(path: &Path, value: &T) -> Result<()> {
    let body = serde_json::to_string_pretty(value)?;
    std::fs::write(path, body + "\n").with_context(|| format!("{}: cannot write", path.display()))
}

/// One point of a one-factor-at-a-time sweep of a thesis experiment: a mode's scenario with
/// `param` set to `value`, its rows under `config`.
pub(crate) struct SweepPoint {
    pub(crate) mode: &'static str,
    pub(crate) param: &'static str,
    pub(crate) value: f64,
    pub(crate) config: String,
    pub(crate) scenario: Scenario,
}

/// Every point of every sweep of every mode `(mode, file, text)`, configs named
/// `{prefix}-{mode}-{param}={value}`, each checked (the field exists, the value is valid)
/// before the first run.
pub(crate) fn sweep_points(
    prefix: &str,
    modes: &[(&'static str, &'static str, &'static str)],
    sweeps: &[(&'static str, &[f64])],
) -> Result<Vec<SweepPoint>> {
    let registry = snet_sim::registry::Registry::builtin();
    let mut points = Vec::new();
    for &(mode, file, text) in modes {
        let base = Scenario::from_toml(file, text)?;
        for &(param, values) in sweeps {
            for &value in values {
                let scenario = base
                    .with_number(param, value, &registry)
                    .map_err(|i| anyhow::anyhow!("{file}: {}: {}", i.field, i.reason))?;
                points.push(SweepPoint {
                    mode,
                    param,
                    value,
                    config: format!("{prefix}-{mode}-{param}={value}"),
                    scenario,
                });
            }
        }
    }
    Ok(points)
}

/// Runs every `(point, seed)` with seeds `1..=seeds` not yet in `csv` (rows of type `T`,
/// appended as each run ends, so an interrupted reproduce resumes).
pub(crate) fn run_points<T: rows::Row>(
    points: &[SweepPoint],
    seeds: u64,
    csv: &Path,
    run: impl Fn(&str, &Scenario) -> Result<Vec<T>>,
) -> Result<()> {
    let (done, mut f) = rows::open_resumable::<T>(csv)?;
    let bar = Progress::new(points.len() as u64 * seeds);
    let mut k = 0;
    for p in points {
        for seed in 1..=seeds {
            k += 1;
            if !done.contains(&(p.config.clone(), seed)) {
                bar.start(k, &format!("{} seed {seed}", p.config));
                let mut s = p.scenario.clone();
                s.seed = seed;
                rows::append(&mut f, csv, &run(&p.config, &s)?)?;
            }
            bar.advance();
        }
    }
    bar.finish();
    Ok(())
}

/// Runs every `(configuration, seed)` of `scenarios` × `1..=seeds` not in `done`, appending
/// each run's rows to `csv` as soon as it ends.
fn run_missing(
    scenarios: &[(String, Scenario)],
    seeds: u64,
    done: &[(String, u64)],
    f: &mut std::fs::File,
    csv: &Path,
) -> Result<()> {
    let total = scenarios.len() as u64 * seeds;
    let bar = Progress::new(total);
    let mut k = 0;
    for (config, scenario) in scenarios {
        for seed in 1..=seeds {
            k += 1;
            if done.contains(&(config.clone(), seed)) {
                bar.advance();
                continue;
            }
            bar.start(k, &format!("{config} seed {seed}"));
            let mut s = scenario.clone();
            s.seed = seed;
            rows::append(f, csv, &robot_rows(config, &s)?)?;
            bar.advance();
        }
    }
    bar.finish();
    Ok(())
}

fn print_summaries(summaries: &[ConfigSummary]) -> Result<()> {
    let width = summaries.iter().map(|s| s.config.len()).max().unwrap_or(0) + 2;
    for s in summaries {
        crate::say(&format!(
            "{:<width$} {}/{} succeed  time {:.2} s [{:.2}, {:.2}] ({:.2}x its limit) = moving {:.2} + turning {:.2} + waiting {:.2} + exploring {:.2} + idle {:.2}  distance {:.2} m  final {:.3} m\n",
            s.config,
            s.successes,
            s.runs,
            s.time_s.mean,
            s.time_s.ci90_low,
            s.time_s.ci90_high,
            s.time_over_limit.as_ref().map_or(f64::NAN, |e| e.mean),
            s.split.moving_s.mean,
            s.split.turning_s.mean,
            s.split.waiting_s.mean,
            s.split.exploring_s.mean,
            s.split.idle_s.mean,
            s.distance_m.mean,
            s.final_distance_m.mean
        ))?;
    }
    Ok(())
}

/// `snet reproduce`: §5.1 both ways, clean and with noise variance 10, then §5.2
/// ([`crate::thesis_5_2`]), seeds `1..=seeds`, then `report.md` ([`crate::report`]). `quick`:
/// at most 3 seeds and fewer §5.2 points.
/// The parts of `snet reproduce`, for `--only`.
pub const PARTS: [&str; 5] = ["chapter3", "5.1", "5.1-sweeps", "5.2", "5.3"];

/// `snet reproduce`: the parts in `only` (every part when empty) over seeds `1..=seeds`,
/// then `report.md` with the claims of the parts that ran.
pub fn reproduce(seeds: u64, quick: bool, only: &[String], out: &Path) -> Result<()> {
    anyhow::ensure!(seeds >= 1, "--seeds: at least 1");
    for p in only {
        if !PARTS.contains(&p.as_str()) {
            return Err(crate::InputError(format!(
                "--only: unknown part {p:?} (parts: {})",
                PARTS.join(", ")
            ))
            .into());
        }
    }
    let run = |part: &str| only.is_empty() || only.iter().any(|p| p == part);
    let seeds = if quick { seeds.min(3) } else { seeds };
    std::fs::create_dir_all(out).with_context(|| format!("{}: cannot create", out.display()))?;
    let chapter3 = if run("chapter3") {
        Some(crate::chapter3::reproduce(out)?)
    } else {
        None
    };
    let summaries = if run("5.1") {
        reproduce_5_1(seeds, out)?
    } else {
        Vec::new()
    };
    let sweeps = if run("5.1-sweeps") {
        crate::thesis_5_1_sweeps::reproduce(seeds, quick, out)?
    } else {
        Vec::new()
    };
    let surround = if run("5.2") {
        crate::thesis_5_2::reproduce(seeds, quick, out)?
    } else {
        Vec::new()
    };
    let (stripes, shuttle) = if run("5.3") {
        (
            crate::thesis_5_3_rd::reproduce(seeds, out)?,
            Some(crate::thesis_5_3::reproduce(seeds, quick, out)?),
        )
    } else {
        (Vec::new(), None)
    };
    crate::report::write(
        out,
        &crate::report::Results {
            chapter3: chapter3.as_ref(),
            s51: &summaries,
            sweeps: &sweeps,
            s52: &surround,
            s53: shuttle.as_ref(),
            stripes: &stripes,
        },
        seeds,
        quick,
    )
}

/// §5.1 both ways, clean and with noise variance 10: rows, summary, traces, mean times.
fn reproduce_5_1(seeds: u64, out: &Path) -> Result<Vec<ConfigSummary>> {
    let csv = out.join("thesis-5.1.csv");
    let (done, mut f) = rows::open_resumable::<RobotRow>(&csv)?;
    let mut scenarios = Vec::new();
    for c in &CONFIGS {
        let mut base = Scenario::from_toml(c.file, c.text)?;
        if let Some(e) = base.selements.as_mut() {
            e.noise_variance = c.variance;
        }
        scenarios.push((c.name.to_string(), base));
    }
    run_missing(&scenarios, seeds, &done, &mut f, &csv)?;
    // The summary from the CSV itself, so a resumed run summarises every run.
    let names: Vec<String> = CONFIGS.iter().map(|c| c.name.to_string()).collect();
    let summaries = summarise(&csv, &names, seeds)?;
    // Figures: seed 1's trace of every configuration, and the mean times with intervals.
    let mut written = 0;
    for (name, base) in &scenarios {
        let mut s = base.clone();
        s.seed = 1;
        trace_plot(
            &s,
            &format!("§5.1 {name}, seed 1"),
            &out.join(format!("thesis-{name}-trace")),
        )?;
        written += 2;
    }
    let bars: Vec<(String, crate::plots::Point)> = summaries
        .iter()
        .map(|s| {
            (
                format!(
                    "{} ({}/{})",
                    s.config.trim_start_matches("5.1-"),
                    s.successes,
                    s.runs
                ),
                crate::plots::Point {
                    x: 0.0,
                    mean: s.time_s.mean,
                    low: s.time_s.ci90_low,
                    high: s.time_s.ci90_high,
                },
            )
        })
        .collect();
    crate::plots::bars(
        &out.join("thesis-5.1-time"),
        &format!("§5.1 time to finish (limit if unfinished), mean, 90 % interval, {seeds} seeds"),
        "time (s); bars: (successes/runs)",
        &bars,
    )?;
    written += 2;
    let json = out.join("thesis-5.1-summary.json");
    write_json(&json, &summaries)?;
    print_summaries(&summaries)?;
    eprintln!(
        "wrote {}, {} and {} figures",
        csv.display(),
        json.display(),
        written
    );
    Ok(summaries)
}
