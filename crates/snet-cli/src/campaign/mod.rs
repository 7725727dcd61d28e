//! `snet sweep` and `snet merge`: factorial campaigns over any numeric scenario field.
//!
//! A design is the base scenario (its hash), the snet version, the factors (`--vary PATH=…`,
//! each a TOML path of [`Scenario::with_number`] and its values), the replications and the
//! master seed. Cells are the full factorial, the first factor varying slowest; run `r` of
//! cell `c` has id `c·R + r` and seed [`snet_sim::campaign::run_seed`]`(master, r)`: every cell sees the same
//! random streams at a replication (common random numbers). Every cell is built and validated
//! before the first run.
//!
//! Files in the output folder: `design.json`; `runs.csv`, one row per run sorted by run id
//! (key, the cell's values under their paths, the run's metrics, one serde row type
//! [`RunResult`] for writing and reading by column name); `summary.csv`, per cell n, mean,
//! variance and the 90 % Student-t interval of every metric. While a sweep runs, finished runs
//! are appended to `runs.journal.csv` and flushed; an interrupted sweep resumes from it. Runs
//! go to a rayon pool of `--jobs` threads; the files do not depend on the thread count.
//! `--shard K/N` runs the runs whose id is `K − 1` modulo `N`; `snet merge` joins the shards
//! of one design into the bytes one machine writes.

mod rows;

pub use snet_sim::campaign::{Design, Factor, METRICS, RunKey, RunResult};

use crate::io::Progress;
use anyhow::{Context, Result, bail, ensure};
use rows::{header, read_rows, read_table, simulate, write_atomic, write_results, write_row};
use serde::{Deserialize, Serialize};
use snet_sim::registry::Registry;
use snet_sim::scenario::Scenario;
use std::collections::BTreeMap;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// A sweep's rows by run id.
pub(crate) type Rows = BTreeMap<u64, (RunKey, RunResult)>;

/// Parses `PATH=a,b,c` or `PATH=START:STOP:STEP` (STOP included when it falls on the grid).
pub fn parse_factor(text: &str) -> Result<Factor> {
    let (path, spec) = text
        .split_once('=')
        .with_context(|| format!("--vary {text:?}: write PATH=a,b,c or PATH=START:STOP:STEP"))?;
    let num = |s: &str| -> Result<f64> {
        let x: f64 = s
            .trim()
            .parse()
            .with_context(|| format!("--vary {text:?}: {s:?} is not a number"))?;
        ensure!(x.is_finite(), "--vary {text:?}: {s:?} is not finite");
        Ok(x)
    };
    let values = if spec.contains(':') {
        let parts: Vec<&str> = spec.split(':').collect();
        let [a, b, step] = parts[..] else {
            bail!("--vary {text:?}: a range is START:STOP:STEP");
        };
        let (a, b, step) = (num(a)?, num(b)?, num(step)?);
        ensure!(step > 0.0, "--vary {text:?}: the step must be > 0");
        ensure!(b >= a, "--vary {text:?}: STOP is below START");
        let n = ((b - a) / step + 1e-9).floor() as u64;
        ensure!(n < 100_000, "--vary {text:?}: {} values is too many", n + 1);
        // Values as a + k·step, rounded to 12 significant digits so 0.1 steps print cleanly.
        (0..=n)
            .map(|k| {
                let x = a + k as f64 * step;
                format!("{x:.12e}").parse().unwrap_or(x)
            })
            .collect()
    } else {
        spec.split(',').map(num).collect::<Result<Vec<f64>>>()?
    };
    ensure!(!values.is_empty(), "--vary {text:?}: no values");
    let path = path.trim().to_string();
    ensure!(!path.is_empty(), "--vary {text:?}: no path");
    Ok(Factor { path, values })
}

/// `design.json`: the design, and the shard this folder holds (none: all of it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct DesignFile {
    design: Design,
    shard: Option<(u64, u64)>,
}

fn write_design(out: &Path, file: &DesignFile) -> Result<()> {
    let body = serde_json::to_string_pretty(file)? + "\n";
    write_atomic(&out.join("design.json"), body.as_bytes())
}

fn read_design(dir: &Path) -> Result<DesignFile> {
    let p = dir.join("design.json");
    let text =
        std::fs::read_to_string(&p).with_context(|| format!("{}: cannot read", p.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{}: not a design", p.display()))
}

/// Options of `snet sweep`.
pub struct SweepArgs {
    /// The scenario file.
    pub scenario: PathBuf,
    /// Its text when the caller has it (a shipped file, a mode with overrides); else the
    /// file is read.
    pub text: Option<String>,
    /// The factors.
    pub factors: Vec<Factor>,
    /// Replications per cell.
    pub seeds: u64,
    /// The master seed (default: the scenario's seed).
    pub master_seed: Option<u64>,
    /// Threads.
    pub jobs: usize,
    /// `(K, N)`: this process runs shard K of N.
    pub shard: Option<(u64, u64)>,
    /// Output folder.
    pub out: PathBuf,
    /// The files `runs` and `summary` are written as.
    pub format: crate::columnar::Format,
}

/// Parses `K/N` (1 ≤ K ≤ N).
pub fn parse_shard(text: &str) -> Result<(u64, u64)> {
    let (k, n) = text
        .split_once('/')
        .with_context(|| format!("--shard {text:?}: write K/N"))?;
    let k: u64 = k
        .trim()
        .parse()
        .with_context(|| format!("--shard {text:?}: K"))?;
    let n: u64 = n
        .trim()
        .parse()
        .with_context(|| format!("--shard {text:?}: N"))?;
    ensure!(
        n >= 1 && (1..=n).contains(&k),
        "--shard {text:?}: need 1 ≤ K ≤ N"
    );
    Ok((k, n))
}

/// `snet sweep`.
pub fn sweep(a: &SweepArgs) -> Result<()> {
    ensure!(a.seeds >= 1, "--seeds: at least 1");
    ensure!(a.jobs >= 1, "--jobs: at least 1");
    let file = a.scenario.display().to_string();
    let text = match &a.text {
        Some(t) => t.clone(),
        None => std::fs::read_to_string(&a.scenario)
            .map_err(|e| crate::io::InputError(format!("{file}: cannot read: {e}")))?,
    };
    let registry = Registry::builtin();
    let base = Scenario::from_toml_with(&file, &text, &registry)?;
    let design = Design::new(&base, a.factors.clone(), a.seeds, a.master_seed)?;
    ensure!(
        design.runs <= 10_000_000,
        "the design has {} runs (limit 10 000 000)",
        design.runs
    );
    // Every cell, built and validated before the first run.
    let cells = design
        .cell_scenarios(&base, &registry)
        .map_err(|i| crate::io::InputError(format!("{file}: --vary {}: {}", i.field, i.reason)))?;
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("{}: cannot create", a.out.display()))?;
    let df = DesignFile {
        design: design.clone(),
        shard: a.shard,
    };
    if a.out.join("design.json").exists() {
        let old = read_design(&a.out)?;
        if old != df {
            return Err(crate::io::InputError(format!(
                "{}: holds another design (scenario, version, factors, seeds or shard differ); use another --out",
                a.out.display()
            ))
            .into());
        }
    }
    write_design(&a.out, &df)?;
    let journal = a.out.join("runs.journal.csv");
    let mut rows = read_table(&a.out, &design)?;
    rows.extend(read_rows(&journal, &design)?);
    let mine = |run: u64| a.shard.is_none_or(|(k, n)| run % n == k - 1);
    let pending: Vec<RunKey> = (0..design.runs)
        .filter(|&run| mine(run) && !rows.contains_key(&run))
        .map(|run| design.key(run))
        .collect();
    let total = (0..design.runs).filter(|&r| mine(r)).count() as u64;
    let bar = Progress::new(total);
    for _ in 0..(total - pending.len() as u64) {
        bar.advance();
    }
    // The journal: header once, then each finished run appended and flushed.
    let fresh = !journal.exists() || std::fs::metadata(&journal).map_or(true, |m| m.len() == 0);
    let mut jf = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&journal)
        .with_context(|| format!("{}: cannot append", journal.display()))?;
    if fresh {
        let mut w = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(Vec::new());
        w.write_record(header(&design))?;
        jf.write_all(&w.into_inner().context("journal header")?)?;
    } else {
        // A cut-short last line is dropped by the reader; end it so appends start clean.
        let text = std::fs::read(&journal)?;
        if text.last().is_some_and(|&b| b != b'\n') {
            let keep = text.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
            std::fs::write(&journal, &text[..keep])?;
            jf = std::fs::OpenOptions::new().append(true).open(&journal)?;
        }
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(a.jobs)
        .build()
        .context("--jobs: cannot start the threads")?;
    let (tx, rx) = std::sync::mpsc::channel::<Result<(RunKey, RunResult)>>();
    let mut failure = None;
    std::thread::scope(|scope| {
        let cells = &cells;
        let pending = &pending;
        let registry = &registry;
        scope.spawn(move || {
            pool.install(|| {
                use rayon::prelude::*;
                pending.par_iter().for_each_with(tx, |tx, key| {
                    let mut s = cells[key.cell as usize].clone();
                    s.seed = key.seed;
                    let r = simulate(&s, registry)
                        .with_context(|| {
                            format!("run {} (cell {}, seed {})", key.run, key.cell, key.seed)
                        })
                        .map(|res| (*key, res));
                    let _ = tx.send(r);
                });
            });
        });
        let mut k = total - pending.len() as u64;
        for r in rx {
            match r {
                Ok((key, result)) => {
                    k += 1;
                    bar.start(k, &format!("run {} (cell {})", key.run, key.cell));
                    let mut w = csv::WriterBuilder::new()
                        .has_headers(false)
                        .from_writer(Vec::new());
                    let line = write_row(&mut w, &design, &key, &result)
                        .and_then(|()| w.into_inner().context("row buffer"));
                    match line.and_then(|b| {
                        jf.write_all(&b)
                            .and_then(|()| jf.flush())
                            .context("journal")
                    }) {
                        Ok(()) => {
                            rows.insert(key.run, (key, result));
                            bar.advance();
                        }
                        Err(e) => failure = failure.take().or(Some(e)),
                    }
                }
                Err(e) => failure = failure.take().or(Some(e)),
            }
        }
    });
    bar.finish();
    if let Some(e) = failure {
        return Err(e);
    }
    write_results(
        &a.out,
        &design,
        &rows,
        a.format,
        &serde_json::to_string(&df)?,
    )?;
    std::fs::remove_file(&journal)
        .with_context(|| format!("{}: cannot remove", journal.display()))?;
    let ext = if a.format.csv() { "csv" } else { "parquet" };
    eprintln!(
        "wrote {} ({} runs of {}), summary.{ext}{} and design.json",
        a.out.join(format!("runs.{ext}")).display(),
        rows.len(),
        design.runs,
        if a.format == crate::columnar::Format::Both {
            ", their .parquet twins"
        } else {
            ""
        }
    );
    Ok(())
}

/// The design and the rows of a finished sweep's folder `dir` (its `runs.csv`).
pub(crate) fn read_results(dir: &Path) -> Result<(Design, Rows)> {
    let f = read_design(dir)?;
    ensure!(
        f.shard.is_none(),
        "{}: holds one shard only; merge the shards first (snet merge)",
        dir.display()
    );
    let rows = read_table(dir, &f.design)?;
    ensure!(
        rows.len() as u64 == f.design.runs,
        "{}: {} of {} runs are done; run it again to finish",
        dir.display(),
        rows.len(),
        f.design.runs
    );
    Ok((f.design, rows))
}

/// `snet merge`: the shards in `dirs` (one design) joined into `out`.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<()> {
    ensure!(!dirs.is_empty(), "merge: name the shard folders");
    let mut design: Option<Design> = None;
    let mut rows = BTreeMap::new();
    for d in dirs {
        let f = read_design(d)?;
        match &design {
            None => design = Some(f.design.clone()),
            Some(first) => {
                if *first != f.design {
                    return Err(crate::io::InputError(format!(
                        "{}: another design than {} (scenario, version, factors or seeds differ)",
                        d.display(),
                        dirs[0].display()
                    ))
                    .into());
                }
            }
        }
        ensure!(
            !d.join("runs.journal.csv").exists(),
            "{}: an unfinished shard (runs.journal.csv); run its sweep again to finish it",
            d.display()
        );
        let Some(first) = &design else { continue };
        for (run, row) in read_table(d, first)? {
            if let Some(old) = rows.insert(run, row.clone()) {
                ensure!(
                    old == row,
                    "{}: run {run} differs from another shard's",
                    d.display()
                );
            }
        }
    }
    let Some(design) = design else {
        bail!("merge: no design");
    };
    let missing = (0..design.runs).filter(|r| !rows.contains_key(r)).count();
    ensure!(
        missing == 0,
        "merge: {missing} of {} runs are in no shard",
        design.runs
    );
    std::fs::create_dir_all(out).with_context(|| format!("{}: cannot create", out.display()))?;
    let df = DesignFile {
        design: design.clone(),
        shard: None,
    };
    write_design(out, &df)?;
    // The merged folder holds the formats the shards hold.
    let format = match (
        dirs.iter().any(|d| d.join("runs.csv").exists()),
        dirs.iter().any(|d| d.join("runs.parquet").exists()),
    ) {
        (true, true) => crate::columnar::Format::Both,
        (false, true) => crate::columnar::Format::Parquet,
        _ => crate::columnar::Format::Csv,
    };
    write_results(out, &design, &rows, format, &serde_json::to_string(&df)?)?;
    eprintln!(
        "merged {} shards: {} runs into {}",
        dirs.len(),
        rows.len(),
        out.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factors_parse_lists_and_ranges() {
        let f = parse_factor("radio.bandwidth=1200,9600").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            (f.path.as_str(), f.values),
            ("radio.bandwidth", vec![1200.0, 9600.0])
        );
        let f = parse_factor("selements.noise_variance=0:1:0.25").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(f.values, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        let f = parse_factor("x=0:0.3:0.1").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(f.values, vec![0.0, 0.1, 0.2, 0.3]);
        for bad in [
            "radio.bandwidth",
            "a=1:2",
            "a=2:1:1",
            "a=0:1:0",
            "a=x",
            "=1",
            "a=1,nan",
        ] {
            assert!(parse_factor(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn shards_are_k_of_n() {
        assert_eq!(parse_shard("2/3").ok(), Some((2, 3)));
        assert!(parse_shard("0/3").is_err() && parse_shard("4/3").is_err());
    }
}
