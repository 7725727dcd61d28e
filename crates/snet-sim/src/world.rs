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
    /// `(cos, sin)` of the heading, as the physics engine holds it.
    pub unit: snet_core::math::Vector,
}

/// A position and a unit heading vector `(cos θ, sin θ)`, world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Place {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// `(cos θ, sin θ)`.
    pub unit: snet_core::math::Vector,
}

impl Place {
    /// The heading θ, rad, in (−π, π].
    #[must_use]
    pub fn heading(&self) -> f64 {
        self.unit.y.atan2(self.unit.x)
    }
}

struct Robot {
    body: RigidBodyHandle,
    /// In contact with anything at the end of the last step.
    touching: bool,
    /// Contact onsets so far.
    collisions: u64,
    /// Steps whose end state was infeasible and was rolled back.
    rollbacks: u64,
    /// Pose at the end of the last feasible step.
    last_feasible: (Vector, Rotation),
    max_speed: f32,
    max_turn: f32,
    /// −1, 0 or 1 times the maximum linear speed.
    go: f32,
    /// −1, 0 or 1 times the maximum rotational speed.
    turn: f32,
    /// Parked: its task is over and it brakes (an immovable disc).
    parked: bool,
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
    /// The fixed body that carries the obstacles and walls.
    ground: RigidBodyHandle,
    /// Scratch of the contact pass, per robot.
    touching: Vec<bool>,
    deepest: Vec<f64>,
}

/// Penetration (m) beyond which a robot's end-of-step state is infeasible (§2.4) and rolled
/// back; contact resolution leaves overlaps far below it.
pub const PENETRATION_TOLERANCE: f64 = 0.02;

impl World {
    /// Builds the world of a validated scenario: arena walls around `world.min..world.max`,
    /// the explicit obstacles, the random ones ([`random_obstacles`]), and one disc per robot
    /// (`count` copies side by side, one diameter apart along +y).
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
        for o in s.world.obstacles.iter().chain(&random_obstacles(s)) {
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
                        // Continuous collision detection where a step can carry the robot
                        // half its diameter or more; it costs time on slow crowds.
                        .ccd_enabled(spec.max_speed * s.time_step >= 0.5 * spec.radius)
                        .can_sleep(false),
                );
                // user_data: robot index + 1 (0 marks obstacles and walls).
                colliders.insert_with_parent(
                    ColliderBuilder::ball(spec.radius as f32)
                        .friction(0.0)
                        .user_data(robots.len() as u128 + 1),
                    body,
                    &mut bodies,
                );
                robots.push(Robot {
                    body,
                    touching: false,
                    collisions: 0,
                    rollbacks: 0,
                    last_feasible: (
                        Vector::new(spec.start[0] as f32, y as f32),
                        Rotation::new(spec.heading as f32),
                    ),
                    max_speed: spec.max_speed as f32,
                    max_turn: spec.max_turn_rate as f32,
                    go: 0.0,
                    turn: 0.0,
                    parked: false,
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
            ground,
            touching: Vec::new(),
            deepest: Vec::new(),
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

    /// Parks robot `i`: its task is over and it brakes, so other robots cannot push it (its
    /// disc becomes a fixed body; contacts with it still count).
    pub fn park(&mut self, i: usize) -> Result<(), WorldError> {
        let r = self.robots.get_mut(i).ok_or(WorldError::NoRobot(i))?;
        if !r.parked {
            r.parked = true;
            (r.go, r.turn) = (0.0, 0.0);
            let body = &mut self.bodies[r.body];
            body.set_linvel(Vector::new(0.0, 0.0), true);
            body.set_angvel(0.0, true);
            body.set_body_type(RigidBodyType::Fixed, true);
        }
        Ok(())
    }

    /// Advances one fixed time step: every robot's velocity is set from its primitives (along
    /// its current heading), then rapier resolves contacts.
    pub fn step(&mut self) {
        for r in self.robots.iter().filter(|r| !r.parked) {
            let body = &mut self.bodies[r.body];
            let rot = body.rotation();
            let v = Vector::new(rot.cos(), rot.sin()) * (r.go * r.max_speed);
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
        self.check_contacts();
    }

    /// One pass over each robot's contacts: counts contact onsets, and runs the §2.4
    /// feasibility check and its handler: a robot that ends a step deeper than
    /// [`PENETRATION_TOLERANCE`] in an obstacle or wall (rapier's own contact depths against
    /// fixed colliders) is put back at its pose at the end of its last feasible step, at rest.
    fn check_contacts(&mut self) {
        // One pass over the active contact pairs (cheaper than asking the contact graph robot
        // by robot in large crowds).
        let n = self.robots.len();
        self.touching.clear();
        self.touching.resize(n, false);
        self.deepest.clear();
        self.deepest.resize(n, 0.0);
        let robot_of = |c: ColliderHandle| -> Option<usize> {
            let data = self.colliders.get(c)?.user_data;
            usize::try_from(data).ok()?.checked_sub(1)
        };
        let fixed =
            |c: ColliderHandle| self.colliders.get(c).and_then(|c| c.parent()) == Some(self.ground);
        for pair in self.narrow_phase.contact_pairs() {
            if !pair.has_any_active_contact() {
                continue;
            }
            for (me, other) in [
                (pair.collider1, pair.collider2),
                (pair.collider2, pair.collider1),
            ] {
                let Some(i) = robot_of(me).filter(|&i| i < n) else {
                    continue;
                };
                self.touching[i] = true;
                if fixed(other) {
                    for m in pair.manifolds() {
                        for p in &m.points {
                            self.deepest[i] = self.deepest[i].max(f64::from(-p.dist));
                        }
                    }
                }
            }
        }
        for (i, r) in self.robots.iter_mut().enumerate() {
            let touching = self.touching[i];
            if touching && !r.touching {
                r.collisions += 1;
            }
            r.touching = touching;
            let body = &mut self.bodies[r.body];
            if self.deepest[i] > PENETRATION_TOLERANCE {
                let (t0, a0) = r.last_feasible;
                body.set_translation(t0, true);
                body.set_rotation(a0, true);
                body.set_linvel(Vector::new(0.0, 0.0), true);
                body.set_angvel(0.0, true);
                r.rollbacks += 1;
            } else {
                r.last_feasible = (body.translation(), *body.rotation());
            }
        }
    }

    /// Contact onsets of robot `i` so far (with obstacles, walls or robots).
    pub fn collisions(&self, i: usize) -> Result<u64, WorldError> {
        self.robots
            .get(i)
            .map(|r| r.collisions)
            .ok_or(WorldError::NoRobot(i))
    }

    /// Steps of robot `i` rolled back by the feasibility handler.
    pub fn rollbacks(&self, i: usize) -> Result<u64, WorldError> {
        self.robots
            .get(i)
            .map(|r| r.rollbacks)
            .ok_or(WorldError::NoRobot(i))
    }

    /// The true range (m) from robot `i`'s centre along `bearing` (rad, robot frame: 0 is
    /// straight ahead) to the nearest obstacle, wall or other robot within `max_range`, by a
    /// ray cast (the `R(x, y, θ)` of eq. 2.3). `None` when nothing is in range. The broad phase
    /// is built by [`Self::step`], so cast after the first step.
    pub fn range(&self, i: usize, bearing: f64, max_range: f64) -> Result<Option<f64>, WorldError> {
        let r = self.robots.get(i).ok_or(WorldError::NoRobot(i))?;
        let b = &self.bodies[r.body];
        let a = b.rotation().angle() + bearing as f32;
        let ray = Ray::new(b.translation(), Vector::new(a.cos(), a.sin()));
        let filter = QueryFilter::default().exclude_rigid_body(r.body);
        let qp = self.broad_phase.as_query_pipeline(
            self.narrow_phase.query_dispatcher(),
            &self.bodies,
            &self.colliders,
            filter,
        );
        Ok(qp
            .cast_ray(&ray, max_range as f32, true)
            .map(|(_, toi)| f64::from(toi)))
    }

    /// Robot `i`'s true position and unit heading vector (world frame): the pose without the
    /// `atan2` of [`Self::pose`]'s heading.
    pub fn place(&self, i: usize) -> Result<Place, WorldError> {
        let r = self.robots.get(i).ok_or(WorldError::NoRobot(i))?;
        let b = &self.bodies[r.body];
        let (t, rot) = (b.translation(), b.rotation());
        Ok(Place {
            x: f64::from(t.x),
            y: f64::from(t.y),
            unit: snet_core::math::Vector::new(f64::from(rot.cos()), f64::from(rot.sin())),
        })
    }

    /// Robot `i`'s true pose (world frame).
    pub fn pose(&self, i: usize) -> Result<TruePose, WorldError> {
        let r = self.robots.get(i).ok_or(WorldError::NoRobot(i))?;
        let b = &self.bodies[r.body];
        let t = b.translation();
        let rot = b.rotation();
        Ok(TruePose {
            x: f64::from(t.x),
            y: f64::from(t.y),
            heading: f64::from(rot.angle()),
            unit: snet_core::math::Vector::new(f64::from(rot.cos()), f64::from(rot.sin())),
        })
    }
}

/// The scenario's random obstacles: `count` squares with centres uniform in the world, drawn
/// from the run's layout stream; a square that would touch a robot's start disc is drawn
/// again (at most 1000 tries each, then skipped), so a valid scenario stays feasible.
#[must_use]
pub fn random_obstacles(s: &Scenario) -> Vec<crate::scenario::Obstacle> {
    use rand::RngExt;
    let Some(spec) = s.world.random_obstacles else {
        return Vec::new();
    };
    let mut rng = crate::rng::stream(s.seed, None, crate::rng::Purpose::Layout);
    let (min, max) = (s.world.min, s.world.max);
    let clear = |c: [f64; 2]| {
        s.robots.iter().all(|r| {
            let dx = ((r.start[0] - c[0]).abs() - 0.5 * spec.edge).max(0.0);
            let dy = ((r.start[1] - c[1]).abs() - 0.5 * spec.edge).max(0.0);
            dx * dx + dy * dy >= r.radius * r.radius
        })
    };
    let mut out = Vec::with_capacity(spec.count as usize);
    for _ in 0..spec.count {
        for _ in 0..1000 {
            let c = [
                min[0] + (max[0] - min[0]) * rng.random::<f64>(),
                min[1] + (max[1] - min[1]) * rng.random::<f64>(),
            ];
            if clear(c) {
                out.push(crate::scenario::Obstacle {
                    center: c,
                    edge: spec.edge,
                });
                break;
            }
        }
    }
    out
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
}
