//! The runner of `snet run` and `snet reproduce`: one run of a scenario reduced to robot rows,
//! and the loop that runs the missing
//! `(configuration, seed)` pairs of a batch, appending rows as each ends (resume), and the trace
//! figures of one run.

use crate::io::Progress;
use crate::rows::{self, RobotRow};
use anyhow::{Context, Result};
use snet_sim::scenario::Scenario;
use std::path::Path;

/// One run of `s`: every robot's row under `config`.
pub(crate) fn robot_rows(config: &str, s: &Scenario) -> Result<Vec<RobotRow>> {
    let mut sim = crate::io::simulation(s)?;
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
    let mut sim = crate::io::simulation(s)?;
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
pub(crate) fn run_file(path: &Path, seeds: Option<Vec<u64>>, out: &Path) -> Result<()> {
    let scenario = crate::io::load(path)?;
    let seeds = seeds.unwrap_or_else(|| vec![scenario.seed]);
    std::fs::create_dir_all(out).with_context(|| format!("{}: cannot create", out.display()))?;
    let csv = out.join(format!("{}.csv", scenario.name));
    let (done, mut f) = rows::open_resumable::<RobotRow>(&csv)?;
    crate::io::say(&format!("{}\n", rows::header::<RobotRow>()?))?;
    for seed in seeds {
        if done.contains(&(scenario.name.clone(), seed)) {
            eprintln!("{}: seed {seed} already done", csv.display());
            continue;
        }
        let mut s = scenario.clone();
        s.seed = seed;
        let robots = robot_rows(&s.name, &s)?;
        for l in rows::lines(&robots)? {
            crate::io::say(&format!("{l}\n"))?;
        }
        rows::append(&mut f, &csv, &robots)?;
    }
    eprintln!("wrote {}", csv.display());
    Ok(())
}

/// Runs every `(configuration, scenario)` with seeds `1..=seeds` not yet in `csv` (rows of type `T`).
/// A configuration's missing seeds run in parallel on the current rayon pool (`snet reproduce
/// --jobs`) and are appended in seed order once all of them ended, so the bytes do not depend
/// on the threads and an interrupted reproduce resumes at the configuration it was in.
pub(crate) fn run_points<T: rows::Row + Send>(
    points: &[(&str, &Scenario)],
    seeds: u64,
    csv: &Path,
    run: impl Fn(&str, &Scenario) -> Result<Vec<T>> + Sync,
) -> Result<()> {
    use rayon::prelude::*;
    let (done, mut f) = rows::open_resumable::<T>(csv)?;
    let bar = Progress::new(points.len() as u64 * seeds);
    for (k, &(config, scenario)) in points.iter().enumerate() {
        let todo: Vec<u64> = (1..=seeds)
            .filter(|seed| !done.contains(&(config.to_string(), *seed)))
            .collect();
        for seed in &todo {
            bar.start(k as u64 * seeds + seed, &format!("{config} seed {seed}"));
        }
        let results: Vec<Result<Vec<T>>> = todo
            .par_iter()
            .map(|&seed| {
                let mut s = scenario.clone();
                s.seed = seed;
                run(config, &s)
            })
            .collect();
        for r in results {
            rows::append(&mut f, csv, &r?)?;
        }
        for _ in 0..seeds {
            bar.advance();
        }
    }
    bar.finish();
    Ok(())
}
