//! §5.2: robots surround a source together, with and without the S-Net (`surround-snet`,
//! `surround-onboard`), over the robot-to-robot channel.

use snet_sim::metrics::Evenness;
use snet_sim::scenario::Scenario;
use snet_sim::sim::Simulation;

use crate::common::load;

/// Runs `s` and returns its evenness, the time and the crew channel's messages.
fn surround(s: &Scenario) -> (Evenness, snet_sim::metrics::RunMetrics) {
    let mut sim = Simulation::new(s).unwrap_or_else(|e| panic!("{e}"));
    let robots = sim.run().unwrap_or_else(|e| panic!("{e}"));
    let run = sim.run_metrics();
    let snap = sim.snapshot();
    let tasks: Vec<String> = snap.robots.iter().map(|r| r.task.clone()).collect();
    assert!(
        robots.iter().all(|m| m.finished),
        "{}: not all done at {} s: {tasks:?} {robots:?}",
        s.name,
        run.time
    );
    let e = run.evenness.unwrap_or_else(|| panic!("no evenness"));
    eprintln!(
        "{} seed {}: {e:?} time {:.2} crew {:?} collisions {:?}",
        s.name,
        s.seed,
        run.time,
        run.crew_radio,
        robots.iter().map(|m| m.collisions).collect::<Vec<_>>()
    );
    (e, run)
}

#[test]
fn three_robots_form_an_equilateral_triangle_with_the_snet() {
    let s = load("thesis-5.2-snet.toml");
    let (e, run) = surround(&s);
    assert!(e.side_spread <= 0.10, "{e:?}");
    // The cooperation messages are counted on the robot-to-robot radio.
    assert!(
        run.crew_radio.sent >= 3 && run.crew_radio.delivered >= 6,
        "{run:?}"
    );
}

#[test]
fn three_robots_spread_evenly_on_an_isotherm_without_the_snet() {
    let s = load("thesis-5.2-onboard.toml");
    let (e, run) = surround(&s);
    assert!(e.side_spread <= 0.10, "{e:?}");
    assert!(run.crew_radio.sent >= 3, "{run:?}");
}

/// snet's extension for N > 3: five S-Net robots end as a regular pentagon.
#[test]
fn five_robots_form_a_regular_pentagon_with_the_snet() {
    let mut s = load("thesis-5.2-snet.toml");
    let template = s.robots[0].clone();
    for (start, heading) in [([4.5, 3.5], 3.5), ([4.5, -1.5], 2.0)] {
        let mut r = template.clone();
        r.start = start;
        r.heading = heading;
        s.robots.push(r);
    }
    assert!(s.validate().is_empty(), "{:?}", s.validate());
    let (e, run) = surround(&s);
    assert_eq!(run.robots, 5);
    assert!(e.side_spread <= 0.10, "{e:?}");
}
