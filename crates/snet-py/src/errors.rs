//! The exceptions snet raises in Python, and their construction from snet-sim's errors.

use pyo3::prelude::*;

pyo3::create_exception!(
    _snet,
    ScenarioError,
    pyo3::exceptions::PyValueError,
    "A scenario that cannot be used: `file`, `field` and `reason` name the problem."
);
pyo3::create_exception!(
    _snet,
    SimulationError,
    pyo3::exceptions::PyRuntimeError,
    "A simulation that cannot be built or stepped."
);

/// A `ScenarioError` naming `file`, `field` and `reason` (its message: `file: field: reason`).
pub(crate) fn scenario_error(py: Python<'_>, file: &str, field: &str, reason: &str) -> PyErr {
    let message = if field.is_empty() {
        format!("{file}: {reason}")
    } else {
        format!("{file}: {field}: {reason}")
    };
    let err = ScenarioError::new_err(message);
    let value = err.value(py);
    for (k, v) in [("file", file), ("field", field), ("reason", reason)] {
        if let Err(e) = value.setattr(k, v) {
            return e;
        }
    }
    err
}

/// A `SimulationError` with the simulator's message.
pub(crate) fn simulation_error(e: &snet_sim::sim::SimError) -> PyErr {
    SimulationError::new_err(e.to_string())
}
