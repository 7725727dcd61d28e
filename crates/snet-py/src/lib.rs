//! `snet._snet`: the native half of the Python package `snet` (the other half is
//! `python/snet/__init__.py`, which wraps these columns into NumPy arrays and DataFrames).
//!
//! | module | what |
//! |---|---|
//! | [`scenario`] | `Scenario` (from TOML, `with_number` on `--vary` paths, validation) and `Registry` (snet's behaviours and the Python controllers registered beside them) |
//! | [`errors`] | the exceptions: `ScenarioError`, `SimulationError` |
//! | [`controller`] | a Python controller run by the simulator's loop as a [`snet_sim::behaviour::Behaviour`] |
//! | [`simulation`] | `Simulation`: step, run, time, snapshot columns, metrics |
//! | [`sweep`] | `sweep`: a factorial campaign of [`snet_sim::campaign`], the rows as columns |
//!
//! Errors reach Python as `snet.ScenarioError` (a `ValueError` with `file`, `field` and
//! `reason`) and `snet.SimulationError` (a `RuntimeError`); an exception raised by a Python
//! controller is re-raised by the call that stepped it.

use pyo3::prelude::*;

pub mod controller;
pub mod errors;
pub mod scenario;
pub mod simulation;
pub mod sweep;

/// The golden trajectory digest of `scenario` ([`snet_sim::digest::golden`]): `(trace bytes,
/// digest)`, the pair the Rust determinism test and the browser page check.
#[pyfunction]
fn golden_digest(scenario: &scenario::Scenario) -> PyResult<(usize, u64)> {
    snet_sim::digest::golden(&scenario.inner).map_err(|e| errors::simulation_error(&e))
}

/// The module.
#[pymodule]
fn _snet(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ScenarioError", py.get_type::<errors::ScenarioError>())?;
    m.add("SimulationError", py.get_type::<errors::SimulationError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<scenario::Registry>()?;
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<controller::Observation>()?;
    m.add_class::<simulation::Simulation>()?;
    m.add_function(wrap_pyfunction!(golden_digest, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_columns, m)?)?;
    Ok(())
}
