//! The §5.3 stripes grown by reaction–diffusion over the radio (`[stripes] method = "rd"`,
//! `snet_sim::rd_stripes`) on the §5.3 layouts of seeds 1–12, against the analytic stripes:
//! whether the white stripe holds the Home → hottest line, the complete stripes' widths, the
//! agreement with the analytic bits, and the periods, messages, bits and energy to a stable
//! pattern.
//!
//! Run: `cargo run --release -p snet-sim --example rd_stripes [SCENARIO] [SEEDS] [LOSS]`

use snet_sim::rd_stripes::{line_share, stripe_widths};
use snet_sim::scenario::{Scenario, StripeMethod};
use snet_sim::sim::Simulation;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let file = args
        .first()
        .cloned()
        .unwrap_or_else(|| "scenarios/thesis-5.3-snet.toml".into());
    let seeds: u64 = args.get(1).and_then(|x| x.parse().ok()).unwrap_or(12);
    let loss: Option<f64> = args.get(2).and_then(|x| x.parse().ok());
    let mut base = Scenario::from_toml(&file, &std::fs::read_to_string(&file)?)?;
    if let Some(l) = loss {
        base.radio.loss = l;
    }
    println!("{file}, radio loss {}", base.radio.loss);
    let st = base
        .stripes
        .as_mut()
        .ok_or("the scenario has no [stripes]")?;
    st.method = StripeMethod::Rd;
    let width = st.width;
    println!(
        "seed | line white | widths (m) | agree with analytic | periods | stable | messages | kbit | energy (J)"
    );
    let mut good = 0;
    for seed in 1..=seeds {
        let mut s = base.clone();
        s.seed = seed;
        let sim = Simulation::new(&s)?;
        let p = sim.stripes().ok_or("no stripes")?;
        let g = p.grown.as_ref().ok_or("not grown")?;
        let view = sim.snet_view().ok_or("no view")?;
        let analytic = snet_sim::stripes::StripePattern::stripes(p.home_at, p.hottest_at, p.width);
        let agree = view
            .positions
            .iter()
            .filter(|(id, q)| {
                p.bits.get(id).copied() == Some(snet_core::rd::patterns::Pattern::bit(&analytic, q))
            })
            .count() as f64
            / view.positions.len() as f64;
        let line = line_share(&view.positions, &p.bits, p.home_at, p.hottest_at, 1.0);
        let widths = stripe_widths(&view.positions, &p.bits, p.home_at, p.hottest_at, 0.25);
        let ok = line >= 0.9
            && !widths.is_empty()
            && widths.iter().all(|(_, w)| (w - width).abs() <= 1.0);
        good += usize::from(ok);
        let ws: Vec<String> = widths
            .iter()
            .map(|(white, w)| format!("{}{w:.2}", if *white { "W" } else { "B" }))
            .collect();
        println!(
            "{seed} | {line:.2} | {} | {agree:.3} | {} | {} | {} | {:.1} | {:.4}{}",
            ws.join(" "),
            g.periods,
            g.stable,
            g.radio.sent,
            g.radio.bits as f64 / 1e3,
            g.radio.energy,
            if ok { "" } else { "  <- misses" }
        );
    }
    println!(
        "{good} of {seeds} layouts: the white stripe holds the line and every complete stripe is {width} ± 1 m"
    );
    Ok(())
}
