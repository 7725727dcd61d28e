//! §5.3: robots shuttle between Home and the source (`back-and-forth-onboard`), each visit
//! lowering the source.

use snet_core::math::Point;
use snet_sim::shuttle::follow::REJECT;
use snet_sim::shuttle::snet::WAYPOINT;
use snet_sim::sim::Simulation;

use crate::common::load;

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
    // Home at the origin (the scenario's `[home]`), the source where the scenario puts it.
    let leg = s.sources[0].position[0].hypot(s.sources[0].position[1]);
    let ideal = 3.0 * 2.0 * leg / 10.0;
    assert!(
        m.time >= ideal && m.time <= 2.0 * ideal,
        "{} s vs {ideal} s",
        m.time
    );
    // Each leg may start and end short of its ends: Home is reached where the mean Home
    // reading is 0.9 H (r = √(1/0.9² − 1) = 0.484 m), the source where r/(r² + 1) < 0.3
    // (r < 0.334 m): 6 legs, each at least L − 0.818 m.
    let short = (1.0f64 / 0.81 - 1.0).sqrt() + (1.0 - 0.64f64.sqrt()) / 0.6;
    assert!(m.distance >= 6.0 * (leg - short), "{m:?}");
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

/// The §5.3 stripes on a dense layout (3 000 s-elements): every s-element within half a
/// stripe (less 1 cm) of the Home → hottest line is white, and the stripes across that line,
/// measured from the s-elements' bits along its normal, are 5 m wide within 20 %.
#[test]
fn the_white_stripe_holds_the_home_source_line_and_stripes_are_5_m() {
    let mut s = load("thesis-5.3-snet.toml");
    if let Some(e) = s.selements.as_mut() {
        e.count = Some(3000);
    }
    let sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
    let snap = sim.snapshot();
    let (home, hot) = {
        let pattern = snap
            .selements
            .iter()
            .filter(|e| e.pattern.is_some())
            .count();
        assert_eq!(pattern, snap.selements.len(), "every s-element has a bit");
        let p = snet_sim::assembly::home_point(
            &s,
            &snet_core::field::SourceField::new(vec![
                snet_core::field::Source::new(Point::new(10.0, 20.0), 100.0)
                    .unwrap_or_else(|e| panic!("{e}")),
            ]),
        )
        .unwrap_or_else(|| panic!("no Home"));
        let hottest = snap
            .selements
            .iter()
            .max_by(|a, b| {
                a.reading
                    .unwrap_or(0.0)
                    .total_cmp(&b.reading.unwrap_or(0.0))
            })
            .map(|e| e.position)
            .unwrap_or_default();
        ([p.x, p.y], hottest)
    };
    // The robots start at Home.
    let r0 = snap.robots[0].pose;
    assert!(
        (r0.x - home[0]).hypot(r0.y - home[1]) < 1e-3,
        "{r0:?} vs {home:?}"
    );
    let (ux, uy) = (hot[0] - home[0], hot[1] - home[1]);
    let len = ux.hypot(uy);
    let (ux, uy) = (ux / len, uy / len);
    // Signed offset from the line (left normal) and position along it.
    let offset = |p: [f64; 2]| -uy * (p[0] - home[0]) + ux * (p[1] - home[1]);
    let along = |p: [f64; 2]| ux * (p[0] - home[0]) + uy * (p[1] - home[1]);
    let on_line: Vec<_> = snap
        .selements
        .iter()
        .filter(|e| offset(e.position).abs() < 2.49 && (0.0..=len).contains(&along(e.position)))
        .collect();
    assert!(on_line.len() > 100, "{}", on_line.len());
    assert!(on_line.iter().all(|e| e.pattern == Some(true)));
    // Widths: sort the s-elements near the line's middle by offset; a boundary lies midway
    // between neighbours of different bits; interior stripes are boundary to boundary.
    let mut band: Vec<(f64, bool)> = snap
        .selements
        .iter()
        .filter(|e| (along(e.position) - 0.5 * len).abs() < 3.0)
        .map(|e| (offset(e.position), e.pattern == Some(true)))
        .collect();
    band.sort_by(|a, b| a.0.total_cmp(&b.0));
    let edges: Vec<f64> = band
        .windows(2)
        .filter(|w| w[0].1 != w[1].1)
        .map(|w| 0.5 * (w[0].0 + w[1].0))
        .collect();
    assert!(edges.len() >= 3, "{edges:?}");
    for w in edges.windows(2) {
        let width = w[1] - w[0];
        assert!((width - 5.0).abs() <= 1.0, "stripe {width} m: {edges:?}");
    }
}

/// With the S-Net, 1, 2 and 3 robots complete 2 round trips with no robot–robot contact in
/// at least 4 of seeds 1–5 (the thesis too reports layouts where robots get lost: "caused by
/// some particular distributions of s-elements"); every robot ends done or with a named
/// outcome.
#[test]
fn snet_robots_complete_their_trips_without_contact() {
    for n in 1..=3u32 {
        let mut clean = 0;
        for seed in 1..=5u64 {
            let mut s = load("thesis-5.3-snet.toml");
            s.seed = seed;
            s.robots[0].count = n;
            let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
            let m = sim.run().unwrap_or_else(|e| panic!("{e}"));
            let ok = m
                .iter()
                .all(|r| r.finished && r.trips == 2 && r.robot_contacts == 0);
            eprintln!(
                "{n} robots, seed {seed}: {}",
                m.iter()
                    .map(|r| format!(
                        "{} {:.2} s, {} trips, {} contacts",
                        r.outcome.name(),
                        r.time,
                        r.trips,
                        r.robot_contacts
                    ))
                    .collect::<Vec<_>>()
                    .join("; ")
            );
            clean += usize::from(ok);
        }
        assert!(clean >= 4, "{n} robots: {clean}/5 clean runs");
    }
}

/// Faults: with loss 0.3 and bit-error rate 10⁻³ on every channel the S-Net robots complete a
/// trip or end with a named outcome; nothing panics.
#[test]
fn snet_robots_under_loss_and_bit_errors() {
    for seed in 1..=3u64 {
        let mut s = load("thesis-5.3-snet.toml");
        s.seed = seed;
        s.radio.loss = 0.3;
        s.radio.bit_error_rate = 1e-3;
        let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
        let m = sim.run().unwrap_or_else(|e| panic!("{e}"));
        for r in &m {
            eprintln!(
                "seed {seed}: {} after {:.2} s, {} trips",
                r.outcome.name(),
                r.time,
                r.trips
            );
            assert!(r.trips >= 1 || r.outcome.name() != "done", "{r:?}");
        }
    }
}

/// On the shared medium (IEEE 802.15.4's 250 kbit/s) the answers to "is Home around" come
/// over the service's reply window, at 10 m/s a metre of travel: the robots orient standing
/// still for each round (`shuttle::snet::ORIENT_STEP`) and drive the orienting leg back when
/// its far end gives no fix. This layout (replication 3 of `experiments/radio-snet.toml`)
/// lost robot 0 before: one fix on the way out, too few answers at the leg's end, and a
/// fit through fixes taken while driving that turned its lanes by 90°.
#[test]
fn snet_robots_orient_over_the_shared_medium() {
    let mut s = load("thesis-5.3-snet.toml");
    s.seed = 7_862_637_804_313_477_842;
    s.radio.medium = snet_sim::scenario::MediumKind::Shared;
    s.radio.bandwidth = 250_000.0;
    let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
    let m = sim.run().unwrap_or_else(|e| panic!("{e}"));
    for r in &m {
        assert!(r.finished && r.trips == 2, "{r:?}");
        let limit = r.limit.unwrap_or(f64::NAN);
        // Within issue 22's 1.5 × the limit (1.14 over the experiment's twelve layouts).
        assert!(r.time <= 1.5 * limit, "{} s, limit {limit} s", r.time);
    }
}

/// Home is found over the radio: the flood's Home (where the robots start) is the origin with
/// the lowest reading on the wire's fixed point (ties: the smaller ID), on a lossless radio
/// and with loss 0.3; the flood's messages are on the run's radio counters before the first
/// step.
#[test]
fn the_flood_finds_home_over_the_radio() {
    for loss in [0.0, 0.3] {
        for seed in 1..=3u64 {
            let mut s = load("thesis-5.3-snet.toml");
            s.seed = seed;
            s.radio.loss = loss;
            let sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
            let snap = sim.snapshot();
            let origins: std::collections::BTreeSet<u32> =
                snap.cliques.iter().map(|c| c.origin).collect();
            let home = snap
                .selements
                .iter()
                .filter(|e| origins.contains(&e.id))
                .min_by_key(|e| {
                    (
                        snet_core::protocol::Reading::saturating(e.reading.unwrap_or(0.0)),
                        e.id,
                    )
                })
                .unwrap_or_else(|| panic!("no origin"));
            let r0 = snap.robots[0].pose;
            assert!(
                (r0.x - home.position[0]).hypot(r0.y - home.position[1]) < 1e-3,
                "loss {loss} seed {seed}: robots at ({}, {}), coldest origin {:?}",
                r0.x,
                r0.y,
                home.position
            );
            let radio = sim.run_metrics().radio;
            eprintln!(
                "loss {loss} seed {seed}: flood {} messages, {} bits",
                radio.sent, radio.bits
            );
            assert!(radio.sent > 0);
        }
    }
}

/// One S-Net robot, 10 round trips, seeds 1–12, with odometry noise σ = 0.03 (each step's
/// translation and rotation × (1 + σ·z)): the return Home's true distance from Home
/// (`home_miss`; the robot starts there), with the stripe readings on (the default) and off (`follow = 0`,
/// open-loop lanes: the ablation). Margin: 1.5 m is the lanes' inset from the edge they
/// follow; a robot farther off has left its lane's side of the edge.
fn home_misses(follow: f64) -> Vec<f64> {
    (1..=12u64)
        .map(|seed| {
            let mut s = load("thesis-5.3-snet.toml");
            s.seed = seed;
            s.robots[0].count = 1;
            s.robots[0].odometry_noise = 0.03;
            s.robots[0].params.insert("trips".into(), 10.0);
            s.robots[0].params.insert("follow".into(), follow);
            let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
            let m = sim.run().unwrap_or_else(|e| panic!("{e}"))[0];
            eprintln!("follow {follow}, seed {seed}: {m:?}");
            if m.finished && m.trips == 10 {
                m.home_miss.unwrap_or(f64::INFINITY)
            } else {
                f64::INFINITY
            }
        })
        .collect()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    0.5 * (v[v.len() / 2 - 1] + v[v.len() / 2])
}

/// Stripe following matters (issue 22): with σ = 0.03 open-loop lanes miss Home (measured:
/// median 2.65 m, 10 of 12 beyond 1.5 m), the stripe followers return within 1.5 m in at
/// least 9 of 12 (measured 10, median 0.87 m). At σ = 0.02 the open-loop lanes' median miss
/// was 1.9 m once Home is placed by the orienting fit (2.8 m when Home was the robot's
/// start); at σ = 0.05 the followers miss too (median 2.5 m).
#[test]
fn stripe_readings_bring_noisy_odometry_home_and_open_loop_lanes_miss_it() {
    let open = home_misses(0.0);
    let follow = home_misses(1.0);
    eprintln!("open loop {open:?}\nfollowing {follow:?}");
    let far = |v: &[f64]| v.iter().filter(|m| **m > 1.5).count();
    assert!(far(&open) >= 8 && median(open.clone()) >= 2.0, "{open:?}");
    assert!(
        far(&follow) <= 3 && median(follow.clone()) <= 1.0,
        "{follow:?}"
    );
}

/// Issue 22's bar for §5.3 (one robot, one trip): ≤ 1.15× the physical limit per round trip.
/// The S-Net robot places the source from fixes in Home's frame in its first half metre and
/// follows the stripes out and back, so every layout (seeds 1–12) stays under the bar, and its
/// visit counts at the hottest s-element (within the 0.3 m arrival radius and a margin).
#[test]
fn the_first_trip_follows_the_stripes_within_the_limit_bar() {
    let mut worst = 0.0f64;
    for seed in 1..=12u64 {
        let mut s = load("thesis-5.3-snet.toml");
        s.seed = seed;
        s.robots[0].count = 1;
        s.robots[0].params.insert("trips".into(), 1.0);
        let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
        let m = sim.run().unwrap_or_else(|e| panic!("{e}"));
        let hottest = sim.stripes().map(|p| p.hottest_at).expect("a pattern");
        let r = &m[0];
        assert!(
            r.finished && r.trips == 1 && r.visits == 1,
            "seed {seed}: {r:?}"
        );
        let ratio = r.time_over_limit().expect("a limit");
        worst = worst.max(ratio);
        assert!(ratio <= 1.15, "seed {seed}: {ratio:.3}× the limit");
        // The visit counts within the arrival radius of the out lane's end, the hottest
        // s-element shifted by the follower's lateral correction (readings farther than
        // `REJECT` off its mean are outliers), and the source is a little off the hottest
        // s-element: the miss is at most the sum.
        let source = Point::new(s.sources[0].position[0], s.sources[0].position[1]);
        let bound = (hottest - source).norm() + WAYPOINT + REJECT;
        let miss = r.visit_miss.expect("a visit");
        assert!(
            miss <= bound,
            "seed {seed}: visit {miss:.2} m from the source > {bound:.2}"
        );
    }
    eprintln!("worst of 12: {worst:.3}× the limit");
}

/// Issue 22's bar for §5.3 teams: ten robots × ten round trips, seeds 1–12, clean and at noise
/// variance 10: every robot done, and the mean over robots of time / limit ≤ 1.15 (the
/// issue's "≤ 1.15× per round trip"). Every robot's trips end at Home itself (the limit's
/// Home), not at its place in the queue. Before the place-based collision rule
/// (`shuttle::watch::PlaceWatch`) robots stopped for teammates behind them: 1.18× clean.
#[test]
fn ten_robots_shuttle_ten_trips_within_the_limit_bar() {
    for noise in [0.0, 10.0] {
        let mut ratios = Vec::new();
        for seed in 1..=12u64 {
            let mut s = load("thesis-5.3-snet.toml");
            s.seed = seed;
            s.robots[0].count = 10;
            s.robots[0].params.insert("trips".into(), 10.0);
            if let Some(e) = s.selements.as_mut() {
                e.noise_variance = noise;
            }
            let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
            let m = sim.run().unwrap_or_else(|e| panic!("{e}"));
            for r in &m {
                assert!(
                    r.finished && r.trips == 10,
                    "noise {noise}, seed {seed}: {r:?}"
                );
                let home_miss = r.home_miss.expect("round trips");
                assert!(
                    home_miss <= 1.5,
                    "noise {noise}, seed {seed}: a return {home_miss:.2} m from Home"
                );
                ratios.push(r.time_over_limit().expect("a limit"));
            }
        }
        let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
        eprintln!(
            "noise {noise}: mean {mean:.3}× the limit over {} robots",
            ratios.len()
        );
        assert!(mean <= 1.15, "noise {noise}: {mean:.3}× the limit");
    }
}
