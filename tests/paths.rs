//! Constrained paths (§3.3, §4.1): the distributed Eikonal over the radio inside the loop,
//! and a robot that descends its arrival time around a wall and along a faster road,
//! compared with snet-core's grid fast-marching path on the same map.

use snet_core::eikonal::distributed::EikonalNetwork;
use snet_core::math::Point;
use snet_sim::eikonal_net::EikonalNet;
use snet_sim::scenario::Scenario;
use snet_sim::sim::Simulation;
use snet_sim::terrain::{Terrain, grid_reference};

use crate::common::load;

/// Runs `s` and returns the robot's metrics and its true trail (the start first).
fn follow(s: &Scenario) -> (snet_sim::metrics::RobotMetrics, Vec<Point>) {
    let mut sim = Simulation::new(s).unwrap_or_else(|e| panic!("{e}"));
    let start = s.robots[0].start;
    let mut trail = vec![Point::new(start[0], start[1])];
    while !sim.over() {
        sim.step().unwrap_or_else(|e| panic!("{e}"));
        let r = &sim.snapshot().robots[0];
        trail.push(Point::new(r.trail_point[0], r.trail_point[1]));
    }
    (sim.robot_metrics()[0], trail)
}

fn length(points: &[Point]) -> f64 {
    points.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}

/// On a lossless radio the in-loop network ends where snet-core's synchronous-rounds driver
/// ends on the same graph and speeds, up to the wire's 0.1 ms steps (each hop rounds once:
/// at most 0.05 ms a hop, and the paths here have fewer than 40 hops, so 2 ms bounds it).
#[test]
fn the_radio_network_equals_the_core_driver() {
    let s = load("path-wall.toml");
    let sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
    let view = sim.snet_view().unwrap_or_else(|| panic!("no S-Net"));
    let terrain = Terrain::of(&s);
    let target = Point::new(6.0, 0.0);
    let mut net = EikonalNet::new(view, &terrain, target, 1.0, s.radio, s.seed)
        .unwrap_or_else(|e| panic!("{e}"));
    while !net.quiescent() {
        net.run_period();
        assert!(net.periods() < 10_000, "no quiescence");
    }
    let ids: Vec<_> = view.positions.keys().copied().collect();
    let neighbours: Vec<Vec<(usize, f64)>> = ids
        .iter()
        .map(|&a| {
            view.ranges
                .neighbours(a)
                .filter_map(|(b, d)| Some((ids.binary_search(&b).ok()?, d)))
                .collect()
        })
        .collect();
    let speed: Vec<f64> = view.positions.values().map(|p| terrain.speed(*p)).collect();
    let mut reference = EikonalNetwork::new(&neighbours, &speed).unwrap_or_else(|e| panic!("{e}"));
    let seeds: Vec<(usize, f64)> = view
        .positions
        .values()
        .enumerate()
        .filter(|(_, p)| {
            (**p - target).norm() <= 0.5 * view.range && terrain.line_of_sight(**p, target)
        })
        .map(|(i, p)| (i, (p - target).norm() / speed[i]))
        .collect();
    reference
        .run(&seeds, 10_000)
        .unwrap_or_else(|e| panic!("{e}"));
    let mut reached = 0;
    for ((_, t), r) in net.values().zip(reference.values()) {
        assert_eq!(t.is_finite(), r.is_finite());
        if t.is_finite() {
            reached += 1;
            assert!((t - r).abs() <= 2e-3, "{t} vs {r}");
        }
    }
    // The wall leaves no s-element cut off in this layout: the front reaches all of them.
    assert_eq!(reached, view.positions.len(), "{reached}");
    eprintln!(
        "eikonal over the radio: {} periods, {:?}",
        net.periods(),
        net.radio().totals()
    );
}

/// Around a wall, seeds 1–5 (the stochastic part is the s-element layout): the robot reaches
/// the target, and the way it drove (its true trail) against the grid fast-marching path of
/// the disc robot's map. Each seed's ratio is printed; the test holds each one to 20 % and
/// their median to 15 % (a stated margin: the trail carries the first localisation legs and
/// the detours round the corner that `T`, the point robot's, grazes; measured 1.018–1.137,
/// median 1.094, with the glide down `T`'s gradient; the stop-and-go hop it replaced drove
/// 1.14–1.36 × the geodesic, median 1.27, which fails it). The hop's measure was the chain of
/// s-elements it went to, within 5 %: the S-Net's path, not the robot's; the glide's planned
/// goals are guesses and clique targets, not a path.
#[test]
fn a_robot_goes_around_a_wall_down_the_arrival_time() {
    let base = load("path-wall.toml");
    let target = Point::new(6.0, 0.0);
    let start = Point::new(base.robots[0].start[0], base.robots[0].start[1]);
    let disc =
        grid_reference(&base, start, target, 1.0, 0.1, 0.05).unwrap_or_else(|e| panic!("{e}"));
    let point =
        grid_reference(&base, start, target, 1.0, 0.0, 0.05).unwrap_or_else(|e| panic!("{e}"));
    // The point robot's geodesic touches the wall's top corner (3, 1.5): two straight legs.
    let corner = 2.0 * (3.0f64.powi(2) + 1.5f64.powi(2)).sqrt();
    assert!(
        (point.length - corner).abs() < 0.02 * corner,
        "{}",
        point.length
    );
    let mut ratios = Vec::new();
    for seed in 1..=5 {
        let mut s = base.clone();
        s.seed = seed;
        let (m, trail) = follow(&s);
        let mut path = trail.clone();
        path.push(target);
        let ratio = length(&path) / disc.length;
        eprintln!(
            "wall seed {seed}: {} at {:.2} m from the target; trail to the target {:.3} m, grid (disc) {:.3} m, point {:.3} m, ratio {ratio:.3}; robot drove {:.3} m in {:.2} s, {} contacts",
            m.outcome.name(),
            m.final_distance,
            length(&path),
            disc.length,
            point.length,
            m.distance,
            m.time,
            m.collisions
        );
        if m.finished && m.final_distance <= 0.5 {
            // The robot passed over the wall's top (grazing the corner, a contact the
            // metrics count, is allowed: `T` is the point robot's) and never entered it.
            assert!(
                trail.iter().any(|p| p.y > 1.5 && (p.x - 3.0).abs() <= 0.25),
                "seed {seed}"
            );
            let terrain = Terrain::of(&s);
            assert!(trail.iter().all(|p| !terrain.blocked(*p)), "seed {seed}");
            assert!(ratio <= 1.20, "seed {seed}: {ratio}");
            ratios.push(ratio);
        }
    }
    assert!(ratios.len() >= 4, "{ratios:?}");
    ratios.sort_by(f64::total_cmp);
    let n = ratios.len();
    let median = 0.5 * (ratios[(n - 1) / 2] + ratios[n / 2]);
    eprintln!("wall: median ratio {median:.3} over {n} arrivals");
    assert!(median <= 1.15, "{ratios:?}");
}

/// With mud on the straight line and a road beside it, the robot's way (its true trail) takes
/// the road, and at the terrain's speeds it is quicker than the straight line.
#[test]
fn a_faster_road_is_taken_when_it_is_quicker() {
    let s = load("path-road.toml");
    let (m, trail) = follow(&s);
    assert!(m.finished && m.final_distance <= 0.5, "{m:?}");
    let target = Point::new(6.0, 0.0);
    let mut path = trail.clone();
    path.push(target);
    let terrain = Terrain::of(&s);
    let on_road = path.iter().filter(|p| (2.0..=3.0).contains(&p.y)).count();
    assert!(on_road >= 1, "{path:?}");
    let snet_time = terrain.travel_time(&path, 1.0);
    let straight = terrain.travel_time(&[trail[0], target], 1.0);
    let reference =
        grid_reference(&s, trail[0], target, 1.0, 0.1, 0.05).unwrap_or_else(|e| panic!("{e}"));
    eprintln!(
        "road: trail {:.3} m, {snet_time:.2} s at F; straight {straight:.2} s; grid {:.3} m, {:.2} s",
        length(&path),
        reference.length,
        reference.time
    );
    // Straight through: 1 m of floor, 4 m of mud at 0.3, 1 m of floor (closed form 15.33 s).
    let closed = 1.0 + 4.0 / 0.3 + 1.0;
    assert!(
        (straight - closed).abs() < 0.01 * closed,
        "{straight} vs {closed}"
    );
    // The road is the quicker way, and the robot took it.
    assert!(snet_time < straight, "{snet_time} vs {straight}");
    assert!(
        reference.time < snet_time * 1.01,
        "{} vs {snet_time}",
        reference.time
    );
}

/// Issue 22's must for every S-Net behaviour, on the wall: `follow-path-snet` over layouts
/// 1–12 reaches the target (within the thesis's 0.5 m) every time, and its time against the
/// physical limit (the disc robot's shortest path at full speed, turns included) averages at
/// most 1.5. Measured 1.36 with the glide down `T`'s gradient; the stop-and-go hop it replaced
/// took 2.35, which fails it.
#[test]
fn the_path_follower_goes_round_the_wall_near_its_limit() {
    let mut runs = Vec::new();
    for seed in 1..=12u64 {
        let mut s = load("path-wall.toml");
        s.seed = seed;
        let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
        let m = sim.run().unwrap_or_else(|e| panic!("{e}"))[0];
        assert!(m.success(), "seed {seed}: {m:?}");
        runs.push(m);
    }
    let (ratios, mean) = crate::common::over_limit(&runs);
    assert!(mean <= 1.5, "time / limit {ratios:?}, mean {mean}");
}
