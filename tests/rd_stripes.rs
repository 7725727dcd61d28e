//! §5.3's stripes grown by reaction–diffusion over the radio (`[stripes] method = "rd"`,
//! `snet_sim::rd_stripes`): the bar on the §5.3 layouts of seeds 1–12, and the
//! messages counted on the stripes' channel.

use crate::common::load;
use snet_sim::rd_stripes::{line_share, stripe_widths};
use snet_sim::scenario::{Scenario, StripeMethod};
use snet_sim::sim::Simulation;

fn rd_scenario(seed: u64, loss: f64) -> Scenario {
    let mut s = load("thesis-5.3-snet.toml");
    s.seed = seed;
    s.radio.loss = loss;
    if let Some(st) = s.stripes.as_mut() {
        st.method = StripeMethod::Rd;
    }
    s
}

/// How many of the layouts of seeds 1–12 grow a white stripe over the Home → hottest line
/// (≥ 90 % of the s-elements within 1 m of it white) with every complete stripe 5 ± 1 m wide
/// (the bar: ≥ 9 of 12), on a radio with `loss`.
fn layouts_meeting_the_bar(loss: f64) -> usize {
    let mut good = 0;
    for seed in 1..=12 {
        let sim = Simulation::new(&rd_scenario(seed, loss)).unwrap_or_else(|e| panic!("{e}"));
        let (Some(p), Some(view)) = (sim.stripes(), sim.snet_view()) else {
            panic!("seed {seed}: no stripes")
        };
        let g = p
            .grown
            .as_ref()
            .unwrap_or_else(|| panic!("seed {seed}: not grown"));
        assert!(
            g.stable,
            "seed {seed}: not stable after {} periods",
            g.periods
        );
        let line = line_share(&view.positions, &p.bits, p.home_at, p.hottest_at, 1.0);
        let widths = stripe_widths(&view.positions, &p.bits, p.home_at, p.hottest_at, 0.25);
        let ok = line >= 0.9
            && widths.len() >= 2
            && widths.iter().all(|(_, w)| (w - p.width).abs() <= 1.0);
        eprintln!(
            "loss {loss} seed {seed}: line {line:.2}, widths {widths:?}, {} periods",
            g.periods
        );
        good += usize::from(ok);
    }
    good
}

#[test]
fn rd_stripes_hold_the_line_at_five_metres_in_nine_of_twelve_layouts() {
    let good = layouts_meeting_the_bar(0.0);
    assert!(good >= 9, "{good} of 12 layouts meet the bar");
}

#[test]
fn rd_stripes_survive_a_lossy_radio() {
    // A lost message counts as zero flux on its edge for one step (snet_core::rd::RdNode).
    let good = layouts_meeting_the_bar(0.3);
    assert!(good >= 9, "{good} of 12 layouts meet the bar at loss 0.3");
}

#[test]
fn every_s_element_sends_its_morphogens_each_period_and_the_run_counts_them() {
    let s = rd_scenario(1, 0.0);
    let sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
    let (Some(p), Some(view)) = (sim.stripes(), sim.snet_view()) else {
        panic!("no stripes")
    };
    let g = p.grown.as_ref().unwrap_or_else(|| panic!("not grown"));
    let n = view.positions.len() as u64;
    assert_eq!(g.radio.sent, g.periods * n);
    // Nine bytes a message: header, sender ID (2), command, u (2), v (2), CRC.
    assert_eq!(g.radio.bits, 72 * g.radio.sent);
    let run = sim.run_metrics();
    assert!(
        run.radio.sent >= p.flood.0.sent + g.radio.sent,
        "{:?}",
        run.radio
    );
    // The analytic method sends no morphogens.
    let mut analytic = s.clone();
    if let Some(st) = analytic.stripes.as_mut() {
        st.method = StripeMethod::Analytic;
    }
    let a = Simulation::new(&analytic).unwrap_or_else(|e| panic!("{e}"));
    assert!(a.stripes().is_some_and(|p| p.grown.is_none()));
    assert_eq!(a.run_metrics().radio.sent + g.radio.sent, run.radio.sent);
}

/// A growth passed for reuse (`Simulation::reusing`) is copied only when it was grown from the
/// same inputs, and then the run is the run that grows its own: the same pattern and the same
/// robot metrics. A copy is what is taken (a planted change of its bits shows up in the
/// pattern), and a growth of another layout is not (the run grows its own).
#[test]
fn a_reused_growth_is_the_growth_of_the_same_inputs_only() {
    let mut s = rd_scenario(1, 0.0);
    s.robots[0].params.insert("trips".into(), 1.0);
    let mut fresh = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
    let grown = fresh
        .stripes()
        .and_then(|p| p.grown.clone())
        .unwrap_or_else(|| panic!("an RD run has a growth"));
    let mut reused = Simulation::reusing(&s, Some(&grown)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(fresh.stripes(), reused.stripes());
    let a = fresh.run().unwrap_or_else(|e| panic!("{e}"));
    let b = reused.run().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(a, b);
    // The copy is taken: its (planted) bits become the run's.
    let mut planted = grown.clone();
    for bit in planted.bits.values_mut() {
        *bit = !*bit;
    }
    let copied = Simulation::reusing(&s, Some(&planted)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(copied.stripes().map(|p| &p.bits), Some(&planted.bits));
    // Another layout (seed 2) grows its own.
    let other = rd_scenario(2, 0.0);
    let own = Simulation::new(&other).unwrap_or_else(|e| panic!("{e}"));
    let offered = Simulation::reusing(&other, Some(&grown)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(own.stripes(), offered.stripes());
    assert_ne!(
        offered.stripes().and_then(|p| p.grown.as_ref()),
        Some(&grown)
    );
}
