//! Robot behaviours (§4.1, §5.1): programs that map what a robot senses to the §2.1
//! primitives. [`Behaviour`] is the open extension point, with what a behaviour sees
//! ([`Observation`], [`Senses`]), what it decides ([`Decision`]) and the steering rules the
//! behaviours share; the behaviours themselves live above it ([`crate::onboard`],
//! [`crate::snet_hop`], [`crate::surround`], [`crate::shuttle`]).

use crate::metrics::{Activity, Outcome};
use crate::world::{Primitive, TurnDirection};
use snet_core::ids::SElementId;
use snet_core::math::{Point, Vector};

/// What a behaviour sees at one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observation {
    /// The robot's pose estimate: position (world frame, m)…
    pub position: Point,
    /// …and heading as the unit vector `(cos θ, sin θ)` ([`Observation::heading`] gives θ).
    pub heading_unit: Vector,
    /// Readings of the four on-board temperature sensors `[+x, +y, −x, −y]`.
    pub onboard: [f64; 4],
    /// Readings of the four on-board home sensors, same placement, when the world has a home.
    pub home: Option<[f64; 4]>,
    /// Distance of those sensors from the robot's centre, m.
    pub sensor_offset: f64,
    /// Simulated time, s.
    pub time: f64,
}

/// Up to [`Primitives::CAPACITY`] primitives, stored inline: every robot decides every step,
/// so a decision allocates nothing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Primitives {
    items: [Option<Primitive>; Primitives::CAPACITY],
}

impl Primitives {
    /// The most primitives one decision holds (a robot's state is one motion and one turn
    /// primitive, so two always suffice; four leave room).
    pub const CAPACITY: usize = 4;

    /// These primitives, applied in order. `N` above [`Self::CAPACITY`] does not compile.
    #[must_use]
    pub fn of<const N: usize>(list: [Primitive; N]) -> Self {
        const { assert!(N <= Primitives::CAPACITY) };
        let mut items = [None; Self::CAPACITY];
        for (slot, p) in items.iter_mut().zip(list) {
            *slot = Some(p);
        }
        Self { items }
    }

    /// The primitives of `list`, in order; `None` when it holds more than
    /// [`Self::CAPACITY`] (a decision made at run time, e.g. by a Python controller).
    #[must_use]
    pub fn from_slice(list: &[Primitive]) -> Option<Self> {
        if list.len() > Self::CAPACITY {
            return None;
        }
        let mut items = [None; Self::CAPACITY];
        for (slot, p) in items.iter_mut().zip(list) {
            *slot = Some(*p);
        }
        Some(Self { items })
    }

    /// The primitives in order.
    pub fn iter(&self) -> impl Iterator<Item = Primitive> + '_ {
        self.items.iter().flatten().copied()
    }
}

impl Observation {
    /// The estimated heading θ, rad, in (−π, π].
    #[must_use]
    pub fn heading(&self) -> f64 {
        self.heading_unit.y.atan2(self.heading_unit.x)
    }
}

/// What a behaviour decides for this step.
#[derive(Clone, Debug, PartialEq)]
pub struct Decision {
    /// Primitives to apply now (they hold until changed).
    pub primitives: Primitives,
    /// The task is over (the robot stops and its metrics are final).
    pub done: bool,
}

impl Decision {
    /// Stop moving and turning ([`halt`]); `done`: the task is over.
    #[must_use]
    pub fn stop(done: bool) -> Self {
        Self {
            primitives: halt(),
            done,
        }
    }
}

/// Measurements a behaviour takes on demand, from the robot's *true* pose (the observation
/// holds only the pose estimate).
pub trait Senses {
    /// The measured distance (m, with the scenario's ranging noise) to s-element `id` when it
    /// lies within `max_range` of the robot (§3.1: ranging to s-elements; beyond one radio
    /// range a member relays), `None` otherwise or without s-elements.
    fn range_to(&mut self, id: SElementId, max_range: f64) -> Option<f64>;

    /// The robot's radio client for talking to s-elements ([`crate::link`]), when the run
    /// has an S-Net service channel.
    fn link(&mut self) -> Option<&mut crate::link::RobotLink> {
        None
    }

    /// The robot's robot-to-robot radio ([`crate::crew`]), when its behaviour declares it.
    fn crew(&mut self) -> Option<&mut crate::crew::CrewLink> {
        None
    }
}

/// A world without s-elements: no ranges.
pub struct NoSenses;

impl Senses for NoSenses {
    fn range_to(&mut self, _id: SElementId, _max_range: f64) -> Option<f64> {
        None
    }
}

/// A robot program. Implement it to add a behaviour.
pub trait Behaviour {
    /// Decides this step's primitives from the observation, taking measurements through
    /// `senses` as needed.
    fn decide(&mut self, obs: &Observation, senses: &mut dyn Senses) -> Decision;

    /// The task state in words, for snapshots and traces (empty by default).
    fn task(&self) -> String {
        String::new()
    }

    /// The path the behaviour plans ahead, in its pose-estimate frame (empty by default).
    fn planned(&self) -> Vec<Point> {
        Vec::new()
    }

    /// What its state means if the time runs out now (asked only while it is not done):
    /// still working ([`Outcome::TimeLimit`], the default), given up, or waiting for a radio
    /// that does not answer.
    fn unfinished(&self) -> Outcome {
        Outcome::TimeLimit
    }

    /// What the robot does until its next decision, when its commanded motion alone does not
    /// say it (waiting for the radio, exploring); `None` (the default) lets the simulator
    /// read it from the held primitives ([`Activity::of_motion`]).
    fn activity(&self) -> Option<Activity> {
        None
    }

    /// Source arrivals so far (§4.2: each lowers the source by its `decay_per_visit`; the
    /// simulator applies it). 0 for behaviours that do not shuttle.
    fn visits(&self) -> u32 {
        0
    }

    /// Round trips completed so far (Home → source → Home).
    fn trips(&self) -> u32 {
        0
    }

    /// When done, the robot docks (leaves the arena where it stands, [`crate::world::World::dock`],
    /// and its robot-to-robot radio falls silent) instead of parking as a fixed disc: for
    /// robots whose task ends at a place others still need, such as Home.
    fn docks(&self) -> bool {
        false
    }
}

/// Heading error below which a robot drives instead of turning, rad.
pub const ALIGNED: f64 = 0.2;

/// The signed angle from `heading` to `desired`, wrapped into [−π, π) (rad).
#[must_use]
pub fn heading_error(heading: f64, desired: f64) -> f64 {
    (desired - heading + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
        - std::f64::consts::PI
}

/// Turn towards the direction `desired` (any length) from the unit heading `unit`, or drive
/// when within [`ALIGNED`] of it: the angle test `|e| ≤ ALIGNED` as `cos e ≥ cos ALIGNED`
/// (dot product) and the turn sense as the sign of the cross product, without `atan2`.
pub fn steer(unit: Vector, desired: Vector) -> Primitives {
    let dot = unit.dot(&desired);
    let cross = unit.x * desired.y - unit.y * desired.x;
    if dot >= ALIGNED.cos() * desired.norm() {
        Primitives::of([Primitive::StopTurn, Primitive::GoForward])
    } else {
        let dir = if cross > 0.0 {
            TurnDirection::CounterClockwise
        } else {
            TurnDirection::Clockwise
        };
        Primitives::of([Primitive::StopGo, Primitive::Turn(dir)])
    }
}

/// Move along the direction `v` (any length) forward or backward, whichever needs the
/// smaller turn: the heading is steered towards `v` or `−v` as [`steer`] does, and the robot
/// drives forward or backward once aligned.
#[must_use]
pub fn steer_reversible(unit: Vector, v: Vector) -> Primitives {
    if unit.dot(&v) >= 0.0 {
        return steer(unit, v);
    }
    let p = steer(unit, -v);
    if p.iter().any(|x| x == Primitive::GoForward) {
        Primitives::of([Primitive::StopTurn, Primitive::GoBackward])
    } else {
        p
    }
}

/// Stop moving and turning.
#[must_use]
pub fn halt() -> Primitives {
    Primitives::of([Primitive::StopGo, Primitive::StopTurn])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primitives_from_a_slice_equal_the_array_form_and_refuse_too_many() {
        let list = [Primitive::StopGo, Primitive::Turn(TurnDirection::Clockwise)];
        assert_eq!(Primitives::from_slice(&list), Some(Primitives::of(list)));
        assert_eq!(Primitives::from_slice(&[]), Some(Primitives::default()));
        assert_eq!(Primitives::from_slice(&[Primitive::GoForward; 5]), None);
    }

    /// The trigonometry-free steering equals the angle rule `|e| > ALIGNED → turn towards e`
    /// away from the boundary `|e| = ALIGNED`.
    #[test]
    fn steering_matches_the_heading_error_rule() {
        let mut checked = 0;
        for i in 0..720 {
            let heading = -3.1 + 0.0087 * f64::from(i);
            for j in 0..90 {
                let desired = -3.0 + 0.0701 * f64::from(j);
                let e = heading_error(heading, desired);
                if (e.abs() - ALIGNED).abs() < 1e-9 || (e.abs() - std::f64::consts::PI).abs() < 1e-9
                {
                    continue;
                }
                let unit = Vector::new(heading.cos(), heading.sin());
                let d = Vector::new(desired.cos(), desired.sin()) * 3.0;
                let expected = if e.abs() > ALIGNED {
                    let dir = if e > 0.0 {
                        TurnDirection::CounterClockwise
                    } else {
                        TurnDirection::Clockwise
                    };
                    Primitives::of([Primitive::StopGo, Primitive::Turn(dir)])
                } else {
                    Primitives::of([Primitive::StopTurn, Primitive::GoForward])
                };
                assert_eq!(
                    steer(unit, d),
                    expected,
                    "heading {heading} desired {desired}"
                );
                checked += 1;
            }
        }
        assert!(checked > 60_000);
    }

    #[test]
    fn primitives_keep_their_order() {
        let p = Primitives::of([Primitive::StopGo, Primitive::GoForward]);
        assert_eq!(
            p.iter().collect::<Vec<_>>(),
            vec![Primitive::StopGo, Primitive::GoForward]
        );
        assert_eq!(Primitives::default().iter().count(), 0);
    }
}
