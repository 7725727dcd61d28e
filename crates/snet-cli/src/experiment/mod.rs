//! Experiment files (`snet campaign FILE`): a campaign described in TOML — the modes (one
//! scenario file each), the factors as `--vary` paths, replications and the master seed, the
//! figures (metric against a factor, one line per mode or per value of another factor) and
//! the claims, each a comparison of two selections' means (or of one against a number) that
//! decides its verdict. Every mode runs on the campaign engine ([`crate::campaign::sweep`]:
//! rayon pool, journal and resume, common random numbers, shards) into `OUT/<mode>/`; then
//! [`report`] draws the figures and writes `claims.json` and `report.md` from the typed rows.
//!
//! The file is checked before the first run: unknown keys, an unknown mode, factor path,
//! metric or value, a figure or claim naming what the file does not declare — each error
//! names the file, the field (`claims[0].left.at`) and the reason.

mod check;
mod report;
mod set;
mod table;
mod trace;

pub(crate) use report::{CellSummary, Concluded, conclude};
pub use table::TableSpec;

use crate::campaign::{self, Factor};
use crate::io::InputError;
use anyhow::{Context, Result};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// An experiment file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Experiment {
    /// Its name (the report's title).
    pub name: String,
    /// What it asks, for the report.
    #[serde(default)]
    pub description: String,
    /// Replications per cell and mode (run `r` of every cell has the seed of `r`).
    pub replications: u64,
    /// The master seed of the run seeds, shared by every mode (common random numbers).
    #[serde(default = "one")]
    pub master_seed: u64,
    /// The modes: one scenario file each, run over the same cells.
    pub modes: Vec<Mode>,
    /// The factors, slowest first (none: one cell).
    #[serde(default)]
    pub factors: Vec<FactorSpec>,
    /// The figures.
    #[serde(default)]
    pub figures: Vec<Figure>,
    /// The claims.
    #[serde(default)]
    pub claims: Vec<ClaimSpec>,
    /// Trace figures: one run's robot paths over its world, drawn by running it again.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub traces: Vec<TraceSpec>,
    /// Tables: a metric's mean per value of two factors of one mode.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub tables: Vec<TableSpec>,
}

/// A trace figure: the paths of the robots of one run (a mode, a value of every factor, a
/// replication) over its world, s-elements, s-clique origins, sources and obstacles, in the
/// thesis's style. The run is simulated again from its seed when the campaign concludes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TraceSpec {
    /// File stem: `NAME.png` and `NAME.svg` in the output folder.
    pub name: String,
    /// The mode.
    pub mode: String,
    /// A value of every factor (factor path → value).
    #[serde(default)]
    pub at: BTreeMap<String, f64>,
    /// The replication (0-based, as `runs.csv` numbers them; default 0).
    #[serde(default)]
    pub replication: u64,
    /// The title (default: `NAME: MODE at …, replication R`).
    pub title: Option<String>,
}

fn one() -> u64 {
    1
}

impl Experiment {
    /// `snet reproduce --quick`: every factor with a `quick` list runs those values instead.
    pub fn quick(&mut self) {
        let specs = self.factors.iter_mut();
        for f in specs.chain(self.modes.iter_mut().flat_map(|m| m.factors.iter_mut())) {
            if let Some(q) = f.quick.take() {
                f.values = q;
                f.range = None;
            }
        }
    }
}

/// A mode: a name and its scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Mode {
    /// Its name: the folder of its runs and the key claims and figures select it by.
    pub name: String,
    /// The scenario file, relative to the experiment file.
    pub scenario: PathBuf,
    /// Values written into the scenario at TOML paths before it is read (what `--vary`
    /// cannot change: `{ "radio.medium" = "shared" }`).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    #[schemars(with = "BTreeMap<String, serde_json::Value>")]
    pub set: BTreeMap<String, toml::Value>,
    /// This mode's own factors, after the file's (a one-factor-at-a-time design is one mode
    /// per factor on the same scenario).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub factors: Vec<FactorSpec>,
}

/// A factor: a numeric scenario field by its TOML path (as `snet sweep --vary`) and its
/// values, as a list or as a range `START:STOP:STEP`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FactorSpec {
    /// The TOML path (`radio.bandwidth`, `robots[0].count`).
    pub path: String,
    /// Its values, in order.
    #[serde(default)]
    pub values: Vec<f64>,
    /// Or `START:STOP:STEP` (STOP included when it falls on the grid).
    pub range: Option<String>,
    /// The values `snet reproduce --quick` runs instead (default: all of them).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quick: Option<Vec<f64>>,
}

/// A figure: the mean of `metric` (90 % interval as error bars) against the factor `x`, one
/// line per mode (`series = "mode"`, the default), per value of another factor, or (with
/// `metrics`, of one mode) per metric; runs of the factors on neither are pooled.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Figure {
    /// File stem: `NAME.png` and `NAME.svg` in the output folder.
    pub name: String,
    /// The metric (a `runs.csv` column: `time_s`, `time_over_limit`, …).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub metric: String,
    /// Or several metrics of one unit, a line each (`["time_s", "moving_s", "waiting_s"]`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub metrics: Vec<String>,
    /// The modes drawn (default: every mode; each must have the factor `x`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub modes: Vec<String>,
    /// The factor on the x axis.
    pub x: String,
    /// `mode` or another factor's path.
    #[serde(default = "mode_key")]
    pub series: String,
    /// The y axis's label (default: `METRIC, mean and 90 % interval`).
    pub y_label: Option<String>,
    /// The title (default: `NAME: METRIC against X`).
    pub title: Option<String>,
    /// Logarithmic x axis (default: when the values are positive and span a decade or more).
    pub log_x: Option<bool>,
}

fn mode_key() -> String {
    "mode".into()
}

/// A claim: `mean(metric over left) OP times × mean(metric over right) + plus`, or
/// `OP value`; with `each`, decided at every value of that factor of the left mode and held
/// when it holds at all of them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ClaimSpec {
    /// A short name (the report's heading).
    pub name: String,
    /// What is claimed, in words (quoted in the report).
    pub statement: String,
    /// The metric compared.
    pub metric: String,
    /// The left side.
    pub left: Selection,
    /// The comparison.
    pub op: Op,
    /// The right side: another selection…
    pub right: Option<Selection>,
    /// …or a number.
    pub value: Option<f64>,
    /// The right side's multiplier (default 1).
    #[serde(default = "unit")]
    pub times: f64,
    /// Added to the right side after `times` (default 0): `"-0.1"` on a share allows a tenth
    /// less.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub plus: f64,
    /// A factor of the left mode: the claim is decided at each of its values (the left side
    /// there, the right side as written) and holds when it holds at every one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub each: Option<String>,
    /// The figure that shows it (default: the first).
    pub figure: Option<String>,
    /// What the report says when the claim does not hold (the reason found, or what to
    /// look at).
    #[serde(default)]
    pub reason: String,
}

fn unit() -> f64 {
    1.0
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// The runs of one mode at some factor values (factors not named are pooled).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Selection {
    /// The mode.
    pub mode: String,
    /// Factor path → a value, or bounds (`{ min = 10 }`) that pool the values within them.
    #[serde(default)]
    pub at: BTreeMap<String, At>,
}

/// What a selection takes of a factor: one value, or the values within bounds (pooled).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum At {
    /// One of the factor's values.
    Value(f64),
    /// Every value `min ≤ v ≤ max` (either bound may be left out).
    Within {
        /// The least value taken.
        min: Option<f64>,
        /// The greatest value taken.
        max: Option<f64>,
    },
}

impl At {
    /// Whether the factor value `v` is taken.
    #[must_use]
    pub fn takes(self, v: f64) -> bool {
        match self {
            At::Value(x) => v == x,
            At::Within { min, max } => min.is_none_or(|m| v >= m) && max.is_none_or(|m| v <= m),
        }
    }

    /// `PATH = V`, `PATH ≥ MIN`, `MIN ≤ PATH ≤ MAX`.
    #[must_use]
    pub fn describe(self, path: &str) -> String {
        match self {
            At::Value(x) => format!("{path} = {x}"),
            At::Within {
                min: Some(a),
                max: Some(b),
            } => format!("{a} ≤ {path} ≤ {b}"),
            At::Within { min: Some(a), .. } => format!("{path} ≥ {a}"),
            At::Within { max: Some(b), .. } => format!("{path} ≤ {b}"),
            At::Within { .. } => format!("every {path}"),
        }
    }
}

/// A comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub enum Op {
    /// Less than.
    #[serde(rename = "<")]
    Less,
    /// At most.
    #[serde(rename = "<=")]
    AtMost,
    /// Greater than.
    #[serde(rename = ">")]
    Greater,
    /// At least.
    #[serde(rename = ">=")]
    AtLeast,
}

impl Op {
    /// `a OP b`.
    #[must_use]
    pub fn holds(self, a: f64, b: f64) -> bool {
        match self {
            Op::Less => a < b,
            Op::AtMost => a <= b,
            Op::Greater => a > b,
            Op::AtLeast => a >= b,
        }
    }

    /// Its symbol.
    #[must_use]
    pub fn symbol(self) -> &'static str {
        match self {
            Op::Less => "<",
            Op::AtMost => "≤",
            Op::Greater => ">",
            Op::AtLeast => "≥",
        }
    }
}

/// The JSON Schema of experiment files (`snet schema --experiment`).
pub fn json_schema() -> schemars::Schema {
    schemars::schema_for!(Experiment)
}

/// An experiment checked against its scenarios: the factors parsed, the scenario paths
/// resolved, every name it uses declared.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checked {
    /// The file as written.
    pub experiment: Experiment,
    /// Each mode's factors, slowest first: the file's, then the mode's own.
    pub factors: Vec<Vec<Factor>>,
    /// Each mode's scenario file, resolved against the experiment file's folder.
    pub scenarios: Vec<PathBuf>,
    /// Each mode's scenario text, its overrides written in (read once, when checked; kept
    /// in `experiment.json` so a merge can draw the traces).
    #[serde(default)]
    pub texts: Vec<String>,
}

impl Checked {
    /// Runs in all: modes × cells × replications.
    #[must_use]
    pub fn runs(&self) -> u64 {
        let cells = |fs: &[Factor]| -> u64 { fs.iter().map(|f| f.values.len() as u64).product() };
        self.factors.iter().map(|fs| cells(fs)).sum::<u64>() * self.experiment.replications
    }

    /// Whether `other` runs the same simulations (mode names, factors, replications, master
    /// seed; each mode's sweep checks its scenario's hash itself).
    fn same_runs(&self, other: &Checked) -> bool {
        let (a, b) = (&self.experiment, &other.experiment);
        let names = |e: &Experiment| e.modes.iter().map(|m| m.name.clone()).collect::<Vec<_>>();
        names(a) == names(b)
            && self.factors == other.factors
            && a.replications == b.replications
            && a.master_seed == b.master_seed
    }
}

/// Where a mode's scenario text comes from: a file, or a built-in text.
pub(crate) enum Source<'a> {
    /// Files, relative to the experiment file's folder.
    Files(&'a Path),
    /// Shipped experiments: `../scenarios/NAME` is the built-in scenario.
    Shipped,
}

/// Reads and checks the experiment file at `path` (`quick`: each factor's `quick` values).
pub fn load(path: &Path, quick: bool) -> Result<Checked> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError(format!("{file}: cannot read: {e}")))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    parse(&file, &text, &Source::Files(dir), quick)
}

/// Checks the experiment `text` (named `file` in errors; `quick`: each factor's `quick`
/// values).
pub(crate) fn parse(file: &str, text: &str, source: &Source<'_>, quick: bool) -> Result<Checked> {
    parse_with(file, text, source, |e| {
        if quick {
            e.quick();
        }
    })
}

/// [`parse`] with `adjust` applied to the file before it is checked (`snet reproduce`:
/// `--quick` and the replications of `--seeds`).
fn parse_with(
    file: &str,
    text: &str,
    source: &Source<'_>,
    adjust: impl FnOnce(&mut Experiment),
) -> Result<Checked> {
    let mut experiment: Experiment =
        toml::from_str(text).map_err(|e| InputError(format!("{file}: {e}")))?;
    adjust(&mut experiment);
    check::check(source, experiment).map_err(|e| InputError(format!("{file}: {e}")).into())
}

/// Options of `snet campaign`.
pub struct CampaignArgs {
    /// The experiment file.
    pub file: PathBuf,
    /// Threads.
    pub jobs: usize,
    /// `(K, N)`: this process runs shard K of N of every mode.
    pub shard: Option<(u64, u64)>,
    /// Output folder.
    pub out: PathBuf,
    /// The files each mode's `runs` and `summary` are written as.
    pub format: crate::columnar::Format,
    /// Each factor's `quick` values instead of all of them (a campaign folder holds one or
    /// the other: the runs differ).
    pub quick: bool,
}

/// `experiment.json`: what a campaign folder holds, for `snet merge` and resumes.
const EXPERIMENT_JSON: &str = "experiment.json";

/// Whether `dir` holds a campaign of an experiment file (not a plain sweep).
pub(crate) fn is_campaign(dir: &Path) -> bool {
    dir.join(EXPERIMENT_JSON).exists()
}

fn write_checked(out: &Path, c: &Checked) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("{}: cannot create", out.display()))?;
    let p = out.join(EXPERIMENT_JSON);
    if p.exists() {
        // The runs are kept when what decides them is the same: a claim or a figure may
        // change and the campaign concludes again without running anything.
        let old = read_checked(out)?;
        if !old.same_runs(c) {
            return Err(InputError(format!(
                "{}: holds the runs of another experiment (modes, factors, replications or master seed differ); use another --out",
                out.display()
            ))
            .into());
        }
    }
    crate::io::write_json(&p, c)
}

fn read_checked(dir: &Path) -> Result<Checked> {
    let p = dir.join(EXPERIMENT_JSON);
    let text =
        std::fs::read_to_string(&p).with_context(|| format!("{}: cannot read", p.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{}: not an experiment", p.display()))
}

/// `snet campaign`: every mode on the campaign engine, then the figures, claims and report
/// (not for a shard: `snet merge` of the shard folders makes them).
pub fn campaign(a: &CampaignArgs) -> Result<()> {
    anyhow::ensure!(a.jobs >= 1, "--jobs: at least 1");
    let c = load(&a.file, a.quick)?;
    run(&c, a.jobs, a.shard, a.format, &a.out)?;
    if a.shard.is_some() {
        eprintln!(
            "a shard: join the shard folders with `snet merge DIR… --out DIR` for the figures, claims and report"
        );
        return Ok(());
    }
    conclude(&c, &a.out).map(|_| ())
}

/// Every mode of `c` (shard `shard` of it) on the campaign engine into `out/<mode>/`.
pub(crate) fn run(
    c: &Checked,
    jobs: usize,
    shard: Option<(u64, u64)>,
    format: crate::columnar::Format,
    out: &Path,
) -> Result<()> {
    write_checked(out, c)?;
    for (k, (m, scenario)) in c.experiment.modes.iter().zip(&c.scenarios).enumerate() {
        eprintln!("mode {}: {}", m.name, scenario.display());
        campaign::sweep(&campaign::SweepArgs {
            scenario: scenario.clone(),
            text: c.texts.get(k).cloned(),
            factors: c.factors[k].clone(),
            seeds: c.experiment.replications,
            master_seed: Some(c.experiment.master_seed),
            jobs,
            shard,
            out: out.join(&m.name),
            format,
        })?;
    }
    Ok(())
}

/// `snet reproduce`'s parts that run shipped experiment files ([`crate::shipped::EXPERIMENTS`]):
/// every file of `part`, concluded, `jobs` runs at once (`quick`: each factor's `quick` values). A thesis file (`thesis-*.toml`) runs
/// `seeds` replications into `out/<stem>/`; the others cap their replications at `seeds`,
/// into `out/experiment-<stem>/` (`-r<R>` added where capped).
pub(crate) fn reproduce(
    part: &str,
    seeds: u64,
    quick: bool,
    jobs: usize,
    format: crate::columnar::Format,
    out: &Path,
) -> Result<Vec<(String, Concluded)>> {
    let mut done = Vec::new();
    for (name, _, text) in crate::shipped::EXPERIMENTS.iter().filter(|e| e.1 == part) {
        let file = format!("experiments/{name}");
        let stem = name.trim_end_matches(".toml");
        let mut folder = format!("experiment-{stem}");
        let c = parse_with(&file, text, &Source::Shipped, |e| {
            if quick {
                e.quick();
            }
            if stem.starts_with("thesis-") {
                e.replications = seeds;
                folder = stem.to_string();
            } else if seeds < e.replications {
                e.replications = seeds;
                folder = format!("experiment-{stem}-r{seeds}");
            }
        })?;
        let dir = out.join(&folder);
        run(&c, jobs, None, format, &dir)?;
        let concluded = conclude(&c, &dir)?;
        done.push((folder, concluded));
    }
    Ok(done)
}

/// `snet merge` of campaign folders: each mode's shards joined, then the figures, claims and
/// report as one machine makes them.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<()> {
    let Some(first) = dirs.first() else {
        anyhow::bail!("merge: name the shard folders");
    };
    let c = read_checked(first)?;
    for d in &dirs[1..] {
        let other = read_checked(d)?;
        if other.experiment != c.experiment || !other.same_runs(&c) {
            return Err(InputError(format!(
                "{}: another experiment than {}",
                d.display(),
                first.display()
            ))
            .into());
        }
    }
    write_checked(out, &c)?;
    for m in &c.experiment.modes {
        let parts: Vec<PathBuf> = dirs.iter().map(|d| d.join(&m.name)).collect();
        campaign::merge(&parts, &out.join(&m.name))?;
    }
    conclude(&c, out).map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `--quick` swaps in each factor's `quick` values (the file's and the modes' own), drops
    /// a range so the values are what runs, and leaves a factor without `quick` alone.
    #[test]
    fn quick_swaps_in_the_quick_values_only_where_given() {
        let text = r#"
            name = "q"
            replications = 1
            [[factors]]
            path = "radio.period"
            range = "0.01:0.05:0.01"
            quick = [0.01]
            [[factors]]
            path = "radio.bandwidth"
            values = [1200, 9600]
            [[modes]]
            name = "a"
            scenario = "../scenarios/thesis-5.1-snet.toml"
            factors = [{ path = "selements.count", values = [100, 200, 300], quick = [100, 300] }]
        "#;
        let mut e: Experiment = toml::from_str(text).unwrap_or_else(|x| panic!("{x}"));
        e.quick();
        assert_eq!(e.factors[0].values, vec![0.01]);
        assert_eq!(e.factors[0].range, None);
        assert_eq!(e.factors[1].values, vec![1200.0, 9600.0]);
        assert_eq!(e.modes[0].factors[0].values, vec![100.0, 300.0]);
        // What runs: 1 period × 2 bandwidths × 2 counts, one replication.
        let c = check::check(&Source::Shipped, e).unwrap_or_else(|x| panic!("{x}"));
        assert_eq!(c.runs(), 4);
    }
}
