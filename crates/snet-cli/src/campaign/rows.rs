//! The rows of a campaign: [`RunKey`] and [`RunResult`] (the one serde row type `runs.csv`
//! is written from and read back into by column name), one run's simulation, and the
//! `runs.csv` / `summary.csv` writers and reader.

use super::Design;
use anyhow::{Context, Result, ensure};
use serde::{Deserialize, Serialize};
use snet_sim::registry::Registry;
use snet_sim::scenario::Scenario;
use std::collections::BTreeMap;
use std::path::Path;

/// A run's identity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct RunKey {
    /// Run id: `cell · replications + replication`.
    pub run: u64,
    /// Cell index.
    pub cell: u64,
    /// Replication index.
    pub replication: u64,
    /// The run's seed.
    pub seed: u64,
}

/// A run's metrics: the one row type `runs.csv` is written from and read into.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// Robots in the run.
    pub robots: u64,
    /// Robots done ([`snet_sim::metrics::Outcome::Done`]).
    pub done: u64,
    /// Robots that succeeded (done within the success radius of a source).
    pub successes: u64,
    /// Robots still working at the time limit.
    pub time_limit: u64,
    /// Robots that gave up.
    pub lost: u64,
    /// Robots waiting for a radio that did not answer.
    pub lost_contact: u64,
    /// When the last robot finished (the time limit if one did not), s.
    pub time_s: f64,
    /// The run's physical limit, s ([`snet_sim::limit`]): the largest of its robots'.
    pub limit_s: Option<f64>,
    /// `time_s / limit_s`.
    pub time_over_limit: Option<f64>,
    /// Mean time per robot, s.
    pub mean_time_s: f64,
    /// Mean distance travelled per robot, m.
    pub distance_m: f64,
    /// Mean final distance per robot, m.
    pub final_distance_m: f64,
    /// Contact onsets, all robots.
    pub collisions: u64,
    /// Radio messages, every channel.
    pub messages: u64,
    /// Radio bits, every channel.
    pub bits: u64,
    /// Motion and radio energy, J.
    pub energy_j: f64,
    /// The final polygon's side spread (runs of ≥ 3 robots).
    pub side_spread: Option<f64>,
    /// The angular spread seen from the source (runs of ≥ 3 robots).
    pub angle_spread: Option<f64>,
    /// Mean time per robot moving, s ([`snet_sim::metrics::TimeSplit`]).
    pub moving_s: f64,
    /// Mean time per robot turning on the spot, s.
    pub turning_s: f64,
    /// Mean time per robot waiting for radio answers, s.
    pub waiting_s: f64,
    /// Mean time per robot exploring, s.
    pub exploring_s: f64,
    /// Mean time per robot standing otherwise, s.
    pub idle_s: f64,
}

impl RunResult {
    /// The value of metric `METRICS[k]` (`None` where the run has none or `k` is out of range).
    #[must_use]
    pub fn metric_at(&self, k: usize) -> Option<f64> {
        self.measures().get(k).copied().flatten()
    }

    /// The metrics `summary.csv` summarises, in the order of [`METRICS`].
    fn measures(&self) -> [Option<f64>; 23] {
        let f = |x: u64| Some(x as f64);
        [
            f(self.robots),
            f(self.done),
            f(self.successes),
            f(self.time_limit),
            f(self.lost),
            f(self.lost_contact),
            Some(self.time_s),
            self.limit_s,
            self.time_over_limit,
            Some(self.mean_time_s),
            Some(self.distance_m),
            Some(self.final_distance_m),
            f(self.collisions),
            f(self.messages),
            f(self.bits),
            Some(self.energy_j),
            self.side_spread,
            self.angle_spread,
            Some(self.moving_s),
            Some(self.turning_s),
            Some(self.waiting_s),
            Some(self.exploring_s),
            Some(self.idle_s),
        ]
    }
}

pub(super) fn simulate(s: &Scenario, registry: &Registry) -> Result<RunResult> {
    use snet_sim::metrics::Outcome;
    let mut sim = crate::io::simulation_with(s, registry)?;
    let robots = sim.run()?;
    let run = sim.run_metrics();
    let n = robots.len().max(1) as f64;
    let count = |o: Outcome| robots.iter().filter(|m| m.outcome == o).count() as u64;
    let time_s = robots.iter().map(|m| m.time).fold(0.0, f64::max);
    Ok(RunResult {
        robots: robots.len() as u64,
        done: count(Outcome::Done),
        successes: robots.iter().filter(|m| m.success()).count() as u64,
        time_limit: count(Outcome::TimeLimit),
        lost: count(Outcome::Lost),
        lost_contact: count(Outcome::LostContact),
        time_s,
        limit_s: run.limit,
        time_over_limit: run.limit.filter(|l| *l > 0.0).map(|l| time_s / l),
        mean_time_s: robots.iter().map(|m| m.time).sum::<f64>() / n,
        distance_m: robots.iter().map(|m| m.distance).sum::<f64>() / n,
        final_distance_m: robots.iter().map(|m| m.final_distance).sum::<f64>() / n,
        collisions: robots.iter().map(|m| m.collisions).sum(),
        messages: run.radio.sent,
        bits: run.radio.bits,
        energy_j: run.energy,
        side_spread: run.evenness.map(|e| e.side_spread),
        angle_spread: run.evenness.map(|e| e.angle_spread),
        moving_s: robots.iter().map(|m| m.split.moving).sum::<f64>() / n,
        turning_s: robots.iter().map(|m| m.split.turning).sum::<f64>() / n,
        waiting_s: robots.iter().map(|m| m.split.waiting).sum::<f64>() / n,
        exploring_s: robots.iter().map(|m| m.split.exploring).sum::<f64>() / n,
        idle_s: robots.iter().map(|m| m.split.idle).sum::<f64>() / n,
    })
}

const KEY_COLUMNS: [&str; 4] = ["run", "cell", "replication", "seed"];
/// The metric columns, as [`RunResult`]'s serde field names (a test checks they agree).
pub const METRICS: [&str; 23] = [
    "robots",
    "done",
    "successes",
    "time_limit",
    "lost",
    "lost_contact",
    "time_s",
    "limit_s",
    "time_over_limit",
    "mean_time_s",
    "distance_m",
    "final_distance_m",
    "collisions",
    "messages",
    "bits",
    "energy_j",
    "side_spread",
    "angle_spread",
    "moving_s",
    "turning_s",
    "waiting_s",
    "exploring_s",
    "idle_s",
];

pub(super) fn header(design: &Design) -> Vec<String> {
    KEY_COLUMNS
        .iter()
        .map(|s| (*s).to_string())
        .chain(design.factors.iter().map(|f| f.path.clone()))
        .chain(METRICS.iter().map(|s| (*s).to_string()))
        .collect()
}

/// Writes one row (no header) to `w`.
pub(super) fn write_row<W: std::io::Write>(
    w: &mut csv::Writer<W>,
    design: &Design,
    key: &RunKey,
    result: &RunResult,
) -> Result<()> {
    for v in [key.run, key.cell, key.replication, key.seed] {
        w.write_field(v.to_string())?;
    }
    for v in design.cell_values(key.cell) {
        w.write_field(format!("{v}"))?;
    }
    w.serialize(result)?;
    Ok(())
}

/// The rows of a `runs.csv` or journal at `path` (none if absent). A last line without its
/// newline (a write cut short) is ignored, so that run is done again.
pub(super) fn read_rows(
    path: &Path,
    design: &Design,
) -> Result<BTreeMap<u64, (RunKey, RunResult)>> {
    let mut rows = BTreeMap::new();
    if !path.exists() {
        return Ok(rows);
    }
    let mut text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read", path.display()))?;
    match text.rfind('\n') {
        Some(end) => text.truncate(end + 1),
        None => text.clear(),
    }
    let mut r = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let headers = r
        .headers()
        .with_context(|| format!("{}: no header", path.display()))?
        .clone();
    let want = header(design);
    ensure!(
        headers.iter().eq(want.iter().map(String::as_str)),
        "{}: the columns are not this design's ({})",
        path.display(),
        want.join(",")
    );
    for (k, rec) in r.records().enumerate() {
        let rec = rec.with_context(|| format!("{}: row {}", path.display(), k + 2))?;
        let key: RunKey = rec
            .deserialize(Some(&headers))
            .with_context(|| format!("{}: row {}: key", path.display(), k + 2))?;
        let result: RunResult = rec
            .deserialize(Some(&headers))
            .with_context(|| format!("{}: row {}: metrics", path.display(), k + 2))?;
        rows.insert(key.run, (key, result));
    }
    Ok(rows)
}

/// Writes `runs.csv` and `summary.csv` of `rows` (sorted by run id) into `out`, atomically.
pub(super) fn write_results(
    out: &Path,
    design: &Design,
    rows: &BTreeMap<u64, (RunKey, RunResult)>,
) -> Result<()> {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    w.write_record(header(design))?;
    for (key, result) in rows.values() {
        write_row(&mut w, design, key, result)?;
    }
    let bytes = w.into_inner().context("runs.csv: buffer")?;
    write_atomic(&out.join("runs.csv"), &bytes)?;
    // Per cell: n, then mean, variance, 90 % interval of every metric.
    let mut by_cell: BTreeMap<u64, Vec<&RunResult>> = BTreeMap::new();
    for (key, result) in rows.values() {
        by_cell.entry(key.cell).or_default().push(result);
    }
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    let mut head: Vec<String> = vec!["cell".into()];
    head.extend(design.factors.iter().map(|f| f.path.clone()));
    head.push("n".into());
    for m in METRICS {
        for s in ["mean", "variance", "ci90_low", "ci90_high"] {
            head.push(format!("{m}_{s}"));
        }
    }
    w.write_record(&head)?;
    for (cell, results) in &by_cell {
        let mut rec: Vec<String> = vec![cell.to_string()];
        rec.extend(design.cell_values(*cell).iter().map(|v| format!("{v}")));
        rec.push(results.len().to_string());
        for (k, _) in METRICS.iter().enumerate() {
            let xs: Vec<f64> = results.iter().filter_map(|r| r.measures()[k]).collect();
            match snet_core::stats::Summary::of(&xs) {
                Ok(s) => {
                    let (lo, hi) = s
                        .confidence_interval(0.90)
                        .map_or((s.mean, s.mean), |c| (c.lower(), c.upper()));
                    for v in [s.mean, s.variance, lo, hi] {
                        rec.push(format!("{v}"));
                    }
                }
                Err(_) => rec.extend(std::iter::repeat_n(String::new(), 4)),
            }
        }
        w.write_record(&rec)?;
    }
    let bytes = w.into_inner().context("summary.csv: buffer")?;
    write_atomic(&out.join("summary.csv"), &bytes)
}

pub(super) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, bytes).with_context(|| format!("{}: cannot write", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("{}: cannot write", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The column names are the row type's serde field names: a row written is read back.
    #[test]
    fn result_columns_are_the_serde_fields() {
        let r = RunResult {
            robots: 3,
            done: 2,
            successes: 1,
            time_limit: 1,
            lost: 0,
            lost_contact: 0,
            time_s: 1.5,
            limit_s: Some(1.2),
            time_over_limit: Some(1.25),
            mean_time_s: 1.25,
            distance_m: 2.0,
            final_distance_m: 0.5,
            collisions: 4,
            messages: 5,
            bits: 6,
            energy_j: 7.0,
            side_spread: Some(0.1),
            angle_spread: None,
            moving_s: 0.75,
            turning_s: 0.25,
            waiting_s: 0.125,
            exploring_s: 0.0,
            idle_s: 0.5,
        };
        let mut w = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(Vec::new());
        w.write_record(METRICS).unwrap_or_else(|e| panic!("{e}"));
        w.serialize(&r).unwrap_or_else(|e| panic!("{e}"));
        let bytes = w.into_inner().unwrap_or_else(|e| panic!("{e}"));
        let mut rd = csv::Reader::from_reader(bytes.as_slice());
        let h = rd.headers().unwrap_or_else(|e| panic!("{e}")).clone();
        let back: Vec<RunResult> = rd
            .records()
            .map(|x| {
                x.unwrap_or_else(|e| panic!("{e}"))
                    .deserialize(Some(&h))
                    .unwrap_or_else(|e| panic!("{e}"))
            })
            .collect();
        assert_eq!(back, vec![r]);
    }
}
