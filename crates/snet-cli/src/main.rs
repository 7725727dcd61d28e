//! `snet`, the command line of the S-Net toolkit.
//!
//! - `snet run <scenario.toml> [--seeds A..B] [--out DIR]`: runs a scenario for each seed and
//!   writes one row per robot and seed to `DIR/<name>.csv` (and prints it).
//! - `snet sweep <scenario.toml> --param P --values a,b,c [--seeds N] [--out DIR]`: one
//!   parameter over values, seeds `1..=N` each (thesis figures 5.3–5.15 are such sweeps): rows,
//!   a summary per value and SVG line charts of time, distance and final distance; resumable.
//! - `snet reproduce [--seeds N] [--out DIR]`: the thesis experiments this build can run (§5.1
//!   both ways, without and with noise variance 10), over seeds `1..=N`; per-run rows in
//!   `DIR/thesis-5.1.csv`, means with 90 % Student-t intervals in `DIR/thesis-5.1-summary.json`,
//!   SVG figures: seed 1's trace per configuration and the mean times with their intervals.
//!   An interrupted run resumes: rows already in the CSV are kept and not run again.
//!
//! - `snet behaviours`: every robot behaviour of this build with its summary, requirements
//!   and parameters (unit, default, valid range), read from the behaviour registry.
//!
//! Errors name the file, the field and the reason; the exit status is 1 on any error.

mod experiments;
mod rows;
mod svg;
mod thesis_5_2;

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "snet",
    version,
    about = "Smart Sensor Networks: scenarios and the thesis experiments"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one scenario file for one or more seeds.
    Run {
        /// The scenario (TOML, schema version 1).
        scenario: PathBuf,
        /// Seeds as `A..B` (inclusive) or one number; default: the scenario's seed.
        #[arg(long)]
        seeds: Option<String>,
        /// Output folder.
        #[arg(long, default_value = "snet-out")]
        out: PathBuf,
    },
    /// Sweep one parameter of a scenario over values, several seeds each.
    Sweep {
        /// The scenario (TOML, schema version 1).
        scenario: PathBuf,
        /// The parameter: selements.count, selements.broadcast_range (also the radio range),
        /// selements.noise_variance, radio.loss or robots.max_speed.
        #[arg(long)]
        param: String,
        /// Comma-separated values.
        #[arg(long)]
        values: String,
        /// Seeds 1..=N per value.
        #[arg(long, default_value_t = 10)]
        seeds: u64,
        /// Output folder.
        #[arg(long, default_value = "snet-out")]
        out: PathBuf,
    },
    /// List the robot behaviours this build knows, with their parameters (units, defaults,
    /// valid ranges) and requirements.
    Behaviours,
    /// Reproduce the thesis experiments this build supports, with their defaults.
    Reproduce {
        /// Seeds 1..=N per configuration (the thesis uses ten).
        #[arg(long, default_value_t = 10)]
        seeds: u64,
        /// Output folder.
        #[arg(long, default_value = "snet-results")]
        out: PathBuf,
    },
}

fn parse_seeds(text: &str) -> Result<Vec<u64>> {
    let parse = |s: &str| {
        s.trim()
            .parse::<u64>()
            .with_context(|| format!("--seeds: {s:?} is not a whole number"))
    };
    match text.split_once("..") {
        Some((a, b)) => {
            let (a, b) = (parse(a)?, parse(b)?);
            if a > b {
                bail!("--seeds: empty range {a}..{b}");
            }
            Ok((a..=b).collect())
        }
        None => Ok(vec![parse(text)?]),
    }
}

fn parse_values(text: &str) -> Result<Vec<f64>> {
    text.split(',')
        .map(|v| {
            let x: f64 = v
                .trim()
                .parse()
                .with_context(|| format!("--values: {v:?} is not a number"))?;
            anyhow::ensure!(x.is_finite(), "--values: {v:?} is not finite");
            Ok(x)
        })
        .collect()
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run {
            scenario,
            seeds,
            out,
        } => seeds
            .as_deref()
            .map(parse_seeds)
            .transpose()
            .and_then(|seeds| experiments::run_file(&scenario, seeds, &out)),
        Command::Sweep {
            scenario,
            param,
            values,
            seeds,
            out,
        } => parse_values(&values)
            .and_then(|values| experiments::sweep(&scenario, &param, &values, seeds, &out)),
        Command::Reproduce { seeds, out } => experiments::reproduce(seeds, &out),
        Command::Behaviours => {
            print!(
                "{}",
                snet_sim::registry::Registry::builtin().help_markdown()
            );
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("snet: {e:#}");
            ExitCode::FAILURE
        }
    }
}
