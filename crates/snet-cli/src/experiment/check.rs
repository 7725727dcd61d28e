//! The checks of an experiment file against its scenarios, before the first run: every name
//! it uses declared, every factor value valid in every mode, each error naming the field
//! (`claims[0].left.at`) and the reason.

use super::{At, Checked, Experiment, FactorSpec, Selection, Source, set};
use crate::campaign::{self, Factor, METRICS};
use snet_sim::registry::Registry;
use snet_sim::scenario::Scenario;

fn bad(field: impl std::fmt::Display, reason: impl std::fmt::Display) -> String {
    format!("{field}: {reason}")
}

pub(super) fn check(source: &Source<'_>, e: Experiment) -> Result<Checked, String> {
    if e.name.trim().is_empty() {
        return Err(bad("name", "is empty"));
    }
    if e.replications == 0 {
        return Err(bad("replications", "must be at least 1"));
    }
    if e.modes.is_empty() {
        return Err(bad("modes", "name at least one mode (a scenario file)"));
    }
    let registry = Registry::builtin();
    let shared = factors_of("factors", &e.factors, &[])?;
    let mut scenarios = Vec::new();
    let mut texts = Vec::new();
    let mut modes_factors: Vec<Vec<Factor>> = Vec::new();
    for (k, m) in e.modes.iter().enumerate() {
        let field = format!("modes[{k}]");
        if m.name.is_empty()
            || !m
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
            || m.name == "mode"
        {
            return Err(bad(
                format!("{field}.name"),
                format!(
                    "{:?}: use letters, digits, '-', '_' or '.' (a folder name), not \"mode\"",
                    m.name
                ),
            ));
        }
        if e.modes[..k].iter().any(|o| o.name == m.name) {
            return Err(bad(
                format!("{field}.name"),
                format!("{:?} is named twice", m.name),
            ));
        }
        let (p, text) = match source {
            Source::Files(dir) => {
                let p = dir.join(&m.scenario);
                let text = std::fs::read_to_string(&p).map_err(|x| {
                    bad(
                        format!("{field}.scenario"),
                        format!("{}: cannot read: {x}", p.display()),
                    )
                })?;
                (p, text)
            }
            Source::Shipped => {
                let text = crate::shipped::scenario(&m.scenario).ok_or_else(|| {
                    bad(
                        format!("{field}.scenario"),
                        format!(
                            "{}: not a shipped scenario (../scenarios/NAME)",
                            m.scenario.display()
                        ),
                    )
                })?;
                (m.scenario.clone(), text.to_string())
            }
        };
        let text = set::apply(&text, &m.set).map_err(|x| bad(format!("{field}.set"), x))?;
        let own = factors_of(&format!("{field}.factors"), &m.factors, &shared)?;
        let factors: Vec<Factor> = shared.iter().cloned().chain(own).collect();
        let base = Scenario::from_toml_with(&p.display().to_string(), &text, &registry)
            .map_err(|x| bad(format!("{field}.scenario"), x))?;
        texts.push(text);
        // Every value of every factor applies to this mode's scenario.
        for (j, f) in factors.iter().enumerate() {
            let place = if j < shared.len() {
                format!("factors[{j}]")
            } else {
                format!("{field}.factors[{}]", j - shared.len())
            };
            for &v in &f.values {
                base.with_number(&f.path, v, &registry).map_err(|i| {
                    bad(
                        &place,
                        format!(
                            "{} = {v} in mode {:?}: {}: {}",
                            f.path, m.name, i.field, i.reason
                        ),
                    )
                })?;
            }
        }
        scenarios.push(p);
        modes_factors.push(factors);
    }

    let metric = |field: String, m: &str| -> Result<(), String> {
        if METRICS.contains(&m) {
            Ok(())
        } else {
            Err(bad(
                field,
                format!("unknown metric {m:?} (metrics: {})", METRICS.join(", ")),
            ))
        }
    };
    let mode_index = |field: String, name: &str| -> Result<usize, String> {
        e.modes.iter().position(|m| m.name == name).ok_or_else(|| {
            let names: Vec<&str> = e.modes.iter().map(|m| m.name.as_str()).collect();
            bad(
                field,
                format!("unknown mode {name:?} (modes: {})", names.join(", ")),
            )
        })
    };
    // A factor of mode `k` by its path.
    let factor = |field: String, k: usize, path: &str| -> Result<&Factor, String> {
        let fs = &modes_factors[k];
        fs.iter().find(|f| f.path == path).ok_or_else(|| {
            let names: Vec<&str> = fs.iter().map(|f| f.path.as_str()).collect();
            bad(
                field,
                format!(
                    "{path:?} is not a factor of mode {:?} (its factors: {})",
                    e.modes[k].name,
                    names.join(", ")
                ),
            )
        })
    };
    for (k, f) in e.figures.iter().enumerate() {
        let field = format!("figures[{k}]");
        stem(&field, &f.name, e.figures[..k].iter().map(|o| &o.name))?;
        match (f.metric.is_empty(), f.metrics.is_empty()) {
            (false, true) => metric(format!("{field}.metric"), &f.metric)?,
            (true, false) => {
                for m in &f.metrics {
                    metric(format!("{field}.metrics"), m)?;
                }
            }
            _ => return Err(bad(&field, "give either metric or metrics")),
        }
        let drawn: Vec<usize> = if f.modes.is_empty() {
            (0..e.modes.len()).collect()
        } else {
            f.modes
                .iter()
                .map(|m| mode_index(format!("{field}.modes"), m))
                .collect::<Result<_, _>>()?
        };
        if !f.metrics.is_empty() && (drawn.len() != 1 || f.series != "mode") {
            return Err(bad(
                format!("{field}.metrics"),
                "a line per metric is of one mode (give modes = [one]) and no series",
            ));
        }
        for &m in &drawn {
            factor(format!("{field}.x"), m, &f.x)?;
            if f.series != "mode" {
                factor(format!("{field}.series"), m, &f.series)?;
                if f.series == f.x {
                    return Err(bad(format!("{field}.series"), "is the x factor"));
                }
            }
        }
    }
    let selection = |field: String, s: &Selection| -> Result<usize, String> {
        let k = mode_index(format!("{field}.mode"), &s.mode)?;
        for (path, at) in &s.at {
            let f = factor(format!("{field}.at"), k, path)?;
            match *at {
                At::Value(v) if !f.values.contains(&v) => {
                    return Err(bad(
                        format!("{field}.at"),
                        format!("{path} = {v} is not one of its values {:?}", f.values),
                    ));
                }
                At::Within { min, max } => {
                    if min.is_none() && max.is_none() {
                        return Err(bad(
                            format!("{field}.at"),
                            format!("{path}: give min or max"),
                        ));
                    }
                    if !f.values.iter().any(|&v| at.takes(v)) {
                        return Err(bad(
                            format!("{field}.at"),
                            format!(
                                "{} takes none of its values {:?}",
                                at.describe(path),
                                f.values
                            ),
                        ));
                    }
                }
                At::Value(_) => {}
            }
        }
        Ok(k)
    };
    for (k, c) in e.claims.iter().enumerate() {
        let field = format!("claims[{k}]");
        metric(format!("{field}.metric"), &c.metric)?;
        let left = selection(format!("{field}.left"), &c.left)?;
        if let Some(path) = &c.each {
            factor(format!("{field}.each"), left, path)?;
            if c.left.at.contains_key(path) {
                return Err(bad(
                    format!("{field}.each"),
                    format!("{path} is fixed by left.at: vary it or fix it, not both"),
                ));
            }
        }
        if !c.plus.is_finite() {
            return Err(bad(format!("{field}.plus"), "not finite"));
        }
        match (&c.right, c.value) {
            (Some(r), None) => {
                selection(format!("{field}.right"), r)?;
            }
            (None, Some(v)) if v.is_finite() => {}
            _ => {
                return Err(bad(
                    &field,
                    "give either right (a selection) or value (a number)",
                ));
            }
        }
        if !c.times.is_finite() {
            return Err(bad(format!("{field}.times"), "not finite"));
        }
        if let Some(f) = &c.figure
            && !e.figures.iter().any(|g| &g.name == f)
        {
            return Err(bad(format!("{field}.figure"), format!("no figure {f:?}")));
        }
    }
    for (k, t) in e.traces.iter().enumerate() {
        let field = format!("traces[{k}]");
        let before = e.figures.iter().map(|f| &f.name);
        stem(
            &field,
            &t.name,
            before.chain(e.traces[..k].iter().map(|o| &o.name)),
        )?;
        let m = selection(
            field.clone(),
            &Selection {
                mode: t.mode.clone(),
                at: t
                    .at
                    .iter()
                    .map(|(p, v)| (p.clone(), At::Value(*v)))
                    .collect(),
            },
        )?;
        if let Some(f) = modes_factors[m]
            .iter()
            .find(|f| !t.at.contains_key(&f.path))
        {
            return Err(bad(
                format!("{field}.at"),
                format!("give {} a value (a trace is one run)", f.path),
            ));
        }
        if t.replication >= e.replications {
            return Err(bad(
                format!("{field}.replication"),
                format!(
                    "{} is not below replications = {} (0-based)",
                    t.replication, e.replications
                ),
            ));
        }
    }
    for (k, t) in e.tables.iter().enumerate() {
        let field = format!("tables[{k}]");
        stem(&field, &t.name, e.tables[..k].iter().map(|o| &o.name))?;
        metric(format!("{field}.metric"), &t.metric)?;
        let m = mode_index(format!("{field}.mode"), &t.mode)?;
        factor(format!("{field}.rows"), m, &t.rows)?;
        factor(format!("{field}.columns"), m, &t.columns)?;
        if t.rows == t.columns {
            return Err(bad(format!("{field}.columns"), "is the rows' factor"));
        }
    }
    Ok(Checked {
        experiment: e,
        factors: modes_factors,
        scenarios,
        texts,
    })
}

/// `FIELD.name`: a file stem without folders that none of the names `before` has (figures
/// and traces share the output folder as `NAME.png` and `.svg`; tables write `NAME.csv`).
fn stem<'a>(
    field: &str,
    name: &str,
    mut before: impl Iterator<Item = &'a String>,
) -> Result<(), String> {
    if name.is_empty() || name.contains(['/', '\\']) {
        return Err(bad(format!("{field}.name"), "a file stem without folders"));
    }
    if before.any(|o| o == name) {
        return Err(bad(
            format!("{field}.name"),
            format!("{name:?} is named twice"),
        ));
    }
    Ok(())
}

/// The factors `specs` (at `field`), parsed: a list or a range each, finite values, no path
/// twice and none of `before`'s paths again.
fn factors_of(field: &str, specs: &[FactorSpec], before: &[Factor]) -> Result<Vec<Factor>, String> {
    let mut factors: Vec<Factor> = Vec::new();
    for (k, f) in specs.iter().enumerate() {
        let field = format!("{field}[{k}]");
        let factor = match (&f.range, f.values.is_empty()) {
            (Some(r), true) => campaign::parse_factor(&format!("{}={r}", f.path))
                .map_err(|x| bad(format!("{field}.range"), format!("{x:#}")))?,
            (None, false) => Factor {
                path: f.path.clone(),
                values: f.values.clone(),
            },
            _ => return Err(bad(&field, "give either values or range")),
        };
        if factor.values.iter().any(|v| !v.is_finite()) {
            return Err(bad(format!("{field}.values"), "not finite"));
        }
        if before.iter().chain(&factors).any(|g| g.path == factor.path) {
            return Err(bad(format!("{field}.path"), "is varied twice"));
        }
        factors.push(factor);
    }
    Ok(factors)
}
