//! §5.3: robots shuttle between Home and the source (`back-and-forth-onboard`), each visit
//! lowering the source.

use snet_sim::scenario::Scenario;
use snet_sim::sim::Simulation;
use std::path::Path;

fn load(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    Scenario::from_toml(name, &text).unwrap_or_else(|e| panic!("{e}"))
}

/// Without the S-Net a single robot completes 3 round trips; each takes at least the
/// straight-line round trip at full speed (2 · |source − Home| / 10 m/s) and, on a clear
/// floor, at most twice that (its path is the gradient's straight line plus the turns).
#[test]
fn one_onboard_robot_completes_three_trips() {
    let mut s = load("thesis-5.3-onboard.toml");
    s.robots[0].count = 1;
    s.robots[0].params.insert("trips".into(), 3.0);
    let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
    let m = sim.run().unwrap_or_else(|e| panic!("{e}"))[0];
    eprintln!("one on-board robot, 3 trips: {m:?}");
    assert!(m.finished && m.trips == 3 && m.visits == 3, "{m:?}");
    let leg = (40.0f64).hypot(46.0);
    let ideal = 3.0 * 2.0 * leg / 10.0;
    assert!(
        m.time >= ideal && m.time <= 2.0 * ideal,
        "{} s vs {ideal} s",
        m.time
    );
    assert!(m.distance >= 3.0 * 2.0 * leg - 3.0, "{m:?}");
    assert_eq!(m.robot_contacts, 0);
}

/// Each visit lowers the source by `decay_per_visit` (§4.2): after the run the source's
/// intensity is C − visits · decay, and the robots still find the weakened source (the
/// arrival rule does not depend on C).
#[test]
fn each_visit_lowers_the_source() {
    let mut s = load("thesis-5.3-onboard.toml");
    s.sources[0].decay_per_visit = 7.5;
    s.robots[0].params.insert("trips".into(), 3.0);
    let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
    let robots = sim.run().unwrap_or_else(|e| panic!("{e}"));
    let visits: u32 = robots.iter().map(|m| m.visits).sum();
    let left = sim.snapshot().sources[0].intensity;
    eprintln!("visits {visits}, intensity left {left}: {robots:?}");
    assert_eq!(visits, 6, "{robots:?}");
    assert!(robots.iter().all(|m| m.finished && m.trips == 3));
    approx::assert_relative_eq!(left, 100.0 - 7.5 * f64::from(visits), epsilon = 1e-9);
}
