//! `surround-snet`: the S-Net mode of the surround (see [`super`]).

use super::{
    LEG, LEG_TIMEOUT, Settle, VERTEX_TOLERANCE, gathered_beacon, pair_table, perp, stop, variant,
};
use crate::behaviour::{Behaviour, Decision, Observation, Primitives, Senses};
use crate::crew::{Beacon, CrewLink};
use crate::snet_hop::Glide;
use crate::snet_hop::glide::Stage as HopStage;
use crate::world::Primitive;
use snet_core::ids::RobotId;
use snet_core::math::Point;

/// Where an S-Net surround robot stands.
#[derive(Clone, Debug, PartialEq)]
pub enum SNetPhase {
    /// Hopping to the hottest s-element.
    Approach,
    /// Backing off from the s-element at `target` (odometry) to the gather radius.
    BackOff {
        /// The s-element's odometry position.
        target: Point,
        /// When the back-off began, s.
        since: f64,
    },
    /// Waiting for the teammates.
    Gathered {
        /// The s-element's odometry position.
        target: Point,
    },
    /// Ranging to the holders from three poses.
    Localise {
        /// The holders.
        holders: (RobotId, RobotId),
        /// The s-element's odometry position.
        target: Point,
        /// Odometry poses and ranges to the two holders taken so far.
        samples: Vec<(Point, f64, f64)>,
        /// What the robot is doing between samples.
        step: LocaliseStep,
    },
    /// Waiting for every mover's distances to the holders (N > 3).
    Assign {
        /// The holders' odometry positions.
        holders: (Point, Point),
        /// Their IDs.
        ids: (RobotId, RobotId),
        /// The s-element's odometry position.
        target: Point,
    },
    /// Going to the vertex.
    Go {
        /// The vertex, odometry.
        to: Point,
    },
    /// Holding or arrived.
    Done,
}

/// Between two localisation samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LocaliseStep {
    /// Stopped since this channel period: waiting for fresh ranges.
    Wait(u64),
    /// Driving a leg from this odometry point, since this time.
    Leg(Point, f64),
    /// Turning a quarter turn counter-clockwise to this heading.
    Turn(f64),
}

/// `surround-snet`: see the module docs.
pub struct SurroundSNet {
    me: RobotId,
    team: usize,
    gather_radius: f64,
    spacing: f64,
    /// The localisation legs go forward (else backward).
    forward: bool,
    hop: Glide,
    phase: SNetPhase,
    settle: Settle,
    /// The hop's last goal point (odometry), when it targets an s-element.
    last_goal: Option<Point>,
}

impl SurroundSNet {
    /// Robot `me` of a team of `team`.
    #[must_use]
    pub fn new(me: RobotId, team: usize, gather_radius: f64, spacing: f64) -> Self {
        Self {
            me,
            team,
            gather_radius,
            spacing,
            forward: false,
            hop: Glide::new(),
            phase: SNetPhase::Approach,
            settle: Settle::default(),
            last_goal: None,
        }
    }

    /// The current phase.
    #[must_use]
    pub fn phase(&self) -> &SNetPhase {
        &self.phase
    }

    /// The movers' vertices in the holders' frame (A at 0, B at (L, 0), polygon on +y),
    /// matched to the movers in angular order: `(mover, vertex)`.
    #[must_use]
    pub fn assignment(
        team: usize,
        side: f64,
        movers: &[(RobotId, f64, f64)],
    ) -> Vec<(RobotId, Point)> {
        let n = team as f64;
        let apothem = side / (2.0 * (std::f64::consts::PI / n).tan());
        let c = Point::new(0.5 * side, apothem);
        let start = (0.0 - c.y).atan2(side - c.x);
        let angle =
            |p: Point| ((p.y - c.y).atan2(p.x - c.x) - start).rem_euclid(std::f64::consts::TAU);
        let mut pos: Vec<(RobotId, f64)> = movers
            .iter()
            .map(|&(id, da, db)| {
                let x = (da * da - db * db + side * side) / (2.0 * side);
                let y = (da * da - x * x).max(0.0).sqrt();
                (id, angle(Point::new(x, y)))
            })
            .collect();
        pos.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        let r = (side - c.x).hypot(c.y);
        pos.iter()
            .enumerate()
            .map(|(k, (id, _))| {
                let phi = start + std::f64::consts::TAU * (k + 1) as f64 / n;
                (*id, Point::new(c.x + r * phi.cos(), c.y + r * phi.sin()))
            })
            .collect()
    }

    fn decide_roles(&mut self, crew: &mut CrewLink, target: Point) -> SNetPhase {
        let table = pair_table(self.me, crew.beacon(), crew.heard());
        let Some((&(a, b), _)) = table.iter().min_by(|x, y| x.1.total_cmp(y.1)) else {
            return SNetPhase::Gathered { target };
        };
        if self.me == a || self.me == b {
            return SNetPhase::Done;
        }
        let range = |r: RobotId| crew.heard().get(&r).map_or(0.0, |h| h.range);
        crew.set_beacon(Beacon {
            first: (a, range(a)),
            second: (b, range(b)),
        });
        SNetPhase::Localise {
            holders: (a, b),
            target,
            samples: Vec::new(),
            step: LocaliseStep::Wait(crew.periods()),
        }
    }
}

impl Behaviour for SurroundSNet {
    fn task(&self) -> String {
        match &self.phase {
            SNetPhase::Approach => format!("Approach/{}", self.hop.task()),
            p => variant(&format!("{p:?}")),
        }
    }

    fn unfinished(&self) -> crate::metrics::Outcome {
        use crate::metrics::Outcome;
        match &self.phase {
            SNetPhase::Approach => self.hop.unfinished(),
            SNetPhase::Gathered { .. } | SNetPhase::Assign { .. } => Outcome::LostContact,
            SNetPhase::Localise {
                step: LocaliseStep::Wait(_),
                ..
            } => Outcome::LostContact,
            _ => Outcome::TimeLimit,
        }
    }

    fn activity(&self) -> Option<crate::metrics::Activity> {
        use crate::metrics::Activity;
        match &self.phase {
            SNetPhase::Approach => self.hop.activity(),
            // Waiting for teammates' beacons (the same states as `unfinished`'s lost contact).
            SNetPhase::Gathered { .. }
            | SNetPhase::Assign { .. }
            | SNetPhase::Localise {
                step: LocaliseStep::Wait(_),
                ..
            } => Some(Activity::Waiting),
            _ => None,
        }
    }

    fn planned(&self) -> Vec<Point> {
        match &self.phase {
            SNetPhase::Approach => self.hop.planned(),
            SNetPhase::Go { to } => vec![*to],
            _ => Vec::new(),
        }
    }

    fn decide(&mut self, obs: &Observation, senses: &mut dyn Senses) -> Decision {
        let odo = obs.position;
        loop {
            match self.phase.clone() {
                SNetPhase::Done => return stop(true),
                SNetPhase::Approach => {
                    let d = self.hop.decide(obs, senses);
                    if let Some((_, at)) = self.hop.target() {
                        self.last_goal = Some(at);
                    }
                    let near_goal = self
                        .last_goal
                        .is_some_and(|g| (g - odo).norm() <= self.gather_radius);
                    let going = self.hop.stage() == HopStage::Go;
                    // A teammate that arrived waits at the gather radius of the same
                    // s-element: if this robot's goal is that s-element, the teammate is
                    // within (distance to the goal + gather radius) of it, plus a slack.
                    let to_goal = self.last_goal.map_or(f64::INFINITY, |g| (g - odo).norm());
                    let reach = to_goal + self.gather_radius + 0.3;
                    let teammate_arrived = senses
                        .crew()
                        .is_some_and(|c| c.heard().values().any(|h| h.range <= reach));
                    // Within `spacing` of a teammate that waits: wait here, so that the
                    // robots wait at least `spacing` apart.
                    let spaced = to_goal <= self.gather_radius + self.spacing
                        && senses
                            .crew()
                            .is_some_and(|c| c.heard().values().any(|h| h.range <= self.spacing));
                    if spaced {
                        self.phase = SNetPhase::Gathered {
                            target: self.last_goal.unwrap_or(odo),
                        };
                        continue;
                    }
                    if d.done || (going && near_goal && teammate_arrived) {
                        let target = self.last_goal.unwrap_or(odo);
                        self.phase = SNetPhase::BackOff {
                            target,
                            since: obs.time,
                        };
                        continue;
                    }
                    return d;
                }
                SNetPhase::BackOff { target, since } => {
                    // Back off to the gather radius, but not into a waiting teammate: with
                    // one in range, wait here.
                    let crowded = senses.crew().is_some_and(|c| {
                        c.recent()
                            .any(|(_, h)| h.range < self.gather_radius + self.spacing)
                    });
                    if (odo - target).norm() < self.gather_radius
                        && obs.time - since < LEG_TIMEOUT
                        && !crowded
                    {
                        return Decision {
                            primitives: Primitives::of([
                                Primitive::StopTurn,
                                Primitive::GoBackward,
                            ]),
                            done: false,
                        };
                    }
                    self.phase = SNetPhase::Gathered { target };
                }
                SNetPhase::Gathered { target } => {
                    let Some(crew) = senses.crew() else {
                        return stop(false);
                    };
                    crew.set_beacon(gathered_beacon(crew));
                    if !self.settle.stable(crew, self.team) {
                        return stop(false);
                    }
                    self.phase = self.decide_roles(crew, target);
                    if matches!(self.phase, SNetPhase::Gathered { .. }) {
                        return stop(false);
                    }
                }
                SNetPhase::Localise {
                    holders,
                    target,
                    mut samples,
                    step,
                } => {
                    let Some(crew) = senses.crew() else {
                        return stop(false);
                    };
                    let next = match step {
                        LocaliseStep::Wait(from) => {
                            let fresh = |r: RobotId| {
                                crew.heard()
                                    .get(&r)
                                    .filter(|h| h.period > from + 1)
                                    .map(|h| h.range)
                            };
                            let (Some(ra), Some(rb)) = (fresh(holders.0), fresh(holders.1)) else {
                                return stop(false);
                            };
                            samples.push((odo, ra, rb));
                            // Legs go forward (towards the s-element the robot faced) while
                            // there is room before the holders, else backward, so that the
                            // holders stay in radio range.
                            self.forward = ra.min(rb) > self.spacing + LEG;
                            match samples.len() {
                                1 => LocaliseStep::Leg(odo, obs.time),
                                2 => {
                                    LocaliseStep::Turn(obs.heading() + std::f64::consts::FRAC_PI_2)
                                }
                                _ => {
                                    self.phase =
                                        localised(&samples, holders, target, self.team, odo);
                                    continue;
                                }
                            }
                        }
                        LocaliseStep::Leg(from, since) => {
                            if (odo - from).norm() < LEG && obs.time - since < LEG_TIMEOUT {
                                self.phase = SNetPhase::Localise {
                                    holders,
                                    target,
                                    samples,
                                    step,
                                };
                                let go = if self.forward {
                                    Primitive::GoForward
                                } else {
                                    Primitive::GoBackward
                                };
                                return Decision {
                                    primitives: Primitives::of([Primitive::StopTurn, go]),
                                    done: false,
                                };
                            }
                            LocaliseStep::Wait(crew.periods())
                        }
                        LocaliseStep::Turn(heading) => {
                            if crate::behaviour::heading_error(obs.heading(), heading) > 0.03 {
                                self.phase = SNetPhase::Localise {
                                    holders,
                                    target,
                                    samples,
                                    step,
                                };
                                return Decision {
                                    primitives: Primitives::of([
                                        Primitive::StopGo,
                                        Primitive::Turn(
                                            crate::world::TurnDirection::CounterClockwise,
                                        ),
                                    ]),
                                    done: false,
                                };
                            }
                            LocaliseStep::Leg(odo, obs.time)
                        }
                    };
                    let moving = !matches!(next, LocaliseStep::Wait(_));
                    self.phase = SNetPhase::Localise {
                        holders,
                        target,
                        samples,
                        step: next,
                    };
                    if !moving {
                        return stop(false);
                    }
                }
                SNetPhase::Assign {
                    holders,
                    ids,
                    target,
                } => {
                    let Some(crew) = senses.crew() else {
                        return stop(false);
                    };
                    self.phase = assign(crew, self.me, self.team, holders, ids, target);
                    if matches!(self.phase, SNetPhase::Assign { .. }) {
                        return stop(false);
                    }
                }
                SNetPhase::Go { to } => {
                    let mut go = crate::behaviour::GoTo {
                        target: to,
                        tolerance: VERTEX_TOLERANCE,
                    };
                    let d = go.decide(obs, senses);
                    if d.done {
                        self.phase = SNetPhase::Done;
                    }
                    return d;
                }
            }
        }
    }
}

/// After three samples: the holders' odometry positions by trilateration; for a triangle the
/// nearer apex at once, else wait for the other movers' distances.
fn localised(
    samples: &[(Point, f64, f64)],
    ids: (RobotId, RobotId),
    target: Point,
    team: usize,
    odo: Point,
) -> SNetPhase {
    let anchors: Vec<Point> = samples.iter().map(|s| s.0).collect();
    let ra: Vec<f64> = samples.iter().map(|s| s.1).collect();
    let rb: Vec<f64> = samples.iter().map(|s| s.2).collect();
    let (Ok(a), Ok(b)) = (
        snet_core::frames::multilaterate(&anchors, &ra),
        snet_core::frames::multilaterate(&anchors, &rb),
    ) else {
        // Degenerate poses: start the localisation again from here.
        return SNetPhase::Localise {
            holders: ids,
            target,
            samples: Vec::new(),
            step: LocaliseStep::Wait(0),
        };
    };
    let (a, b) = (a.position, b.position);
    if team == 3 {
        let l = (b - a).norm();
        let m = Point::from((a.coords + b.coords) * 0.5);
        let h = perp((b - a) / l) * (0.75f64.sqrt() * l);
        let (p, q) = (m + h, m - h);
        let to = if (p - odo).norm() <= (q - odo).norm() {
            p
        } else {
            q
        };
        return SNetPhase::Go { to };
    }
    SNetPhase::Assign {
        holders: (a, b),
        ids,
        target,
    }
}

/// N > 3: once every mover beacons its distances to the two holders, this robot's vertex.
fn assign(
    crew: &CrewLink,
    me: RobotId,
    team: usize,
    holders: (Point, Point),
    ids: (RobotId, RobotId),
    target: Point,
) -> SNetPhase {
    let wait = SNetPhase::Assign {
        holders,
        ids,
        target,
    };
    let mut movers = Vec::new();
    if let Some(b) = crew.beacon() {
        movers.push((me, b.first.1, b.second.1));
    }
    for (s, h) in crew.heard() {
        if *s == ids.0 || *s == ids.1 {
            continue;
        }
        if (h.first, h.second) != ids {
            return wait;
        }
        movers.push((*s, h.distance_first, h.distance_second));
    }
    if movers.len() + 2 < team {
        return wait;
    }
    let (a, b) = holders;
    let side = (b - a).norm();
    let x = (b - a) / side;
    // The polygon lies on the side of the holders' line where the hottest s-element is.
    let toward = (target - a).dot(&perp(x));
    let y = perp(x) * if toward >= 0.0 { 1.0 } else { -1.0 };
    SurroundSNet::assignment(team, side, &movers)
        .into_iter()
        .find(|(id, _)| *id == me)
        .map_or(wait, |(_, v)| SNetPhase::Go {
            to: a + x * v.x + y * v.y,
        })
}
