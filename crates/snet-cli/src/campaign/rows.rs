//! The rows of a campaign: [`RunKey`] and [`RunResult`] (the one serde row type `runs.csv`
//! is written from and read back into by column name), one run's simulation, and the
//! `runs.csv` / `summary.csv` writers and reader.

use super::{Design, Rows};
use crate::columnar;
use anyhow::{Context, Result, ensure};
use snet_sim::campaign::{KEY_COLUMNS, METRICS, RunKey, RunResult};
use snet_sim::registry::Registry;
use snet_sim::scenario::Scenario;
use std::collections::BTreeMap;
use std::path::Path;

pub(super) fn simulate(s: &Scenario, registry: &Registry) -> Result<RunResult> {
    Ok(snet_sim::campaign::run(crate::io::simulation_with(
        s, registry,
    )?)?)
}

pub(super) fn header(design: &Design) -> Vec<String> {
    KEY_COLUMNS
        .iter()
        .map(|s| (*s).to_string())
        .chain(
            design
                .factors
                .iter()
                .map(snet_sim::campaign::Factor::column),
        )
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

/// The rows of a finished folder `dir`: its `runs.csv`, else its `runs.parquet` (none if
/// neither is there).
pub(super) fn read_table(dir: &Path, design: &Design) -> Result<Rows> {
    let parquet = dir.join("runs.parquet");
    if dir.join("runs.csv").exists() || !parquet.exists() {
        return read_rows(&dir.join("runs.csv"), design);
    }
    let bytes =
        std::fs::read(&parquet).with_context(|| format!("{}: cannot read", parquet.display()))?;
    let (columns, table, _) =
        columnar::from_parquet(bytes).with_context(|| format!("{}", parquet.display()))?;
    let want = header(design);
    ensure!(
        columns == want,
        "{}: the columns are not this design's ({})",
        parquet.display(),
        want.join(",")
    );
    let mut rows = Rows::new();
    for (k, row) in table.into_iter().enumerate() {
        let v = serde_json::Value::Object(row);
        let key: RunKey = serde_json::from_value(v.clone())
            .with_context(|| format!("{}: row {}: key", parquet.display(), k + 1))?;
        let result: RunResult = serde_json::from_value(v)
            .with_context(|| format!("{}: row {}: metrics", parquet.display(), k + 1))?;
        rows.insert(key.run, (key, result));
    }
    Ok(rows)
}

/// `runs` rows as typed records, in `header(design)`'s columns.
fn run_records(design: &Design, rows: &Rows) -> Result<Vec<columnar::Row>> {
    let mut out = Vec::with_capacity(rows.len());
    for (key, result) in rows.values() {
        let mut r = columnar::Row::new();
        for (name, v) in KEY_COLUMNS
            .iter()
            .zip([key.run, key.cell, key.replication, key.seed])
        {
            r.insert((*name).to_string(), v.into());
        }
        for (f, v) in design.factors.iter().zip(design.cell_values(key.cell)) {
            r.insert(f.column(), serde_json::Value::from(v));
        }
        let serde_json::Value::Object(m) = serde_json::to_value(result)? else {
            anyhow::bail!("run {}: the metrics are not a record", key.run);
        };
        r.extend(m);
        out.push(r);
    }
    Ok(out)
}

/// `summary` records: per cell n, then mean, variance and 90 % interval of every metric.
fn summary_records(design: &Design, rows: &Rows) -> (Vec<String>, Vec<columnar::Row>) {
    let mut head: Vec<String> = vec!["cell".into()];
    head.extend(
        design
            .factors
            .iter()
            .map(snet_sim::campaign::Factor::column),
    );
    head.push("n".into());
    for m in METRICS {
        for s in ["mean", "variance", "ci90_low", "ci90_high"] {
            head.push(format!("{m}_{s}"));
        }
    }
    let mut by_cell: BTreeMap<u64, Vec<&RunResult>> = BTreeMap::new();
    for (key, result) in rows.values() {
        by_cell.entry(key.cell).or_default().push(result);
    }
    let mut out = Vec::with_capacity(by_cell.len());
    for (cell, results) in &by_cell {
        let mut values: Vec<serde_json::Value> = vec![(*cell).into()];
        values.extend(
            design
                .cell_values(*cell)
                .into_iter()
                .map(serde_json::Value::from),
        );
        values.push((results.len() as u64).into());
        for (k, _) in METRICS.iter().enumerate() {
            let xs: Vec<f64> = results.iter().filter_map(|r| r.metric_at(k)).collect();
            match snet_core::stats::Summary::of(&xs) {
                Ok(s) => {
                    let (lo, hi) = s
                        .confidence_interval(0.90)
                        .map_or((s.mean, s.mean), |c| (c.lower(), c.upper()));
                    values.extend([s.mean, s.variance, lo, hi].map(serde_json::Value::from));
                }
                Err(_) => values.extend(std::iter::repeat_n(serde_json::Value::Null, 4)),
            }
        }
        out.push(head.iter().cloned().zip(values).collect());
    }
    (head, out)
}

/// A record as CSV fields: numbers as Rust prints them (`{}` of the `f64` or integer), a
/// missing value as an empty field.
fn csv_line<W: std::io::Write>(
    w: &mut csv::Writer<W>,
    head: &[String],
    r: &columnar::Row,
) -> Result<()> {
    for name in head {
        match r.get(name) {
            None | Some(serde_json::Value::Null) => w.write_field("")?,
            Some(serde_json::Value::Number(n)) => match (n.as_u64(), n.as_f64()) {
                (Some(u), _) if !n.is_f64() => w.write_field(u.to_string())?,
                (_, Some(x)) => w.write_field(format!("{x}"))?,
                _ => w.write_field(n.to_string())?,
            },
            Some(serde_json::Value::String(s)) => w.write_field(s)?,
            Some(other) => w.write_field(other.to_string())?,
        }
    }
    w.write_record(None::<&[u8]>)?;
    Ok(())
}

/// Writes the results of `rows` (sorted by run id) into `out`, atomically: `runs` and
/// `summary` as CSV and/or Parquet (`format`; the Parquet files carry `design_json` as their
/// `snet.design` metadata).
pub(super) fn write_results(
    out: &Path,
    design: &Design,
    rows: &Rows,
    format: columnar::Format,
    design_json: &str,
) -> Result<()> {
    let runs = if format.parquet() {
        run_records(design, rows)?
    } else {
        Vec::new()
    };
    let (summary_head, summary) = summary_records(design, rows);
    let tables = [
        ("runs", header(design), runs),
        ("summary", summary_head, summary),
    ];
    for (name, head, records) in &tables {
        if format.csv() {
            let mut w = csv::WriterBuilder::new()
                .has_headers(false)
                .from_writer(Vec::new());
            w.write_record(head)?;
            if *name == "runs" {
                // The journal's own row writer: runs.csv is the journal's lines, sorted.
                for (key, result) in rows.values() {
                    write_row(&mut w, design, key, result)?;
                }
            } else {
                for r in records {
                    csv_line(&mut w, head, r)?;
                }
            }
            let bytes = w
                .into_inner()
                .with_context(|| format!("{name}.csv: buffer"))?;
            write_atomic(&out.join(format!("{name}.csv")), &bytes)?;
        }
        if format.parquet() {
            let bytes = columnar::to_parquet(
                head,
                records,
                &[
                    ("snet.design", design_json.to_string()),
                    ("snet.table", (*name).to_string()),
                ],
            )
            .with_context(|| format!("{name}.parquet"))?;
            write_atomic(&out.join(format!("{name}.parquet")), &bytes)?;
        }
    }
    Ok(())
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
            even: Some(1.0),
            surrounds: Some(0.0),
            encircles_hottest: None,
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

    /// A factor whose path is also a metric's name (`--vary time_limit=…`) gets its own
    /// column: every column name of `runs` and `summary` is unique.
    #[test]
    fn a_factor_named_like_a_metric_gets_a_column_of_its_own() {
        use snet_sim::campaign::Factor;
        let base = Scenario::from_toml("thesis-5.1-snet.toml", crate::shipped::THESIS_5_1_SNET)
            .unwrap_or_else(|e| panic!("{e}"));
        let factors = vec![
            Factor {
                path: "time_limit".into(),
                values: vec![5.0, 10.0],
            },
            Factor {
                path: "selements.count".into(),
                values: vec![100.0],
            },
        ];
        let design = Design::new(&base, factors, 1, None).unwrap_or_else(|e| panic!("{e}"));
        let h = header(&design);
        assert!(h.contains(&"vary.time_limit".to_string()), "{h:?}");
        assert!(h.contains(&"selements.count".to_string()), "{h:?}");
        let unique: std::collections::BTreeSet<&String> = h.iter().collect();
        assert_eq!(unique.len(), h.len(), "{h:?}");
        let (sh, _) = summary_records(&design, &Rows::new());
        let unique: std::collections::BTreeSet<&String> = sh.iter().collect();
        assert_eq!(unique.len(), sh.len(), "{sh:?}");
    }
}
