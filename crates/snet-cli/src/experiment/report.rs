//! The end of a campaign of an experiment file: its figures (PNG and SVG), `claims.json` (each
//! claim's two sides as typed summaries and its verdict) and `report.md`, all from the modes'
//! `runs.csv`.

use super::{At, Checked, ClaimSpec, Figure, Selection};
use crate::campaign::{self, Design, Factor, METRICS, Rows};
use crate::claim::Claim;
use crate::plots::{Point, Series};
use crate::summaries::{Estimate, estimate, estimate_all};
use anyhow::{Context, Result};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// One mode's finished sweep.
pub(super) struct ModeRuns {
    pub(super) name: String,
    pub(super) design: Design,
    rows: Rows,
}

impl ModeRuns {
    /// The values of `metric` over the runs at `at` (factor path → what it takes; others
    /// pooled).
    pub(super) fn values(&self, metric: &str, at: &[(&str, At)]) -> Vec<f64> {
        let Some(m) = METRICS.iter().position(|x| *x == metric) else {
            return Vec::new();
        };
        let index: Vec<(usize, At)> = at
            .iter()
            .filter_map(|(p, v)| {
                self.design
                    .factors
                    .iter()
                    .position(|f| f.path == *p)
                    .map(|k| (k, *v))
            })
            .collect();
        // The cells that match, decided once per cell rather than per run.
        let matches: Vec<bool> = (0..self.design.cells())
            .map(|c| {
                let cell = self.design.cell_values(c);
                index.iter().all(|&(k, v)| v.takes(cell[k]))
            })
            .collect();
        self.rows
            .values()
            .filter(|(key, _)| matches.get(key.cell as usize).copied().unwrap_or(false))
            .filter_map(|(_, r)| r.metric_at(m))
            .collect()
    }
}

/// One side of a claim, summarised.
#[derive(Serialize)]
struct Side {
    /// What was selected, in words.
    what: String,
    /// Runs with a value.
    n: usize,
    /// The metric's estimate over them (none when no run has a value).
    estimate: Option<Estimate>,
}

/// A decided claim, as `claims.json` holds it.
#[derive(Serialize)]
struct Verdict<'a> {
    name: &'a str,
    statement: &'a str,
    metric: &'a str,
    left: Side,
    op: &'static str,
    times: f64,
    plus: f64,
    right: Side,
    /// With `each`: the left side and the verdict at each value of the factor.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    each: Vec<EachVerdict>,
    agrees: bool,
}

/// The left side of an `each` claim at one value, and whether the comparison holds there.
#[derive(Serialize)]
struct EachVerdict {
    value: f64,
    left: Side,
    agrees: bool,
}

fn describe(s: &Selection) -> String {
    let mut t = s.mode.clone();
    for (p, v) in &s.at {
        let _ = write!(t, ", {}", v.describe(p));
    }
    t
}

fn side(modes: &[ModeRuns], metric: &str, s: &Selection) -> Result<Side> {
    let m = modes
        .iter()
        .find(|m| m.name == s.mode)
        .with_context(|| format!("mode {:?} has no runs", s.mode))?;
    let at: Vec<(&str, At)> = s.at.iter().map(|(p, v)| (p.as_str(), *v)).collect();
    let xs = m.values(metric, &at);
    Ok(Side {
        what: describe(s),
        n: xs.len(),
        estimate: if xs.is_empty() {
            None
        } else {
            Some(estimate(&xs)?)
        },
    })
}

fn decide<'a>(modes: &[ModeRuns], c: &'a ClaimSpec) -> Result<Verdict<'a>> {
    let left = side(modes, &c.metric, &c.left)?;
    let right = match (&c.right, c.value) {
        (Some(r), _) => side(modes, &c.metric, r)?,
        (None, v) => {
            let v = v.unwrap_or(0.0);
            Side {
                what: format!("{v}"),
                n: 0,
                estimate: Some(estimate(&[v])?),
            }
        }
    };
    let holds = |l: &Side| match (&l.estimate, &right.estimate) {
        (Some(l), Some(r)) => c.op.holds(l.mean, c.times * r.mean + c.plus),
        _ => false,
    };
    let mut each = Vec::new();
    if let Some(path) = &c.each {
        let m = modes
            .iter()
            .find(|m| m.name == c.left.mode)
            .with_context(|| format!("mode {:?} has no runs", c.left.mode))?;
        for &v in &factor_of(m, path)?.values {
            let mut at = c.left.clone();
            at.at.insert(path.clone(), At::Value(v));
            let l = side(modes, &c.metric, &at)?;
            each.push(EachVerdict {
                value: v,
                agrees: holds(&l),
                left: l,
            });
        }
    }
    let agrees = if c.each.is_some() {
        !each.is_empty() && each.iter().all(|e| e.agrees)
    } else {
        holds(&left)
    };
    Ok(Verdict {
        name: &c.name,
        statement: &c.statement,
        metric: &c.metric,
        left,
        op: c.op.symbol(),
        times: c.times,
        plus: c.plus,
        right,
        each,
        agrees,
    })
}

fn side_text(s: &Side) -> String {
    match &s.estimate {
        Some(e) if s.n > 0 => format!(
            "{}: {:.4} [{:.4}, {:.4}] (n = {})",
            s.what, e.mean, e.ci90_low, e.ci90_high, s.n
        ),
        Some(e) => format!("{:.4}", e.mean),
        None => format!("{}: no values", s.what),
    }
}

/// The factor `path` of mode `m` (its design's).
fn factor_of<'m>(m: &'m ModeRuns, path: &str) -> Result<&'m Factor> {
    m.design
        .factors
        .iter()
        .find(|g| g.path == path)
        .with_context(|| format!("mode {:?} has no factor {path}", m.name))
}

fn draw(modes: &[ModeRuns], c: &Checked, f: &Figure, out: &Path) -> Result<()> {
    let drawn: Vec<&ModeRuns> = modes
        .iter()
        .filter(|m| f.modes.is_empty() || f.modes.contains(&m.name))
        .collect();
    // (legend, the mode's runs, the metric, the series factor's value)
    type Group<'m> = (String, &'m ModeRuns, &'m str, Option<(&'m str, f64)>);
    let mut groups: Vec<Group<'_>> = Vec::new();
    for &m in &drawn {
        if !f.metrics.is_empty() {
            groups.extend(f.metrics.iter().map(|k| (k.clone(), m, k.as_str(), None)));
        } else if f.series == "mode" {
            groups.push((m.name.clone(), m, f.metric.as_str(), None));
        } else {
            let sf = factor_of(m, &f.series)?;
            for &v in &sf.values {
                let name = if drawn.len() > 1 {
                    format!("{}, {} = {v}", m.name, sf.path)
                } else {
                    format!("{} = {v}", sf.path)
                };
                groups.push((name, m, f.metric.as_str(), Some((sf.path.as_str(), v))));
            }
        }
    }
    // The x values: every drawn mode's, in order of first appearance.
    let mut xs_all: Vec<f64> = Vec::new();
    for &m in &drawn {
        for &x in &factor_of(m, &f.x)?.values {
            if !xs_all.contains(&x) {
                xs_all.push(x);
            }
        }
    }
    let auto = crate::plots::Axis::auto(&xs_all);
    let axis = crate::plots::Axis {
        log: f.log_x.unwrap_or(auto.log),
        ..auto
    };
    let mut series: Vec<(String, Vec<Point>)> = Vec::new();
    for (name, m, metric, extra) in groups {
        let mut pts = Vec::new();
        for &x in &factor_of(m, &f.x)?.values {
            let mut at = vec![(f.x.as_str(), At::Value(x))];
            at.extend(extra.map(|(p, v)| (p, At::Value(v))));
            let xs = m.values(metric, &at);
            if xs.is_empty() {
                continue;
            }
            let e = estimate(&xs)?;
            pts.push(Point {
                x,
                mean: e.mean,
                low: e.ci90_low,
                high: e.ci90_high,
            });
        }
        series.push((name, pts));
    }
    let series: Vec<Series<'_>> = series
        .iter()
        .map(|(name, pts)| Series {
            name,
            points: pts.clone(),
        })
        .collect();
    let what = if f.metrics.is_empty() {
        f.metric.clone()
    } else {
        f.metrics.join(", ")
    };
    let title = f
        .title
        .clone()
        .unwrap_or_else(|| format!("{}: {what} against {}", c.experiment.name, f.x));
    let y = f
        .y_label
        .clone()
        .unwrap_or_else(|| format!("{what}, mean and 90 % interval"));
    crate::plots::line_axes(
        &out.join(&f.name),
        &format!("{title} ({} replications)", c.experiment.replications),
        &f.x,
        &y,
        &series,
        axis,
    )
}

/// What a concluded campaign found.
pub(crate) struct Concluded {
    /// The experiment's name.
    pub(crate) name: String,
    /// Each claim as its `report.md` states it, in the file's order (figure links relative
    /// to the campaign folder).
    pub(crate) claims: Vec<Claim>,
    /// Every mode × cell's estimates, in mode then cell order.
    pub(crate) cells: Vec<CellSummary>,
}

/// One mode × cell's runs summarised (`snet reproduce`'s tables: the times against the
/// physical limit, the time split).
pub(crate) struct CellSummary {
    /// `MODE, PATH = V, …`.
    pub(crate) config: String,
    /// The mode.
    pub(crate) mode: String,
    /// The cell's factor values (path, value).
    pub(crate) values: Vec<(String, f64)>,
    /// Runs.
    pub(crate) runs: usize,
    /// Each metric's estimate, in [`METRICS`] order (none when a run has no value).
    estimates: Vec<Option<Estimate>>,
}

impl CellSummary {
    /// The estimate of `metric` (none for an unknown metric or a run without a value).
    pub(crate) fn get(&self, metric: &str) -> Option<&Estimate> {
        let k = METRICS.iter().position(|m| *m == metric)?;
        self.estimates.get(k)?.as_ref()
    }
}

fn cell_summaries(modes: &[ModeRuns]) -> Result<Vec<CellSummary>> {
    let mut out = Vec::new();
    for m in modes {
        for cell in 0..m.design.cells() {
            let runs: Vec<_> = m.rows.values().filter(|(k, _)| k.cell == cell).collect();
            if runs.is_empty() {
                continue;
            }
            let estimates = (0..METRICS.len())
                .map(|k| {
                    estimate_all(&runs.iter().map(|(_, r)| r.metric_at(k)).collect::<Vec<_>>())
                })
                .collect::<Result<Vec<_>>>()?;
            let values: Vec<(String, f64)> = m
                .design
                .factors
                .iter()
                .zip(m.design.cell_values(cell))
                .map(|(f, v)| (f.path.clone(), v))
                .collect();
            let mut config = m.name.clone();
            for (p, v) in &values {
                let _ = write!(config, ", {p} = {v}");
            }
            out.push(CellSummary {
                config,
                mode: m.name.clone(),
                values,
                runs: runs.len(),
                estimates,
            });
        }
    }
    Ok(out)
}

/// The figures, `claims.json` and `report.md` of the finished campaign in `out`.
pub(crate) fn conclude(c: &Checked, out: &Path) -> Result<Concluded> {
    let mut modes = Vec::new();
    for m in &c.experiment.modes {
        let (design, rows) = campaign::read_results(&out.join(&m.name))?;
        modes.push(ModeRuns {
            name: m.name.clone(),
            design,
            rows,
        });
    }
    for f in &c.experiment.figures {
        draw(&modes, c, f, out).with_context(|| format!("figure {:?}", f.name))?;
    }
    for t in &c.experiment.traces {
        super::trace::draw(c, t, out).with_context(|| format!("trace {:?}", t.name))?;
    }
    let mut tables = String::new();
    for t in &c.experiment.tables {
        let md =
            super::table::write(&modes, t, out).with_context(|| format!("table {:?}", t.name))?;
        tables.push_str(&md);
        tables.push('\n');
    }
    let verdicts = c
        .experiment
        .claims
        .iter()
        .map(|cl| decide(&modes, cl).with_context(|| format!("claim {:?}", cl.name)))
        .collect::<Result<Vec<_>>>()?;
    crate::io::write_json(&out.join("claims.json"), &verdicts)?;
    let e = &c.experiment;
    let mut md = String::new();
    let _ = writeln!(md, "# {}\n", e.name);
    if !e.description.is_empty() {
        let _ = writeln!(md, "{}\n", e.description.trim());
    }
    let _ = writeln!(
        md,
        "{} replications per cell and mode, master seed {} (common random numbers across modes and cells).\n",
        e.replications, e.master_seed
    );
    for (m, p) in e.modes.iter().zip(&c.scenarios) {
        let file = p
            .file_name()
            .map_or_else(String::new, |f| f.to_string_lossy().into_owned());
        let _ = writeln!(md, "- mode `{}`: `{file}` (runs in `{}/`)", m.name, m.name);
    }
    // The file's factors (every mode's first ones), then each mode's own.
    let shared = e.factors.len();
    let values = |f: &Factor| f.values.iter().map(|v| format!("{v}")).collect::<Vec<_>>();
    for f in c
        .factors
        .first()
        .map_or(&[][..], |fs| &fs[..shared.min(fs.len())])
    {
        let _ = writeln!(md, "- factor `{}`: {}", f.path, values(f).join(", "));
    }
    for (m, fs) in e.modes.iter().zip(&c.factors) {
        for f in fs.iter().skip(shared) {
            let _ = writeln!(
                md,
                "- factor `{}` of mode `{}`: {}",
                f.path,
                m.name,
                values(f).join(", ")
            );
        }
    }
    let agree = verdicts.iter().filter(|v| v.agrees).count();
    let _ = writeln!(md, "\n{agree} of {} claims agree.\n", verdicts.len());
    let mut claims = Vec::new();
    for (v, cl) in verdicts.iter().zip(&e.claims) {
        let figure = cl
            .figure
            .as_ref()
            .or(e.figures.first().map(|f| &f.name))
            .map_or_else(|| "claims.json".to_string(), |f| format!("{f}.png"));
        let mut rhs = if v.times == 1.0 {
            side_text(&v.right)
        } else {
            format!("{} × {}", v.times, side_text(&v.right))
        };
        if v.plus != 0.0 {
            let _ = write!(
                rhs,
                " {} {}",
                if v.plus < 0.0 { "−" } else { "+" },
                v.plus.abs()
            );
        }
        let lhs = match &cl.each {
            None => side_text(&v.left),
            Some(path) => {
                let at: Vec<String> = v
                    .each
                    .iter()
                    .map(|e| {
                        let mark = if e.agrees { "" } else { " ✗" };
                        match &e.left.estimate {
                            Some(x) => format!(
                                "{} = {}: {:.4} [{:.4}, {:.4}] (n = {}){mark}",
                                path, e.value, x.mean, x.ci90_low, x.ci90_high, e.left.n
                            ),
                            None => format!("{path} = {}: no values{mark}", e.value),
                        }
                    })
                    .collect();
                format!("{} at each {path} ({})", v.left.what, at.join("; "))
            }
        };
        let line = format!("mean {} of {lhs} {} {rhs}", v.metric, v.op);
        let claim = Claim {
            section: v.name.to_string(),
            quote: v.statement.to_string(),
            numbers: line,
            agrees: v.agrees,
            reason: if v.agrees {
                String::new()
            } else {
                cl.reason.trim().to_string()
            },
            figure,
        };
        md.push_str(&claim.markdown());
        claims.push(claim);
    }
    if !tables.is_empty() {
        md.push_str("## Tables\n\nMeans over the runs of each cell (also as `NAME.csv`).\n\n");
        md.push_str(&tables);
    }
    if !e.figures.is_empty() || !e.traces.is_empty() {
        md.push_str("## Figures\n\n");
        let names = e.figures.iter().map(|f| &f.name);
        for name in names.chain(e.traces.iter().map(|t| &t.name)) {
            let _ = writeln!(md, "- [{name}.png]({name}.png) ([svg]({name}.svg))");
        }
        md.push('\n');
    }
    let p = out.join("report.md");
    std::fs::write(&p, md).with_context(|| format!("{}: cannot write", p.display()))?;
    eprintln!(
        "wrote {} ({agree} of {} claims agree), claims.json and {} figures",
        p.display(),
        verdicts.len(),
        2 * (e.figures.len() + e.traces.len())
    );
    Ok(Concluded {
        name: e.name.clone(),
        claims,
        cells: cell_summaries(&modes)?,
    })
}
