//! `report.md` of `snet reproduce`: each chapter-5 claim of the thesis this build can test,
//! quoted, beside snet's numbers and figure, with a verdict (agrees / differs) computed from
//! the summaries and, where it differs, the reason found.

use crate::claim::Claim;
use crate::summaries::ConfigSummary;
use anyhow::{Context, Result};
use std::fmt::Write as _;
use std::path::Path;

/// How much of the §5.1 S-Net time is the radio (not a thesis claim: the thesis gives no
/// bandwidth): every cell of the §5.1 sweeps with its time split, and per swept field the
/// time and its waiting part at both ends.
fn time_split_section(sweeps: &[(String, crate::experiment::Concluded)]) -> String {
    let mut md = String::from("## How much of the §5.1 S-Net time is the radio

The thesis gives no radio bandwidth; snet ships 9600 bit/s and a period of 0.01 s. The S-Net robot (noise-free) against each and against the number of s-elements, one field at a time, with its time split into moving, turning, waiting for radio answers and exploring:

| field | value | runs | time s | moving s | turning s | waiting s | exploring s | successes |\n|---|---|---|---|---|---|---|---|---|\n");
    let mean = |c: &crate::experiment::CellSummary, m: &str| c.get(m).map_or(f64::NAN, |e| e.mean);
    for (folder, c) in sweeps {
        for cell in &c.cells {
            let Some((path, value)) = cell.values.last() else {
                continue;
            };
            let _ = writeln!(
                md,
                "| `{path}` | {value} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.0} |",
                cell.runs,
                mean(cell, "time_s"),
                mean(cell, "moving_s"),
                mean(cell, "turning_s"),
                mean(cell, "waiting_s"),
                mean(cell, "exploring_s"),
                mean(cell, "successes") * cell.runs as f64,
            );
        }
        let mut modes: Vec<&str> = c.cells.iter().map(|x| x.mode.as_str()).collect();
        modes.dedup();
        for mode in modes {
            let of: Vec<_> = c.cells.iter().filter(|x| x.mode == mode).collect();
            let (Some(a), Some(b)) = (of.first(), of.last()) else {
                continue;
            };
            let (Some((path, va)), Some((_, vb))) = (a.values.last(), b.values.last()) else {
                continue;
            };
            let _ = writeln!(
                md,
                "\n`{path}` {va} → {vb}: time {:.2} → {:.2} s, of which waiting {:.2} → {:.2} s; moving and turning change by {:+.2} s. Figure: [{folder}/{path}-time-split.png]({folder}/{path}-time-split.png)",
                mean(a, "time_s"),
                mean(b, "time_s"),
                mean(a, "waiting_s"),
                mean(b, "waiting_s"),
                (mean(b, "moving_s") + mean(b, "turning_s"))
                    - (mean(a, "moving_s") + mean(a, "turning_s"))
            );
        }
    }
    md
}

/// The chapter-3 figures (no chapter-5 claims: what the algorithms draw).
fn chapter3_section(c: &crate::chapter3::Chapter3) -> String {
    let mut md = format!(
        "\n## Chapter 3 figures\n\nPatterns (§3.2, figs 3.4–3.8): [chapter3-patterns.png](chapter3-patterns.png). Murray's Thomas parameters grow fastest at wavelength {:.2}; share of set bits per panel:\n\n",
        c.wavelength
    );
    for p in &c.patterns {
        let _ = writeln!(md, "- {}: {} sites, {:.3} set", p.name, p.sites, p.ones);
    }
    for g in &c.growth {
        let _ = writeln!(
            md,
            "- reaction–diffusion on the {}: {} steps of {:.5}, spread of u {:.2} (the 1 % start: 0.377)",
            g.layout, g.steps, g.dt, g.u_spread
        );
    }
    let _ = writeln!(
        md,
        "\nLevel-set paths (§3.3, figs 3.9–3.12): [chapter3-paths.png](chapter3-paths.png)\n"
    );
    for p in &c.paths {
        let _ = writeln!(
            md,
            "- `{}`: shortest path {:.2} m taking {:.2} s (straight line {:.2} m)",
            p.scenario, p.length_m, p.time_s, p.straight_m
        );
    }
    md
}

fn verdict(agrees: bool) -> &'static str {
    if agrees { "agrees" } else { "differs" }
}

/// The shipped experiment files' verdicts, each with the link to its own report.
fn experiments_section(experiments: &[(String, crate::experiment::Concluded)]) -> String {
    let mut md = String::from(
        "## Experiment files\n\nThe other files of `experiments/`, each run by the campaign engine as `snet campaign` runs it (its own report, figures and `claims.json` in its folder).\n\n",
    );
    for (folder, c) in experiments {
        let agree = c.claims.iter().filter(|c| c.agrees).count();
        let claims: Vec<String> = c
            .claims
            .iter()
            .map(|c| format!("{} ({})", c.section, verdict(c.agrees)))
            .collect();
        let _ = writeln!(
            md,
            "- {} ([{folder}/report.md]({folder}/report.md)): {agree} of {} claims agree: {}.",
            c.name,
            c.claims.len(),
            claims.join("; ")
        );
    }
    md.push('\n');
    md
}

/// The part `radio`: each claim of its experiment files with its numbers, so the report
/// says how much of each S-Net result depends on the ideal medium.
fn radio_medium_section(radio: &[(String, crate::experiment::Concluded)]) -> String {
    let mut md = String::from(
        "## The S-Net on the shared radio medium\n\nThe thesis's radio is ideal: every agent its own bandwidth, no collisions. These runs repeat the S-Net parts on IEEE 802.15.4's shared medium (CSMA/CA at 250 kbit/s, collisions within twice the range, the robot service's answers acknowledged and retried), with and without faults (`experiments/radio-*.toml`, `--only radio`).\n\n",
    );
    for (folder, c) in radio {
        let _ = writeln!(
            md,
            "### {} ([{folder}/report.md]({folder}/report.md))\n",
            c.name
        );
        for c in &c.claims {
            let _ = writeln!(
                md,
                "- **{}** ({}): {}.",
                c.section,
                verdict(c.agrees),
                c.numbers
            );
        }
        md.push('\n');
    }
    md
}

/// Everything `snet reproduce` measured.
pub struct Results<'a> {
    pub(crate) chapter3: Option<&'a crate::chapter3::Chapter3>,
    /// §5.1 (`experiments/thesis-5.1.toml` on the campaign engine): (folder, what it concluded).
    pub(crate) s51: &'a [(String, crate::experiment::Concluded)],
    /// The S-Net behaviours no thesis part runs ([`crate::limits`]).
    pub(crate) limits: &'a [ConfigSummary],
    /// The §5.1 sweeps (`experiments/thesis-5.1-sweeps.toml`): (folder, what it concluded).
    pub(crate) sweeps: &'a [(String, crate::experiment::Concluded)],
    /// §5.2 (`experiments/thesis-5.2.toml`): (folder, what it concluded).
    pub(crate) s52: &'a [(String, crate::experiment::Concluded)],
    pub(crate) s53: Option<&'a crate::thesis_5_3::Shuttle>,
    /// §5.3's stripes by both methods, per layout.
    pub(crate) stripes: &'a [crate::thesis_5_3_rd::StripeStat],
    /// The shipped experiment files: (folder, what each concluded).
    /// The part `radio`: the S-Net on the ideal and the shared medium.
    pub(crate) radio: &'a [(String, crate::experiment::Concluded)],
    pub(crate) experiments: &'a [(String, crate::experiment::Concluded)],
}

/// Writes `out/report.md`.
pub fn write(out: &Path, r: &Results<'_>, seeds: u64, quick: bool) -> Result<()> {
    let (chapter3, s51, sweeps, s52) = (r.chapter3, r.s51, r.sweeps, r.s52);
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# snet reproduce: the thesis's chapter-5 claims\n\nSeeds 1..={seeds} per point{}; numbers from `thesis-5.1/`, `thesis-5.1-sweeps/` and `thesis-5.2/` in this folder (the campaign engine's `runs.csv` and `summary.csv` per mode, `claims.json`). §5.3: `thesis-5.3-summary.json` and `thesis-5.3-tables.md`.\n",
        if quick {
            " (`--quick`: fewer points)"
        } else {
            ""
        }
    );
    // The thesis parts run as experiment files first, their figures linked into their folder.
    let mut claims: Vec<Claim> = s51
        .iter()
        .chain(sweeps)
        .chain(s52)
        .flat_map(|(folder, c)| {
            c.claims.iter().map(move |cl| Claim {
                figure: format!("{folder}/{}", cl.figure),
                ..cl.clone()
            })
        })
        .collect();
    if let Some(s53) = r.s53 {
        crate::report_5_3::claims(s53, &mut claims);
    }
    let agree = claims.iter().filter(|c| c.agrees).count();
    let _ = writeln!(md, "{agree} of {} claims agree.\n", claims.len());
    for c in &claims {
        md.push_str(&c.markdown());
    }
    md.push_str(&crate::report_limit::section(s51, r.limits, s52, r.s53));
    md.push_str(&crate::thesis_5_3_rd::section(r.stripes, r.s53));
    if !sweeps.is_empty() {
        md.push_str(&time_split_section(sweeps));
    }
    if let Some(c) = chapter3 {
        md.push_str(&chapter3_section(c));
    }
    if !r.radio.is_empty() {
        md.push_str(&radio_medium_section(r.radio));
    }
    if !r.experiments.is_empty() {
        md.push_str(&experiments_section(r.experiments));
    }
    let p = out.join("report.md");
    std::fs::write(&p, md).with_context(|| format!("{}: cannot write", p.display()))?;
    eprintln!(
        "wrote {} ({agree} of {} claims agree)",
        p.display(),
        claims.len()
    );
    Ok(())
}
