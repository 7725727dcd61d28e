//! `snet`, the command line of the S-Net toolkit.
//!
//! - `snet run <scenario.toml> [--seeds A..B] [--out DIR]`: runs a scenario for each seed and
//!   writes one row per robot and seed to `DIR/<name>.csv` (and prints it); with `--seed N`
//!   one run recorded in full: `DIR/metrics.json` and `DIR/trace.csv` ([`record`]).
//! - `snet sweep <scenario.toml> --vary PATH=a,b,c [--vary …] [--seeds N] [--jobs N]
//!   [--shard K/N] [--out DIR]`: a factorial campaign over any numeric fields ([`campaign`]):
//!   `runs.csv`, `summary.csv`, `design.json`; parallel, resumable, shardable.
//! - `snet merge DIR… --out DIR`: joins the shards of one sweep.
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

mod campaign;
mod experiments;
mod record;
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
        #[arg(long, conflicts_with = "seed")]
        seeds: Option<String>,
        /// One run with this seed, recorded in full: `--out/metrics.json` (every metric) and
        /// `--out/trace.csv` (every step's true and estimated poses).
        #[arg(long)]
        seed: Option<u64>,
        /// Output folder.
        #[arg(long, default_value = "snet-out")]
        out: PathBuf,
    },
    /// A factorial campaign: every combination of the varied fields, several replications
    /// each, on all cores; rows, per-cell summaries and the design in --out (resumable).
    Sweep {
        /// The scenario (TOML, schema version 1).
        scenario: PathBuf,
        /// A factor: `PATH=a,b,c` or `PATH=START:STOP:STEP`, PATH any numeric scenario field
        /// by its TOML path (`radio.bandwidth`, `robots[0].max_speed`, `robots[*].max_speed`).
        /// Repeat for the full factorial.
        #[arg(long, required = true)]
        vary: Vec<String>,
        /// Replications per cell (seeds derive from the master seed and the replication).
        #[arg(long, default_value_t = 10)]
        seeds: u64,
        /// Master seed (default: the scenario's seed).
        #[arg(long)]
        master_seed: Option<u64>,
        /// Threads running simulations (the files do not depend on it).
        #[arg(long, default_value_t = 1)]
        jobs: usize,
        /// Run only shard K of N (`K/N`), for job arrays; join them with `snet merge`.
        #[arg(long)]
        shard: Option<String>,
        /// Output folder.
        #[arg(long, default_value = "snet-out")]
        out: PathBuf,
    },
    /// Join the shard folders of one sweep into the files one machine would have written.
    Merge {
        /// The shard folders.
        dirs: Vec<PathBuf>,
        /// Output folder.
        #[arg(long)]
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

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run {
            scenario,
            seeds,
            seed: Some(seed),
            out,
        } => {
            let _ = seeds;
            experiments::load(&scenario).and_then(|s| record::record(&s, seed, &out))
        }
        Command::Run {
            scenario,
            seeds,
            seed: None,
            out,
        } => seeds
            .as_deref()
            .map(parse_seeds)
            .transpose()
            .and_then(|seeds| experiments::run_file(&scenario, seeds, &out)),
        Command::Sweep {
            scenario,
            vary,
            seeds,
            master_seed,
            jobs,
            shard,
            out,
        } => (|| {
            let factors = vary
                .iter()
                .map(|v| campaign::parse_factor(v))
                .collect::<Result<Vec<_>>>()?;
            let shard = shard.as_deref().map(campaign::parse_shard).transpose()?;
            campaign::sweep(&campaign::SweepArgs {
                scenario,
                factors,
                seeds,
                master_seed,
                jobs,
                shard,
                out,
            })
        })(),
        Command::Merge { dirs, out } => campaign::merge(&dirs, &out),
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
