//! `snet`, the command line of the S-Net toolkit.
//!
//! - `snet run <scenario.toml> [--seeds A..B] [--out DIR]`: runs a scenario for each seed and
//!   writes one row per robot and seed to `DIR/<name>.csv` (and prints it); with `--seed N`
//!   one run recorded in full: `DIR/metrics.json` and `DIR/trace.csv` ([`record`]).
//! - `snet sweep <scenario.toml> --vary PATH=a,b,c [--vary …] [--seeds N] [--jobs N]
//!   [--shard K/N] [--out DIR]`: a factorial campaign over any numeric fields ([`campaign`]):
//!   `runs.csv`, `summary.csv`, `design.json`; parallel, resumable, shardable.
//! - `snet merge DIR… --out DIR`: joins the shards of one sweep or of one campaign.
//! - `snet campaign FILE [--jobs N] [--shard K/N] [--out DIR]`: an experiment file
//!   ([`experiment`]): its modes on the campaign engine, its figures, claims and `report.md`.
//! - `snet reproduce [--seeds N] [--quick] [--jobs N] [--out DIR]`: the thesis experiments this build can
//!   run, over seeds `1..=N`: §5.1 both ways, without and with noise variance 10
//!   (`experiments/thesis-5.1.toml` on the campaign engine: `thesis-5.1/`, [`experiment`]); the
//!   S-Net behaviours no thesis part runs against their limit ([`limits`]); the
//!   §5.1 S-Net robot against the s-element count, radio bandwidth and period with its time
//!   split (`experiments/thesis-5.1-sweeps.toml`); §5.2 both ways (`experiments/thesis-5.2.toml`); `report.md`
//!   ([`report`]). Rows are serde types read back by column name ([`rows`]); an interrupted
//!   run resumes: rows already in a CSV are kept and not run again.
//!
//! - `snet behaviours`: every robot behaviour of this build with its summary, requirements
//!   and parameters (unit, default, valid range), read from the behaviour registry.
//!
//! - `snet render <scenario.toml> --out DIR [--every N] [--size WxH] [--layer L]`: the run
//!   drawn offscreen by the viewer's renderer, on the software adapter where there is no GPU
//!   ([`view`]): `DIR/frame-NNNNN.png` and `DIR/run.gif`.
//! - `snet view [scenario.toml]`: starts the desktop viewer (`snet-viewer`).
//!
//! - `snet validate FILE…`: every problem of every scenario or experiment file.
//! - `snet schema`: the JSON Schema of the scenario format.
//!
//! Errors name the file, the field and the reason, with their causes. Exit status: 0 done (also
//! when the reader of stdout went away, `snet … | head`), 1 a run failed, 2 a usage or input
//! error (a bad scenario, file or value).

mod campaign;
mod chapter3;
mod claim;
mod columnar;
mod experiment;
mod io;
mod limits;
mod plots;
mod record;
mod report;
mod report_5_3;
mod report_limit;
mod reproduce;
mod rows;
mod runner;
mod shipped;
mod summaries;
mod thesis_5_3;
mod thesis_5_3_rd;
mod view;

/// mimalloc: formation and the radio allocate small messages by the million; with glibc's
/// malloc a reception cost 1.6–2.5× as much (ARCHITECTURE.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use io::{InputError, input, say};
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
    /// Threads each simulation steps its S-Net layers on (formation, the distributed
    /// Eikonal): the outputs do not depend on it. Default: the cores over `--jobs` (`run`:
    /// every core), and 1 for `reproduce`, whose parts already run many simulations at once.
    #[arg(long, global = true)]
    threads: Option<usize>,
}

/// The `--threads` a command runs on when none is given (the flag's help).
fn default_threads(command: &Command) -> usize {
    let cores = snet_sim::threads::available();
    match command {
        Command::Sweep { jobs, .. } | Command::Campaign { jobs, .. } => {
            (cores / (*jobs).max(1)).max(1)
        }
        Command::Reproduce { .. } => 1,
        _ => cores,
    }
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
        /// The files `runs` and `summary` are written as (Parquet: typed columns, the design
        /// as file metadata).
        #[arg(long, value_enum, default_value_t)]
        format: columnar::Format,
    },
    /// Run an experiment file: its modes (scenarios) over its factors on the campaign engine,
    /// then its figures, claims (`claims.json`) and `report.md` in --out (resumable).
    Campaign {
        /// The experiment file (TOML; `snet schema --experiment` prints its JSON Schema).
        file: PathBuf,
        /// Threads running simulations (the files do not depend on it).
        #[arg(long, default_value_t = 1)]
        jobs: usize,
        /// Run only shard K of N (`K/N`) of every mode; join them with `snet merge`.
        #[arg(long)]
        shard: Option<String>,
        /// Output folder.
        #[arg(long, default_value = "snet-campaign")]
        out: PathBuf,
        /// The files each mode's `runs` and `summary` are written as.
        #[arg(long, value_enum, default_value_t)]
        format: columnar::Format,
        /// Each factor's `quick` values instead of all of them (a smaller campaign).
        #[arg(long)]
        quick: bool,
    },
    /// Join the shard folders of one sweep (or of one campaign) into the files one machine
    /// would have written.
    Merge {
        /// The shard folders.
        dirs: Vec<PathBuf>,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
    },
    /// Draw a run offscreen (no window, no GPU needed): numbered PNG frames and an animated
    /// GIF in --out.
    Render(view::RenderArgs),
    /// Watch a scenario live in the desktop viewer (`snet-viewer`, built beside `snet`).
    View {
        /// The scenario; without it the viewer opens with its scenario menu.
        scenario: Option<PathBuf>,
        /// Seed (default: the scenario's seed).
        #[arg(long)]
        seed: Option<u64>,
        /// S-element layer: clique, reading, pattern, arrival or air (the shared medium's channel-busy share per s-clique).
        #[arg(long)]
        layer: Option<String>,
        /// Start paused.
        #[arg(long)]
        paused: bool,
    },
    /// Print the JSON Schema of the scenario format (for TOML editors: taplo, Even Better TOML).
    Schema {
        /// The schema of experiment files (`snet campaign`) instead.
        #[arg(long)]
        experiment: bool,
    },
    /// Validate scenario and experiment files: every problem of every file, with its field.
    Validate {
        /// The scenario or experiment files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// List the robot behaviours this build knows, with their parameters (units, defaults,
    /// valid ranges) and requirements.
    Behaviours,
    /// Reproduce the thesis experiments this build supports, with their defaults.
    Reproduce {
        /// Seeds 1..=N per configuration and per §5.3 cell (the thesis's §5.3 uses twelve).
        #[arg(long, default_value_t = thesis_5_3::REPLICATIONS)]
        seeds: u64,
        /// At most 3 seeds and fewer points: every claim of the report, in seconds.
        #[arg(long)]
        quick: bool,
        /// Only these parts (comma-separated: chapter3, 5.1, limits, 5.1-sweeps, 5.2, 5.3, radio, experiments; default all).
        #[arg(long, value_delimiter = ',')]
        only: Vec<String>,
        /// Output folder.
        #[arg(long, default_value = "snet-results")]
        out: PathBuf,
        /// `parquet` or `both`: Parquet twins of the parts' tables (`thesis-5.3.parquet`, …)
        /// beside their CSVs, and the experiments' `runs` and `summary` in that format.
        #[arg(long, value_enum, default_value_t)]
        format: columnar::Format,
        /// Simulations at once (default: every core); the outputs do not depend on it.
        #[arg(long)]
        jobs: Option<usize>,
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
    let threads = cli.threads.unwrap_or_else(|| default_threads(&cli.command));
    match snet_sim::threads::Threads::new(threads) {
        Ok(t) => io::set_threads(t),
        Err(e) => {
            eprintln!("error: --threads {threads}: {e}");
            return ExitCode::from(2);
        }
    }
    let result = match cli.command {
        Command::Run {
            scenario,
            seeds,
            seed: Some(seed),
            out,
        } => {
            let _ = seeds;
            io::load(&scenario).and_then(|s| record::record(&s, seed, &out))
        }
        Command::Run {
            scenario,
            seeds,
            seed: None,
            out,
        } => seeds
            .as_deref()
            .map(|t| parse_seeds(t).map_err(input))
            .transpose()
            .and_then(|seeds| runner::run_file(&scenario, seeds, &out)),
        Command::Sweep {
            scenario,
            vary,
            seeds,
            master_seed,
            jobs,
            shard,
            out,
            format,
        } => (|| {
            let factors = vary
                .iter()
                .map(|v| campaign::parse_factor(v).map_err(input))
                .collect::<Result<Vec<_>>>()?;
            let shard = shard
                .as_deref()
                .map(|t| campaign::parse_shard(t).map_err(input))
                .transpose()?;
            campaign::sweep(&campaign::SweepArgs {
                scenario,
                text: None,
                factors,
                seeds,
                master_seed,
                jobs,
                shard,
                out,
                format,
            })
        })(),
        Command::Campaign {
            file,
            jobs,
            shard,
            out,
            format,
            quick,
        } => shard
            .as_deref()
            .map(|t| campaign::parse_shard(t).map_err(input))
            .transpose()
            .and_then(|shard| {
                experiment::campaign(&experiment::CampaignArgs {
                    file,
                    jobs,
                    shard,
                    out,
                    format,
                    quick,
                })
            }),
        Command::Merge { dirs, out } => {
            if dirs.first().is_some_and(|d| experiment::is_campaign(d)) {
                experiment::merge(&dirs, &out)
            } else {
                campaign::merge(&dirs, &out)
            }
        }
        Command::Reproduce {
            seeds,
            quick,
            only,
            out,
            format,
            jobs,
        } => reproduce::reproduce(
            seeds,
            quick,
            &only,
            format,
            jobs.unwrap_or_else(snet_sim::threads::available),
            &out,
        ),
        Command::Render(args) => view::render(&args),
        Command::View {
            scenario,
            seed,
            layer,
            paused,
        } => {
            let mut rest = Vec::new();
            if let Some(s) = seed {
                rest.extend(["--seed".to_string(), s.to_string()]);
            }
            if let Some(l) = layer {
                rest.extend(["--layer".to_string(), l]);
            }
            if paused {
                rest.push("--paused".into());
            }
            view::view(scenario.as_deref(), &rest)
        }
        Command::Behaviours => say(&snet_sim::registry::Registry::builtin().help_markdown()),
        Command::Validate { files } => validate(&files),
        Command::Schema { experiment } => serde_json::to_string_pretty(&if experiment {
            experiment::json_schema()
        } else {
            snet_sim::scenario::json_schema()
        })
        .map_err(anyhow::Error::from)
        .and_then(|text| say(&(text + "\n"))),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // `snet … | head`: the reader went away; stop quietly.
        Err(e)
            if e.chain().any(|c| {
                c.downcast_ref::<std::io::Error>()
                    .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            }) =>
        {
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("snet: {e:#}");
            // 2: the input is wrong (a scenario, a value); 1: a run failed.
            let input = e
                .chain()
                .any(|c| c.is::<snet_sim::scenario::ScenarioError>() || c.is::<InputError>());
            ExitCode::from(if input { 2 } else { 1 })
        }
    }
}

/// `snet validate`: every file, every problem; exit 2 when any file is invalid.
fn validate(files: &[PathBuf]) -> Result<()> {
    let mut bad = 0;
    for f in files {
        let name = f.display().to_string();
        let text = std::fs::read_to_string(f).map_err(|e| format!("{name}: cannot read: {e}"));
        // An experiment file (it names modes) is checked as `snet campaign` checks it.
        let is_experiment = text.as_deref().is_ok_and(|t| {
            t.parse::<toml::Table>()
                .is_ok_and(|table| table.contains_key("modes"))
        });
        let verdict = text.and_then(|text| {
            if is_experiment {
                let dir = f.parent().unwrap_or(std::path::Path::new("."));
                experiment::parse(&name, &text, &experiment::Source::Files(dir), false)
                    .map(|c| {
                        format!(
                            "experiment {}, {} modes, {} runs",
                            c.experiment.name,
                            c.experiment.modes.len(),
                            c.runs()
                        )
                    })
                    .map_err(|e| format!("{e:#}"))
            } else {
                snet_sim::scenario::Scenario::from_toml(&name, &text)
                    .map(|s| {
                        // Every copy counts (`count`): the robots the run will have.
                        let robots: u64 = s.robots.iter().map(|r| u64::from(r.count)).sum();
                        format!("{}, {robots} robots", s.name)
                    })
                    .map_err(|e| e.to_string())
            }
        });
        match verdict {
            Ok(what) => say(&format!("{name}: ok ({what})\n"))?,
            Err(e) => {
                bad += 1;
                eprintln!("{e}");
            }
        }
    }
    if bad > 0 {
        return Err(InputError(format!("{bad} of {} files are invalid", files.len())).into());
    }
    Ok(())
}
