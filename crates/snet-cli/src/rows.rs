//! One CSV row per robot and run, written in a fixed format so that the same runs give the
//! same bytes; reading back the rows of an interrupted file lets a sweep resume.

use anyhow::{Context, Result};
use snet_sim::metrics::RobotMetrics;
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::Path;

/// The CSV header.
pub const HEADER: &str = "config,seed,robot,success,finished,time_s,distance_m,final_distance_m,collisions,motion_energy_j,messages,bits,radio_energy_j,outcome";

/// One robot's metrics in one run of configuration `config` with `seed`.
pub fn format(config: &str, seed: u64, robot: usize, m: &RobotMetrics) -> String {
    format!(
        "{config},{seed},{robot},{},{},{:.4},{:.4},{:.4},{},{:.4},{},{},{:.6e},{}",
        u8::from(m.success()),
        u8::from(m.finished),
        m.time,
        m.distance,
        m.final_distance,
        m.collisions,
        m.motion_energy,
        m.messages,
        m.bits,
        m.radio_energy,
        m.outcome.name()
    )
}

/// The `(config, seed)` pairs already complete in `path` (every row of a run is written before
/// the next run starts), and an append handle with the header in place. A last line without
/// its newline (a write cut short) is dropped, so that run is done again.
pub fn open_resumable(path: &Path) -> Result<(Vec<(String, u64)>, File)> {
    open_resumable_with(path, HEADER)
}

/// As [`open_resumable`] for rows under `header` (whose first two columns are config and
/// seed).
pub fn open_resumable_with(path: &Path, header: &str) -> Result<(Vec<(String, u64)>, File)> {
    let mut done = Vec::new();
    let mut keep = String::new();
    if path.exists() {
        let f = File::open(path).with_context(|| format!("{}: cannot read", path.display()))?;
        let mut lines = Vec::new();
        let mut reader = BufReader::new(f);
        loop {
            let mut line = String::new();
            let n = reader
                .read_line(&mut line)
                .with_context(|| format!("{}: cannot read", path.display()))?;
            if n == 0 {
                break;
            }
            if line.ends_with('\n') {
                lines.push(line);
            }
        }
        if lines.first().map(|l| l.trim_end()) == Some(header) {
            for (k, line) in lines.iter().enumerate().skip(1) {
                let mut cols = line.trim_end().split(',');
                let (Some(config), Some(seed)) = (cols.next(), cols.next()) else {
                    anyhow::bail!("{}: line {}: not a result row", path.display(), k + 1);
                };
                let seed: u64 = seed.parse().with_context(|| {
                    format!(
                        "{}: line {}: seed {seed:?} is not a number",
                        path.display(),
                        k + 1
                    )
                })?;
                if !done.contains(&(config.to_string(), seed)) {
                    done.push((config.to_string(), seed));
                }
            }
            keep = lines.concat();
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
pub fn append(f: &mut File, path: &Path, rows: &[String]) -> Result<()> {
    let mut text = String::new();
    for r in rows {
        text.push_str(r);
        text.push('\n');
    }
    f.write_all(text.as_bytes())
        .and_then(|()| f.flush())
        .with_context(|| format!("{}: cannot append", path.display()))
}
