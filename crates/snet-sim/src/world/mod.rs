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
    /// In contact with another robot at the end of the last step.
    touching_robot: bool,
    /// Onsets of contact with other robots so far.
    robot_contacts: u64,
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
    /// Regions of other speeds (none: every robot moves at its maximum speed).
    terrain: Option<crate::terrain::Terrain>,
    /// Scratch of the contact pass, per robot.
    touching: Vec<bool>,
    /// Scratch of [`Self::check_contacts`]: robot `i` touches another robot.
    touching_robots: Vec<bool>,
    deepest: Vec<f64>,
}

/// Where each robot of `s` starts by its spec (copies numbered consecutively, in spec order):
/// `count` copies side by side, one `spacing` apart along +y from `start` (or on a grid of
/// `columns`: [`crate::scenario::RobotSpec::copy_offset`]).
#[must_use]
pub fn declared_starts(s: &Scenario) -> Vec<[f64; 2]> {
    s.robots
        .iter()
        .flat_map(|spec| {
            (0..spec.count).map(move |k| {
                let [dx, dy] = spec.copy_offset(k);
                [spec.start[0] + dx, spec.start[1] + dy]
            })
        })
        .collect()
}

/// Penetration (m) beyond which a robot's end-of-step state is infeasible (§2.4) and rolled
/// back; contact resolution leaves overlaps far below it.
pub const PENETRATION_TOLERANCE: f64 = 0.02;

impl World {
    /// Builds the world of a validated scenario: arena walls around `world.min..world.max`,
    /// the explicit obstacles, the random ones ([`crate::scenario::random_obstacles`]), and one disc per robot
    /// (`count` copies side by side, one diameter apart along +y).
    pub fn new(s: &Scenario) -> Result<Self, WorldError> {
        Self::with_starts(s, &declared_starts(s))
    }

    /// As [`World::new`], robot `i` (copies numbered consecutively, in spec order) starting
    /// at `starts[i]` in place of its spec's start (the robots the simulation queues at Home);
    /// a robot without an entry starts at its spec's `start` ([`declared_starts`] gives every
    /// robot its entry, copies one `spacing` apart). A start outside the world is an
    /// [`WorldError::InvalidScenario`].
    pub fn with_starts(s: &Scenario, starts: &[[f64; 2]]) -> Result<Self, WorldError> {
        let issues = s.validate_world();
        if !issues.is_empty() {
            return Err(WorldError::InvalidScenario(issues.len()));
        }
        let outside = starts
            .iter()
            .filter(|p| (0..2).any(|k| !(s.world.min[k]..=s.world.max[k]).contains(&p[k])))
            .count();
        if outside > 0 {
            return Err(WorldError::InvalidScenario(outside));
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
        for o in s
            .world
            .obstacles
            .iter()
            .chain(&crate::scenario::random_obstacles(s))
        {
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
            for _ in 0..spec.count {
                let i = robots.len();
                let [x, y] = starts.get(i).copied().unwrap_or(spec.start);
                let body = bodies.insert(
                    RigidBodyBuilder::dynamic()
                        .translation(Vector::new(x as f32, y as f32))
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
                    touching_robot: false,
                    robot_contacts: 0,
                    rollbacks: 0,
                    last_feasible: (
                        Vector::new(x as f32, y as f32),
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
            terrain: (!s.world.regions.is_empty()).then(|| crate::terrain::Terrain::of(s)),
            touching: Vec::new(),
            touching_robots: Vec::new(),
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

    /// Robot `i`'s held motion: (forward −1/0/1, turn −1/0/1), as its primitives set them.
    pub fn held(&self, i: usize) -> Result<(f64, f64), WorldError> {
        let r = self.robots.get(i).ok_or(WorldError::NoRobot(i))?;
        Ok((f64::from(r.go), f64::from(r.turn)))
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

    /// Docks robot `i`: its task is over and it leaves the arena where it stands (a robot
    /// entering its Home station): its disc no longer takes part in the physics, so it blocks
    /// nobody; its position stays for the metrics.
    pub fn dock(&mut self, i: usize) -> Result<(), WorldError> {
        self.park(i)?;
        let r = self.robots.get(i).ok_or(WorldError::NoRobot(i))?;
        let handles: Vec<ColliderHandle> = self.bodies[r.body].colliders().to_vec();
        for h in handles {
            if let Some(c) = self.colliders.get_mut(h) {
                c.set_enabled(false);
            }
        }
        Ok(())
    }

    /// Advances one fixed time step: every robot's velocity is set from its primitives (along
    /// its current heading), then rapier resolves contacts.
    pub fn step(&mut self) {
        for r in self.robots.iter().filter(|r| !r.parked) {
            let body = &mut self.bodies[r.body];
            let rot = body.rotation();
            // The floor's speed factor where the robot is (fig. 3.9: road, mud).
            let floor = self.terrain.as_ref().map_or(1.0, |t| {
                let p = body.translation();
                t.floor_speed(snet_core::math::Point::new(f64::from(p.x), f64::from(p.y))) as f32
            });
            let v = Vector::new(rot.cos(), rot.sin()) * (r.go * r.max_speed * floor);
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
        self.touching_robots.clear();
        self.touching_robots.resize(n, false);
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
                if robot_of(other).is_some() {
                    self.touching_robots[i] = true;
                }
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
            let robot = self.touching_robots[i];
            if robot && !r.touching_robot {
                r.robot_contacts += 1;
            }
            r.touching_robot = robot;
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

    /// Onsets of robot `i`'s contacts with other robots so far (part of [`Self::collisions`]).
    pub fn robot_contacts(&self, i: usize) -> Result<u64, WorldError> {
        self.robots
            .get(i)
            .map(|r| r.robot_contacts)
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

#[cfg(test)]
mod tests;
