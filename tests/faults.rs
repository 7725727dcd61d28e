//! Faults on every channel (formation, service, robot-to-robot, Eikonal): under message loss 0–50 % and bit error rates up to 10⁻³ each
//! behaviour succeeds or ends with a named outcome, nothing panics, and on every channel each
//! attempted reception is delivered, lost or corrupted.

use snet_sim::metrics::Outcome;
use snet_sim::radio::RadioCounters;
use snet_sim::sim::Simulation;
use std::collections::BTreeMap;

use crate::common::load;

fn balanced(c: &RadioCounters, what: &str) {
    assert_eq!(
        c.receptions,
        c.delivered + c.lost + c.corrupted_detected + c.corrupted_undetected,
        "{what}: {c:?}"
    );
}

/// The loss × BER grid (4 × 3) over `seeds`, for the S-Net and on-board scenarios of §5.1
/// and §5.2 and the constrained path round a wall: outcome counts per cell, robot by robot.
fn sweep(seeds: u64) -> BTreeMap<(String, String, String), BTreeMap<Outcome, u32>> {
    let mut table = BTreeMap::new();
    for file in [
        "thesis-5.1-snet.toml",
        "thesis-5.2-snet.toml",
        "thesis-5.2-onboard.toml",
        "path-wall.toml",
    ] {
        let base = load(file);
        for loss in [0.0, 0.1, 0.3, 0.5] {
            for ber in [0.0, 1e-4, 1e-3] {
                let cell = table
                    .entry((base.name.clone(), format!("{loss}"), format!("{ber:e}")))
                    .or_insert_with(BTreeMap::new);
                for seed in 1..=seeds {
                    let mut s = base.clone();
                    (s.seed, s.radio.loss, s.radio.bit_error_rate) = (seed, loss, ber);
                    let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
                    let robots = sim.run().unwrap_or_else(|e| panic!("{file}: {e}"));
                    for m in &robots {
                        assert_eq!(m.finished, m.outcome == Outcome::Done, "{m:?}");
                        *cell.entry(m.outcome).or_insert(0) += 1;
                    }
                    let what = format!("{file} loss {loss} ber {ber} seed {seed}");
                    if let Some(n) = sim.service() {
                        balanced(&n.radio().totals(), &format!("{what} service"));
                    }
                    if let Some(n) = sim.crew() {
                        balanced(&n.radio().totals(), &format!("{what} crew"));
                    }
                    if let Some(e) = sim.eikonal() {
                        balanced(&e.radio().totals(), &format!("{what} eikonal"));
                    }
                    if let Some(f) = sim.formation() {
                        balanced(&f.radio().totals(), &format!("{what} formation"));
                    }
                }
            }
        }
    }
    table
}

#[test]
fn every_behaviour_ends_with_a_named_outcome_under_loss_and_bit_errors() {
    let table = sweep(5);
    for ((name, loss, ber), outcomes) in &table {
        let row: Vec<String> = outcomes
            .iter()
            .map(|(o, n)| format!("{} {n}", o.name()))
            .collect();
        eprintln!("{name} loss {loss} ber {ber}: {}", row.join(", "));
    }
    // On a clean radio the S-Net robots reach their goals.
    for name in [
        "thesis-5.1-snet",
        "thesis-5.2-snet",
        "thesis-5.2-onboard",
        "path-wall",
    ] {
        let clean = &table[&(name.to_string(), "0".to_string(), "0e0".to_string())];
        assert!(
            clean.get(&Outcome::Done).copied().unwrap_or(0) >= 1,
            "{name}: {clean:?}"
        );
    }
}
