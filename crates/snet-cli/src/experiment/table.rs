//! The tables of an experiment file (`[[tables]]`): the mean of a metric over one mode's runs
//! per value of one factor (rows) and another (columns), as the thesis's §5.3 tables give the
//! time per robot for each robot and trip count. Written as `NAME.csv` (4 decimals, empty
//! where a cell has no value) and as a Markdown table in the campaign's `report.md`.

use super::At;
use super::report::ModeRuns;
use anyhow::{Context, Result};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;

/// A table: the mean of `metric` of mode `mode` per value of the factor `rows` (a row each)
/// and of the factor `columns` (a column each); the mode's other factors are pooled.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TableSpec {
    /// File stem: `NAME.csv` in the output folder.
    pub name: String,
    /// The metric (a `runs.csv` column).
    pub metric: String,
    /// The mode.
    pub mode: String,
    /// The factor whose values are the rows.
    pub rows: String,
    /// The factor whose values are the columns.
    pub columns: String,
    /// The heading in `report.md` (default: `METRIC of MODE, ROWS × COLUMNS`).
    pub title: Option<String>,
}

/// Writes `out/NAME.csv` and returns the Markdown table (with its heading).
pub(super) fn write(modes: &[ModeRuns], t: &TableSpec, out: &Path) -> Result<String> {
    let m = modes
        .iter()
        .find(|m| m.name == t.mode)
        .with_context(|| format!("mode {:?} has no runs", t.mode))?;
    let values = |path: &str| -> Result<Vec<f64>> {
        m.design
            .factors
            .iter()
            .find(|f| f.path == path)
            .map(|f| f.values.clone())
            .with_context(|| format!("mode {:?} has no factor {path}", t.mode))
    };
    let (rows, columns) = (values(&t.rows)?, values(&t.columns)?);
    let title = t
        .title
        .clone()
        .unwrap_or_else(|| format!("{} of {}, {} × {}", t.metric, t.mode, t.rows, t.columns));
    let mut md = format!("### {title}\n\n| {} \\ {} |", t.rows, t.columns);
    let mut csv = t.rows.clone();
    for c in &columns {
        let _ = write!(md, " {c} |");
        let _ = write!(csv, ",{c}");
    }
    md.push_str("\n|---|");
    md.push_str(&"---|".repeat(columns.len()));
    md.push('\n');
    csv.push('\n');
    for &r in &rows {
        let _ = write!(md, "| {r} |");
        let _ = write!(csv, "{r}");
        for &c in &columns {
            let xs = m.values(
                &t.metric,
                &[
                    (t.rows.as_str(), At::Value(r)),
                    (t.columns.as_str(), At::Value(c)),
                ],
            );
            if xs.is_empty() {
                md.push_str(" — |");
                csv.push(',');
            } else {
                let mean = xs.iter().sum::<f64>() / xs.len() as f64;
                let _ = write!(md, " {mean:.2} |");
                let _ = write!(csv, ",{mean:.4}");
            }
        }
        md.push('\n');
        csv.push('\n');
    }
    let p = out.join(format!("{}.csv", t.name));
    std::fs::write(&p, csv).with_context(|| format!("{}: cannot write", p.display()))?;
    Ok(md)
}
