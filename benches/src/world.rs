//! The world-step workload, set up like `shared/peers/rapier_bench`: N disc robots of radius
//! 0.25 m at one robot per 4 m², N/50 square obstacles, arena walls, dt = 1/60 s, 0.5 m/s.
//! Each step runs snet's full robot pipeline as far as it exists today: the event list, four
//! noisy temperature readings per robot, the on-board gradient behaviour, the primitives, the
//! rapier step, the feasibility check and contact counting. (No s-elements or radio yet.)

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use snet_sim::scenario::{
    Obstacle, RadioSpec, RobotSpec, Scenario, SelementSpec, SourceSpec, WorldSpec,
};

/// The scenario with `n` robots and `s` s-elements (uniform, outside obstacles; broadcast and
/// radio range 1 m, ~2.5 s-elements per m² at `s = 10 n`), whose s-clique formation runs
/// over the radio inside the loop.
pub fn scenario_with_selements(n: usize, s: u32) -> Scenario {
    let mut sc = scenario(n);
    sc.name = format!("world-step-{n}-{s}");
    sc.selements = Some(SelementSpec {
        count: Some(s),
        area: None,
        positions: None,
        broadcast_range: 1.0,
        noise_variance: 1.0,
        ranging_sigma: 0.0,
        form_cliques_in_loop: true,
    });
    sc.radio.range = 1.0;
    sc
}

/// The scenario with `n` robots.
pub fn scenario(n: usize) -> Scenario {
    let mut rng = ChaCha8Rng::seed_from_u64(12_345 + n as u64);
    let side = (4.0 * n as f64).sqrt().max(10.0);
    let h = side / 2.0;
    let obstacles: Vec<Obstacle> = (0..(n / 50).max(1))
        .map(|_| Obstacle {
            center: [
                (rng.random::<f64>() - 0.5) * (side - 4.0),
                (rng.random::<f64>() - 0.5) * (side - 4.0),
            ],
            edge: 1.0 + 2.0 * rng.random::<f64>(),
        })
        .collect();
    let mut robots = Vec::with_capacity(n);
    while robots.len() < n {
        let start = [
            (rng.random::<f64>() - 0.5) * (side - 2.0),
            (rng.random::<f64>() - 0.5) * (side - 2.0),
        ];
        let clear = obstacles.iter().all(|o| {
            (start[0] - o.center[0]).abs() > 0.5 * o.edge + 0.3
                || (start[1] - o.center[1]).abs() > 0.5 * o.edge + 0.3
        });
        if clear {
            robots.push(RobotSpec {
                start,
                heading: rng.random::<f64>() * std::f64::consts::TAU,
                radius: 0.25,
                max_speed: 0.5,
                max_turn_rate: std::f64::consts::PI,
                sensor_offset: 0.2,
                behaviour: "to-source-onboard".into(),
                count: 1,
                params: Default::default(),
                odometry_noise: 0.0,
                spacing: None,
            });
        }
    }
    Scenario {
        version: 1,
        name: format!("world-step-{n}"),
        description: "world-step benchmark".into(),
        seed: 1,
        time_step: 1.0 / 60.0,
        // Far beyond any bench run (the scenario check allows at most 1e9 steps).
        time_limit: 1e6,
        world: WorldSpec {
            min: [-h, -h],
            max: [h, h],
            obstacles,
            random_obstacles: None,
            regions: Vec::new(),
        },
        sources: vec![SourceSpec {
            position: [0.0, 0.0],
            intensity: 100.0,
            decay_per_visit: 0.0,
        }],
        selements: Some(SelementSpec {
            count: Some(1),
            area: None,
            positions: None,
            broadcast_range: 2.0,
            noise_variance: 1.0,
            ranging_sigma: 0.0,
            form_cliques_in_loop: false,
        }),
        robots,
        radio: RadioSpec::default(),
        home: None,
        energy: Default::default(),
        path: None,
        stripes: None,
    }
}
