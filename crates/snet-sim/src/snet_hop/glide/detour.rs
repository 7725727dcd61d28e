//! The glide's detour round an obstacle (`follow-path-snet`, §4.1 "go along constrained path").
//!
//! The glide drives straight at its clique's target: on a constrained path that target is the
//! member with the least arrival time `T`, often round a corner, and the straight line to it
//! grazes the obstacle the path bends round (the robot is a disc; `T` is the point robot's).
//! The robot has no contact sensor: it knows it is blocked when its odometry comes no closer
//! to the goal ([`super::STALL`]). Then, instead of taking the block for an arrival (right
//! for a teammate at the source, wrong at a wall), it backs off [`BACK`] and drives to a
//! waypoint [`SIDE`] off to one side of the goal's direction at [`ANGLE`], and steers to the
//! goal again. The side stays while detours work and changes when a detour is blocked itself
//! (the wall lies that way). The fixes and surveys go on throughout.

use super::super::steer::track;
use super::{ARRIVAL, Glide};
use crate::behaviour::{Decision, Observation, Primitives};
use crate::world::Primitive;
use snet_core::math::{Point, Vector};

/// How far the robot backs off the block, m (the shipped robots' radius).
pub const BACK: f64 = 0.1;

/// The waypoint's distance from where the robot backed off to, m.
pub const SIDE: f64 = 0.4;

/// The waypoint's angle off the goal's direction, rad (60°: it clears a corner the robot
/// stands below by `SIDE · sin 60°` ≈ 0.35 m while still gaining on the goal).
pub const ANGLE: f64 = std::f64::consts::FRAC_PI_3;

/// Blocked farther than this from its goal, the robot detours; nearer, the block counts as an
/// arrival (an s-element within the robot's radius of a wall cannot be reached), m — the
/// hop's arrival check ([`super::super::ARRIVAL_CHECK`]).
pub const NEAR: f64 = super::super::ARRIVAL_CHECK;

/// A detour in progress.
#[derive(Clone, Copy, Debug)]
pub(super) struct Detour {
    /// Where the block was met (odometry).
    from: Point,
    /// The goal's direction then (unit).
    toward: Vector,
    /// The waypoint, once backed off (odometry).
    to: Option<Point>,
}

impl Glide {
    /// Starts a detour from `odo`, blocked on the way along `d` (towards the goal).
    pub(super) fn start_detour(&mut self, odo: Point, d: Vector) {
        if self.detour.is_some() {
            // Blocked on the detour itself: the wall lies on that side.
            self.side = -self.side;
        }
        self.detour = Some(Detour {
            from: odo,
            toward: d / d.norm().max(1e-9),
            to: None,
        });
        self.progress = None;
    }

    /// The next step of the detour in progress, or `None` when there is none (or it just
    /// ended). A detour blocked on its way to the waypoint starts again on the other side.
    pub(super) fn detour_step(&mut self, obs: &Observation) -> Option<Decision> {
        let mut detour = self.detour?;
        let odo = obs.position;
        let to = match detour.to {
            Some(to) => to,
            None if (odo - detour.from).norm() < BACK => {
                return Some(Decision {
                    primitives: Primitives::of([Primitive::StopTurn, Primitive::GoBackward]),
                    done: false,
                });
            }
            None => {
                let (s, c) = (self.side * ANGLE).sin_cos();
                let u = detour.toward;
                let to = odo + SIDE * Vector::new(c * u.x - s * u.y, s * u.x + c * u.y);
                detour.to = Some(to);
                self.detour = Some(detour);
                self.progress = None;
                to
            }
        };
        let d = to - odo;
        if d.norm() <= ARRIVAL.max(self.stride) {
            self.detour = None;
            self.progress = None;
            return None;
        }
        if self.stalled(to, d.norm(), obs.time) {
            self.start_detour(odo, detour.toward);
            return Some(Decision::stop(false));
        }
        let primitives = track(obs.heading_unit, d);
        if primitives.iter().any(|p| p == Primitive::StopGo) {
            self.progress = None;
        }
        Some(Decision {
            primitives,
            done: false,
        })
    }
}
