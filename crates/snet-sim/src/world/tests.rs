//! Tests of [`super`].
use super::*;
use crate::scenario::random_obstacles;

fn scenario(extra_world: &str, robot: &str) -> Scenario {
    let text = format!(
        r#"
version = 1
name = "w"
time_step = 0.01
time_limit = 10.0
world = {{ min = [-5.0, -5.0], max = [5.0, 5.0]{extra_world} }}
robots = [{{ {robot}, behaviour = "to-source-onboard" }}]
"#
    );
    Scenario::from_toml("w.toml", &text).unwrap_or_else(|e| panic!("{e}"))
}

fn run(w: &mut World, steps: usize) {
    for _ in 0..steps {
        w.step();
    }
}

#[test]
fn go_forward_moves_at_the_maximum_speed() {
    let mut w = World::new(&scenario("", "start = [0.0, 0.0], max_speed = 1.0")).expect("valid");
    w.apply(0, Primitive::GoForward).expect("robot 0");
    run(&mut w, 100);
    let p = w.pose(0).expect("robot 0");
    assert!((p.x - 1.0).abs() < 0.02 && p.y.abs() < 1e-3, "{p:?}");
    w.apply(0, Primitive::StopGo).expect("robot 0");
    run(&mut w, 10);
    let q = w.pose(0).expect("robot 0");
    assert!((q.x - p.x).abs() < 1e-3, "stopped: {p:?} → {q:?}");
    w.apply(0, Primitive::GoBackward).expect("robot 0");
    run(&mut w, 50);
    assert!((w.pose(0).expect("robot 0").x - (q.x - 0.5)).abs() < 0.02);
}

#[test]
fn turning_at_the_maximum_rate() {
    let mut w = World::new(&scenario(
        "",
        "start = [0.0, 0.0], max_turn_rate = 3.141592653589793",
    ))
    .expect("valid");
    w.apply(0, Primitive::Turn(TurnDirection::CounterClockwise))
        .expect("robot 0");
    run(&mut w, 50);
    let h = w.pose(0).expect("robot 0").heading;
    assert!((h - std::f64::consts::FRAC_PI_2).abs() < 0.05, "{h}");
    w.apply(0, Primitive::StopTurn).expect("robot 0");
    w.apply(0, Primitive::GoForward).expect("robot 0");
    run(&mut w, 100);
    let p = w.pose(0).expect("robot 0");
    // Heading π/2: it moved along +y.
    assert!(p.x.abs() < 0.05 && (p.y - 1.0).abs() < 0.05, "{p:?}");
}

/// No tunnelling: a robot at 10 m/s aimed at a 0.2 m wall with dt = 0.01 never passes.
#[test]
fn a_fast_robot_never_passes_a_thin_wall() {
    // Overlapping squares make a 0.2 m thick wall at x ∈ [1.9, 2.1], y ∈ [−1, 1].
    let wall: String = (0..11)
        .map(|k| {
            format!(
                "{{ center = [2.0, {}], edge = 0.2 }}",
                -1.0 + 0.2 * f64::from(k)
            )
        })
        .collect::<Vec<_>>()
        .join(", ");
    let s = scenario(
        &format!(", obstacles = [{wall}]"),
        "start = [0.0, 0.0], max_speed = 10.0",
    );
    let mut w = World::new(&s).expect("valid");
    w.apply(0, Primitive::GoForward).expect("robot 0");
    let mut max_x = f64::NEG_INFINITY;
    for _ in 0..300 {
        w.step();
        max_x = max_x.max(w.pose(0).expect("robot 0").x);
    }
    // Wall face at 1.9, radius 0.1: the centre stays at ≤ 1.8 (plus contact slop).
    assert!(max_x < 1.85, "robot centre reached x = {max_x}");
    assert!(max_x > 1.7, "robot stopped early at {max_x}");
}

#[test]
fn arena_walls_hold_the_robots_in() {
    let mut w = World::new(&scenario("", "start = [0.0, 0.0], max_speed = 5.0")).expect("valid");
    w.apply(0, Primitive::GoForward).expect("robot 0");
    run(&mut w, 400);
    let p = w.pose(0).expect("robot 0");
    assert!(p.x < 5.0 && p.x > 4.7, "{p:?}");
}

#[test]
fn same_commands_same_bits() {
    let s = scenario(
        ", obstacles = [{ center = [1.0, 0.3], edge = 0.5 }]",
        "start = [0.0, 0.0], count = 3",
    );
    let drive = |w: &mut World| {
        for step in 0..300 {
            for i in 0..w.robot_count() {
                let p = if (step / 40 + i) % 3 == 0 {
                    Primitive::Turn(TurnDirection::Clockwise)
                } else {
                    Primitive::StopTurn
                };
                w.apply(i, p).expect("robot");
                w.apply(i, Primitive::GoForward).expect("robot");
            }
            w.step();
        }
        (0..w.robot_count())
            .map(|i| w.pose(i).expect("robot"))
            .collect::<Vec<_>>()
    };
    let a = drive(&mut World::new(&s).expect("valid"));
    let b = drive(&mut World::new(&s).expect("valid"));
    assert_eq!(a.len(), 3);
    for (p, q) in a.iter().zip(&b) {
        assert_eq!(
            (p.x.to_bits(), p.y.to_bits(), p.heading.to_bits()),
            (q.x.to_bits(), q.y.to_bits(), q.heading.to_bits())
        );
    }
}

#[test]
fn range_rays_hit_obstacles_walls_and_robots() {
    let s = scenario(
        ", obstacles = [{ center = [2.0, 0.0], edge = 0.2 }]",
        "start = [0.0, 0.0]",
    );
    let mut w = World::new(&s).expect("valid");
    w.step();
    // Face of the square at x = 1.9; straight behind, the arena wall at x = −5.
    let ahead = w.range(0, 0.0, 10.0).expect("robot 0").expect("hit");
    assert!((ahead - 1.9).abs() < 1e-3, "{ahead}");
    let behind = w
        .range(0, std::f64::consts::PI, 10.0)
        .expect("robot 0")
        .expect("hit");
    assert!((behind - 5.0).abs() < 1e-3, "{behind}");
    assert_eq!(w.range(0, 0.0, 1.0).expect("robot 0"), None, "out of range");
    let two = scenario("", "start = [0.0, 0.0], count = 2");
    let mut w = World::new(&two).expect("valid");
    w.step();
    // The copy stands 0.2 m along +y: its near edge is 0.1 m away.
    let up = w
        .range(0, std::f64::consts::FRAC_PI_2, 10.0)
        .expect("robot 0")
        .expect("hit");
    assert!((up - 0.1).abs() < 1e-3, "{up}");
}

#[test]
fn contacts_are_counted_and_feasibility_holds() {
    let s = scenario(
        ", obstacles = [{ center = [1.0, 0.0], edge = 0.2 }]",
        "start = [0.0, 0.0], max_speed = 2.0",
    );
    let mut w = World::new(&s).expect("valid");
    w.apply(0, Primitive::GoForward).expect("robot 0");
    run(&mut w, 100);
    assert_eq!(
        w.collisions(0).expect("robot 0"),
        1,
        "one contact onset with the block"
    );
    assert_eq!(
        w.rollbacks(0).expect("robot 0"),
        0,
        "contact resolution keeps the state feasible"
    );
    w.apply(0, Primitive::GoBackward).expect("robot 0");
    run(&mut w, 20);
    w.apply(0, Primitive::GoForward).expect("robot 0");
    run(&mut w, 40);
    assert_eq!(
        w.collisions(0).expect("robot 0"),
        2,
        "backing off and returning is a new contact"
    );
}

#[test]
fn an_infeasible_state_is_rolled_back() {
    let s = scenario(
        ", obstacles = [{ center = [2.0, 0.0], edge = 1.0 }]",
        "start = [0.0, 0.0]",
    );
    let mut w = World::new(&s).expect("valid");
    run(&mut w, 3);
    // Force the robot into the block, as a bad actuation model could.
    let h = w.robots[0].body;
    w.bodies[h].set_translation(Vector::new(2.0, 0.0), true);
    w.step();
    let p = w.pose(0).expect("robot 0");
    assert_eq!(w.rollbacks(0).expect("robot 0"), 1);
    assert!(
        p.x.abs() < 1e-6 && p.y.abs() < 1e-6,
        "back at the last feasible pose: {p:?}"
    );
}

/// Copies on a grid (`columns`): copy `k` at `start + ((k mod c)·d, ⌊k / c⌋·d)`, and random
/// obstacles clear of every copy, not only the first.
#[test]
fn copies_on_a_grid_and_obstacles_clear_of_every_copy() {
    let s = scenario(
        ", random_obstacles = { count = 30, edge = 0.5 }",
        "start = [-4.0, -4.0], count = 20, columns = 5, spacing = 2.0, radius = 0.2",
    );
    let starts = declared_starts(&s);
    assert_eq!(starts.len(), 20);
    assert_eq!(starts[0], [-4.0, -4.0]);
    assert_eq!(starts[4], [4.0, -4.0]);
    assert_eq!(starts[5], [-4.0, -2.0]);
    assert_eq!(starts[19], [4.0, 2.0]);
    let obstacles = random_obstacles(&s);
    assert_eq!(obstacles.len(), 30);
    for o in &obstacles {
        for p in &starts {
            let dx = ((p[0] - o.center[0]).abs() - 0.25).max(0.0);
            let dy = ((p[1] - o.center[1]).abs() - 0.25).max(0.0);
            assert!(dx.hypot(dy) >= 0.2, "{o:?} touches the copy at {p:?}");
        }
    }
    // The grid must fit the walls: a sixth column would stand at x = 6 m.
    let text = s
        .to_toml()
        .unwrap_or_default()
        .replace("columns = 5", "columns = 6");
    let err = Scenario::from_toml("w.toml", &text).expect_err("outside the walls");
    assert!(err.to_string().contains("robots[0].start"), "{err}");
}

#[test]
fn random_obstacles_are_seeded_and_clear_of_the_robots() {
    let s = scenario(
        ", random_obstacles = { count = 40, edge = 1.0 }",
        "start = [0.0, 0.0]",
    );
    let a = random_obstacles(&s);
    assert_eq!(a.len(), 40);
    assert_eq!(a, random_obstacles(&s), "same seed, same obstacles");
    for o in &a {
        let d = ((o.center[0].abs() - 0.5).max(0.0)).hypot((o.center[1].abs() - 0.5).max(0.0));
        assert!(d >= 0.1, "{o:?} touches the robot");
    }
    let mut t = s.clone();
    t.seed += 1;
    assert_ne!(a, random_obstacles(&t));
    // They are in the physics: the robot's rays now hit more than the walls.
    let mut w = World::new(&s).expect("valid");
    w.step();
    let hits = (0..16)
        .filter_map(|k| {
            w.range(0, f64::from(k) * std::f64::consts::TAU / 16.0, 20.0)
                .expect("robot 0")
        })
        .filter(|&r| r < 4.8)
        .count();
    assert!(hits > 0);
}

#[test]
fn errors() {
    let mut w = World::new(&scenario("", "start = [0.0, 0.0]")).expect("valid");
    assert_eq!(
        w.apply(3, Primitive::GoForward),
        Err(WorldError::NoRobot(3))
    );
    assert!(w.pose(1).is_err());
    let mut bad = scenario("", "start = [0.0, 0.0]");
    bad.time_step = -1.0;
    assert!(matches!(
        World::new(&bad),
        Err(WorldError::InvalidScenario(_))
    ));
}
