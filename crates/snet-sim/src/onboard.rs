//! The on-board behaviours (§5.1, §5.3 without the S-Net): [`OnboardGradient`] is the thesis's
//! "go to the source without the S-Net", [`ToHome`] the same climb on the home sensors, and
//! [`GoTo`] drives to a location given in the world frame from the robot's own pose estimate.

use crate::behaviour::{Behaviour, Decision, Observation, Senses, steer};
use crate::registry::{BehaviourDecl, ParamDecl, ParamDefault, Requirements};
use snet_core::math::{Point, Vector};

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
    fn decide(&mut self, obs: &Observation, _senses: &mut dyn Senses) -> Decision {
        let mean = obs.onboard.iter().sum::<f64>() / 4.0;
        if mean >= self.stop_temperature {
            return Decision::stop(true);
        }
        let g: Vector =
            crate::sensors::onboard_gradient(obs.onboard, obs.heading_unit, obs.sensor_offset);
        Decision {
            primitives: steer(obs.heading_unit, g),
            done: false,
        }
    }
}

/// Back home without the S-Net (§5 overview, back and forth: "using four on-board *Home*
/// sensors to move back to *Home*"): [`OnboardGradient`] on the home-sensor readings, done once
/// their mean reaches `stop_level`. A robot without home readings stops (not done).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToHome {
    /// Mean home reading at which the robot stops.
    pub stop_level: f64,
}

impl Behaviour for ToHome {
    fn decide(&mut self, obs: &Observation, senses: &mut dyn Senses) -> Decision {
        let Some(home) = obs.home else {
            return Decision::stop(false);
        };
        let mut towards = OnboardGradient {
            stop_temperature: self.stop_level,
        };
        towards.decide(
            &Observation {
                onboard: home,
                ..*obs
            },
            senses,
        )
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
    fn decide(&mut self, obs: &Observation, _senses: &mut dyn Senses) -> Decision {
        let d = self.target - obs.position;
        if d.norm() <= self.tolerance {
            return Decision::stop(true);
        }
        Decision {
            primitives: steer(obs.heading_unit, d),
            done: false,
        }
    }
}

/// The strongest source's intensity C (0 without sources).
fn strongest_source(s: &crate::scenario::Scenario) -> f64 {
    s.sources.iter().map(|x| x.intensity).fold(0.0, f64::max)
}

/// `to-source-onboard`: [`OnboardGradient`].
pub const ONBOARD_DECL: BehaviourDecl = BehaviourDecl {
    name: "to-source-onboard",
    summary: "Climb the temperature gradient with the four on-board sensors and stop at a reading level (§5.1 without the S-Net).",
    params: &[ParamDecl::real(
        "stop_temperature",
        "temperature",
        "mean on-board reading at which the robot stops (eq. 2.1: reached at r = √((C/T)² − 1))",
        ParamDefault::Derived {
            text: "0.95·C of the strongest source",
            of: |s| 0.95 * strongest_source(s),
        },
        0.0,
        1e12,
    )],
    requires: Requirements::NONE,
    task: crate::limit::Task::Reach(crate::limit::Target::Source),
    build: |c| {
        Box::new(OnboardGradient {
            stop_temperature: c.params.get("stop_temperature"),
        })
    },
};

/// `to-home-onboard`: [`ToHome`].
pub const TO_HOME_DECL: BehaviourDecl = BehaviourDecl {
    name: "to-home-onboard",
    summary: "Back home by the four on-board home sensors (§5 overview, back and forth without the S-Net).",
    params: &[ParamDecl::real(
        "stop_level",
        "home signal",
        "mean home-sensor reading at which the robot stops",
        ParamDefault::Derived {
            text: "0.95·H of the home beacon",
            of: |s| 0.95 * s.home.map_or(0.0, |h| h.intensity),
        },
        0.0,
        1e12,
    )],
    requires: Requirements {
        home: true,
        ..Requirements::NONE
    },
    task: crate::limit::Task::Reach(crate::limit::Target::Home),
    build: |c| {
        Box::new(ToHome {
            stop_level: c.params.get("stop_level"),
        })
    },
};

/// `go-to-source`: [`GoTo`] the first source.
pub const GO_TO_SOURCE_DECL: BehaviourDecl = BehaviourDecl {
    name: "go-to-source",
    summary: "Drive straight to the first source from the pose estimate (a reference robot that knows where the source is).",
    params: &[ParamDecl::real(
        "tolerance",
        "m",
        "arrival radius",
        ParamDefault::Value(0.1),
        0.001,
        1000.0,
    )],
    requires: Requirements::NONE,
    task: crate::limit::Task::Reach(crate::limit::Target::Source),
    build: |c| {
        let target = c
            .field
            .sources()
            .first()
            .map_or(Point::origin(), snet_core::field::Source::position);
        Box::new(GoTo {
            target,
            tolerance: c.params.get("tolerance"),
        })
    },
};
