//! §5.3's stripes both ways in `snet reproduce`: the analytic stripes (§3.2 option (b)) and
//! the stripes grown by reaction–diffusion over the radio (option (a),
//! [`snet_sim::rd_stripes`]) on the §5.3 layouts of seeds 1…`seeds`.
//!
//! Output: `thesis-5.3-rd-stripes.{png,svg}` (seed 1: the analytic bits, the grown bits, and
//! where they differ, with the Home → hottest line) and `thesis-5.3-rd-stripes.json` (per
//! seed and method: the share of the s-elements near the line that are white, the complete
//! stripes' widths, the agreement with the analytic bits, and the periods, messages, bits and
//! energy of the flood and the growth).

use crate::plots::maps::{MapPanel, maps};
use anyhow::{Context, Result};
use plotters::style::{BLACK, RGBColor};
use serde::Serialize;
use snet_core::rd::patterns::Pattern;
use snet_sim::rd_stripes::{line_share, stripe_widths};
use snet_sim::scenario::{Scenario, StripeMethod};
use snet_sim::sim::Simulation;
use std::path::Path;

/// One layout's stripes by one method.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct StripeStat {
    pub(crate) seed: u64,
    pub(crate) method: &'static str,
    /// Share of the s-elements within 1 m of the Home → hottest segment that are white.
    pub(crate) line_white: f64,
    /// The complete stripes' widths across the line, m (white or black).
    pub(crate) widths_m: Vec<f64>,
    /// Every complete stripe is within 1 m of the scenario's width and the line is ≥ 90 %
    /// white (the bar).
    pub(crate) meets_bar: bool,
    /// Share of the s-elements whose bit equals the analytic one.
    pub(crate) agreement: f64,
    /// Radio periods of the flood of extremes, and of the growth (0 for `analytic`).
    pub(crate) flood_periods: u64,
    pub(crate) growth_periods: u64,
    /// Messages, bits and energy of the flood and the growth together.
    pub(crate) messages: u64,
    pub(crate) bits: u64,
    pub(crate) energy_j: f64,
}

/// The stripes of `base` at `seed` made by `method`, and the simulation that made them.
fn stripes_of(
    base: &Scenario,
    seed: u64,
    method: StripeMethod,
) -> Result<(StripeStat, Simulation)> {
    let mut s = base.clone();
    s.seed = seed;
    s.robots[0].count = 1;
    let st = s
        .stripes
        .as_mut()
        .context("§5.3 scenario without [stripes]")?;
    st.method = method;
    let width = st.width;
    let sim = crate::io::simulation(&s).with_context(|| format!("§5.3 stripes, seed {seed}"))?;
    let (Some(p), Some(view)) = (sim.stripes(), sim.snet_view()) else {
        anyhow::bail!("§5.3 stripes, seed {seed}: the flood found no Home");
    };
    let analytic = snet_sim::stripes::StripePattern::stripes(p.home_at, p.hottest_at, p.width);
    let agree = view
        .positions
        .iter()
        .filter(|(id, q)| p.bits.get(id).copied() == Some(analytic.bit(q)))
        .count() as f64
        / view.positions.len().max(1) as f64;
    let line_white = line_share(&view.positions, &p.bits, p.home_at, p.hottest_at, 1.0);
    let widths = stripe_widths(&view.positions, &p.bits, p.home_at, p.hottest_at, 0.25);
    let mut radio = p.flood.0;
    if let Some(g) = &p.grown {
        radio.add(&g.radio);
    }
    let stat = StripeStat {
        seed,
        method: if method == StripeMethod::Rd {
            "rd"
        } else {
            "analytic"
        },
        line_white: crate::rows::r4(line_white),
        meets_bar: line_white >= 0.9
            && widths.len() >= 2
            && widths.iter().all(|(_, w)| (w - width).abs() <= 1.0),
        widths_m: widths.iter().map(|(_, w)| *w).collect(),
        agreement: crate::rows::r4(agree),
        flood_periods: p.flood.1,
        growth_periods: p.grown.as_ref().map_or(0, |g| g.periods),
        messages: radio.sent,
        bits: radio.bits,
        energy_j: crate::rows::r4(radio.energy),
    };
    Ok((stat, sim))
}

fn panel(title: String, sim: &Simulation, colour: impl Fn(bool, bool) -> RGBColor) -> MapPanel {
    let (mut dots, mut lines) = (Vec::new(), Vec::new());
    let (mut min, mut max) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    if let (Some(p), Some(view)) = (sim.stripes(), sim.snet_view()) {
        let analytic = snet_sim::stripes::StripePattern::stripes(p.home_at, p.hottest_at, p.width);
        for (id, q) in &view.positions {
            let bit = p.bits.get(id).copied().unwrap_or(false);
            dots.push(([q.x, q.y], colour(bit, analytic.bit(q))));
            min = [min[0].min(q.x), min[1].min(q.y)];
            max = [max[0].max(q.x), max[1].max(q.y)];
        }
        lines.push((
            vec![[p.home_at.x, p.home_at.y], [p.hottest_at.x, p.hottest_at.y]],
            RGBColor(30, 90, 200),
            2,
        ));
    }
    MapPanel {
        title,
        min,
        max,
        cells: None,
        dots,
        dot_size: 3,
        lines,
    }
}

/// Both methods on the layouts of seeds 1…`seeds`: the figure (seed 1), the JSON, the stats.
pub fn reproduce(seeds: u64, out: &Path) -> Result<Vec<StripeStat>> {
    let base = Scenario::from_toml(
        "scenarios/thesis-5.3-snet.toml",
        crate::shipped::THESIS_5_3_SNET,
    )?;
    let mut stats = Vec::new();
    let mut first = None;
    for seed in 1..=seeds.max(1) {
        let (a, sa) = stripes_of(&base, seed, StripeMethod::Analytic)?;
        let (r, sr) = stripes_of(&base, seed, StripeMethod::Rd)?;
        stats.push(a);
        stats.push(r);
        if first.is_none() {
            first = Some((sa, sr));
        }
    }
    if let Some((sa, sr)) = first {
        let light = RGBColor(240, 160, 160);
        let panels = [
            panel("analytic stripes (§3.2 b), seed 1".into(), &sa, |b, _| {
                if b { BLACK } else { light }
            }),
            panel(
                "grown by RD over the radio (§3.2 a), seed 1".into(),
                &sr,
                |b, _| {
                    if b { BLACK } else { light }
                },
            ),
            panel("RD ≠ analytic (red), seed 1".into(), &sr, |b, a| {
                if b == a {
                    RGBColor(200, 200, 200)
                } else {
                    RGBColor(220, 30, 30)
                }
            }),
        ];
        maps(
            &out.join("thesis-5.3-rd-stripes"),
            "§5.3 stripes on the s-elements: white bit black, black bit light red; Home → hottest in blue",
            3,
            &panels,
        )?;
    }
    let json = out.join("thesis-5.3-rd-stripes.json");
    std::fs::write(&json, serde_json::to_string_pretty(&stats)? + "\n")
        .with_context(|| format!("{}: cannot write", json.display()))?;
    for method in ["analytic", "rd"] {
        let of: Vec<&StripeStat> = stats.iter().filter(|s| s.method == method).collect();
        let n = of.len().max(1) as f64;
        crate::io::say(&format!(
            "5.3 stripes {method:<8}: {}/{} layouts meet the bar (line white, widths 5 ± 1 m), agreement {:.3}, periods {:.0} + {:.0}, messages {:.0}, kbit {:.0}, energy {:.3} J (means)\n",
            of.iter().filter(|s| s.meets_bar).count(),
            of.len(),
            of.iter().map(|s| s.agreement).sum::<f64>() / n,
            of.iter().map(|s| s.flood_periods as f64).sum::<f64>() / n,
            of.iter().map(|s| s.growth_periods as f64).sum::<f64>() / n,
            of.iter().map(|s| s.messages as f64).sum::<f64>() / n,
            of.iter().map(|s| s.bits as f64).sum::<f64>() / n / 1e3,
            of.iter().map(|s| s.energy_j).sum::<f64>() / n,
        ))?;
    }
    Ok(stats)
}

/// The `report.md` section: both stripe methods over the layouts (means), and the S-Net's
/// time over its limit on each in the cells both ran.
pub(crate) fn section(
    stats: &[StripeStat],
    shuttle: Option<&crate::thesis_5_3::Shuttle>,
) -> String {
    use std::fmt::Write as _;
    if stats.is_empty() {
        return String::new();
    }
    let mut md = String::from(
        "## §5.3 stripes: analytic and grown by reaction–diffusion\n\nThe thesis's two options for the stripes (§3.2): (b) each s-element's bit from its offset from the Home → hottest line (snet's default), (a) grown by reaction–diffusion on the s-elements, every s-element running Thomas's equations with its radio neighbours' `(u, v)` messages under a spatially periodic forcing along that line, of amplitude κ = 0.5 (in γ·u₀; the forcing places the stripes, the Turing instability saturates them; `[stripes] method = \"rd\"`). The bar: ≥ 90 % of the s-elements within 1 m of the line white and every complete stripe 5 ± 1 m. Figure: [thesis-5.3-rd-stripes.png](thesis-5.3-rd-stripes.png); per layout: `thesis-5.3-rd-stripes.json`.\n\n| method | layouts meeting the bar | agreement with (b) | flood periods | growth periods | messages | kbit | energy (J) |\n|---|---|---|---|---|---|---|---|\n",
    );
    for method in ["analytic", "rd"] {
        let of: Vec<&StripeStat> = stats.iter().filter(|s| s.method == method).collect();
        let n = of.len().max(1) as f64;
        let mean = |f: fn(&StripeStat) -> f64| of.iter().map(|s| f(s)).sum::<f64>() / n;
        let _ = writeln!(
            md,
            "| {method} | {} of {} | {:.3} | {:.0} | {:.0} | {:.0} | {:.0} | {:.3} |",
            of.iter().filter(|s| s.meets_bar).count(),
            of.len(),
            mean(|s| s.agreement),
            mean(|s| s.flood_periods as f64),
            mean(|s| s.growth_periods as f64),
            mean(|s| s.messages as f64),
            mean(|s| s.bits as f64) / 1e3,
            mean(|s| s.energy_j),
        );
    }
    if let Some(sh) = shuttle {
        md.push_str("\nThe S-Net robots on each kind (mean time over the physical limit; robots done):\n\n| robots | trips | analytic | RD-grown |\n|---|---|---|---|\n");
        for c in sh.cells.iter().filter(|c| c.mode == "snet-rd") {
            let Some(a) = sh.cell("snet", c.robots, c.trips) else {
                continue;
            };
            let ratio = |c: &crate::thesis_5_3::CellSummary| {
                c.time_over_limit.as_ref().map_or(f64::NAN, |e| e.mean)
            };
            let _ = writeln!(
                md,
                "| {} | {} | {:.2}× ({}/{}) | {:.2}× ({}/{}) |",
                c.robots,
                c.trips,
                ratio(a),
                a.done,
                a.robot_runs,
                ratio(c),
                c.done,
                c.robot_runs
            );
        }
    }
    md.push('\n');
    md
}
