//! Estimates of a measure over runs (mean, standard deviation, 90 % interval) and the §5.1
//! configuration summary built from robot rows.

use crate::rows::{self, RobotRow};
use anyhow::Result;
use serde::Serialize;
use snet_core::stats::Summary;
use std::path::Path;

/// Mean and 90 % interval of one measure.
#[derive(Serialize)]
pub(crate) struct Estimate {
    pub(crate) mean: f64,
    std_dev: f64,
    pub(crate) ci90_low: f64,
    pub(crate) ci90_high: f64,
}

#[derive(Serialize)]
pub(crate) struct ConfigSummary {
    pub(crate) config: String,
    pub(crate) runs: usize,
    pub(crate) successes: usize,
    pub(crate) time_s: Estimate,
    /// The physical limit of the robots' task ([`snet_sim::limit`]).
    pub(crate) limit_s: Option<Estimate>,
    /// Per robot and run `time / limit`.
    pub(crate) time_over_limit: Option<Estimate>,
    pub(crate) distance_m: Estimate,
    pub(crate) final_distance_m: Estimate,
    /// Where the robots' time went.
    pub(crate) split: Split,
}

/// The means of a configuration's time split ([`snet_sim::metrics::TimeSplit`]).
#[derive(Serialize)]
pub(crate) struct Split {
    pub(crate) moving_s: Estimate,
    pub(crate) turning_s: Estimate,
    pub(crate) waiting_s: Estimate,
    pub(crate) exploring_s: Estimate,
    pub(crate) idle_s: Estimate,
}

pub(crate) fn estimate(xs: &[f64]) -> Result<Estimate> {
    let s = Summary::of(xs)?;
    let (lo, hi) = if xs.len() >= 2 {
        let ci = s.confidence_interval(0.90)?;
        (ci.lower(), ci.upper())
    } else {
        (s.mean, s.mean)
    };
    // Fixed precision: the same runs give the same bytes.
    let r = |x: f64| (x * 1e6).round() / 1e6;
    Ok(Estimate {
        mean: r(s.mean),
        std_dev: r(s.std_dev()),
        ci90_low: r(lo),
        ci90_high: r(hi),
    })
}

/// The estimate of `xs` when every value is there (a limit: `None` where a task has none).
pub(crate) fn estimate_all(xs: &[Option<f64>]) -> Result<Option<Estimate>> {
    match xs.iter().copied().collect::<Option<Vec<f64>>>() {
        Some(v) if !v.is_empty() => Ok(Some(estimate(&v)?)),
        _ => Ok(None),
    }
}

/// Per configuration, the runs with seeds `1..=seeds` in the CSV at `csv`, summarised.
pub(crate) fn summarise(csv: &Path, configs: &[String], seeds: u64) -> Result<Vec<ConfigSummary>> {
    let all = rows::read_all::<RobotRow>(csv, seeds)?;
    let mut summaries = Vec::new();
    for c in configs {
        let rows = rows::of(&all, c);
        let col = |f: fn(&RobotRow) -> f64| -> Vec<f64> { rows.iter().map(f).collect() };
        summaries.push(ConfigSummary {
            config: c.clone(),
            runs: rows.len(),
            successes: rows.iter().filter(|r| r.success == 1).count(),
            time_s: estimate(&col(|r| r.time_s))?,
            limit_s: estimate_all(&rows.iter().map(|r| r.limit_s).collect::<Vec<_>>())?,
            time_over_limit: estimate_all(
                &rows.iter().map(|r| r.time_over_limit).collect::<Vec<_>>(),
            )?,
            distance_m: estimate(&col(|r| r.distance_m))?,
            final_distance_m: estimate(&col(|r| r.final_distance_m))?,
            split: Split {
                moving_s: estimate(&col(|r| r.moving_s))?,
                turning_s: estimate(&col(|r| r.turning_s))?,
                waiting_s: estimate(&col(|r| r.waiting_s))?,
                exploring_s: estimate(&col(|r| r.exploring_s))?,
                idle_s: estimate(&col(|r| r.idle_s))?,
            },
        });
    }
    Ok(summaries)
}
