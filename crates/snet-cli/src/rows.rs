//! Result rows of `snet run` and `snet reproduce`: serde row types written and read back
//! through the `csv` crate by column name (one type per file, shared by writer and reader),
//! in a fixed format so that the same runs give the same bytes; reading back the rows of an
//! interrupted file lets a run resume.

use anyhow::{Context, Result};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use snet_sim::metrics::RobotMetrics;
use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::Path;

/// A result row: its first two columns are `config` and `seed`, the run's identity.
pub trait Row: Serialize + DeserializeOwned + Default {
    /// The configuration the row belongs to.
    fn config(&self) -> &str;
    /// The run's seed.
    fn seed(&self) -> u64;
}

/// Rounded to 4 decimals: rows stay readable and the same runs give the same bytes.
pub fn r4(x: f64) -> f64 {
    (x * 1e4).round() / 1e4
}

/// One robot's metrics in one run (`snet run`, `limits.csv`, the §5.1 sweeps).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RobotRow {
    /// Configuration (scenario name in `snet run`).
    pub config: String,
    /// The run's seed.
    pub seed: u64,
    /// Robot index.
    pub robot: usize,
    /// 1 when the robot finished within the success radius of the source.
    pub success: u8,
    /// 1 when the robot's task ended before the time limit.
    pub finished: u8,
    /// Time used, s (the time limit if unfinished).
    pub time_s: f64,
    /// The physical limit of the robot's task, s ([`snet_sim::limit`]; empty without one).
    pub limit_s: Option<f64>,
    /// `time_s / limit_s`.
    pub time_over_limit: Option<f64>,
    /// Distance travelled, m.
    pub distance_m: f64,
    /// Final distance to the source, m.
    pub final_distance_m: f64,
    /// Contact onsets.
    pub collisions: u64,
    /// Motion energy, J.
    pub motion_energy_j: f64,
    /// Messages sent by the robot.
    pub messages: u64,
    /// Bits sent by the robot.
    pub bits: u64,
    /// Radio energy, J.
    pub radio_energy_j: f64,
    /// How the task ended (`done`, `time-limit`, `lost`, `lost-contact`).
    pub outcome: String,
    /// Time moving, s.
    pub moving_s: f64,
    /// Time turning on the spot, s.
    pub turning_s: f64,
    /// Time waiting for radio answers, s.
    pub waiting_s: f64,
    /// Time exploring, s.
    pub exploring_s: f64,
    /// Time standing otherwise, s.
    pub idle_s: f64,
    /// S-cliques formed in the run (0 without s-elements).
    pub cliques: usize,
}

impl Row for RobotRow {
    fn config(&self) -> &str {
        &self.config
    }
    fn seed(&self) -> u64 {
        self.seed
    }
}

impl RobotRow {
    /// Robot `robot`'s metrics `m` in the run of `config` with `seed` that formed `cliques`
    /// s-cliques.
    pub fn of(config: &str, seed: u64, robot: usize, m: &RobotMetrics, cliques: usize) -> Self {
        Self {
            config: config.to_string(),
            seed,
            robot,
            success: u8::from(m.success()),
            finished: u8::from(m.finished),
            time_s: r4(m.time),
            limit_s: m.limit.map(r4),
            time_over_limit: m.time_over_limit().map(r4),
            distance_m: r4(m.distance),
            final_distance_m: r4(m.final_distance),
            collisions: m.collisions,
            motion_energy_j: r4(m.motion_energy),
            messages: m.messages,
            bits: m.bits,
            radio_energy_j: m.radio_energy,
            outcome: m.outcome.name().to_string(),
            moving_s: r4(m.split.moving),
            turning_s: r4(m.split.turning),
            waiting_s: r4(m.split.waiting),
            exploring_s: r4(m.split.exploring),
            idle_s: r4(m.split.idle),
            cliques,
        }
    }
}

/// The header line of rows of type `T` (its serde field names).
pub fn header<T: Row>() -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(T::default())?;
    let bytes = w.into_inner().context("csv header: buffer")?;
    let text = String::from_utf8(bytes)?;
    Ok(text.lines().next().unwrap_or_default().to_string())
}

/// `rows` as CSV lines without the header.
pub fn lines<T: Row>(rows: &[T]) -> Result<Vec<String>> {
    let mut w = csv::WriterBuilder::new()
        .has_headers(false)
        .from_writer(Vec::new());
    for r in rows {
        w.serialize(r)?;
    }
    let bytes = w.into_inner().context("csv rows: buffer")?;
    Ok(String::from_utf8(bytes)?
        .lines()
        .map(str::to_string)
        .collect())
}

/// Every row with a seed in `1..=seeds` of the CSV at `path`, read once by column name and
/// grouped by configuration (a malformed row is an error naming the file and row).
pub fn read_all<T: Row>(path: &Path, seeds: u64) -> Result<BTreeMap<String, Vec<T>>> {
    let mut r =
        csv::Reader::from_path(path).with_context(|| format!("{}: cannot read", path.display()))?;
    let mut rows: BTreeMap<String, Vec<T>> = BTreeMap::new();
    for (k, rec) in r.deserialize::<T>().enumerate() {
        let row = rec.with_context(|| format!("{}: row {}", path.display(), k + 2))?;
        if row.seed() <= seeds {
            rows.entry(row.config().to_string()).or_default().push(row);
        }
    }
    Ok(rows)
}

/// Writes the Parquet twin of the CSV of `T` rows at `path` (`thesis-5.3.csv` →
/// `thesis-5.3.parquet`): the same rows and columns, typed by `T`'s fields, the file name as
/// `snet.table` metadata. The CSV stays: it is the part's resumable journal.
pub fn parquet_twin<T: Row>(path: &Path) -> Result<()> {
    let mut r =
        csv::Reader::from_path(path).with_context(|| format!("{}: cannot read", path.display()))?;
    let rows = r
        .deserialize::<T>()
        .enumerate()
        .map(|(k, rec)| rec.with_context(|| format!("{}: row {}", path.display(), k + 2)))
        .collect::<Result<Vec<T>>>()?;
    let head: Vec<String> = header::<T>()?.split(',').map(str::to_string).collect();
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let bytes = crate::columnar::to_parquet(
        &head,
        &crate::columnar::rows_of(&rows)?,
        &[("snet.table", name)],
    )
    .with_context(|| format!("{}: as Parquet", path.display()))?;
    let twin = path.with_extension("parquet");
    std::fs::write(&twin, bytes).with_context(|| format!("{}: cannot write", twin.display()))
}

/// The rows of `config` in rows grouped by [`read_all`] (none if it has none).
pub fn of<'a, T>(rows: &'a BTreeMap<String, Vec<T>>, config: &str) -> &'a [T] {
    rows.get(config).map_or(&[], Vec::as_slice)
}

/// The `(config, seed)` pairs already complete in `path` (every row of a run is written before
/// the next run starts), and an append handle with the header of `T` in place. A last line
/// without its newline (a write cut short) is dropped, so that run is done again; a file with
/// another header is started afresh.
pub fn open_resumable<T: Row>(path: &Path) -> Result<(Vec<(String, u64)>, File)> {
    let header = header::<T>()?;
    let mut done = Vec::new();
    let mut keep = String::new();
    if path.exists() {
        let f = File::open(path).with_context(|| format!("{}: cannot read", path.display()))?;
        let mut text = String::new();
        let mut reader = BufReader::new(f);
        loop {
            let mut line = String::new();
            let n = reader
                .read_line(&mut line)
                .with_context(|| format!("{}: cannot read", path.display()))?;
            if n == 0 || !line.ends_with('\n') {
                break;
            }
            text.push_str(&line);
        }
        if text.lines().next() == Some(header.as_str()) {
            let mut r = csv::Reader::from_reader(text.as_bytes());
            for (k, rec) in r.deserialize::<T>().enumerate() {
                let row = rec.with_context(|| format!("{}: line {}", path.display(), k + 2))?;
                let key = (row.config().to_string(), row.seed());
                if !done.contains(&key) {
                    done.push(key);
                }
            }
            keep = text;
        }
    }
    if keep.is_empty() {
        keep = format!("{header}\n");
    }
    std::fs::write(path, &keep).with_context(|| format!("{}: cannot write", path.display()))?;
    let f = OpenOptions::new()
        .append(true)
        .open(path)
        .with_context(|| format!("{}: cannot append", path.display()))?;
    Ok((done, f))
}

/// Appends the rows of one run and flushes them.
pub fn append<T: Row>(f: &mut File, path: &Path, rows: &[T]) -> Result<()> {
    let mut text = String::new();
    for l in lines(rows)? {
        text.push_str(&l);
        text.push('\n');
    }
    f.write_all(text.as_bytes())
        .and_then(|()| f.flush())
        .with_context(|| format!("{}: cannot append", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A row written is the row read back, by column name.
    #[test]
    fn a_robot_row_round_trips() {
        let dir = std::env::temp_dir().join(format!("snet-rows-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
        let path = dir.join("r.csv");
        let row = RobotRow {
            config: "c".into(),
            seed: 2,
            time_s: 1.25,
            waiting_s: 0.5,
            outcome: "done".into(),
            ..RobotRow::default()
        };
        let (done, mut f) = open_resumable::<RobotRow>(&path).unwrap_or_else(|e| panic!("{e}"));
        assert!(done.is_empty());
        append(&mut f, &path, std::slice::from_ref(&row)).unwrap_or_else(|e| panic!("{e}"));
        let (done, _) = open_resumable::<RobotRow>(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(done, vec![("c".to_string(), 2)]);
        let back = read_all::<RobotRow>(&path, 2).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(of(&back, "c"), std::slice::from_ref(&row));
        let early = read_all::<RobotRow>(&path, 1).unwrap_or_else(|e| panic!("{e}"));
        assert!(of(&early, "c").is_empty());
        std::fs::remove_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    }
}
