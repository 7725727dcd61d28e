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

mod report;
mod set;

pub(crate) use report::{Concluded, conclude};

use crate::campaign::{self, Factor, METRICS};
use crate::io::InputError;
use anyhow::{Context, Result};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use snet_sim::registry::Registry;
use snet_sim::scenario::Scenario;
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
}

fn one() -> u64 {
    1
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
}

/// A figure: the mean of `metric` (90 % interval as error bars) against the factor `x`, one
/// line per mode (`series = "mode"`, the default) or per value of another factor; runs of the
/// factors on neither are pooled.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Figure {
    /// File stem: `NAME.png` and `NAME.svg` in the output folder.
    pub name: String,
    /// The metric (a `runs.csv` column: `time_s`, `time_over_limit`, …).
    pub metric: String,
    /// The factor on the x axis.
    pub x: String,
    /// `mode` or another factor's path.
    #[serde(default = "mode_key")]
    pub series: String,
    /// The title (default: `NAME: METRIC against X`).
    pub title: Option<String>,
    /// Logarithmic x axis (default: when the values are positive and span a decade or more).
    pub log_x: Option<bool>,
}

fn mode_key() -> String {
    "mode".into()
}

/// A claim: `mean(metric over left) OP times × mean(metric over right)`, or `OP value`.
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

/// The runs of one mode at some factor values (factors not named are pooled).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Selection {
    /// The mode.
    pub mode: String,
    /// Factor path → value.
    #[serde(default)]
    pub at: BTreeMap<String, f64>,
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
    /// The factors, slowest first.
    pub factors: Vec<Factor>,
    /// Each mode's scenario file, resolved against the experiment file's folder.
    pub scenarios: Vec<PathBuf>,
    /// Each mode's scenario text, its overrides written in (read once, when checked).
    #[serde(skip)]
    pub texts: Vec<String>,
}

impl Checked {
    /// Runs in all: modes × cells × replications.
    #[must_use]
    pub fn runs(&self) -> u64 {
        let cells: u64 = self.factors.iter().map(|f| f.values.len() as u64).product();
        self.experiment.modes.len() as u64 * cells * self.experiment.replications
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

/// Reads and checks the experiment file at `path`.
pub fn load(path: &Path) -> Result<Checked> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError(format!("{file}: cannot read: {e}")))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    parse(&file, &text, &Source::Files(dir))
}

/// Checks the experiment `text` (named `file` in errors).
pub(crate) fn parse(file: &str, text: &str, source: &Source<'_>) -> Result<Checked> {
    let experiment: Experiment =
        toml::from_str(text).map_err(|e| InputError(format!("{file}: {e}")))?;
    check(source, experiment).map_err(|e| InputError(format!("{file}: {e}")).into())
}

/// `field: reason`.
fn bad(field: impl std::fmt::Display, reason: impl std::fmt::Display) -> String {
    format!("{field}: {reason}")
}

fn check(source: &Source<'_>, e: Experiment) -> Result<Checked, String> {
    if e.name.trim().is_empty() {
        return Err(bad("name", "is empty"));
    }
    if e.replications == 0 {
        return Err(bad("replications", "must be at least 1"));
    }
    if e.modes.is_empty() {
        return Err(bad("modes", "name at least one mode (a scenario file)"));
    }
    let registry = Registry::builtin();
    let mut factors = Vec::new();
    for (k, f) in e.factors.iter().enumerate() {
        let field = format!("factors[{k}]");
        let factor = match (&f.range, f.values.is_empty()) {
            (Some(r), true) => campaign::parse_factor(&format!("{}={r}", f.path))
                .map_err(|x| bad(format!("{field}.range"), format!("{x:#}")))?,
            (None, false) => Factor {
                path: f.path.clone(),
                values: f.values.clone(),
            },
            _ => return Err(bad(&field, "give either values or range")),
        };
        if factor.values.iter().any(|v| !v.is_finite()) {
            return Err(bad(format!("{field}.values"), "not finite"));
        }
        if factors.iter().any(|g: &Factor| g.path == factor.path) {
            return Err(bad(format!("{field}.path"), "is varied twice"));
        }
        factors.push(factor);
    }
    let mut scenarios = Vec::new();
    let mut texts = Vec::new();
    for (k, m) in e.modes.iter().enumerate() {
        let field = format!("modes[{k}]");
        if m.name.is_empty()
            || !m
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
            || m.name == "mode"
        {
            return Err(bad(
                format!("{field}.name"),
                format!(
                    "{:?}: use letters, digits, '-', '_' or '.' (a folder name), not \"mode\"",
                    m.name
                ),
            ));
        }
        if e.modes[..k].iter().any(|o| o.name == m.name) {
            return Err(bad(
                format!("{field}.name"),
                format!("{:?} is named twice", m.name),
            ));
        }
        let (p, text) = match source {
            Source::Files(dir) => {
                let p = dir.join(&m.scenario);
                let text = std::fs::read_to_string(&p).map_err(|x| {
                    bad(
                        format!("{field}.scenario"),
                        format!("{}: cannot read: {x}", p.display()),
                    )
                })?;
                (p, text)
            }
            Source::Shipped => {
                let text = crate::shipped::scenario(&m.scenario).ok_or_else(|| {
                    bad(
                        format!("{field}.scenario"),
                        format!(
                            "{}: not a shipped scenario (../scenarios/NAME)",
                            m.scenario.display()
                        ),
                    )
                })?;
                (m.scenario.clone(), text.to_string())
            }
        };
        let text = set::apply(&text, &m.set).map_err(|x| bad(format!("{field}.set"), x))?;
        let base = Scenario::from_toml_with(&p.display().to_string(), &text, &registry)
            .map_err(|x| bad(format!("{field}.scenario"), x))?;
        texts.push(text);
        // Every value of every factor applies to this mode's scenario.
        for (j, f) in factors.iter().enumerate() {
            for &v in &f.values {
                base.with_number(&f.path, v, &registry).map_err(|i| {
                    bad(
                        format!("factors[{j}]"),
                        format!(
                            "{} = {v} in mode {:?}: {}: {}",
                            f.path, m.name, i.field, i.reason
                        ),
                    )
                })?;
            }
        }
        scenarios.push(p);
    }

    let metric = |field: String, m: &str| -> Result<(), String> {
        if METRICS.contains(&m) {
            Ok(())
        } else {
            Err(bad(
                field,
                format!("unknown metric {m:?} (metrics: {})", METRICS.join(", ")),
            ))
        }
    };
    let factor = |field: String, path: &str| -> Result<&Factor, String> {
        factors.iter().find(|f| f.path == path).ok_or_else(|| {
            let names: Vec<&str> = factors.iter().map(|f| f.path.as_str()).collect();
            bad(
                field,
                format!("{path:?} is not a factor (factors: {})", names.join(", ")),
            )
        })
    };
    for (k, f) in e.figures.iter().enumerate() {
        let field = format!("figures[{k}]");
        if f.name.is_empty() || f.name.contains(['/', '\\']) {
            return Err(bad(format!("{field}.name"), "a file stem without folders"));
        }
        if e.figures[..k].iter().any(|o| o.name == f.name) {
            return Err(bad(
                format!("{field}.name"),
                format!("{:?} is named twice", f.name),
            ));
        }
        metric(format!("{field}.metric"), &f.metric)?;
        factor(format!("{field}.x"), &f.x)?;
        if f.series != "mode" {
            factor(format!("{field}.series"), &f.series)?;
            if f.series == f.x {
                return Err(bad(format!("{field}.series"), "is the x factor"));
            }
        }
    }
    let selection = |field: String, s: &Selection| -> Result<(), String> {
        if !e.modes.iter().any(|m| m.name == s.mode) {
            let names: Vec<&str> = e.modes.iter().map(|m| m.name.as_str()).collect();
            return Err(bad(
                format!("{field}.mode"),
                format!("unknown mode {:?} (modes: {})", s.mode, names.join(", ")),
            ));
        }
        for (path, v) in &s.at {
            let f = factor(format!("{field}.at"), path)?;
            if !f.values.contains(v) {
                return Err(bad(
                    format!("{field}.at"),
                    format!("{path} = {v} is not one of its values {:?}", f.values),
                ));
            }
        }
        Ok(())
    };
    for (k, c) in e.claims.iter().enumerate() {
        let field = format!("claims[{k}]");
        metric(format!("{field}.metric"), &c.metric)?;
        selection(format!("{field}.left"), &c.left)?;
        match (&c.right, c.value) {
            (Some(r), None) => selection(format!("{field}.right"), r)?,
            (None, Some(v)) if v.is_finite() => {}
            _ => {
                return Err(bad(
                    &field,
                    "give either right (a selection) or value (a number)",
                ));
            }
        }
        if !c.times.is_finite() {
            return Err(bad(format!("{field}.times"), "not finite"));
        }
        if let Some(f) = &c.figure
            && !e.figures.iter().any(|g| &g.name == f)
        {
            return Err(bad(format!("{field}.figure"), format!("no figure {f:?}")));
        }
    }
    Ok(Checked {
        experiment: e,
        factors,
        scenarios,
        texts,
    })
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
    let c = load(&a.file)?;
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
            factors: c.factors.clone(),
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

/// `snet reproduce`'s parts `experiments` and `radio`: every shipped experiment file of
/// `part` ([`crate::shipped::EXPERIMENTS`]), its replications capped at `seeds`, into
/// `out/experiment-<stem>/` (`-r<R>` added where capped), concluded, `jobs` runs at once.
pub(crate) fn reproduce(
    part: &str,
    seeds: u64,
    jobs: usize,
    format: crate::columnar::Format,
    out: &Path,
) -> Result<Vec<(String, Concluded)>> {
    let mut done = Vec::new();
    for (name, _, text) in crate::shipped::EXPERIMENTS.iter().filter(|e| e.1 == part) {
        let file = format!("experiments/{name}");
        let mut c = parse(&file, text, &Source::Shipped)?;
        let stem = name.trim_end_matches(".toml");
        let folder = if seeds < c.experiment.replications {
            c.experiment.replications = seeds;
            format!("experiment-{stem}-r{seeds}")
        } else {
            format!("experiment-{stem}")
        };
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
