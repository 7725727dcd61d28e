//! The leaf of snet-cli: reading scenario files, writing to stdout and JSON files, progress on
//! stderr and the error type for bad input. Every other module may use it; it uses none.

use anyhow::{Context, Result};
use serde::Serialize;
use snet_sim::registry::Registry;
use snet_sim::scenario::Scenario;
use snet_sim::sim::Simulation;
use snet_sim::threads::Threads;
use std::path::Path;
use std::sync::OnceLock;

/// The threads every simulation of this process steps its S-Net layers on (`--threads`),
/// set once by `main` before the first run. Decision: the CLI's one process-wide setting
/// (beside plotters' font): it changes how fast a run goes, never what it writes, so the
/// parts that build simulations read it here instead of carrying it through every call.
static THREADS: OnceLock<Threads> = OnceLock::new();

/// Sets the threads of every later simulation (the first call wins).
pub fn set_threads(threads: Threads) {
    let _ = THREADS.set(threads);
}

/// The run of `s` with `registry`'s behaviours, on the process's threads: every part of
/// snet-cli builds its simulations here.
pub(crate) fn simulation_with(s: &Scenario, registry: &Registry) -> Result<Simulation> {
    simulation_reusing(s, registry, None)
}

/// [`simulation_with`], the reaction–diffusion stripes taken from `grown` when they were grown
/// from the same inputs ([`Simulation::with_registry_reusing`]: the same run, faster).
pub(crate) fn simulation_reusing(
    s: &Scenario,
    registry: &Registry,
    grown: Option<&snet_sim::rd_stripes::Grown>,
) -> Result<Simulation> {
    let mut sim = Simulation::with_registry_reusing(s, registry, grown)
        .with_context(|| format!("scenario {:?}", s.name))?;
    if let Some(t) = THREADS.get() {
        sim.set_threads(t);
    }
    Ok(sim)
}

/// [`simulation_with`] snet's own behaviours.
pub(crate) fn simulation(s: &Scenario) -> Result<Simulation> {
    simulation_with(s, &Registry::builtin())
}

/// An error in what the user gave (exit status 2).
#[derive(Debug)]
pub struct InputError(pub String);

impl std::fmt::Display for InputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for InputError {}

/// `e` marked as an error in what the user gave.
pub fn input(e: anyhow::Error) -> anyhow::Error {
    InputError(format!("{e:#}")).into()
}

/// Writes `text` to stdout (a closed pipe is an error `main` ends quietly on).
pub fn say(text: &str) -> Result<()> {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()?;
    Ok(())
}

/// The scenario file at `path`, validated.
pub(crate) fn load(path: &Path) -> Result<Scenario> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError(format!("{}: cannot read: {e}", path.display())))?;
    Ok(Scenario::from_toml(&path.display().to_string(), &text)?)
}

/// Writes `value` as pretty JSON with a final newline to `path` (fixed field order: the same
/// values give the same bytes).
pub(crate) fn write_json<T: Serialize + ?Sized>(path: &Path, value: &T) -> Result<()> {
    let body = serde_json::to_string_pretty(value)?;
    std::fs::write(path, body + "\n").with_context(|| format!("{}: cannot write", path.display()))
}

/// Progress of a batch of runs on stderr: a bar with the run under way and the time left when
/// stderr is a terminal, one `[k/total] run` line per run otherwise (logs, CI).
pub(crate) struct Progress {
    bar: Option<indicatif::ProgressBar>,
    total: u64,
}

impl Progress {
    pub(crate) fn new(total: u64) -> Self {
        use std::io::IsTerminal;
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = indicatif::ProgressBar::new(total);
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "{bar:30} {pos}/{len} runs, {per_sec}, {elapsed} elapsed, ~{eta} left: {msg}",
            ) {
                b.set_style(style);
            }
            b
        });
        Self { bar, total }
    }

    pub(crate) fn start(&self, k: u64, what: &str) {
        match &self.bar {
            Some(b) => b.set_message(what.to_string()),
            None => eprintln!("[{k}/{}] {what}", self.total),
        }
    }

    /// One more run done (or found done already).
    pub(crate) fn advance(&self) {
        if let Some(b) = &self.bar {
            b.inc(1);
        }
    }

    pub(crate) fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}
