//! `snet run SCENARIO --seed N --out DIR`: one run recorded in full — `DIR/metrics.json` (the
//! seed, the snet version, the scenario's name and hash, every robot's and the run's metrics)
//! and `DIR/trace.csv` (every step: time, agent, true and estimated pose), both read from the
//! simulator's [`snet_sim::snapshot::Snapshot`].

use anyhow::{Context, Result};
use serde::Serialize;
use snet_sim::metrics::{RobotMetrics, RunMetrics};
use snet_sim::scenario::Scenario;
use std::io::Write as _;
use std::path::Path;

#[derive(Serialize)]
struct Record<'a> {
    seed: u64,
    snet_version: &'a str,
    scenario: &'a str,
    scenario_hash: String,
    robots: Vec<RobotMetrics>,
    run: RunMetrics,
}

/// Runs `s` with `seed`, writing `metrics.json` and `trace.csv` into `out`.
pub fn record(s: &Scenario, seed: u64, out: &Path) -> Result<()> {
    let mut s = s.clone();
    s.seed = seed;
    std::fs::create_dir_all(out).with_context(|| format!("{}: cannot create", out.display()))?;
    let trace_path = out.join("trace.csv");
    let file = std::fs::File::create(&trace_path)
        .with_context(|| format!("{}: cannot write", trace_path.display()))?;
    let mut trace = std::io::BufWriter::new(file);
    let io = |e: std::io::Error| anyhow::anyhow!("{}: cannot write: {e}", trace_path.display());
    writeln!(
        trace,
        "time_s,agent,x_m,y_m,heading_rad,est_x_m,est_y_m,est_heading_rad"
    )
    .map_err(io)?;
    let mut sim = crate::io::simulation(&s)?;
    write_rows(&mut trace, &sim.snapshot()).map_err(io)?;
    while !sim.over() {
        sim.step()?;
        write_rows(&mut trace, &sim.snapshot()).map_err(io)?;
    }
    trace.flush().map_err(io)?;
    let record = Record {
        seed,
        snet_version: env!("CARGO_PKG_VERSION"),
        scenario: &s.name,
        scenario_hash: snet_sim::campaign::scenario_hash(&s)?,
        robots: sim.robot_metrics(),
        run: sim.run_metrics(),
    };
    let json = out.join("metrics.json");
    crate::io::write_json(&json, &record)?;
    eprintln!("wrote {} and {}", json.display(), trace_path.display());
    Ok(())
}

/// One trace row per robot of `snap`.
fn write_rows(
    w: &mut impl std::io::Write,
    snap: &snet_sim::snapshot::Snapshot,
) -> std::io::Result<()> {
    for r in &snap.robots {
        writeln!(
            w,
            "{:.4},robot-{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}",
            snap.time,
            r.id,
            r.pose.x,
            r.pose.y,
            r.pose.heading,
            r.estimate.x,
            r.estimate.y,
            r.estimate.heading
        )?;
    }
    Ok(())
}
