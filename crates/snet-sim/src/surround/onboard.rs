//! `surround-onboard`: the on-board mode of the surround (see [`super`]).

use super::{CALM, SEGMENT, Settle, gathered_beacon, nearest_two, pair_table, perp, stop, variant};
use crate::behaviour::{Behaviour, Decision, Observation, Senses, steer_reversible};
use crate::crew::Beacon;
use snet_core::ids::RobotId;
use std::collections::BTreeMap;

/// Where an on-board surround robot stands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OnboardPhase {
    /// Climbing the gradient.
    Climb,
    /// Waiting for the teammates.
    Gathered,
    /// Moving along the isotherm (the holder is `holder`).
    Spread {
        /// The robot that holds.
        holder: RobotId,
        /// +1 forward along the tangent `perp(ĝ)`, −1 the other way.
        sense: f64,
        /// When the current segment began, s, and the imbalance then.
        segment: (f64, f64),
        /// Since when every mover has been balanced, s.
        calm_since: Option<f64>,
    },
    /// Holding or spread.
    Done,
}

/// `surround-onboard`: see the module docs. A mover that hears only one of its two nearest
/// teammates takes the other to be one radio range away (it is at least that far), which moves
/// it back towards it.
pub struct SurroundOnboard {
    me: RobotId,
    team: usize,
    level: f64,
    tolerance: f64,
    phase: OnboardPhase,
    settle: Settle,
    /// A spreading robot hears two teammates recently.
    in_contact: bool,
    /// The radio range, m: a teammate not heard lately is at least this far.
    radio_range: f64,
}

impl SurroundOnboard {
    /// Robot `me` of a team of `team`, spreading on the isotherm `level`, balanced within
    /// `tolerance`.
    #[must_use]
    pub fn new(me: RobotId, team: usize, level: f64, tolerance: f64, radio_range: f64) -> Self {
        Self {
            me,
            team,
            level,
            tolerance,
            phase: OnboardPhase::Climb,
            settle: Settle::default(),
            in_contact: true,
            radio_range,
        }
    }

    /// The current phase.
    #[must_use]
    pub fn phase(&self) -> OnboardPhase {
        self.phase
    }

    fn balanced(&self, d1: f64, d2: f64) -> bool {
        (d1 - d2).abs() <= self.tolerance * 0.5 * (d1 + d2)
    }
}

/// The holder: the robot with the smallest sum of tabled distances to the others (ties: the
/// lower ID).
#[must_use]
pub fn closest_to_others(table: &BTreeMap<(RobotId, RobotId), f64>) -> Option<RobotId> {
    let mut sums: BTreeMap<RobotId, f64> = BTreeMap::new();
    for (&(a, b), &d) in table {
        *sums.entry(a).or_insert(0.0) += d;
        *sums.entry(b).or_insert(0.0) += d;
    }
    sums.into_iter()
        .min_by(|x, y| x.1.total_cmp(&y.1).then(x.0.cmp(&y.0)))
        .map(|x| x.0)
}

impl Behaviour for SurroundOnboard {
    fn task(&self) -> String {
        variant(&format!("{:?}", self.phase))
    }

    fn unfinished(&self) -> crate::metrics::Outcome {
        match self.phase {
            OnboardPhase::Gathered => crate::metrics::Outcome::LostContact,
            OnboardPhase::Spread { .. } if !self.in_contact => crate::metrics::Outcome::LostContact,
            _ => crate::metrics::Outcome::TimeLimit,
        }
    }

    fn decide(&mut self, obs: &Observation, senses: &mut dyn Senses) -> Decision {
        loop {
            match self.phase {
                OnboardPhase::Done => return stop(true),
                OnboardPhase::Climb => {
                    let mut climb = crate::onboard::OnboardGradient {
                        stop_temperature: self.level,
                    };
                    let d = climb.decide(obs, senses);
                    // A gathered teammate in contact (closer than two diameters) blocks the way.
                    let contact = senses
                        .crew()
                        .is_some_and(|c| c.heard().values().any(|h| h.range < 0.4));
                    if !(d.done || contact) {
                        return d;
                    }
                    self.phase = OnboardPhase::Gathered;
                }
                OnboardPhase::Gathered => {
                    let Some(crew) = senses.crew() else {
                        return stop(false);
                    };
                    crew.set_beacon(gathered_beacon(crew));
                    if !self.settle.stable(crew, self.team) {
                        return stop(false);
                    }
                    let table = pair_table(self.me, crew.beacon(), crew.heard());
                    let Some(holder) = closest_to_others(&table) else {
                        return stop(false);
                    };
                    self.phase = if holder == self.me {
                        OnboardPhase::Done
                    } else {
                        OnboardPhase::Spread {
                            holder,
                            sense: 1.0,
                            segment: (obs.time, f64::INFINITY),
                            calm_since: None,
                        }
                    };
                }
                OnboardPhase::Spread {
                    holder,
                    mut sense,
                    mut segment,
                    mut calm_since,
                } => {
                    let Some(crew) = senses.crew() else {
                        return stop(false);
                    };
                    // A teammate not heard lately is at least the radio range away.
                    let near = nearest_two(crew).or_else(|| {
                        let (r1, h1) = crew
                            .recent()
                            .min_by(|a, b| a.1.range.total_cmp(&b.1.range))?;
                        let other = crew.heard().keys().find(|k| **k != r1)?;
                        Some(((r1, h1.range), (*other, self.radio_range)))
                    });
                    self.in_contact = near.is_some();
                    let Some(((n1, r1), (n2, r2))) = near else {
                        return stop(false);
                    };
                    crew.set_beacon(Beacon {
                        first: (n1.min(n2), if n1 < n2 { r1 } else { r2 }),
                        second: (n1.max(n2), if n1 < n2 { r2 } else { r1 }),
                    });
                    let mine = self.balanced(r1, r2);
                    // Every other mover, heard recently, reports itself balanced.
                    let movers = crew.heard().keys().filter(|s| **s != holder).count();
                    let others = crew
                        .recent()
                        .filter(|(s, h)| {
                            *s != holder && self.balanced(h.distance_first, h.distance_second)
                        })
                        .count()
                        == movers;
                    calm_since = match (mine && others, calm_since) {
                        (true, None) => Some(obs.time),
                        (true, s) => s,
                        (false, _) => None,
                    };
                    if calm_since.is_some_and(|s| obs.time - s >= CALM) {
                        self.phase = OnboardPhase::Done;
                        continue;
                    }
                    let e = (r1 - r2).abs();
                    if obs.time - segment.0 >= SEGMENT {
                        if e > segment.1 {
                            sense = -sense;
                        }
                        segment = (obs.time, e);
                    } else if segment.1.is_infinite() {
                        segment.1 = e;
                    }
                    self.phase = OnboardPhase::Spread {
                        holder,
                        sense,
                        segment,
                        calm_since,
                    };
                    if mine {
                        return stop(false);
                    }
                    // Near balance, creep: move one period in every beacon period, so each
                    // move is judged on fresh ranges.
                    let near = e <= 3.0 * self.tolerance * 0.5 * (r1 + r2);
                    if near && !crew.periods().is_multiple_of(crate::crew::BEACON_PERIODS) {
                        return stop(false);
                    }
                    let g = crate::sensors::onboard_gradient(
                        obs.onboard,
                        obs.heading_unit,
                        obs.sensor_offset,
                    );
                    let n = g.norm();
                    if n == 0.0 {
                        return stop(false);
                    }
                    let mean = obs.onboard.iter().sum::<f64>() / 4.0;
                    let radial = ((self.level - mean) / (n * 0.3)).clamp(-0.5, 0.5);
                    let v = perp(g / n) * sense + (g / n) * radial;
                    return Decision {
                        primitives: steer_reversible(obs.heading_unit, v),
                        done: false,
                    };
                }
            }
        }
    }
}
