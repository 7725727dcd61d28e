//! Scenarios and the registry they validate against, for Python.
//!
//! A Python controller is declared once, like a Rust behaviour ([`BehaviourDecl`]): name,
//! summary, parameters with units, defaults and ranges, and its task (for the physical
//! limit). Validation, `snet behaviours`-style help and the simulation read that one
//! declaration; the class itself is kept beside it and instantiated per robot by
//! [`crate::simulation::Simulation`].

use crate::errors::scenario_error;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use snet_sim::limit::{Target, Task};
use snet_sim::registry::{BehaviourDecl, ParamDecl, ParamDefault, Requirements};
use snet_sim::scenario::{ScenarioError as SimScenarioError, ScenarioIssue};
use std::collections::BTreeMap;

/// snet's behaviours and the Python controllers registered beside them.
#[pyclass(module = "snet._snet")]
pub struct Registry {
    pub(crate) inner: snet_sim::registry::Registry,
    /// The Python class of each registered controller, by behaviour name.
    pub(crate) classes: BTreeMap<String, Py<PyAny>>,
}

impl Registry {
    /// A copy for threads that run without the interpreter lock.
    pub(crate) fn copy(&self, py: Python<'_>) -> Self {
        Self {
            inner: self.inner.clone(),
            classes: self
                .classes
                .iter()
                .map(|(k, v)| (k.clone(), v.clone_ref(py)))
                .collect(),
        }
    }
}

/// A registered controller's constructor in the registry: a placeholder that stands still;
/// the simulation replaces it by an instance of the Python class before the first step.
fn placeholder(
    _c: &snet_sim::registry::BuildContext<'_>,
) -> Box<dyn snet_sim::behaviour::Behaviour> {
    Box::new(crate::controller::Unbound)
}

fn leak(s: String) -> &'static str {
    // Declarations are `&'static` (the registry is a table of constants); a registered
    // controller lives as long as the process, like a class in a module.
    Box::leak(s.into_boxed_str())
}

#[pymethods]
impl Registry {
    /// snet's own behaviours.
    #[new]
    fn new() -> Self {
        Self {
            inner: snet_sim::registry::Registry::builtin(),
            classes: BTreeMap::new(),
        }
    }

    /// Registers controller class `cls` as behaviour `name`: `params` are `(name, default,
    /// min, max, unit, summary)`, `task` one of `open`, `reach-source`, `reach-hottest`,
    /// `final-place` (what the physical limit measures).
    #[pyo3(signature = (name, summary, params, task, cls))]
    fn register(
        &mut self,
        name: String,
        summary: String,
        params: Vec<(String, f64, f64, f64, String, String)>,
        task: &str,
        cls: Py<PyAny>,
    ) -> PyResult<()> {
        let task = match task {
            "open" => Task::Open,
            "reach-source" => Task::Reach(Target::Source),
            "reach-hottest" => Task::Reach(Target::HottestSElement),
            "final-place" => Task::FinalPlace,
            other => {
                return Err(PyValueError::new_err(format!(
                    "{name}: TASK {other:?} is not one of open, reach-source, reach-hottest, final-place"
                )));
            }
        };
        for (p, default, min, max, _, _) in &params {
            if !(min <= default && default <= max) {
                return Err(PyValueError::new_err(format!(
                    "{name}: parameter {p}: the default {default} is outside [{min}, {max}]"
                )));
            }
        }
        if self.inner.get(&name).is_some() {
            return Err(PyValueError::new_err(format!(
                "behaviour {name:?} is already registered"
            )));
        }
        let params: Vec<ParamDecl> = params
            .into_iter()
            .map(|(p, default, min, max, unit, summary)| {
                ParamDecl::real(
                    leak(p),
                    leak(unit),
                    leak(summary),
                    ParamDefault::Value(default),
                    min,
                    max,
                )
            })
            .collect();
        let decl = BehaviourDecl {
            name: leak(name.clone()),
            summary: leak(summary),
            params: Box::leak(params.into_boxed_slice()),
            requires: Requirements::NONE,
            task,
            build: placeholder,
        };
        self.inner
            .register(decl)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        self.classes.insert(name, cls);
        Ok(())
    }

    /// Every behaviour's name, snet's and the registered ones, sorted.
    fn names(&self) -> Vec<String> {
        self.inner.iter().map(|d| d.name.to_string()).collect()
    }

    /// The names of the controllers registered from Python.
    fn python_names(&self) -> Vec<String> {
        self.classes.keys().cloned().collect()
    }

    /// One behaviour's summary and parameters (name, unit, summary, default, min, max), or
    /// `None` for a name it does not know.
    #[allow(clippy::type_complexity)]
    fn describe(
        &self,
        name: &str,
    ) -> Option<(String, Vec<(String, String, String, Option<f64>, f64, f64)>)> {
        let d = self.inner.get(name)?;
        let params = d
            .params
            .iter()
            .map(|p| {
                let default = match p.default {
                    ParamDefault::Value(v) => Some(v),
                    _ => None,
                };
                (
                    p.name.to_string(),
                    p.unit.to_string(),
                    p.summary.to_string(),
                    default,
                    p.min,
                    p.max,
                )
            })
            .collect();
        Some((d.summary.to_string(), params))
    }
}

/// A validated scenario and the registry it was validated against.
#[pyclass(module = "snet._snet", frozen)]
pub struct Scenario {
    pub(crate) inner: snet_sim::scenario::Scenario,
    /// The file it came from (or the label given for text).
    pub(crate) file: String,
    pub(crate) registry: Py<Registry>,
}

fn issue_error(py: Python<'_>, file: &str, i: &ScenarioIssue) -> PyErr {
    scenario_error(py, file, &i.field, &i.reason)
}

#[pymethods]
impl Scenario {
    /// Parses and validates scenario text (`file` labels it in errors).
    #[staticmethod]
    #[pyo3(signature = (text, file, registry))]
    fn from_toml(py: Python<'_>, text: &str, file: &str, registry: Py<Registry>) -> PyResult<Self> {
        let parsed = {
            let reg = registry.borrow(py);
            snet_sim::scenario::Scenario::from_toml_with(file, text, &reg.inner)
        };
        match parsed {
            Ok(inner) => Ok(Self {
                inner,
                file: file.to_string(),
                registry,
            }),
            Err(SimScenarioError::Parse { file, message }) => {
                Err(scenario_error(py, &file, "", &message))
            }
            Err(SimScenarioError::Invalid { file, issues }) => Err(match issues.first() {
                Some(i) => issue_error(py, &file, i),
                None => scenario_error(py, &file, "", "invalid"),
            }),
            Err(e) => Err(scenario_error(py, file, "", &e.to_string())),
        }
    }

    /// The scenario with the number at `path` (a `snet sweep --vary` path, e.g.
    /// `robots[0].max_speed`) set to `value`, validated.
    fn with_number(&self, py: Python<'_>, path: &str, value: f64) -> PyResult<Self> {
        let reg = self.registry.borrow(py);
        let inner = self
            .inner
            .with_number(path, value, &reg.inner)
            .map_err(|i| issue_error(py, &self.file, &i))?;
        Ok(Self {
            inner,
            file: self.file.clone(),
            registry: self.registry.clone_ref(py),
        })
    }

    /// The scenario with seed `seed`.
    fn with_seed(&self, py: Python<'_>, seed: u64) -> Self {
        let mut inner = self.inner.clone();
        inner.seed = seed;
        Self {
            inner,
            file: self.file.clone(),
            registry: self.registry.clone_ref(py),
        }
    }

    /// Validates again against the registry; raises `ScenarioError` for the first problem
    /// (every problem is in its message).
    fn validate(&self, py: Python<'_>) -> PyResult<()> {
        let reg = self.registry.borrow(py);
        let issues = self.inner.validate_with(&reg.inner);
        match issues.first() {
            None => Ok(()),
            Some(first) => {
                let all: Vec<String> = issues
                    .iter()
                    .map(|i| format!("{}: {}: {}", self.file, i.field, i.reason))
                    .collect();
                let err = issue_error(py, &self.file, first);
                err.value(py).setattr("issues", all)?;
                Err(err)
            }
        }
    }

    /// The canonical TOML text.
    fn to_toml(&self) -> PyResult<String> {
        self.inner
            .to_toml()
            .map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// The scenario's seed.
    #[getter]
    fn seed(&self) -> u64 {
        self.inner.seed
    }

    /// The file it came from.
    #[getter]
    fn file(&self) -> String {
        self.file.clone()
    }

    /// Robots, copies included.
    #[getter]
    fn robot_count(&self) -> u64 {
        self.inner.robots.iter().map(|r| u64::from(r.count)).sum()
    }

    fn __repr__(&self) -> String {
        format!("Scenario({:?}, file={:?})", self.inner.name, self.file)
    }
}
