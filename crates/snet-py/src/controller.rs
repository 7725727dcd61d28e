//! A controller written in Python, run by the simulator's loop like snet's own behaviours.
//!
//! Each decision calls the instance's `decide(observation)` with an [`Observation`] (the
//! robot's pose estimate, its four on-board readings `[+x, +y, −x, −y]`, the home sensors
//! where the world has a home, the time) and reads back a sequence of primitive names (§2.1):
//! `go-forward`, `go-backward`, `stop-go`, `turn-ccw`, `turn-cw`, `stop-turn`, at most four,
//! applied in order; the name `done` ends the task (the robot stops, its metrics are final).
//! An exception in `decide`, or an answer that is not such a sequence, stops the robot and is
//! raised by the call that stepped the simulation.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use snet_sim::behaviour::{Behaviour, Decision, Observation as SimObservation, Primitives, Senses};
use snet_sim::world::{Primitive, TurnDirection};
use std::cell::{Cell, RefCell};
use std::rc::Rc;

/// What a Python controller sees at a decision.
#[pyclass(module = "snet._snet", frozen, get_all)]
pub struct Observation {
    /// Pose estimate x, m (world frame).
    pub x: f64,
    /// Pose estimate y, m.
    pub y: f64,
    /// Estimated heading, rad, in (−π, π].
    pub heading: f64,
    /// The four on-board readings `[+x, +y, −x, −y]`.
    pub onboard: (f64, f64, f64, f64),
    /// The four home-sensor readings, same placement, where the world has a home.
    pub home: Option<(f64, f64, f64, f64)>,
    /// Distance of the sensors from the robot's centre, m.
    pub sensor_offset: f64,
    /// Simulated time, s.
    pub time: f64,
    /// The robot's index (spec order, copies consecutively).
    pub robot: usize,
}

#[pymethods]
impl Observation {
    fn __repr__(&self) -> String {
        format!(
            "Observation(robot={}, time={}, x={:.4}, y={:.4}, heading={:.4}, onboard={:?})",
            self.robot, self.time, self.x, self.y, self.heading, self.onboard
        )
    }
}

/// The first error a run's Python controllers raised, and the decisions they made: shared by
/// a simulation's controllers and read by whoever steps it.
#[derive(Clone, Default)]
pub(crate) struct Shared {
    pub(crate) failure: Rc<RefCell<Option<PyErr>>>,
    pub(crate) decisions: Rc<Cell<u64>>,
}

/// The stand-in of a Python controller until the simulation binds the instance: stands still.
pub(crate) struct Unbound;

impl Behaviour for Unbound {
    fn decide(&mut self, _obs: &SimObservation, _senses: &mut dyn Senses) -> Decision {
        Decision::stop(false)
    }
}

/// One robot's Python controller instance.
pub(crate) struct PyController {
    pub(crate) instance: Py<PyAny>,
    pub(crate) robot: usize,
    pub(crate) shared: Shared,
}

/// The primitive named `name`; `None` for `done`.
fn primitive(name: &str) -> PyResult<Option<Primitive>> {
    Ok(Some(match name {
        "go-forward" => Primitive::GoForward,
        "go-backward" => Primitive::GoBackward,
        "stop-go" => Primitive::StopGo,
        "turn-ccw" => Primitive::Turn(TurnDirection::CounterClockwise),
        "turn-cw" => Primitive::Turn(TurnDirection::Clockwise),
        "stop-turn" => Primitive::StopTurn,
        "done" => return Ok(None),
        other => {
            return Err(PyValueError::new_err(format!(
                "decide() returned {other:?}: not one of go-forward, go-backward, stop-go, \
                 turn-ccw, turn-cw, stop-turn, done"
            )));
        }
    }))
}

impl PyController {
    fn call(&self, py: Python<'_>, obs: &SimObservation) -> PyResult<Decision> {
        let four = |a: [f64; 4]| (a[0], a[1], a[2], a[3]);
        let o = Observation {
            x: obs.position.x,
            y: obs.position.y,
            heading: obs.heading(),
            onboard: four(obs.onboard),
            home: obs.home.map(four),
            sensor_offset: obs.sensor_offset,
            time: obs.time,
            robot: self.robot,
        };
        let answer = self.instance.call_method1(py, "decide", (o,))?;
        let answer = answer.bind(py);
        if answer.is_instance_of::<pyo3::types::PyString>() {
            return Err(PyValueError::new_err(
                "decide() must return a sequence of primitive names, not one string",
            ));
        }
        let names: Vec<String> = answer.extract().map_err(|_| {
            PyValueError::new_err("decide() must return a sequence of primitive names")
        })?;
        let mut list = Vec::with_capacity(names.len());
        let mut done = false;
        for n in &names {
            match primitive(n)? {
                Some(p) => list.push(p),
                None => done = true,
            }
        }
        if done {
            return Ok(Decision::stop(true));
        }
        let primitives = Primitives::from_slice(&list).ok_or_else(|| {
            PyValueError::new_err(format!(
                "decide() returned {} primitives; at most {}",
                list.len(),
                Primitives::CAPACITY
            ))
        })?;
        Ok(Decision {
            primitives,
            done: false,
        })
    }
}

impl Behaviour for PyController {
    fn decide(&mut self, obs: &SimObservation, _senses: &mut dyn Senses) -> Decision {
        if self.shared.failure.borrow().is_some() {
            return Decision::stop(false);
        }
        self.shared.decisions.set(self.shared.decisions.get() + 1);
        Python::attach(|py| {
            self.call(py, obs).unwrap_or_else(|e| {
                *self.shared.failure.borrow_mut() = Some(e);
                Decision::stop(false)
            })
        })
    }

    fn task(&self) -> String {
        "python".to_string()
    }
}
