//! Numeric scenario fields addressed by their TOML path (`radio.bandwidth`,
//! `robots[0].max_speed`, `robots[*].max_speed` for every robot, `selements.count`), for
//! sweeps over any field. A path must name an existing number of the scenario (integers stay
//! whole); coupled fields ([`COUPLED`]) follow the field they depend on; the changed scenario
//! is validated again.

use super::RobotRules;
use super::{Scenario, ScenarioIssue};

/// Fields that follow another: setting the first also sets the second (the s-elements'
/// broadcast range is the radio's range, §2.2).
pub const COUPLED: &[(&str, &str)] = &[("selements.broadcast_range", "radio.range")];

#[derive(Debug, PartialEq)]
enum Step<'a> {
    Key(&'a str),
    Index(usize),
    All,
}

fn parse(path: &str) -> Result<Vec<Step<'_>>, String> {
    let mut steps = Vec::new();
    for part in path.split('.') {
        let (key, rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if key.is_empty() || !key.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_') {
            return Err(format!("{part:?} is not a field name"));
        }
        steps.push(Step::Key(key));
        let mut rest = rest;
        while let Some(r) = rest.strip_prefix('[') {
            let Some(end) = r.find(']') else {
                return Err(format!("{part:?}: unclosed '['"));
            };
            let inner = &r[..end];
            steps.push(if inner == "*" {
                Step::All
            } else {
                Step::Index(
                    inner
                        .parse()
                        .map_err(|_| format!("{part:?}: {inner:?} is not an index"))?,
                )
            });
            rest = &r[end + 1..];
        }
        if !rest.is_empty() {
            return Err(format!("{part:?}: unexpected {rest:?}"));
        }
    }
    Ok(steps)
}

/// Sets the number(s) at `steps` under `v`; returns how many were set.
fn set_in(v: &mut toml::Value, steps: &[Step<'_>], x: f64) -> Result<usize, String> {
    let Some((first, rest)) = steps.split_first() else {
        return match v {
            toml::Value::Float(f) => {
                *f = x;
                Ok(1)
            }
            toml::Value::Integer(i) => {
                if x.fract() != 0.0 || !(-9.2e18..=9.2e18).contains(&x) {
                    return Err(format!(
                        "{x} is not a whole number (the field is an integer)"
                    ));
                }
                *i = x as i64;
                Ok(1)
            }
            other => Err(format!("is a {}, not a number", other.type_str())),
        };
    };
    match (first, v) {
        (Step::Key(k), toml::Value::Table(t)) => match t.get_mut(*k) {
            Some(child) => set_in(child, rest, x),
            None => Err(format!(
                "no field {k:?} here (the scenario does not set it, or it is misspelt)"
            )),
        },
        (Step::Index(i), toml::Value::Array(a)) => {
            let n = a.len();
            let child = a
                .get_mut(*i)
                .ok_or_else(|| format!("index {i} is out of range (the list has {n})"))?;
            set_in(child, rest, x)
        }
        (Step::All, toml::Value::Array(a)) => {
            let mut n = 0;
            for child in a.iter_mut() {
                n += set_in(child, rest, x)?;
            }
            Ok(n)
        }
        (Step::Key(k), other) => Err(format!("{k:?}: the value here is a {}", other.type_str())),
        (_, other) => Err(format!("an index on a {}, not a list", other.type_str())),
    }
}

impl Scenario {
    /// The scenario with the number at the TOML path `path` set to `value` (and its coupled
    /// fields), validated against `registry`; the error is `path: reason` (or the first
    /// validation problems). Absent optional sections cannot be addressed: the scenario must
    /// name the field (with its default value if need be).
    pub fn with_number(
        &self,
        path: &str,
        value: f64,
        registry: &dyn RobotRules,
    ) -> Result<Scenario, ScenarioIssue> {
        let issue = |reason: String| ScenarioIssue {
            field: path.to_string(),
            reason,
        };
        if !value.is_finite() {
            return Err(issue(format!("{value} is not a finite number")));
        }
        let mut v = toml::Value::try_from(self).map_err(|e| issue(e.to_string()))?;
        let mut targets = vec![path.to_string()];
        targets.extend(
            COUPLED
                .iter()
                .filter(|(a, _)| *a == path)
                .map(|(_, b)| (*b).to_string()),
        );
        for p in &targets {
            let steps = parse(p).map_err(issue)?;
            if set_in(&mut v, &steps, value).map_err(issue)? == 0 {
                return Err(issue("names no number (an empty list)".to_string()));
            }
        }
        let s: Scenario = v
            .try_into()
            .map_err(|e: toml::de::Error| issue(e.to_string()))?;
        let problems = s.validate_with(registry);
        if let Some(first) = problems.first() {
            return Err(issue(format!(
                "{value} makes the scenario invalid: {}: {}",
                first.field, first.reason
            )));
        }
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn demo() -> Scenario {
        let text = r#"
            version = 1
            name = "f"
            time_limit = 10.0
            world = { min = [-2.0, -2.0], max = [8.0, 6.0] }
            sources = [{ position = [3.0, 2.0], intensity = 100.0 }]
            selements = { count = 100, broadcast_range = 2.0 }
            robots = [
                { start = [0.0, 0.0], behaviour = "to-source-onboard" },
                { start = [1.0, 0.0], behaviour = "to-source-onboard" },
            ]
        "#;
        Scenario::from_toml("f.toml", text).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn any_numeric_field_by_path() {
        let r = crate::registry::Registry::builtin();
        let s = demo();
        let t = s
            .with_number("radio.bandwidth", 1200.0, &r)
            .unwrap_or_else(|e| panic!("{e:?}"));
        assert_eq!(t.radio.bandwidth, 1200.0);
        let t = s
            .with_number("robots[1].max_speed", 2.5, &r)
            .unwrap_or_else(|e| panic!("{e:?}"));
        assert_eq!((t.robots[0].max_speed, t.robots[1].max_speed), (1.0, 2.5));
        let t = s
            .with_number("robots[*].max_speed", 0.5, &r)
            .unwrap_or_else(|e| panic!("{e:?}"));
        assert!(t.robots.iter().all(|x| x.max_speed == 0.5));
        let t = s
            .with_number("selements.count", 250.0, &r)
            .unwrap_or_else(|e| panic!("{e:?}"));
        assert_eq!(t.selements.as_ref().and_then(|e| e.count), Some(250));
        let t = s
            .with_number("sources[0].position[1]", 3.0, &r)
            .unwrap_or_else(|e| panic!("{e:?}"));
        assert_eq!(t.sources[0].position, [3.0, 3.0]);
        // Coupled: the broadcast range also sets the radio range.
        let t = s
            .with_number("selements.broadcast_range", 1.5, &r)
            .unwrap_or_else(|e| panic!("{e:?}"));
        assert_eq!(
            (
                t.selements.as_ref().map(|e| e.broadcast_range),
                t.radio.range
            ),
            (Some(1.5), 1.5)
        );
    }

    #[test]
    fn bad_paths_and_values_are_named_errors() {
        let r = crate::registry::Registry::builtin();
        let s = demo();
        for (path, value, needle) in [
            ("radio.bandwith", 1.0, "no field \"bandwith\""),
            ("selements.count", 2.5, "not a whole number"),
            ("robots[7].max_speed", 1.0, "out of range"),
            ("name", 1.0, "not a number"),
            ("radio.loss", 1.5, "makes the scenario invalid: radio.loss"),
            ("robots[0", 1.0, "unclosed"),
            ("radio.range", f64::NAN, "not a finite number"),
        ] {
            let e = s
                .with_number(path, value, &r)
                .err()
                .unwrap_or_else(|| panic!("{path} accepted"));
            assert_eq!(e.field, path);
            assert!(e.reason.contains(needle), "{path}: {}", e.reason);
        }
    }
}
