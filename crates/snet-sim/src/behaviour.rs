//! Robot behaviours (§4.1, §5.1): programs that map what a robot senses to the §2.1
//! primitives. [`Behaviour`] is the open extension point; [`OnboardGradient`] is the thesis's
//! "go to the source without the S-Net" and [`GoTo`] drives to a location given in the world
//! frame from the robot's own pose estimate.

use crate::world::{Primitive, TurnDirection};
use snet_core::math::{Point, Vector};

/// What a behaviour sees at one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observation {
    /// The robot's pose estimate: position (world frame, m)…
    pub position: Point,
    /// …and heading (rad).
    pub heading: f64,
    /// Readings of the four on-board temperature sensors `[+x, +y, −x, −y]`.
    pub onboard: [f64; 4],
    /// Distance of those sensors from the robot's centre, m.
    pub sensor_offset: f64,
    /// Simulated time, s.
    pub time: f64,
}

/// What a behaviour decides for this step.
#[derive(Clone, Debug, PartialEq)]
pub struct Decision {
    /// Primitives to apply now (they hold until changed).
    pub primitives: Vec<Primitive>,
    /// The task is over (the robot stops and its metrics are final).
    pub done: bool,
}

/// A robot program. Implement it to add a behaviour.
pub trait Behaviour {
    /// Decides this step's primitives from the observation.
    fn decide(&mut self, obs: &Observation) -> Decision;
}

/// Heading error below which a robot drives instead of turning, rad.
const ALIGNED: f64 = 0.2;

/// The signed angle from `heading` to `desired`, wrapped into [−π, π) (rad).
#[must_use]
pub fn heading_error(heading: f64, desired: f64) -> f64 {
    (desired - heading + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
        - std::f64::consts::PI
}

fn steer(heading: f64, desired: f64) -> Vec<Primitive> {
    let e = heading_error(heading, desired);
    if e.abs() > ALIGNED {
        let dir = if e > 0.0 {
            TurnDirection::CounterClockwise
        } else {
            TurnDirection::Clockwise
        };
        vec![Primitive::StopGo, Primitive::Turn(dir)]
    } else {
        vec![Primitive::StopTurn, Primitive::GoForward]
    }
}

/// Gradient ascent with the four on-board sensors (§5 overview: "move against temperature
/// gradient toward the temperature source"): turn towards the central-difference gradient,
/// drive when aligned, and stop once the mean of the four readings reaches the temperature
/// limit `stop_temperature` (§2.1: "stopping when it reaches a certain distance from the
/// temperature source"; for eq. 2.1 the limit `T` is reached at `r = √((C/T)² − 1)`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OnboardGradient {
    /// Mean reading at which the robot stops, temperature units.
    pub stop_temperature: f64,
}

impl Behaviour for OnboardGradient {
    fn decide(&mut self, obs: &Observation) -> Decision {
        let mean = obs.onboard.iter().sum::<f64>() / 4.0;
        if mean >= self.stop_temperature {
            return Decision {
                primitives: vec![Primitive::StopGo, Primitive::StopTurn],
                done: true,
            };
        }
        let g: Vector =
            crate::sensors::onboard_gradient(obs.onboard, obs.heading, obs.sensor_offset);
        Decision {
            primitives: steer(obs.heading, g.y.atan2(g.x)),
            done: false,
        }
    }
}

/// Drive to `target` (world frame) using the pose estimate; done within `tolerance` m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GoTo {
    /// Where to go, m.
    pub target: Point,
    /// Arrival radius, m.
    pub tolerance: f64,
}

impl Behaviour for GoTo {
    fn decide(&mut self, obs: &Observation) -> Decision {
        let d = self.target - obs.position;
        if d.norm() <= self.tolerance {
            return Decision {
                primitives: vec![Primitive::StopGo, Primitive::StopTurn],
                done: true,
            };
        }
        Decision {
            primitives: steer(obs.heading, d.y.atan2(d.x)),
            done: false,
        }
    }
}
