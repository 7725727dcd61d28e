//! §5.2: robots surround a source together, with and without the S-Net (`surround-snet`,
//! `surround-onboard`), over the robot-to-robot channel.

use snet_sim::metrics::Evenness;
use snet_sim::scenario::{MediumKind, Scenario};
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

/// A layout with a local maximum of the s-clique graph on a robot's way (replication 7 of
/// `snet sweep scenarios/thesis-5.2-snet.toml --seeds 20`): robot 0 reaches the hottest member
/// (reading 40.7) of the only clique it hears, while s-elements in range read hotter; the
/// teammates reach the hottest s-element (91.7) in another clique. Before the glide's search
/// (`Stage::Search`), robot 0 stopped there and the team waited for it until the time limit:
/// 0 of 3 done.
#[test]
fn a_robot_at_a_local_maximum_of_the_clique_graph_searches_on() {
    let mut s = load("thesis-5.2-snet.toml");
    s.seed = 4_638_043_754_431_676_516;
    all_three_enclose_the_hottest(&s);
}

/// The same layout on the shared medium (IEEE 802.15.4's 250 kbit/s): there only origins
/// answer surveys, so no plain reading shows robot 0 the hotter s-element in range and the
/// glide's search does not start; robot 0 announces its local maximum and hears no teammate.
/// Before the surround's patience (`surround::snet::PATIENCE`) the team waited for it until
/// the time limit (0 of 3 done, every robot `lost-contact`); now robot 0 searches on after
/// 4 s unheard, finds the teammates' clique and all three finish (at 16.7 s).
#[test]
fn a_robot_unheard_by_its_teammates_searches_on_over_the_shared_medium() {
    let mut s = load("thesis-5.2-snet.toml");
    s.seed = 4_638_043_754_431_676_516;
    s.radio.medium = MediumKind::Shared;
    s.radio.bandwidth = 250_000.0;
    all_three_enclose_the_hottest(&s);
}

/// `s` runs to its end with all three robots done around the hottest s-element.
fn all_three_enclose_the_hottest(s: &Scenario) {
    let mut sim = Simulation::new(s).unwrap_or_else(|e| panic!("{e}"));
    let robots = sim.run().unwrap_or_else(|e| panic!("{e}"));
    let done = robots.iter().filter(|m| m.finished).count();
    assert_eq!(done, 3, "{robots:?}");
    let h = sim.run_metrics().around_hottest;
    assert!(h.is_some_and(|h| h.encloses), "{h:?}");
}

/// Issue 23's bar for §5.2 under message loss: every S-Net robot done in at least 8 of 10 seeds
/// at loss 0.3 (ideal medium, the scenario's 9 600 bit/s). Before the checked survey and the
/// retried cliques (`link::robot`, `snet_hop::glide`) all three were done in 5 of these 10
/// seeds. The same bar on the shared medium at IEEE 802.15.4's 250 kbit/s, where the
/// answers to a robot are acknowledged and retried (`radio::Outgoing`) and a robot unheard by
/// its teammates searches on (`surround::snet::PATIENCE`): before those two, 7 of 10 (the
/// robustness table's replications; these seeds were not measured then).
#[test]
fn three_snet_robots_all_finish_at_loss_0_3_in_8_of_10_seeds_on_both_media() {
    for shared in [false, true] {
        let mut all = 0;
        for seed in 1..=10u64 {
            let mut s = load("thesis-5.2-snet.toml");
            s.seed = seed;
            s.radio.loss = 0.3;
            if shared {
                s.radio.medium = MediumKind::Shared;
                s.radio.bandwidth = 250_000.0;
            }
            let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
            let robots = sim.run().unwrap_or_else(|e| panic!("{e}"));
            if robots.iter().all(|m| m.finished) {
                all += 1;
            }
        }
        assert!(
            all >= 8,
            "shared {shared}: every robot done in {all} of 10 seeds"
        );
    }
}

/// Seeds 1–10 of a shipped S-Net surround file with `robots` robots: how many runs end with
/// every robot done and a polygon that encloses the hottest s-element with sides equal
/// within 10 %, and the mean over the runs of the last robot's time over the run's limit.
fn around_the_hottest(file: &str, robots: usize) -> (usize, f64) {
    let mut ratios = Vec::new();
    let mut good = 0;
    for seed in 1..=10u64 {
        let mut s = load(file);
        s.seed = seed;
        let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
        let ended = sim.run().unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(ended.len(), robots);
        let run = sim.run_metrics();
        let h = run
            .around_hottest
            .unwrap_or_else(|| panic!("seed {seed}: no hottest"));
        let time = ended.iter().map(|m| m.time).fold(0.0, f64::max);
        let limit = run.limit.unwrap_or_else(|| panic!("seed {seed}: no limit"));
        ratios.push(time / limit);
        let done = ended.iter().all(|m| m.finished);
        eprintln!("seed {seed}: done {done}, {h:?}, time {time:.2} / limit {limit:.2}");
        if done && h.encloses && h.side_spread <= 0.10 {
            good += 1;
        }
    }
    let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
    eprintln!("{file}: time / limit {ratios:.3?}, mean {mean:.3}; {good}/10 around the hottest");
    (good, mean)
}

/// Issue 22: the S-Net robots surround the s-element with the highest temperature (§4.2), as
/// an even triangle, without back-off or holders. Over seeds 1–10: the polygon encloses the
/// hottest s-element and its sides are equal within 10 % in at least 9 (the must);
/// the last robot's time against the run's limit averages at most 1.5 (the must;
/// 1.31 with the early announcement, 1.64 without it, 2.16 with the back-off design).
#[test]
fn three_snet_robots_surround_the_hottest_s_element_near_their_limit() {
    let (good, mean) = around_the_hottest("thesis-5.2-snet.toml", 3);
    assert!(good >= 9, "{good}/10");
    assert!(mean <= 1.5, "mean time / limit {mean}");
}

#[test]
fn three_robots_spread_evenly_on_an_isotherm_without_the_snet() {
    let s = load("thesis-5.2-onboard.toml");
    let (e, run) = surround(&s);
    assert!(e.side_spread <= 0.10, "{e:?}");
    assert!(run.crew_radio.sent >= 3, "{run:?}");
}

/// snet's extension for N > 3: five S-Net robots (`thesis-5.2-snet-5.toml`) end as a regular
/// pentagon round the hottest s-element in at least 9 of seeds 1–10 (issue 22's bar for 3 and
/// 5 robots), and their time against the limit averages at most 1.5 (the must; 1.41
/// over these seeds with the search's clique localised on the way on, arcing relocalisation
/// and either end leading on the last leg; 1.59 before them, which this bar fails).
#[test]
fn five_robots_form_a_regular_pentagon_with_the_snet() {
    let (good, mean) = around_the_hottest("thesis-5.2-snet-5.toml", 5);
    assert!(good >= 9, "{good}/10");
    assert!(mean <= 1.5, "mean time / limit {mean}");
}
