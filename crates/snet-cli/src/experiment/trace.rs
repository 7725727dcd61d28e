//! The trace figures of an experiment file (`[[traces]]`): one run of a mode at a cell and
//! replication, simulated again from its seed ([`snet_sim::campaign::run_seed`]) on the
//! cell's scenario as the campaign engine built it, drawn by [`crate::runner::trace_plot`].

use super::{Checked, TraceSpec};
use anyhow::{Context, Result};
use snet_sim::registry::Registry;
use snet_sim::scenario::Scenario;
use std::path::Path;

/// The scenario of `t`'s run: its mode's text, every factor at `t.at` (in the factors'
/// order, as [`snet_sim::campaign::Design::cell_scenarios`] sets them), the replication's seed.
pub(super) fn scenario(c: &Checked, t: &TraceSpec) -> Result<Scenario> {
    let k = c
        .experiment
        .modes
        .iter()
        .position(|m| m.name == t.mode)
        .with_context(|| format!("no mode {:?}", t.mode))?;
    let text = c.texts.get(k).with_context(|| {
        format!(
            "the scenario of mode {:?} is not in experiment.json (written by an older snet): run the campaign again",
            t.mode
        )
    })?;
    let registry = Registry::builtin();
    let file = c.scenarios[k].display().to_string();
    let mut s = Scenario::from_toml_with(&file, text, &registry)?;
    for f in &c.factors[k] {
        let v = *t
            .at
            .get(&f.path)
            .with_context(|| format!("no value of {}", f.path))?;
        s = s
            .with_number(&f.path, v, &registry)
            .map_err(|i| anyhow::anyhow!("{file}: {}: {}", i.field, i.reason))?;
    }
    s.seed = snet_sim::campaign::run_seed(c.experiment.master_seed, t.replication);
    Ok(s)
}

/// Draws `t` as `out/NAME.png` and `.svg`.
pub(super) fn draw(c: &Checked, t: &TraceSpec, out: &Path) -> Result<()> {
    let s = scenario(c, t)?;
    let title = t.title.clone().unwrap_or_else(|| {
        let mut w = t.mode.clone();
        for (p, v) in &t.at {
            w.push_str(&format!(", {p} = {v}"));
        }
        format!("{}: {w}, replication {}", c.experiment.name, t.replication)
    });
    crate::runner::trace_plot(&s, &title, &out.join(&t.name))
}
