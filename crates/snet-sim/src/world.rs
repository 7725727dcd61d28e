//! The physical world of §2.1 on rapier2d: robots as dynamic discs driven by the motion
//! primitives, static square obstacles (which may overlap) and arena walls.
//!
//! rapier works in `f32` with its own (glam) vector types; this module is the one place that
//! converts them, so the rest of snet stays in `f64` world-frame metres and radians. Robots
//! are dynamic bodies whose velocity is set every step from their primitive state (a
//! velocity-based kinematic body would pass through fixed obstacles), with continuous collision
//! detection so that a fast robot cannot tunnel through a thin wall.

use crate::scenario::Scenario;
use rapier2d::prelude::*;
use thiserror::Error;

/// Thickness of the arena walls, m.
const WALL_THICKNESS: f32 = 0.5;

/// A world that cannot be built.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum WorldError {
    /// The scenario did not validate; build worlds only from validated scenarios.
    #[error("the scenario is invalid ({0} problems); validate it first")]
    InvalidScenario(usize),
    /// A robot index that does not exist.
    #[error("no robot {0}")]
    NoRobot(usize),
}

/// Direction of a turn primitive.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum TurnDirection {
    /// Counter-clockwise (positive angular velocity).
    CounterClockwise,
    /// Clockwise.
    Clockwise,
}

/// The primitive behaviours of §2.1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Primitive {
    /// Rotate at the maximum rotational speed.
    Turn(TurnDirection),
    /// Move along the robot's +x axis at the maximum linear speed.
    GoForward,
    /// Move along −x at the maximum linear speed.
    GoBackward,
    /// Stop rotating.
    StopTurn,
    /// Stop moving.
    StopGo,
}

/// A robot's pose in the world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TruePose {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// Heading, rad, in (−π, π].
    pub heading: f64,
}

struct Robot {
    body: RigidBodyHandle,
    max_speed: f32,
    max_turn: f32,
    /// −1, 0 or 1 times the maximum linear speed.
    go: f32,
    /// −1, 0 or 1 times the maximum rotational speed.
    turn: f32,
}

/// The rapier world of one run.
pub struct World {
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    pipeline: PhysicsPipeline,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    islands: IslandManager,
    ccd: CCDSolver,
    params: IntegrationParameters,
    robots: Vec<Robot>,
}

impl World {
    /// Builds the world of a validated scenario: arena walls around `world.min..world.max`,
    /// the explicit obstacles (random ones are placed by the simulator with its seed), and one
    /// disc per robot (`count` copies side by side, one diameter apart along +y).
    pub fn new(s: &Scenario) -> Result<Self, WorldError> {
        let issues = s.validate();
        if !issues.is_empty() {
            return Err(WorldError::InvalidScenario(issues.len()));
        }
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let ground = bodies.insert(RigidBodyBuilder::fixed());
        let (min, max) = (s.world.min, s.world.max);
        let (cx, cy) = (
            0.5 * (min[0] + max[0]) as f32,
            0.5 * (min[1] + max[1]) as f32,
        );
        let (hx, hy) = (
            0.5 * (max[0] - min[0]) as f32,
            0.5 * (max[1] - min[1]) as f32,
        );
        let t = WALL_THICKNESS;
        for (x, y, wx, wy) in [
            (cx, cy - hy - 0.5 * t, hx + t, 0.5 * t),
            (cx, cy + hy + 0.5 * t, hx + t, 0.5 * t),
            (cx - hx - 0.5 * t, cy, 0.5 * t, hy + t),
            (cx + hx + 0.5 * t, cy, 0.5 * t, hy + t),
        ] {
            colliders.insert_with_parent(
                ColliderBuilder::cuboid(wx, wy).translation(Vector::new(x, y)),
                ground,
                &mut bodies,
            );
        }
        for o in &s.world.obstacles {
            let h = 0.5 * o.edge as f32;
            colliders.insert_with_parent(
                ColliderBuilder::cuboid(h, h)
                    .translation(Vector::new(o.center[0] as f32, o.center[1] as f32)),
                ground,
                &mut bodies,
            );
        }
        let mut robots = Vec::new();
        for spec in &s.robots {
            for k in 0..spec.count {
                let y = spec.start[1] + 2.0 * spec.radius * f64::from(k);
                let body = bodies.insert(
                    RigidBodyBuilder::dynamic()
                        .translation(Vector::new(spec.start[0] as f32, y as f32))
                        .rotation(spec.heading as f32)
                        .ccd_enabled(true)
                        .can_sleep(false),
                );
                colliders.insert_with_parent(
                    ColliderBuilder::ball(spec.radius as f32).friction(0.0),
                    body,
                    &mut bodies,
                );
                robots.push(Robot {
                    body,
                    max_speed: spec.max_speed as f32,
                    max_turn: spec.max_turn_rate as f32,
                    go: 0.0,
                    turn: 0.0,
                });
            }
        }
        let params = IntegrationParameters {
            dt: s.time_step as f32,
            ..IntegrationParameters::default()
        };
        Ok(Self {
            bodies,
            colliders,
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            pipeline: PhysicsPipeline::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            islands: IslandManager::new(),
            ccd: CCDSolver::new(),
            params,
            robots,
        })
    }

    /// Number of robots.
    #[must_use]
    pub fn robot_count(&self) -> usize {
        self.robots.len()
    }

    /// Applies a primitive to robot `i`; it holds until another primitive changes it.
    pub fn apply(&mut self, i: usize, p: Primitive) -> Result<(), WorldError> {
        let r = self.robots.get_mut(i).ok_or(WorldError::NoRobot(i))?;
        match p {
            Primitive::Turn(TurnDirection::CounterClockwise) => r.turn = 1.0,
            Primitive::Turn(TurnDirection::Clockwise) => r.turn = -1.0,
            Primitive::StopTurn => r.turn = 0.0,
            Primitive::GoForward => r.go = 1.0,
            Primitive::GoBackward => r.go = -1.0,
            Primitive::StopGo => r.go = 0.0,
        }
        Ok(())
    }

    /// Advances one fixed time step: every robot's velocity is set from its primitives (along
    /// its current heading), then rapier resolves contacts.
    pub fn step(&mut self) {
        for r in &self.robots {
            let body = &mut self.bodies[r.body];
            let a = body.rotation().angle();
            let v = Vector::new(a.cos(), a.sin()) * (r.go * r.max_speed);
            body.set_linvel(v, true);
            body.set_angvel(r.turn * r.max_turn, true);
        }
        self.pipeline.step(
            Vector::new(0.0, 0.0),
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
    }

    /// Robot `i`'s true pose (world frame).
    pub fn pose(&self, i: usize) -> Result<TruePose, WorldError> {
        let r = self.robots.get(i).ok_or(WorldError::NoRobot(i))?;
        let b = &self.bodies[r.body];
        let t = b.translation();
        Ok(TruePose {
            x: f64::from(t.x),
            y: f64::from(t.y),
            heading: f64::from(b.rotation().angle()),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenario(extra_world: &str, robot: &str) -> Scenario {
        let text = format!(
            r#"
version = 1
name = "w"
time_step = 0.01
time_limit = 10.0
world = {{ min = [-5.0, -5.0], max = [5.0, 5.0]{extra_world} }}
robots = [{{ {robot}, behaviour = "test" }}]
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
        let mut w =
            World::new(&scenario("", "start = [0.0, 0.0], max_speed = 1.0")).expect("valid");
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
        let mut w =
            World::new(&scenario("", "start = [0.0, 0.0], max_speed = 5.0")).expect("valid");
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
}
