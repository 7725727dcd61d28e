//! Thesis §5.1 both ways, over 10 seeds. On-board: the robot climbs the gradient sensed by its
//! four on-board sensors; noise-free it reaches the source, with noise variance 10 (§5.1's
//! sweep goes to 25) it fails. S-Net: the robot hops clique to clique to the hottest
//! s-element; it succeeds with and without noise, and is slower than on-board sensing in the
//! noise-free case, the direction of the thesis's findings.

use snet_sim::metrics::RobotMetrics;
use snet_sim::scenario::Scenario;
use snet_sim::sim::Simulation;
use std::path::Path;

fn scenario() -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/thesis-5.1-onboard.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    Scenario::from_toml("thesis-5.1-onboard.toml", &text).unwrap_or_else(|e| panic!("{e}"))
}

fn run(variance: f64, seed: u64) -> RobotMetrics {
    let mut s = scenario();
    s.seed = seed;
    if let Some(e) = s.selements.as_mut() {
        e.noise_variance = variance;
    }
    let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
    let m = sim.run().unwrap_or_else(|e| panic!("{e}"));
    m[0]
}

#[test]
fn onboard_sensing_reaches_the_source_without_noise_and_degrades_with_it() {
    let seeds = 1..=10u64;
    let clean: Vec<RobotMetrics> = seeds.clone().map(|s| run(0.0, s)).collect();
    let noisy: Vec<RobotMetrics> = seeds.map(|s| run(10.0, s)).collect();
    for (k, m) in clean.iter().enumerate() {
        assert!(m.success(), "seed {}: {m:?}", k + 1);
    }
    let mean = |v: &[RobotMetrics], f: fn(&RobotMetrics) -> f64| {
        v.iter().map(f).sum::<f64>() / v.len() as f64
    };
    let (tc, tn) = (mean(&clean, |m| m.time), mean(&noisy, |m| m.time));
    let (dc, dn) = (mean(&clean, |m| m.distance), mean(&noisy, |m| m.distance));
    let ok = noisy.iter().filter(|m| m.success()).count();
    eprintln!(
        "clean: time {tc:.2} s, distance {dc:.2} m; noise 10: time {tn:.2} s, distance {dn:.2} m, {ok}/10 succeed"
    );
    assert!(
        tn > 1.5 * tc || ok < 10,
        "noise did not degrade on-board sensing: {noisy:?}"
    );
}

#[test]
fn same_seed_same_metrics_bitwise() {
    let a = run(10.0, 3);
    let b = run(10.0, 3);
    assert_eq!(
        (
            a.time.to_bits(),
            a.distance.to_bits(),
            a.final_distance.to_bits()
        ),
        (
            b.time.to_bits(),
            b.distance.to_bits(),
            b.final_distance.to_bits()
        )
    );
    let c = run(10.0, 4);
    assert_ne!(
        a.distance.to_bits(),
        c.distance.to_bits(),
        "different seeds, same path"
    );
}

fn run_snet(variance: f64, seed: u64) -> RobotMetrics {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/thesis-5.1-snet.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut s =
        Scenario::from_toml("thesis-5.1-snet.toml", &text).unwrap_or_else(|e| panic!("{e}"));
    s.seed = seed;
    if let Some(e) = s.selements.as_mut() {
        e.noise_variance = variance;
    }
    let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
    sim.run().unwrap_or_else(|e| panic!("{e}"))[0]
}

#[test]
fn snet_degrades_far_less_than_onboard_sensing() {
    let seeds = 1..=10u64;
    let clean: Vec<RobotMetrics> = seeds.clone().map(|s| run_snet(0.0, s)).collect();
    let noisy: Vec<RobotMetrics> = seeds.clone().map(|s| run_snet(10.0, s)).collect();
    let onboard: Vec<RobotMetrics> = seeds.map(|s| run(10.0, s)).collect();
    let ok = |v: &[RobotMetrics]| v.iter().filter(|m| m.success()).count();
    let mean = |v: &[RobotMetrics], f: fn(&RobotMetrics) -> f64| {
        v.iter().map(f).sum::<f64>() / v.len() as f64
    };
    eprintln!(
        "S-Net clean: {}/10, time {:.2} s, distance {:.2} m, final {:.3} m; noise 10: {}/10, time {:.2} s, distance {:.2} m; on-board noise 10: {}/10",
        ok(&clean),
        mean(&clean, |m| m.time),
        mean(&clean, |m| m.distance),
        mean(&clean, |m| m.final_distance),
        ok(&noisy),
        mean(&noisy, |m| m.time),
        mean(&noisy, |m| m.distance),
        ok(&onboard)
    );
    for (k, m) in clean.iter().enumerate().filter(|(_, m)| !m.success()) {
        eprintln!("  seed {}: {m:?}", k + 1);
    }
    assert_eq!(ok(&clean), 10, "S-Net without noise: {clean:?}");
    // §5: in the ideal (noise-free) case the S-Net robot takes more time than on-board sensing.
    let onboard_clean = run(0.0, 1);
    assert!(
        mean(&clean, |m| m.time) > onboard_clean.time,
        "{clean:?} vs {onboard_clean:?}"
    );
    assert!(
        ok(&noisy) >= ok(&onboard) + 5,
        "S-Net {noisy:?} vs on-board {onboard:?}"
    );
}

/// Issue 22: the S-Net robot drives on one smooth path, localising while it moves. Over seeds
/// 1–10, noise-free and at noise variance 10, its time against the physical limit (start →
/// hottest s-element at full speed, turn included) averages at most 1.3 (the goal) and
/// no run takes over 1.5 (its must); the hop → stop → localise robot it replaced took 1.8.
#[test]
fn the_snet_robot_drives_near_its_physical_limit() {
    for variance in [0.0, 10.0] {
        let ratios: Vec<f64> = (1..=10u64)
            .map(|seed| {
                let m = run_snet(variance, seed);
                m.time_over_limit()
                    .unwrap_or_else(|| panic!("seed {seed}: no limit: {m:?}"))
            })
            .collect();
        let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
        eprintln!("noise {variance}: time / limit {ratios:.3?}, mean {mean:.3}");
        assert!(mean <= 1.3, "noise {variance}: mean {mean} over {ratios:?}");
        assert!(
            ratios.iter().all(|r| *r <= 1.5),
            "noise {variance}: {ratios:?}"
        );
    }
}

/// §4.1's other S-Net robot: it steers up the gradient the origins fit to their members'
/// readings at its place (`X1000100`), on one smooth path, to the hottest s-element.
/// Noise-free, seeds 1–10: at least 8 reach the source region, every robot that stops is a
/// success (within the thesis's 0.5 m of the source: it ends at the hottest s-element, as the
/// §5.1 glide does, no longer at the walk's turning point), and the time against the limit
/// averages at most 1.5 (issue 22's must; 1.20 over seeds 1–12 measured, 3.12 with the
/// stop-and-go walk it replaced, which this bar fails).
#[test]
fn the_gradient_walk_reaches_the_source() {
    let runs: Vec<RobotMetrics> = (1..=10u64)
        .map(|seed| {
            let path =
                Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/thesis-5.1-snet.toml");
            let text = std::fs::read_to_string(&path)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let mut s = Scenario::from_toml("thesis-5.1-snet.toml", &text)
                .unwrap_or_else(|e| panic!("{e}"));
            s.seed = seed;
            for r in &mut s.robots {
                r.behaviour = "to-source-snet-gradient".into();
            }
            let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
            sim.run().unwrap_or_else(|e| panic!("{e}"))[0]
        })
        .collect();
    let ok = runs.iter().filter(|m| m.success()).count();
    eprintln!("gradient walk: {ok}/10 succeed: {runs:?}");
    assert!(ok >= 8, "{runs:?}");
    for m in runs.iter().filter(|m| m.finished) {
        assert!(m.success(), "{m:?}");
        assert!(m.messages > 0);
    }
    let (ratios, mean) = crate::common::over_limit(&runs);
    assert!(mean <= 1.5, "time / limit {ratios:?}, mean {mean}");
}

/// The time split (issue 10): its parts add up to the robot's time (each step counted once);
/// the S-Net robot waits for radio answers and the on-board robot never does (it has no
/// radio); the on-board robot's time is all motion (moving and turning), since it never stops
/// before it is done.
#[test]
fn the_time_split_adds_up_and_tells_the_modes_apart() {
    let dt = scenario().time_step;
    for seed in 1..=3u64 {
        for (mode, m) in [
            ("S-Net", run_snet(10.0, seed)),
            ("on-board", run(0.0, seed)),
        ] {
            let s = m.split;
            eprintln!("{mode} seed {seed}: time {:.3} s = {s:?}", m.time);
            assert!(
                (s.total() - m.time).abs() <= dt + 1e-9,
                "{mode} seed {seed}: parts {} vs time {}",
                s.total(),
                m.time
            );
            if mode == "S-Net" {
                assert!(s.waiting > 0.0 && s.moving > 0.0, "{s:?}");
            } else {
                assert_eq!(s.waiting + s.exploring + s.idle, 0.0, "{s:?}");
            }
        }
    }
}

/// A layout where the robot's first clique has a local maximum of the s-clique graph
/// (replication 31 of `snet sweep scenarios/thesis-5.1-snet.toml --seeds 40`): at the hottest
/// member of the only clique it heard (reading 30.7) an s-element in range read 62.0. Before the
/// glide's search (`Stage::Search`) the robot declared itself done there after 1.22 s, 3.1 m
/// from the source; it now searches on and ends within the success radius.
#[test]
fn the_snet_robot_searches_on_from_a_local_maximum_of_the_clique_graph() {
    let mut s = crate::common::load("thesis-5.1-snet.toml");
    s.seed = 16_008_992_338_070_553_086;
    let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
    let robots = sim.run().unwrap_or_else(|e| panic!("{e}"));
    assert!(robots[0].success(), "{:?}", robots[0]);
}
