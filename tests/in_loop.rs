//! S-clique formation inside the simulation loop (§2.4 `RunSElements`, §2.2 radio): the
//! in-loop network elects exactly what the standalone formation run elects on the same
//! layout, seed and radio, and falls silent once formed.

use snet_core::clique::program::SCHEDULE_END;
use snet_sim::assembly::selement_positions;
use snet_sim::programs::FormationNet;
use snet_sim::scenario::Scenario;
use snet_sim::sim::Simulation;
use std::path::Path;

fn scenario() -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/thesis-5.1-snet.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut s =
        Scenario::from_toml("thesis-5.1-snet.toml", &text).unwrap_or_else(|e| panic!("{e}"));
    s.radio.loss = 0.1;
    s.radio.bit_error_rate = 1e-3;
    if let Some(e) = s.selements.as_mut() {
        e.form_cliques_in_loop = true;
        e.ranging_sigma = 0.01;
    }
    s
}

#[test]
fn in_loop_formation_equals_the_standalone_run_and_falls_silent() {
    let s = scenario();
    let spec = s.selements.clone().unwrap_or_else(|| panic!("s-elements"));
    let positions = selement_positions(&s).unwrap_or_else(|| panic!("layout"));
    let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
    // The schedule, the renewals, and the resends of corrupted messages (each resent until
    // no receiver detects a corruption): silent well within 1000 more periods.
    let cap = ((SCHEDULE_END + 1000) as f64 * s.radio.period / s.time_step).ceil() as usize;
    for _ in 0..cap {
        sim.step().unwrap_or_else(|e| panic!("{e}"));
        if sim.formation().is_some_and(|n| n.quiescent()) {
            break;
        }
    }
    let net = sim
        .formation()
        .unwrap_or_else(|| panic!("formation runs in the loop"));
    let loud: Vec<_> = net
        .programs()
        .iter()
        .filter(|p| !p.is_quiet(net.periods()))
        .map(|p| p.status())
        .collect();
    assert!(
        net.quiescent(),
        "silent after {} periods: {loud:?}, idle {}",
        net.periods(),
        net.radio().is_idle()
    );
    let sent = net.radio().totals().sent;
    assert!(sent > positions.len() as u64, "{sent} messages");
    // The same network run alone for the same number of periods: the same statuses and
    // radio counters, s-element by s-element.
    let mut alone = FormationNet::new(&positions, s.radio, spec.ranging_sigma, s.seed);
    while alone.periods() < net.periods() {
        alone.run_period();
    }
    let statuses = |n: &FormationNet| n.programs().iter().map(|p| p.status()).collect::<Vec<_>>();
    assert_eq!(statuses(net), statuses(&alone));
    assert_eq!(net.radio().totals(), alone.radio().totals());
    assert!(alone.settled());
    let t = net.radio().totals();
    assert!((t.energy - t.bits as f64 * s.energy.radio_per_bit).abs() < 1e-9 * t.energy);
    assert!(net.programs().iter().filter(|p| p.is_origin()).count() >= 3);
    // Quiet: more steps send nothing more.
    for _ in 0..60 {
        sim.step().unwrap_or_else(|e| panic!("{e}"));
    }
    let net = sim.formation().unwrap_or_else(|| panic!("formation"));
    assert_eq!(net.radio().totals().sent, sent);
    let run = sim.run_metrics();
    // The run's radio is the formation channel plus the robot service channel.
    let mut both = net.radio().totals();
    let channel = sim.service().unwrap_or_else(|| panic!("service"));
    // The services serve the in-loop formation's frames, not the reference's.
    let served: Vec<_> = channel
        .services()
        .iter()
        .filter(|s| s.is_origin())
        .map(|s| s.id())
        .collect();
    let mut formed: Vec<_> = net
        .programs()
        .iter()
        .filter(|p| p.is_origin())
        .map(|p| p.id())
        .collect();
    formed.sort_unstable();
    assert_eq!(served, formed);
    let service = channel.radio().totals();
    assert!(service.sent > 0);
    both.add(&service);
    assert_eq!(run.radio, both);
    let robot = sim.robot_metrics()[0];
    assert!(robot.messages > 0 && robot.bits > 8 * 5 * robot.messages);
    assert!((robot.radio_energy - robot.bits as f64 * s.energy.radio_per_bit).abs() < 1e-12);
    assert!(run.radio.bits > 0 && run.distance > 0.0);
    assert!((run.energy - (run.motion_energy + run.radio.energy)).abs() < 1e-12);
    assert_eq!(run.robots, 1);
}
