//! §5.1 of the thesis both ways (on board, S-Net), clean and with noise variance 10: rows,
//! summary, seed 1's traces and the mean times.

use crate::rows::RobotRow;
use crate::runner::{robot_rows, run_points, trace_plot};
use crate::summaries::{ConfigSummary, summarise};
use anyhow::Result;
use snet_sim::scenario::Scenario;
use std::path::Path;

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
        text: crate::shipped::THESIS_5_1_ONBOARD,
        variance: 0.0,
    },
    Config {
        name: "5.1-onboard-noise10",
        file: "scenarios/thesis-5.1-onboard.toml",
        text: crate::shipped::THESIS_5_1_ONBOARD,
        variance: 10.0,
    },
    Config {
        name: "5.1-snet-clean",
        file: "scenarios/thesis-5.1-snet.toml",
        text: crate::shipped::THESIS_5_1_SNET,
        variance: 0.0,
    },
    Config {
        name: "5.1-snet-noise10",
        file: "scenarios/thesis-5.1-snet.toml",
        text: crate::shipped::THESIS_5_1_SNET,
        variance: 10.0,
    },
];

fn print_summaries(summaries: &[ConfigSummary]) -> Result<()> {
    let width = summaries.iter().map(|s| s.config.len()).max().unwrap_or(0) + 2;
    for s in summaries {
        crate::io::say(&format!(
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

/// §5.1 both ways, clean and with noise variance 10: rows, summary, traces, mean times.
pub(crate) fn reproduce(seeds: u64, out: &Path) -> Result<Vec<ConfigSummary>> {
    let csv = out.join("thesis-5.1.csv");
    let mut scenarios = Vec::new();
    for c in &CONFIGS {
        let mut base = Scenario::from_toml(c.file, c.text)?;
        if let Some(e) = base.selements.as_mut() {
            e.noise_variance = c.variance;
        }
        scenarios.push((c.name.to_string(), base));
    }
    let pairs: Vec<(&str, &Scenario)> = scenarios.iter().map(|(c, s)| (c.as_str(), s)).collect();
    run_points::<RobotRow>(&pairs, seeds, &csv, robot_rows)?;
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
    crate::io::write_json(&json, &summaries)?;
    print_summaries(&summaries)?;
    eprintln!(
        "wrote {}, {} and {} figures",
        csv.display(),
        json.display(),
        written
    );
    Ok(summaries)
}
