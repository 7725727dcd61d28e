//! Same bytes at any thread count (issue 25, `snet_sim::threads`): runs whose S-Net layers
//! step on 2 and 3 threads give exactly what the sequential run gives — every robot's and
//! the run's metrics, every radio counter (energy to the bit), the last snapshot and the
//! formed s-cliques — on layouts large enough that the s-elements, the senders and the
//! receivers are cut into several chunks per thread, with loss, bit errors (resends) and
//! ranging noise drawing from their streams.

use crate::common::load;
use snet_sim::scenario::Scenario;
use snet_sim::sim::Simulation;
use snet_sim::threads::{MIN_CHUNK, Threads};

/// Everything a run produced, as text (`{:?}` of `f64` is the shortest text that reads back
/// to the same bits, so equal text is equal numbers).
fn outcome(s: &Scenario, threads: usize, steps: Option<usize>) -> String {
    let mut sim = Simulation::new(s).unwrap_or_else(|e| panic!("{e}"));
    let t = Threads::new(threads).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(t.count(), threads);
    sim.set_threads(&t);
    match steps {
        Some(n) => {
            for _ in 0..n {
                sim.step().unwrap_or_else(|e| panic!("{e}"));
            }
        }
        None => {
            sim.run().unwrap_or_else(|e| panic!("{e}"));
        }
    }
    let cliques: Vec<_> = sim.formation().map_or_else(Vec::new, |f| {
        f.programs()
            .iter()
            .map(|p| (p.id(), p.status(), p.frame()))
            .collect()
    });
    let radio = sim.formation().map(|f| f.radio().totals());
    let eikonal = sim.eikonal().map(|e| e.radio().totals());
    let service = sim.service().map(|e| e.radio().totals());
    format!(
        "{:?}\n{:?}\n{radio:?}\n{eikonal:?}\n{service:?}\n{cliques:?}\n{:?}",
        sim.robot_metrics(),
        sim.run_metrics(),
        sim.snapshot()
    )
}

/// §5.1's S-Net scenario with 1 500 s-elements of range 0.7 m on a lossy radio with bit
/// errors (250 kbit/s) and ranging noise.
fn lossy_5_1() -> Scenario {
    let mut s = load("thesis-5.1-snet.toml");
    s.radio.loss = 0.1;
    s.radio.bit_error_rate = 1e-3;
    s.radio.range = 0.7;
    s.radio.bandwidth = 250_000.0;
    if let Some(e) = s.selements.as_mut() {
        e.count = Some(1500);
        e.broadcast_range = 0.7;
        e.ranging_sigma = 0.01;
    }
    s
}

/// §5.1's S-Net robot with 1 500 s-elements forming s-cliques in the loop over a lossy,
/// noisy radio with ranging noise: the same run on 1, 2 and 3 threads.
#[test]
fn in_loop_formation_and_the_run_are_the_same_on_1_2_and_3_threads() {
    let mut s = lossy_5_1();
    if let Some(e) = s.selements.as_mut() {
        e.form_cliques_in_loop = true;
    }
    // Nets of two chunks or more run threaded (node_net.rs): three chunks here.
    const { assert!(1500 >= 2 * MIN_CHUNK) };
    let one = outcome(&s, 1, Some(300));
    assert!(one.contains("sent: "), "{}", &one[..200.min(one.len())]);
    for n in [2, 3] {
        let many = outcome(&s, n, Some(300));
        assert!(one == many, "{n} threads differ from 1");
    }
}

/// The distributed Eikonal of `path-wall` at 1 200 s-elements of range 1 m (1.5 times its
/// density) and the robot that descends it: the whole run on 3 threads equals the sequential one.
#[test]
fn the_distributed_eikonal_run_is_the_same_on_3_threads() {
    let mut s = load("path-wall.toml");
    s.radio.loss = 0.05;
    s.radio.range = 1.0;
    if let Some(e) = s.selements.as_mut() {
        e.count = Some(1200);
        e.broadcast_range = 1.0;
    }
    // Nets below two chunks run sequentially whatever the threads (node_net.rs).
    const { assert!(1200 >= 2 * MIN_CHUNK) };
    let one = outcome(&s, 1, None);
    let three = outcome(&s, 3, None);
    assert!(one == three, "3 threads differ from 1");
    // The run did something worth comparing: the robot moved.
    assert!(one.contains("distance: "), "{}", &one[..200.min(one.len())]);
}

/// The service channel on the pool (issue 25): 24 S-Net robots of §5.1 on a grid asking
/// 1 500 s-elements (surveys, fixes, resends through loss and bit errors, ranging noise),
/// 400 steps: robots, the service channel's counters and the snapshot equal on 1, 2 and 3
/// threads.
#[test]
fn many_snet_robots_on_the_service_channel_are_the_same_on_1_2_and_3_threads() {
    let mut s = lossy_5_1();
    let r = &mut s.robots[0];
    r.start = [-1.5, -1.5];
    r.count = 24;
    r.columns = Some(6);
    r.spacing = Some(0.5);
    // 1 524 agents on the channel: two chunks or more run threaded (link/mod.rs).
    const { assert!(1524 >= 2 * MIN_CHUNK) };
    let one = outcome(&s, 1, Some(400));
    assert!(
        one.contains("delivered: "),
        "{}",
        &one[..200.min(one.len())]
    );
    for n in [2, 3] {
        let many = outcome(&s, n, Some(400));
        assert!(one == many, "{n} threads differ from 1");
    }
}
