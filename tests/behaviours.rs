//! Behaviours beyond §5.1's pair: back home by the on-board home sensors, to a point given in an
//! s-clique's local frame, behaviour parameters honoured, and odometry noise that separates the
//! pose estimate from the true pose.

use snet_core::clique::{RangeTable, form_cliques};
use snet_sim::assembly::selement_positions;
use snet_sim::scenario::{HomeSpec, Scenario};
use snet_sim::sim::Simulation;
use std::path::Path;

fn load(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../scenarios/{name}"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    Scenario::from_toml(name, &text).unwrap_or_else(|e| panic!("{e}"))
}

fn final_position(s: &Scenario) -> (snet_core::math::Point, snet_sim::metrics::RobotMetrics) {
    let mut sim = Simulation::new(s).unwrap_or_else(|e| panic!("{e}"));
    let m = sim.run().unwrap_or_else(|e| panic!("{e}"));
    let p = sim.pose(0).unwrap_or_else(|e| panic!("{e}"));
    (snet_core::math::Point::new(p.x, p.y), m[0])
}

#[test]
fn home_sensors_lead_back_home() {
    let mut s = load("thesis-5.1-onboard.toml");
    s.robots[0].start = [3.0, 2.0];
    s.robots[0].heading = 2.0;
    s.robots[0].behaviour = "to-home-onboard".into();
    s.home = Some(HomeSpec {
        position: [0.0, 0.0],
        intensity: 100.0,
    });
    assert!(s.validate().is_empty(), "{:?}", s.validate());
    let (p, m) = final_position(&s);
    // 0.95·H is reached √((1/0.95)² − 1) = 0.33 m from home.
    assert!(m.finished && p.coords.norm() < 0.45, "{p} {m:?}");
    assert!(m.distance > 3.0 && m.motion_energy == m.distance * s.energy.motion_per_metre);
    // Without a home section the behaviour is refused before the run.
    s.home = None;
    assert!(
        s.validate()
            .iter()
            .any(|i| i.field == "robots[0].behaviour")
    );
}

#[test]
fn stop_temperature_parameter_is_honoured() {
    let mut s = load("thesis-5.1-onboard.toml");
    let (near, _) = final_position(&s);
    s.robots[0].params.insert("stop_temperature".into(), 60.0);
    let (far, m) = final_position(&s);
    let src = snet_core::math::Point::new(3.0, 2.0);
    // 60 of C = 100 is reached at r = √((100/60)² − 1) = 1.33 m.
    assert!(
        m.finished && ((far - src).norm() - 1.33).abs() < 0.15,
        "{far}"
    );
    assert!((near - src).norm() < 0.45, "{near}");
}

/// The §5.1 layout of `s` with its robot sent to a point in the local frame of the clique whose
/// origin is nearest the start: that clique's located member farthest from the start (whose
/// true position is the point). Returns the scenario and the point's true position.
fn clique_point_task(mut s: Scenario) -> (Scenario, snet_core::math::Point) {
    let positions = selement_positions(&s).unwrap_or_else(|| panic!("layout"));
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
    let table =
        RangeTable::measure(&positions, 2.0, 0.0, &mut rng).unwrap_or_else(|e| panic!("{e}"));
    let cliques = form_cliques(&table);
    let start = snet_core::math::Point::new(0.0, 0.0);
    let at = |id| positions.iter().find(|(i, _)| *i == id).map(|p| p.1);
    // The clique whose origin is nearest the start, and its member farthest from the start.
    let clique = cliques
        .cliques()
        .iter()
        .filter(|c| c.frame.is_some())
        .min_by(|a, b| {
            let d = |c: &&snet_core::clique::SClique| {
                at(c.origin).map_or(f64::INFINITY, |p| (p - start).norm())
            };
            d(a).total_cmp(&d(b))
        })
        .unwrap_or_else(|| panic!("a clique"));
    let frame = clique.frame.as_ref().unwrap_or_else(|| panic!("frame"));
    let (member, local) = frame
        .coordinates
        .iter()
        .max_by(|a, b| {
            let d = |id| at(id).map_or(0.0, |p| (p - start).norm());
            d(*a.0).total_cmp(&d(*b.0))
        })
        .unwrap_or_else(|| panic!("members"));
    let goal = at(*member).unwrap_or_else(|| panic!("position"));
    s.robots[0].behaviour = "go-to-clique-point".into();
    s.robots[0]
        .params
        .insert("origin".into(), f64::from(clique.origin.0));
    s.robots[0].params.insert("x".into(), local.x);
    s.robots[0].params.insert("y".into(), local.y);
    assert!(s.validate().is_empty(), "{:?}", s.validate());
    (s, goal)
}

#[test]
fn goes_to_a_point_given_in_a_clique_frame() {
    let (mut s, goal) = clique_point_task(load("thesis-5.1-snet.toml"));
    let start = snet_core::math::Point::new(0.0, 0.0);
    let (p, m) = final_position(&s);
    assert!(
        m.finished && (p - goal).norm() < 0.3,
        "ended at {p}, goal {goal}, {m:?}"
    );
    assert!((goal - start).norm() > 0.5, "a real trip: {goal}");
    // Its limit (issue 22): the straight drive from the start to the member, turn included —
    // the clique frame's fit to the true positions puts the member's local coordinates on
    // the member itself (exact ranges).
    let r = &s.robots[0];
    let want = snet_sim::limit::route_time(
        snet_core::math::Point::new(r.start[0], r.start[1]),
        r.heading,
        &[goal],
        snet_sim::limit::Motion {
            speed: r.max_speed,
            turn_rate: r.max_turn_rate,
        },
    );
    let limit = m
        .limit
        .unwrap_or_else(|| panic!("go-to-clique-point has a limit"));
    assert!(
        (limit - want).abs() < 1e-6,
        "limit {limit}, straight drive {want}"
    );
    // A missing origin is a named error.
    s.robots[0].params.remove("origin");
    assert!(
        s.validate()
            .iter()
            .any(|i| i.field == "robots[0].params.origin")
    );
}

use rand::SeedableRng;

/// Issue 22: `go-to-clique-point` drives on one smooth path (the glide), fixing in the
/// clique's frame while it moves. Over layouts 1–12 every robot ends within 0.1 m of its point
/// (the glide's arrival radius 0.04 m plus a margin for the fit) and the time against the
/// physical limit averages at most 1.3 (the goal; measured 1.15 with the glide, 1.50
/// with the stop-and-go hop it replaced, which this bar fails).
#[test]
fn goes_to_a_clique_point_near_its_limit_in_every_layout() {
    let mut runs = Vec::new();
    for seed in 1..=12u64 {
        let mut s = load("thesis-5.1-snet.toml");
        s.seed = seed;
        let (s, goal) = clique_point_task(s);
        let (p, m) = final_position(&s);
        assert!(
            m.finished && (p - goal).norm() < 0.1,
            "seed {seed}: ended at {p}, goal {goal}, {m:?}"
        );
        assert!(
            m.final_distance < 0.1,
            "final distance is from the point: {m:?}"
        );
        runs.push(m);
    }
    let (ratios, mean) = crate::common::over_limit(&runs);
    assert!(mean <= 1.3, "time / limit {ratios:?}, mean {mean}");
}
#[test]
fn odometry_noise_separates_the_estimate_from_the_true_pose() {
    // S-Net localisation works on odometry: with 5 % odometry noise the robot still reaches
    // the source region on most seeds, and the clean run is unchanged by the feature.
    let mut s = load("thesis-5.1-snet.toml");
    let (clean, _) = final_position(&s);
    s.robots[0].odometry_noise = 0.05;
    let mut reached = 0;
    let mut differs = 0;
    for seed in 1..=5 {
        s.seed = seed;
        let (p, m) = final_position(&s);
        let mut s0 = s.clone();
        s0.robots[0].odometry_noise = 0.0;
        let (p0, _) = final_position(&s0);
        if (p - p0).norm() > 1e-6 {
            differs += 1;
        }
        if m.finished && (p - snet_core::math::Point::new(3.0, 2.0)).norm() < 0.8 {
            reached += 1;
        }
    }
    assert_eq!(differs, 5, "noise changes every run");
    assert!(reached >= 3, "{reached}/5 reached the source region");
    assert!(
        (clean - snet_core::math::Point::new(3.0, 2.0)).norm() < 0.5,
        "{clean}"
    );
}
