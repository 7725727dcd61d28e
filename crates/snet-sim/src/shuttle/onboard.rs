//! `back-and-forth-onboard`: the §5.3 robots without the S-Net (see [`super`]).

use super::{ARRIVED, PEAKED, TRIPS, Watch};
use crate::behaviour::{Behaviour, Decision, Observation, Primitives, Senses, steer};
use crate::layers::Layer;
use crate::registry::{BehaviourDecl, ParamDecl, ParamDefault, Requirements};
use crate::sensors::onboard_gradient;
use crate::world::{Primitive, TurnDirection};
use snet_core::ids::RobotId;

/// Time an avoiding robot turns right, then drives straight before it rejoins, s.
pub const AVOID_TURN: f64 = 0.025;
/// Time it drives straight after the turn, s.
pub const AVOID_DRIVE: f64 = 0.1;

/// Which way a shuttling robot is going.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Leg {
    /// Out to the source; `peaked`: `|∇T|/T` has exceeded [`PEAKED`] on this leg.
    Out {
        /// The peak region has been passed into.
        peaked: bool,
    },
    /// Back to Home.
    Back,
}

/// `back-and-forth-onboard`.
pub struct BackAndForthOnboard {
    me: RobotId,
    trips_wanted: u32,
    home_level: f64,
    leg: Leg,
    /// Avoiding since this time, s.
    avoiding: Option<f64>,
    watch: Watch,
    visits: u32,
    trips: u32,
    done: bool,
}

impl BackAndForthOnboard {
    /// Robot `me` of `radius` m on a channel of `period` s, for `trips` round trips, Home
    /// reached at a mean Home reading of `home_level`.
    #[must_use]
    pub fn new(me: RobotId, trips: u32, home_level: f64, period: f64, radius: f64) -> Self {
        Self {
            me,
            trips_wanted: trips,
            home_level,
            leg: Leg::Out { peaked: false },
            avoiding: None,
            watch: Watch::new(period, radius),
            visits: 0,
            trips: 0,
            done: false,
        }
    }

    /// The current leg.
    #[must_use]
    pub fn leg(&self) -> Leg {
        self.leg
    }
}

fn decision(primitives: Primitives, done: bool) -> Decision {
    Decision { primitives, done }
}

impl Behaviour for BackAndForthOnboard {
    fn task(&self) -> String {
        match (self.avoiding, self.leg) {
            (Some(_), _) => "Avoid".into(),
            (None, Leg::Out { .. }) => format!("Out {}", self.trips + 1),
            (None, Leg::Back) => format!("Back {}", self.trips + 1),
        }
    }

    fn visits(&self) -> u32 {
        self.visits
    }

    fn trips(&self) -> u32 {
        self.trips
    }

    fn docks(&self) -> bool {
        true
    }

    fn decide(&mut self, obs: &Observation, senses: &mut dyn Senses) -> Decision {
        if self.done {
            return Decision::stop(true);
        }
        let predicted = senses
            .crew()
            .is_some_and(|c| !self.watch.predicted(self.me, c).is_empty());
        if let Some(since) = self.avoiding {
            let dt = obs.time - since;
            if dt < AVOID_TURN {
                return decision(
                    Primitives::of([
                        Primitive::GoForward,
                        Primitive::Turn(TurnDirection::Clockwise),
                    ]),
                    false,
                );
            }
            if dt < AVOID_TURN + AVOID_DRIVE {
                return decision(
                    Primitives::of([Primitive::StopTurn, Primitive::GoForward]),
                    false,
                );
            }
            self.avoiding = None;
        } else if predicted {
            self.avoiding = Some(obs.time);
            return decision(
                Primitives::of([
                    Primitive::GoForward,
                    Primitive::Turn(TurnDirection::Clockwise),
                ]),
                false,
            );
        }
        match self.leg {
            Leg::Out { peaked } => {
                let g = onboard_gradient(obs.onboard, obs.heading_unit, obs.sensor_offset);
                let mean = obs.onboard.iter().sum::<f64>() / 4.0;
                let ratio = if mean > 0.0 { g.norm() / mean } else { 0.0 };
                if peaked && ratio < ARRIVED {
                    self.visits += 1;
                    self.leg = Leg::Back;
                } else {
                    self.leg = Leg::Out {
                        peaked: peaked || ratio > PEAKED,
                    };
                    return decision(steer(obs.heading_unit, g), false);
                }
            }
            Leg::Back => {}
        }
        let Some(home) = obs.home else {
            return Decision::stop(false);
        };
        if home.iter().sum::<f64>() / 4.0 >= self.home_level {
            self.trips += 1;
            if self.trips >= self.trips_wanted {
                self.done = true;
                return Decision::stop(true);
            }
            self.leg = Leg::Out { peaked: false };
            let g = onboard_gradient(obs.onboard, obs.heading_unit, obs.sensor_offset);
            return decision(steer(obs.heading_unit, g), false);
        }
        let g = onboard_gradient(home, obs.heading_unit, obs.sensor_offset);
        decision(steer(obs.heading_unit, g), false)
    }
}

/// `back-and-forth-onboard`: [`BackAndForthOnboard`].
pub const BACK_AND_FORTH_ONBOARD_DECL: BehaviourDecl = BehaviourDecl {
    name: "back-and-forth-onboard",
    summary: "Shuttle between Home and the source: out by on-board gradient ascent, back by the Home sensors, a right turn on a predicted collision (§4.2, §5.3 without the S-Net).",
    params: &[
        TRIPS,
        ParamDecl::real(
            "home_level",
            "home signal",
            "mean Home-sensor reading at which the robot is Home",
            ParamDefault::Derived {
                text: "0.9·H of the home beacon (r = 0.48 m)",
                of: |s| 0.9 * s.home.map_or(0.0, |h| h.intensity),
            },
            0.0,
            1e12,
        ),
    ],
    requires: Requirements {
        layers: &[Layer::Crew],
        home: true,
        ..Requirements::NONE
    },
    task: crate::limit::Task::RoundTrips {
        out: crate::limit::Target::Source,
        trips_param: "trips",
    },
    build: |c| {
        Box::new(BackAndForthOnboard::new(
            c.robot,
            c.params.get("trips") as u32,
            c.params.get("home_level"),
            c.scenario.radio.period,
            c.spec.radius,
        ))
    },
};
