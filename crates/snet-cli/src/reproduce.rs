//! `snet reproduce`: the parts of the thesis this build runs (§5.1, its sweeps and §5.2 as the
//! shipped experiment files `experiments/thesis-5.*.toml`), the other shipped experiment files (`experiments/`),
//! all of those on the campaign engine, then `report.md`.

use anyhow::{Context, Result};
use std::path::Path;

/// The parts of `snet reproduce`, for `--only`.
pub const PARTS: [&str; 8] = [
    "chapter3",
    "5.1",
    "limits",
    "5.1-sweeps",
    "5.2",
    "5.3",
    "radio",
    "experiments",
];

/// `snet reproduce`: the parts in `only` (every part when empty) over seeds `1..=seeds`,
/// then `report.md` with the claims of the parts that ran. `format`: Parquet twins of the
/// parts' tables beside their CSVs, and the experiments' files in that format. `jobs`:
/// simulations at once (the rayon pool every part runs on); the outputs do not depend on it.
pub fn reproduce(
    seeds: u64,
    quick: bool,
    only: &[String],
    format: crate::columnar::Format,
    jobs: usize,
    out: &Path,
) -> Result<()> {
    anyhow::ensure!(seeds >= 1, "--seeds: at least 1");
    anyhow::ensure!(jobs >= 1, "--jobs: at least 1");
    for p in only {
        if !PARTS.contains(&p.as_str()) {
            return Err(crate::io::InputError(format!(
                "--only: unknown part {p:?} (parts: {})",
                PARTS.join(", ")
            ))
            .into());
        }
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .context("--jobs: cannot start the threads")?;
    // `run_points` and §5.3's grid run on `pool`; the campaigns build pools of `jobs` threads.
    pool.install(|| -> Result<()> {
        let run = |part: &str| only.is_empty() || only.iter().any(|p| p == part);
        let seeds = if quick { seeds.min(3) } else { seeds };
        std::fs::create_dir_all(out)
            .with_context(|| format!("{}: cannot create", out.display()))?;
        let chapter3 = if run("chapter3") {
            Some(crate::chapter3::reproduce(out)?)
        } else {
            None
        };
        let s51 = if run("5.1") {
            crate::experiment::reproduce("5.1", seeds, quick, jobs, format, out)?
        } else {
            Vec::new()
        };
        let limits = if run("limits") {
            crate::limits::reproduce(seeds, out)?
        } else {
            Vec::new()
        };
        let sweeps = if run("5.1-sweeps") {
            crate::experiment::reproduce("5.1-sweeps", seeds, quick, jobs, format, out)?
        } else {
            Vec::new()
        };
        let surround = if run("5.2") {
            crate::experiment::reproduce("5.2", seeds, quick, jobs, format, out)?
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
        let radio = if run("radio") {
            crate::experiment::reproduce("radio", seeds, quick, jobs, format, out)?
        } else {
            Vec::new()
        };
        let experiments = if run("experiments") {
            crate::experiment::reproduce("experiments", seeds, quick, jobs, format, out)?
        } else {
            Vec::new()
        };
        if format.parquet() {
            use crate::rows::{RobotRow, parquet_twin};
            for (part, file) in [("limits", "limits.csv")] {
                if run(part) {
                    parquet_twin::<RobotRow>(&out.join(file))?;
                }
            }
            if run("5.3") {
                parquet_twin::<crate::thesis_5_3::ShuttleRow>(&out.join("thesis-5.3.csv"))?;
            }
        }
        crate::report::write(
            out,
            &crate::report::Results {
                chapter3: chapter3.as_ref(),
                s51: &s51,
                limits: &limits,
                sweeps: &sweeps,
                s52: &surround,
                s53: shuttle.as_ref(),
                stripes: &stripes,
                radio: &radio,
                experiments: &experiments,
            },
            seeds,
            quick,
        )
    })
}
