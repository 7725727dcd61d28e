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
                columns: None,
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

/// `n` robots doing S-Net work over `10 n` s-elements (issue 25's `world-snet`; at
/// `n = 100 000` it is the shipped `scenarios/scale-100k.toml`, a test checks): every robot
/// runs `to-source-snet` (the §5.1 S-Net robot: no temperature sensor; it surveys the
/// s-elements in radio range, localises in an s-clique's frame by ranging to its anchors and
/// glides to the hottest s-element its s-cliques know, asking again on the way). The robots
/// stand on a 2 m grid of `c = ⌈√n⌉` columns (one per 4 m², as [`scenario`]) in a square
/// world of half side `h`, the least multiple of `2k` above `c` with `k = ⌈√(n/1000)⌉`, so
/// that `k × k` sources (one per 1 000 robots, intensity 100) sit at round centres of a grid
/// `2h/k` apart: every robot's nearest source is within ~0.7·2h/k (≈ 45 m at 100 000), where
/// eq. 2.1's slope (≈ C/d² per m) still exceeds the 0.02 reading resolution across a 1 m
/// range. The s-elements (≈ 2.4 per m², range 1 m) form their s-cliques over the radio
/// inside the loop. No obstacles: the robots' grid fills the world.
pub fn scenario_snet(n: usize) -> Scenario {
    let c = (n as f64).sqrt().ceil() as u32;
    let k = (n as f64 / 1000.0).sqrt().ceil().max(1.0) as u32;
    let h = f64::from((c + 1).div_ceil(2 * k) * 2 * k);
    let step = 2.0 * h / f64::from(k);
    let sources = (0..k * k)
        .map(|i| SourceSpec {
            position: [
                -h + step * (0.5 + f64::from(i % k)),
                -h + step * (0.5 + f64::from(i / k)),
            ],
            intensity: 100.0,
            decay_per_visit: 0.0,
        })
        .collect();
    let mut robot = RobotSpec::new([-f64::from(c - 1), -f64::from(c - 1)], "to-source-snet");
    robot.radius = 0.25;
    robot.max_speed = 0.5;
    robot.count = u32::try_from(n).unwrap_or(u32::MAX);
    robot.spacing = Some(2.0);
    robot.columns = Some(c);
    Scenario {
        version: 1,
        name: format!("world-snet-{n}"),
        description: "world-snet benchmark".into(),
        seed: 1,
        time_step: 1.0 / 60.0,
        time_limit: 600.0,
        world: WorldSpec {
            min: [-h, -h],
            max: [h, h],
            obstacles: Vec::new(),
            random_obstacles: None,
            regions: Vec::new(),
        },
        sources,
        selements: Some(SelementSpec {
            count: Some(u32::try_from(10 * n).unwrap_or(u32::MAX)),
            area: None,
            positions: None,
            broadcast_range: 1.0,
            noise_variance: 1.0,
            ranging_sigma: 0.0,
            form_cliques_in_loop: true,
        }),
        robots: vec![robot],
        radio: RadioSpec {
            range: 1.0,
            ..RadioSpec::default()
        },
        home: None,
        energy: Default::default(),
        path: None,
        stripes: None,
    }
}

#[cfg(test)]
mod tests {
    /// The shipped `scenarios/scale-100k.toml` is [`super::scenario_snet`] at 100 000 robots
    /// (but its name and description), so `snet run` and `peers world-snet` run one world.
    #[test]
    fn the_shipped_scale_scenario_is_the_world_snet_bench() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenarios/scale-100k.toml");
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let shipped = snet_sim::scenario::Scenario::from_toml("scale-100k.toml", &text)
            .unwrap_or_else(|e| panic!("{e}"));
        let mut bench = super::scenario_snet(100_000);
        bench.name.clone_from(&shipped.name);
        bench.description.clone_from(&shipped.description);
        assert_eq!(shipped, bench);
        assert_eq!(bench.sources.len(), 100);
        assert_eq!(bench.world.max, [320.0, 320.0]);
    }
}
