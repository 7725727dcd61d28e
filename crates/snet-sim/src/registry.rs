//! The behaviour registry: each robot behaviour is declared once — name, summary, parameters
//! (unit, default, valid range), requirements and constructor — and scenario validation,
//! [`crate::sim::Simulation`], `snet behaviours` and the schema docs all read that
//! declaration.
//!
//! The registry is open: a library user declares a [`BehaviourDecl`] for their own
//! [`Behaviour`] implementation, adds it with [`Registry::register`], and runs scenarios that
//! name it through [`crate::scenario::Scenario::from_toml_with`] and
//! [`crate::sim::Simulation::with_registry`] (see `crates/snet-sim/examples/custom_behaviour.rs`).

use crate::behaviour::Behaviour;
use crate::layers::{Layer, Section};
use crate::scenario::{RobotRules, RobotSpec, Scenario, ScenarioIssue};
use snet_core::field::SourceField;
use snet_core::ids::RobotId;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use thiserror::Error;

/// A parameter's default.
#[derive(Clone, Copy, Debug)]
pub enum ParamDefault {
    /// This value.
    Value(f64),
    /// Computed from the scenario (`text` says how, for help and docs).
    Derived {
        /// How, in words (e.g. "0.95·C of the strongest source").
        text: &'static str,
        /// The computation.
        of: fn(&Scenario) -> f64,
    },
    /// No default: the scenario must give it.
    Required,
}

/// One behaviour parameter.
#[derive(Clone, Copy, Debug)]
pub struct ParamDecl {
    /// Name in the scenario's `params` table.
    pub name: &'static str,
    /// Unit (`"m"`, `"s"`, `"1"` for a pure number, `"id"` for an integer ID).
    pub unit: &'static str,
    /// What it means.
    pub summary: &'static str,
    /// Its default.
    pub default: ParamDefault,
    /// Smallest valid value (inclusive).
    pub min: f64,
    /// Largest valid value (inclusive).
    pub max: f64,
    /// Only whole numbers are valid.
    pub integer: bool,
}

impl ParamDecl {
    /// A real parameter in `[min, max]` with a default.
    #[must_use]
    pub const fn real(
        name: &'static str,
        unit: &'static str,
        summary: &'static str,
        default: ParamDefault,
        min: f64,
        max: f64,
    ) -> Self {
        Self {
            name,
            unit,
            summary,
            default,
            min,
            max,
            integer: false,
        }
    }

    /// A whole-number parameter in `[min, max]` with a default (a count).
    #[must_use]
    pub const fn whole(
        name: &'static str,
        unit: &'static str,
        summary: &'static str,
        default: ParamDefault,
        min: f64,
        max: f64,
    ) -> Self {
        Self {
            integer: true,
            ..Self::real(name, unit, summary, default, min, max)
        }
    }

    /// Why `value` is invalid, if it is.
    #[must_use]
    pub fn check(&self, value: f64) -> Option<String> {
        if !value.is_finite() || value < self.min || value > self.max {
            return Some(format!(
                "{value} is outside the valid range [{}, {}] {}",
                self.min, self.max, self.unit
            ));
        }
        if self.integer && value.fract() != 0.0 {
            return Some(format!("{value} is not a whole number"));
        }
        None
    }

    fn default_text(&self) -> String {
        match self.default {
            ParamDefault::Value(v) => format!("{v}"),
            ParamDefault::Derived { text, .. } => text.to_string(),
            ParamDefault::Required => "required".to_string(),
        }
    }
}

/// What a behaviour needs of its scenario: the S-Net layers it uses, by name
/// ([`crate::layers`]: each layer names the sections it needs), the on-board `[home]` source,
/// and a minimum team.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Requirements {
    /// The S-Net layers its robots use.
    pub layers: &'static [Layer],
    /// A `[home]` section (the on-board Home sensors).
    pub home: bool,
    /// At least this many robots run the behaviour (0: no minimum).
    pub min_robots: u32,
}

impl Requirements {
    /// Nothing beyond a world and a robot.
    pub const NONE: Self = Self {
        layers: &[],
        home: false,
        min_robots: 0,
    };

    /// It uses `layer`.
    #[must_use]
    pub fn uses(&self, layer: Layer) -> bool {
        self.layers.contains(&layer)
    }

    /// The scenario sections it needs (its layers' and `[home]`).
    #[must_use]
    pub fn sections(&self) -> Vec<Section> {
        crate::layers::sections_of(self.layers, self.home)
    }
}

/// The parameters of one robot, every declared one resolved (given or default).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Params {
    values: BTreeMap<&'static str, f64>,
}

impl Params {
    /// The value of `name` (0 for a name the declaration lacks: validation rejects those).
    #[must_use]
    pub fn get(&self, name: &str) -> f64 {
        self.values.get(name).copied().unwrap_or(0.0)
    }
}

/// What a constructor gets: the scenario, the robot's spec, its resolved parameters and its
/// place in the team.
pub struct BuildContext<'a> {
    /// The whole scenario.
    pub scenario: &'a Scenario,
    /// The robot's spec.
    pub spec: &'a RobotSpec,
    /// Its parameters.
    pub params: &'a Params,
    /// The robot's ID (robots are numbered in spec order, copies consecutively).
    pub robot: RobotId,
    /// How many robots of the scenario run this behaviour (its team).
    pub team: usize,
    /// The scenario's source field.
    pub field: &'a SourceField,
}

/// The declaration of one behaviour.
#[derive(Clone, Copy, Debug)]
pub struct BehaviourDecl {
    /// Name used in scenarios (`robots[k].behaviour`).
    pub name: &'static str,
    /// One line: what it does and which thesis section it follows.
    pub summary: &'static str,
    /// Its parameters.
    pub params: &'static [ParamDecl],
    /// What it needs.
    pub requires: Requirements,
    /// What its task must visit, for the run's physical limit ([`crate::limit`]).
    pub task: crate::limit::Task,
    /// Builds one robot's behaviour.
    pub build: fn(&BuildContext<'_>) -> Box<dyn Behaviour>,
}

/// A registry that cannot take a declaration.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum RegistryError {
    /// A behaviour of that name is already registered.
    #[error("behaviour {0:?} is already registered")]
    Duplicate(String),
    /// The name is empty or not kebab-case ASCII.
    #[error("behaviour name {0:?} must be non-empty lowercase ASCII, digits and '-'")]
    BadName(String),
}

impl RobotRules for Registry {
    fn check(&self, s: &Scenario) -> Vec<ScenarioIssue> {
        Registry::check(self, s)
    }
}

/// The behaviours a build knows, by name.
#[derive(Clone, Debug, Default)]
pub struct Registry {
    decls: BTreeMap<&'static str, BehaviourDecl>,
}

impl Registry {
    /// No behaviours.
    #[must_use]
    pub fn empty() -> Self {
        Self::default()
    }

    /// Adds `decl`.
    pub fn register(&mut self, decl: BehaviourDecl) -> Result<(), RegistryError> {
        let ok = !decl.name.is_empty()
            && decl
                .name
                .bytes()
                .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-');
        if !ok {
            return Err(RegistryError::BadName(decl.name.to_string()));
        }
        if self.decls.contains_key(decl.name) {
            return Err(RegistryError::Duplicate(decl.name.to_string()));
        }
        self.decls.insert(decl.name, decl);
        Ok(())
    }

    /// The declaration of `name`.
    #[must_use]
    pub fn get(&self, name: &str) -> Option<&BehaviourDecl> {
        self.decls.get(name)
    }

    /// Every declaration, by name.
    pub fn iter(&self) -> impl Iterator<Item = &BehaviourDecl> {
        self.decls.values()
    }

    /// The known names, comma-separated (for error messages).
    #[must_use]
    pub fn names(&self) -> String {
        self.decls.keys().copied().collect::<Vec<_>>().join(", ")
    }

    /// Robot `k`'s parameters resolved against `decl`: given values, else defaults.
    /// (`Required` parameters that are missing resolve to 0; validation reports them.)
    #[must_use]
    pub fn resolve(decl: &BehaviourDecl, s: &Scenario, spec: &RobotSpec) -> Params {
        let values = decl
            .params
            .iter()
            .map(|p| {
                let v = spec.params.get(p.name).copied().unwrap_or(match p.default {
                    ParamDefault::Value(v) => v,
                    ParamDefault::Derived { of, .. } => of(s),
                    ParamDefault::Required => 0.0,
                });
                (p.name, v)
            })
            .collect();
        Params { values }
    }

    /// The problems of `s`'s robots against this registry: unknown behaviours, unknown,
    /// missing or out-of-range parameters, unmet requirements.
    #[must_use]
    pub fn check(&self, s: &Scenario) -> Vec<ScenarioIssue> {
        let mut issues = Vec::new();
        let mut push = |field: String, reason: String| issues.push(ScenarioIssue { field, reason });
        // Once per scenario, not per robot spec (a scale run lists 100 000 robots).
        let serves_path = s.robots.iter().any(|o| {
            self.get(&o.behaviour)
                .is_some_and(|d| d.requires.uses(Layer::Eikonal))
        });
        let teams = teams(s);
        for (k, r) in s.robots.iter().enumerate() {
            let f = |name: &str| format!("robots[{k}].{name}");
            let Some(decl) = self.get(&r.behaviour) else {
                push(
                    f("behaviour"),
                    format!(
                        "unknown behaviour {:?} (known: {})",
                        r.behaviour,
                        self.names()
                    ),
                );
                continue;
            };
            let need = decl.requires;
            for section in need.sections() {
                if !section.present(s) {
                    push(
                        f("behaviour"),
                        format!("{} needs a {} section", decl.name, section.name()),
                    );
                }
            }
            if need.uses(Layer::Service) && !need.uses(Layer::Eikonal) && serves_path {
                push(
                    f("behaviour"),
                    format!(
                        "{} needs the s-elements' readings, but in this run they serve the arrival time of [path]",
                        decl.name
                    ),
                );
            }
            let team = teams.get(r.behaviour.as_str()).copied().unwrap_or(0);
            if team < u64::from(need.min_robots) {
                push(
                    f("behaviour"),
                    format!(
                        "{} needs at least {} robots running it, the scenario has {team}",
                        decl.name, need.min_robots
                    ),
                );
            }
            for (name, value) in &r.params {
                let field = f(&format!("params.{name}"));
                match decl.params.iter().find(|p| p.name == name) {
                    None => {
                        let allowed: Vec<&str> = decl.params.iter().map(|p| p.name).collect();
                        push(
                            field,
                            format!(
                                "unknown parameter for behaviour {:?} (allowed: {})",
                                r.behaviour,
                                if allowed.is_empty() {
                                    "none".to_string()
                                } else {
                                    allowed.join(", ")
                                }
                            ),
                        );
                    }
                    Some(p) => {
                        if let Some(reason) = p.check(*value) {
                            push(field, reason);
                        }
                    }
                }
            }
            for p in decl.params {
                if matches!(p.default, ParamDefault::Required) && !r.params.contains_key(p.name) {
                    push(f(&format!("params.{}", p.name)), "is required".to_string());
                }
            }
        }
        issues
    }

    /// Help text: every behaviour with its summary, requirements and parameters (what
    /// `snet behaviours` prints, and the table in `scenarios/README.md`).
    #[must_use]
    pub fn help_markdown(&self) -> String {
        let mut out = String::new();
        for d in self.iter() {
            let _ = writeln!(out, "### `{}`\n\n{}\n", d.name, d.summary);
            let mut needs: Vec<String> = d
                .requires
                .sections()
                .into_iter()
                .map(|sec| match sec {
                    Section::Stripes => format!("`{}` (robots start at Home)", sec.name()),
                    _ => format!("`{}`", sec.name()),
                })
                .collect();
            if d.requires.min_robots > 1 {
                needs.push(format!("≥ {} robots", d.requires.min_robots));
            }
            if !d.requires.layers.is_empty() {
                let names: Vec<String> = d
                    .requires
                    .layers
                    .iter()
                    .map(|l| format!("`{}`", l.name()))
                    .collect();
                let _ = writeln!(out, "S-Net layers: {}.\n", names.join(", "));
            }
            if !needs.is_empty() {
                let _ = writeln!(out, "Needs: {}.\n", needs.join(", "));
            }
            if d.params.is_empty() {
                let _ = writeln!(out, "No parameters.\n");
                continue;
            }
            let _ = writeln!(
                out,
                "| parameter | unit | default | valid | meaning |\n|---|---|---|---|---|"
            );
            for p in d.params {
                let _ = writeln!(
                    out,
                    "| `{}` | {} | {} | [{}, {}]{} | {} |",
                    p.name,
                    p.unit,
                    p.default_text(),
                    number(p.min),
                    number(p.max),
                    if p.integer { ", whole" } else { "" },
                    p.summary
                );
            }
            out.push('\n');
        }
        out
    }
}

/// A bound as text: plain, or in exponent form from 10¹⁰ on.
fn number(x: f64) -> String {
    if x.abs() >= 1e10 {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// The robots running each behaviour (the sum of the specs' counts), by behaviour name.
#[must_use]
pub fn teams(s: &Scenario) -> BTreeMap<&str, u64> {
    let mut teams = BTreeMap::new();
    for o in &s.robots {
        *teams.entry(o.behaviour.as_str()).or_insert(0) += u64::from(o.count);
    }
    teams
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A team is the robots of one behaviour summed over the specs that name it: two specs
    /// of `surround-onboard` with counts 1 and 2 make the 3 it needs, one of count 2 does not.
    #[test]
    fn teams_sum_the_specs_of_each_behaviour() {
        let text = r#"
            version = 1
            name = "teams"
            time_limit = 10.0
            world = { min = [-5.0, -5.0], max = [5.0, 5.0] }
            sources = [{ position = [3.0, 2.0], intensity = 100.0 }]
            robots = [
                { start = [0.0, 0.0], behaviour = "surround-onboard", count = 2, spacing = 0.5 },
                { start = [0.0, 2.0], behaviour = "to-source-onboard" },
                { start = [0.0, -2.0], behaviour = "surround-onboard" },
            ]
        "#;
        let s: Scenario = toml::from_str(text).unwrap_or_else(|e| panic!("{e}"));
        let t = teams(&s);
        assert_eq!(t.get("surround-onboard"), Some(&3));
        assert_eq!(t.get("to-source-onboard"), Some(&1));
        let r = Registry::builtin();
        let short = |issues: &[ScenarioIssue]| {
            issues
                .iter()
                .any(|i| i.reason.contains("needs at least 3 robots"))
        };
        assert!(!short(&r.check(&s)), "{:?}", r.check(&s));
        let mut fewer = s.clone();
        fewer.robots.pop();
        assert!(short(&r.check(&fewer)), "{:?}", r.check(&fewer));
    }

    #[test]
    fn builtin_names_are_distinct_and_registered() {
        let r = Registry::builtin();
        assert_eq!(r.iter().count(), 11, "{}", r.names());
        let mut again = r.clone();
        let any = *r.iter().next().unwrap_or_else(|| panic!("empty"));
        assert_eq!(
            again.register(any),
            Err(RegistryError::Duplicate(any.name.to_string()))
        );
        let bad = BehaviourDecl {
            name: "Bad Name",
            ..any
        };
        assert!(matches!(
            again.register(bad),
            Err(RegistryError::BadName(_))
        ));
    }

    #[test]
    fn parameter_ranges_are_checked() {
        let p = ParamDecl {
            integer: true,
            ..ParamDecl::real("n", "1", "a count", ParamDefault::Value(1.0), 0.0, 10.0)
        };
        assert!(p.check(3.0).is_none());
        assert!(p.check(3.5).is_some());
        assert!(p.check(-1.0).is_some());
        assert!(p.check(f64::NAN).is_some());
        assert!(p.check(11.0).is_some());
    }

    /// A behaviour whose layers need a section the scenario lacks gets one named error per
    /// missing section, on `robots[k].behaviour`; the sections present, none.
    #[test]
    fn a_missing_layer_section_is_a_named_error() {
        let r = Registry::builtin();
        let mut checked = 0;
        for d in r.iter() {
            let sections = d.requires.sections();
            let mut s = Scenario::new("layers", [0.0, 0.0], [10.0, 10.0], 5.0);
            s.robots.push(RobotSpec::new([1.0, 1.0], d.name));
            let errors: Vec<String> = r
                .check(&s)
                .into_iter()
                .filter(|i| i.field == "robots[0].behaviour" && i.reason.contains(" section"))
                .map(|i| i.reason)
                .collect();
            let want: Vec<String> = sections
                .iter()
                .map(|sec| format!("{} needs a {} section", d.name, sec.name()))
                .collect();
            assert_eq!(errors, want, "{}", d.name);
            checked += usize::from(!want.is_empty());
        }
        // Every layer that needs a section is used by some built-in behaviour.
        for l in Layer::ALL {
            assert!(
                r.iter().any(|d| d.requires.uses(l)),
                "no behaviour uses {}",
                l.name()
            );
        }
        assert!(checked >= 6, "{checked}");
    }
}
