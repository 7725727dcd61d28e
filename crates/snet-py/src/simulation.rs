//! A running simulation for Python: stepping, snapshots as columns, metrics as JSON text
//! (the Python half turns them into NumPy arrays and dicts).

use crate::controller::{PyController, Shared};
use crate::errors::simulation_error;
use crate::scenario::{Registry, Scenario};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use snet_sim::registry::ParamDefault;

/// Builds the run of `scenario` with `registry`'s behaviours, each robot whose behaviour is a
/// Python controller bound to a new instance of its class, `cls(params, robot)` (`params`:
/// the declaration's parameters, the scenario's values over the defaults).
pub(crate) fn build(
    py: Python<'_>,
    scenario: &snet_sim::scenario::Scenario,
    registry: &Registry,
) -> PyResult<(snet_sim::sim::Simulation, Shared)> {
    let mut sim = snet_sim::sim::Simulation::with_registry(scenario, &registry.inner)
        .map_err(|e| simulation_error(&e))?;
    let shared = Shared::default();
    let mut robot = 0;
    for spec in &scenario.robots {
        for _ in 0..spec.count {
            if let (Some(cls), Some(decl)) = (
                registry.classes.get(&spec.behaviour),
                registry.inner.get(&spec.behaviour),
            ) {
                let params = PyDict::new(py);
                for p in decl.params {
                    let default = match p.default {
                        ParamDefault::Value(v) => Some(v),
                        _ => None,
                    };
                    if let Some(v) = spec.params.get(p.name).copied().or(default) {
                        params.set_item(p.name, v)?;
                    }
                }
                let instance = cls.call1(py, (params, robot))?;
                sim.set_behaviour(
                    robot,
                    Box::new(PyController {
                        instance,
                        robot,
                        shared: shared.clone(),
                    }),
                )
                .map_err(|e| simulation_error(&e))?;
            }
            robot += 1;
        }
    }
    Ok((sim, shared))
}

/// The first error a Python controller raised since the last check, if any.
pub(crate) fn take_failure(shared: &Shared) -> PyResult<()> {
    match shared.failure.borrow_mut().take() {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// One simulation of a scenario (the §2.4 loop of snet-sim).
#[pyclass(module = "snet._snet", unsendable)]
pub struct Simulation {
    sim: snet_sim::sim::Simulation,
    shared: Shared,
    steps: u64,
}

/// `(bytes, dtype, shape)` of a column: the little-endian bytes of `values`.
fn column<'py, T: Copy, const N: usize>(
    py: Python<'py>,
    values: impl Iterator<Item = T>,
    bytes_of: fn(T) -> [u8; N],
    dtype: &str,
    shape: Vec<usize>,
) -> (Bound<'py, PyBytes>, String, Vec<usize>) {
    let mut out = Vec::with_capacity(shape.iter().product::<usize>() * N);
    for v in values {
        out.extend_from_slice(&bytes_of(v));
    }
    (PyBytes::new(py, &out), dtype.to_string(), shape)
}

/// [`column`] of reals (`<f8`; NaN where a value is missing).
fn reals<'py>(
    py: Python<'py>,
    values: impl Iterator<Item = f64>,
    shape: Vec<usize>,
) -> (Bound<'py, PyBytes>, String, Vec<usize>) {
    column(py, values, f64::to_le_bytes, "<f8", shape)
}

#[pymethods]
impl Simulation {
    /// The run of `scenario`; `threads`: the S-Net layers' thread count (0: every core; the
    /// results are the same bytes for any count).
    #[new]
    #[pyo3(signature = (scenario, threads = 1))]
    fn new(py: Python<'_>, scenario: &Scenario, threads: usize) -> PyResult<Self> {
        let registry = scenario.registry.borrow(py);
        let (mut sim, shared) = build(py, &scenario.inner, &registry)?;
        let threads = snet_sim::threads::Threads::new(threads)
            .map_err(|e| PyValueError::new_err(format!("threads: {e}")))?;
        sim.set_threads(&threads);
        Ok(Self {
            sim,
            shared,
            steps: 0,
        })
    }

    /// Advances up to `n` fixed steps (fewer once the run is over); returns the steps taken.
    #[pyo3(signature = (n = 1))]
    fn step(&mut self, n: u64) -> PyResult<u64> {
        let mut taken = 0;
        while taken < n && !self.sim.over() {
            self.sim.step().map_err(|e| simulation_error(&e))?;
            self.steps += 1;
            taken += 1;
            take_failure(&self.shared)?;
        }
        Ok(taken)
    }

    /// Steps until every robot is done or the time limit is reached.
    fn run(&mut self) -> PyResult<()> {
        self.step(u64::MAX).map(|_| ())
    }

    /// Simulated time, s.
    #[getter]
    fn time(&self) -> f64 {
        self.sim.time()
    }

    /// Steps taken.
    #[getter]
    fn steps(&self) -> u64 {
        self.steps
    }

    /// Whether the run is over (every robot done, or the time limit).
    #[getter]
    fn over(&self) -> bool {
        self.sim.over()
    }

    /// Decisions the Python controllers of this run have made.
    #[getter]
    fn python_decisions(&self) -> u64 {
        self.shared.decisions.get()
    }

    /// The snapshot of the current step as columns `name → (bytes, dtype, shape)`.
    fn snapshot_columns<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.sim.snapshot();
        let d = PyDict::new(py);
        let (n, m) = (s.robots.len(), s.selements.len());
        let pose = |p: &snet_sim::snapshot::PoseSnap| [p.x, p.y, p.heading];
        d.set_item("time", s.time)?;
        d.set_item("step", s.step)?;
        let robots = &s.robots;
        d.set_item(
            "robot_id",
            column(
                py,
                robots.iter().map(|r| r.id),
                u32::to_le_bytes,
                "<u4",
                vec![n],
            ),
        )?;
        d.set_item(
            "robot_pose",
            reals(py, robots.iter().flat_map(|r| pose(&r.pose)), vec![n, 3]),
        )?;
        d.set_item(
            "robot_estimate",
            reals(
                py,
                robots.iter().flat_map(|r| pose(&r.estimate)),
                vec![n, 3],
            ),
        )?;
        d.set_item(
            "robot_done",
            column(
                py,
                robots.iter().map(|r| u8::from(r.done)),
                u8::to_le_bytes,
                "|b1",
                vec![n],
            ),
        )?;
        d.set_item(
            "robot_behaviour",
            robots
                .iter()
                .map(|r| r.behaviour.clone())
                .collect::<Vec<_>>(),
        )?;
        let e = &s.selements;
        d.set_item(
            "selement_id",
            column(py, e.iter().map(|x| x.id), u32::to_le_bytes, "<u4", vec![m]),
        )?;
        d.set_item(
            "selement_position",
            reals(py, e.iter().flat_map(|x| x.position), vec![m, 2]),
        )?;
        d.set_item(
            "reading",
            reals(py, e.iter().map(|x| x.reading.unwrap_or(f64::NAN)), vec![m]),
        )?;
        d.set_item(
            "pattern",
            column(
                py,
                e.iter().map(|x| x.pattern.map_or(-1, i8::from)),
                i8::to_le_bytes,
                "|i1",
                vec![m],
            ),
        )?;
        d.set_item(
            "arrival",
            reals(py, e.iter().map(|x| x.arrival.unwrap_or(f64::NAN)), vec![m]),
        )?;
        d.set_item(
            "clique",
            column(
                py,
                e.iter().map(|x| x.clique.map_or(-1, i64::from)),
                i64::to_le_bytes,
                "<i8",
                vec![m],
            ),
        )?;
        d.set_item(
            "origin",
            column(
                py,
                e.iter().map(|x| u8::from(x.origin)),
                u8::to_le_bytes,
                "|b1",
                vec![m],
            ),
        )?;
        let k = s.sources.len();
        d.set_item(
            "source_position",
            reals(py, s.sources.iter().flat_map(|x| x.position), vec![k, 2]),
        )?;
        let o = s.obstacles.len();
        d.set_item(
            "obstacle",
            reals(
                py,
                s.obstacles
                    .iter()
                    .flat_map(|x| [x.center[0], x.center[1], x.edge]),
                vec![o, 3],
            ),
        )?;
        d.set_item("world", s.world)?;
        Ok(d)
    }

    /// Every robot's metrics (`snet run`'s `metrics.json` `robots`), as JSON text.
    fn metrics_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.sim.robot_metrics())
            .map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// The run's metrics (`metrics.json` `run`), as JSON text.
    fn run_metrics_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.sim.run_metrics())
            .map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// The run's row of a campaign (`runs.csv`'s metric columns), as JSON text.
    fn row_json(&self) -> PyResult<String> {
        serde_json::to_string(&snet_sim::campaign::RunResult::of(&self.sim))
            .map_err(|e| PyValueError::new_err(e.to_string()))
    }
}
