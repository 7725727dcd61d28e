//! `snet.sweep`: a factorial campaign ([`snet_sim::campaign`]) run on a pool of `jobs`
//! threads, its rows returned as typed columns in run order — the rows and columns of
//! `snet sweep`'s `runs.csv` (key, the factors under their paths, the metrics), for the same
//! design. The Python half makes a pandas DataFrame of them through a pyarrow table.

use crate::errors::scenario_error;
use crate::scenario::{Registry, Scenario};
use crate::simulation::{build, take_failure};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use snet_sim::campaign::{Design, Factor, KEY_COLUMNS, METRICS, RunResult, metric_is_count};

/// One column: name, little-endian bytes, NumPy dtype.
type Column<'py> = (String, Bound<'py, PyBytes>, &'static str);

fn run_one(s: &snet_sim::scenario::Scenario, registry: &Registry) -> PyResult<RunResult> {
    let uses_python = s
        .robots
        .iter()
        .any(|r| registry.classes.contains_key(&r.behaviour));
    if uses_python {
        let (sim, shared) = Python::attach(|py| build(py, s, registry))?;
        let row = snet_sim::campaign::run(sim).map_err(|e| crate::errors::simulation_error(&e))?;
        take_failure(&shared)?;
        Ok(row)
    } else {
        let sim = snet_sim::sim::Simulation::with_registry(s, &registry.inner)
            .map_err(|e| crate::errors::simulation_error(&e))?;
        snet_sim::campaign::run(sim).map_err(|e| crate::errors::simulation_error(&e))
    }
}

/// Runs the full factorial of `factors` (`(path, values)`, the first slowest) × `seeds`
/// replications of `scenario` on `jobs` threads; returns `(name, bytes, dtype)` per column in
/// `runs.csv`'s order. Seeds: [`snet_sim::campaign::run_seed`] of `master_seed` (the
/// scenario's seed when `None`) and the replication, as `snet sweep`.
#[pyfunction]
#[pyo3(signature = (scenario, factors, seeds, jobs = 1, master_seed = None))]
pub fn sweep_columns<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    factors: Vec<(String, Vec<f64>)>,
    seeds: u64,
    jobs: usize,
    master_seed: Option<u64>,
) -> PyResult<Vec<Column<'py>>> {
    if seeds == 0 {
        return Err(PyValueError::new_err("seeds: at least 1"));
    }
    if jobs == 0 {
        return Err(PyValueError::new_err("jobs: at least 1"));
    }
    if let Some((path, _)) = factors.iter().find(|(_, v)| v.is_empty()) {
        return Err(PyValueError::new_err(format!("vary {path}: no values")));
    }
    let factors: Vec<Factor> = factors
        .into_iter()
        .map(|(path, values)| Factor { path, values })
        .collect();
    let design = Design::new(&scenario.inner, factors, seeds, master_seed)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let registry = scenario.registry.borrow(py).copy(py);
    let cells = design
        .cell_scenarios(&scenario.inner, &registry.inner)
        .map_err(|i| scenario_error(py, &scenario.file, &i.field, &i.reason))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| PyValueError::new_err(format!("jobs: cannot start the threads: {e}")))?;
    let keys: Vec<_> = (0..design.runs).map(|r| design.key(r)).collect();
    let rows: Vec<PyResult<RunResult>> = py.detach(|| {
        use rayon::prelude::*;
        pool.install(|| {
            keys.par_iter()
                .map(|k| {
                    let mut s = cells[k.cell as usize].clone();
                    s.seed = k.seed;
                    run_one(&s, &registry)
                })
                .collect()
        })
    });
    let rows: Vec<RunResult> = rows.into_iter().collect::<PyResult<_>>()?;
    let mut out: Vec<Column<'py>> = Vec::new();
    let of_keys = |f: fn(&snet_sim::campaign::RunKey) -> u64| -> Vec<u8> {
        keys.iter().flat_map(|k| f(k).to_le_bytes()).collect()
    };
    let key_values: [Vec<u8>; 4] = [
        of_keys(|k| k.run),
        of_keys(|k| k.cell),
        of_keys(|k| k.replication),
        of_keys(|k| k.seed),
    ];
    for (name, bytes) in KEY_COLUMNS.iter().zip(key_values) {
        out.push((name.to_string(), PyBytes::new(py, &bytes), "<u8"));
    }
    // Each cell's factor values, once per cell.
    let values: Vec<Vec<f64>> = (0..design.cells()).map(|c| design.cell_values(c)).collect();
    for (k, f) in design.factors.iter().enumerate() {
        let bytes: Vec<u8> = keys
            .iter()
            .flat_map(|key| values[key.cell as usize][k].to_le_bytes())
            .collect();
        out.push((f.column(), PyBytes::new(py, &bytes), "<f8"));
    }
    for (k, name) in METRICS.iter().enumerate() {
        let (bytes, dtype): (Vec<u8>, &'static str) = if metric_is_count(k) {
            let b = rows
                .iter()
                .flat_map(|r| (r.metric_at(k).unwrap_or(0.0) as i64).to_le_bytes())
                .collect();
            (b, "<i8")
        } else {
            let b = rows
                .iter()
                .flat_map(|r| r.metric_at(k).unwrap_or(f64::NAN).to_le_bytes())
                .collect();
            (b, "<f8")
        };
        out.push((name.to_string(), PyBytes::new(py, &bytes), dtype));
    }
    Ok(out)
}
