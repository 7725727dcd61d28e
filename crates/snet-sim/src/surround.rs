//! Robots that surround a source together (§4.2, §5.2), N ≥ 3, over the robot-to-robot
//! channel ([`crate::crew`]).
//!
//! Both modes share the gathering: a robot that has arrived beacons the §2.2 cooperation
//! message naming its two nearest teammates and its measured distances to them; once it has
//! heard every teammate's beacon, each naming two teammates, and nothing changed for
//! [`STABLE_PERIODS`], every robot builds the same table of pairwise distances (the mean of
//! the reports of a pair) and takes the same roles from it ([`pair_table`]).
//!
//! - **With the S-Net** ([`SurroundSNet`], `surround-snet`): each robot goes to the hottest
//!   s-element by s-clique hops ([`SNetHop`]); it has arrived when its hop is done, or when
//!   it is within `gather_radius` of its hop's target and hears a teammate that has arrived.
//!   It then backs off to `gather_radius` from that s-element; a robot that comes within
//!   `spacing` of a waiting teammate near its goal waits where it is (so the robots, discs,
//!   wait apart and the polygon is not a cluster of touching robots). The two robots closest to
//!   each other hold (§4.2). Each other robot localises the two holders in its odometry frame
//!   by ranging to their beacons from three poses (a leg, a quarter turn, a leg, forward
//!   while there is room before the holders, else backward —
//!   the §3.1.2 exploration with robots as anchors), computes the two points that make an
//!   equilateral triangle with them and goes to the nearer one. *snet's extension* for
//!   N > 3: the movers go to the vertices of the regular N-gon with the holders' pair as one
//!   side, on the side of the line where the hottest s-element lies; movers are matched to
//!   vertices in angular order of their positions in the holders' frame, which every mover
//!   computes from the distances to the holders that the movers beacon after the decision.
//! - **Without the S-Net** ([`SurroundOnboard`], `surround-onboard`): on-board gradient
//!   ascent until the mean reading reaches `level` (or a gathered teammate is in contact);
//!   the robot with the smallest sum of distances to the others holds (§5 overview: "one
//!   robot, which is closer to the others will maintain its position"); the others move
//!   along the isotherm, perpendicular to the measured gradient (with a small correction
//!   towards the level, since a straight step along the tangent drifts outwards), each
//!   balancing its distances to its two nearest teammates: it keeps a direction along the
//!   isotherm while the imbalance shrinks and reverses it when the imbalance grew over a
//!   segment of [`SEGMENT`]. A mover is done when it and every other mover (from their
//!   beacons) are balanced within `tolerance` for [`CALM`].

use crate::behaviour::{
    Behaviour, Decision, Observation, OnboardGradient, Primitives, Senses, halt, steer_reversible,
};
use crate::crew::{Beacon, CrewLink};
use crate::registry::{BehaviourDecl, ParamDecl, ParamDefault, Requirements};
use crate::snet_hop::{Goal, Phase as HopPhase, SNetHop};
use crate::world::Primitive;
use snet_core::ids::RobotId;
use snet_core::math::{Point, Vector};
use std::collections::BTreeMap;

/// Channel periods the gathering must stay unchanged before the robots decide.
pub const STABLE_PERIODS: u64 = 3 * crate::crew::BEACON_PERIODS;

/// Length of each localisation leg of the S-Net mover, m.
pub const LEG: f64 = 0.3;

/// Longest time a leg or a back-off may take before the robot stops it (blocked), s.
pub const LEG_TIMEOUT: f64 = 2.0;

/// How long an on-board mover drives one way before it compares the imbalance, s.
pub const SEGMENT: f64 = 0.3;

/// How long every mover must be balanced before an on-board mover is done, s.
pub const CALM: f64 = 1.0;

/// Arrival tolerance of the S-Net mover at its vertex, m.
pub const VERTEX_TOLERANCE: f64 = 0.01;

/// Pairwise distances reported in the beacons `heard` (sender → message) and in this robot's
/// own `mine`: the mean of the reports of each unordered pair, keyed `(lower, higher)`.
#[must_use]
pub fn pair_table(
    me: RobotId,
    mine: Option<Beacon>,
    heard: &BTreeMap<RobotId, crate::crew::Heard>,
) -> BTreeMap<(RobotId, RobotId), f64> {
    let mut sums: BTreeMap<(RobotId, RobotId), (f64, u32)> = BTreeMap::new();
    let mut add = |a: RobotId, b: RobotId, d: f64| {
        if a != b {
            let e = sums.entry((a.min(b), a.max(b))).or_insert((0.0, 0));
            e.0 += d;
            e.1 += 1;
        }
    };
    if let Some(b) = mine {
        add(me, b.first.0, b.first.1);
        add(me, b.second.0, b.second.1);
    }
    for (s, h) in heard {
        for (o, d) in h.reports(*s) {
            add(*s, o, d);
        }
    }
    sums.into_iter()
        .map(|(k, (s, n))| (k, s / f64::from(n)))
        .collect()
}

/// The two teammates nearest by measured range, `(id, range)`, nearest first.
fn nearest_two(crew: &CrewLink) -> Option<((RobotId, f64), (RobotId, f64))> {
    let mut v: Vec<(RobotId, f64)> = crew.heard().iter().map(|(r, h)| (*r, h.range)).collect();
    v.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    match v.as_slice() {
        [a, b, ..] => Some((*a, *b)),
        _ => None,
    }
}

/// The beacon of a gathered robot: its two nearest teammates (placeholders: itself, 0).
fn gathered_beacon(crew: &CrewLink) -> Beacon {
    let me = (crew.id(), 0.0);
    let mut v: Vec<(RobotId, f64)> = crew.heard().iter().map(|(r, h)| (*r, h.range)).collect();
    v.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    Beacon {
        first: v.first().copied().unwrap_or(me),
        second: v.get(1).copied().unwrap_or(me),
    }
}

/// The gathering is complete: `team − 1` teammates heard, every beacon (this robot's too)
/// names two teammates.
fn complete(crew: &CrewLink, team: usize) -> bool {
    let me = crew.id();
    let named = |s: RobotId, a: RobotId, b: RobotId| a != s && b != s && a != b;
    crew.heard().len() + 1 >= team
        && crew
            .beacon()
            .is_some_and(|b| named(me, b.first.0, b.second.0))
        && crew
            .heard()
            .iter()
            .all(|(s, h)| named(*s, h.first, h.second))
}

/// Tracks when the gathering last changed, and says when it has been stable long enough.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Settle {
    /// The gathering's signature (who is heard and named) and the period it was first seen.
    seen: Option<(u64, u64)>,
}

impl Settle {
    fn stable(&mut self, crew: &CrewLink, team: usize) -> bool {
        if !complete(crew, team) {
            self.seen = None;
            return false;
        }
        // A signature of who names whom (distances may jitter with ranging noise).
        let mut sig: u64 = 0xcbf2_9ce4_8422_2325;
        for (s, h) in crew.heard() {
            for x in [s.0, h.first.0, h.second.0] {
                sig = (sig ^ u64::from(x)).wrapping_mul(0x0100_0000_01b3);
            }
        }
        let now = crew.periods();
        match self.seen {
            Some((s, since)) if s == sig => now >= since + STABLE_PERIODS,
            _ => {
                self.seen = Some((sig, now));
                false
            }
        }
    }
}

fn stop(done: bool) -> Decision {
    Decision {
        primitives: halt(),
        done,
    }
}

fn perp(v: Vector) -> Vector {
    Vector::new(-v.y, v.x)
}

/// The robot-to-robot requirements of both modes.
const fn needs(selements: bool) -> Requirements {
    Requirements {
        selements,
        home: false,
        min_robots: 3,
        service: selements,
        crew: true,
    }
}

/// `surround-snet`.
pub const SURROUND_SNET_DECL: BehaviourDecl = BehaviourDecl {
    name: "surround-snet",
    summary: "Reach the hottest s-element by s-clique hops, then the two closest robots hold and the others complete an equilateral triangle (N > 3: a regular polygon, snet's extension) with them (§4.2, §5.2 with the S-Net).",
    params: &[
        ParamDecl::real(
            "gather_radius",
            "m",
            "distance from the hottest s-element at which a robot waits for its teammates",
            ParamDefault::Value(0.75),
            0.2,
            10.0,
        ),
        ParamDecl::real(
            "spacing",
            "m",
            "an arriving robot waits where it comes this close to a waiting teammate",
            ParamDefault::Value(0.6),
            0.25,
            10.0,
        ),
    ],
    requires: needs(true),
    build: |c| {
        Box::new(SurroundSNet::new(
            c.robot,
            c.team,
            c.params.get("gather_radius"),
            c.params.get("spacing"),
        ))
    },
};

/// `surround-onboard`.
pub const SURROUND_ONBOARD_DECL: BehaviourDecl = BehaviourDecl {
    name: "surround-onboard",
    summary: "Climb the gradient on board to a reading level, then one robot holds and the others spread evenly along the isotherm (§4.2, §5.2 without the S-Net).",
    params: &[
        ParamDecl::real(
            "level",
            "temperature",
            "mean on-board reading at which a robot stops climbing: the isotherm it spreads on (eq. 2.1: r = √((C/T)² − 1))",
            ParamDefault::Derived {
                text: "0.8·C of the strongest source (r = 0.75 m)",
                of: |s| 0.8 * s.sources.iter().map(|x| x.intensity).fold(0.0, f64::max),
            },
            0.0,
            1e12,
        ),
        ParamDecl::real(
            "tolerance",
            "1",
            "balance: |d₁ − d₂| ≤ tolerance · mean(d₁, d₂) to the two nearest teammates",
            ParamDefault::Value(0.03),
            0.001,
            0.5,
        ),
    ],
    requires: needs(false),
    build: |c| {
        Box::new(SurroundOnboard::new(
            c.robot,
            c.team,
            c.params.get("level"),
            c.params.get("tolerance"),
        ))
    },
};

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
    hop: SNetHop,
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
            hop: SNetHop::with_goal(Goal::HottestSElement),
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

/// The variant name of a phase's debug text.
fn variant(text: &str) -> String {
    text.split([' ', '{', '(']).next().unwrap_or("").to_string()
}

impl Behaviour for SurroundSNet {
    fn task(&self) -> String {
        match &self.phase {
            SNetPhase::Approach => format!("Approach/{}", self.hop.task()),
            p => variant(&format!("{p:?}")),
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
                    if let HopPhase::Go {
                        at,
                        target: Some(_),
                        ..
                    } = self.hop.phase()
                    {
                        self.last_goal = Some(at);
                    }
                    let near_goal = self
                        .last_goal
                        .is_some_and(|g| (g - odo).norm() <= self.gather_radius);
                    let going = matches!(self.hop.phase(), HopPhase::Go { .. });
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
                    let spaced = going
                        && to_goal <= self.gather_radius + self.spacing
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
                    if (odo - target).norm() < self.gather_radius && obs.time - since < LEG_TIMEOUT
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

/// `surround-onboard`: see the module docs.
pub struct SurroundOnboard {
    me: RobotId,
    team: usize,
    level: f64,
    tolerance: f64,
    phase: OnboardPhase,
    settle: Settle,
}

impl SurroundOnboard {
    /// Robot `me` of a team of `team`, spreading on the isotherm `level`, balanced within
    /// `tolerance`.
    #[must_use]
    pub fn new(me: RobotId, team: usize, level: f64, tolerance: f64) -> Self {
        Self {
            me,
            team,
            level,
            tolerance,
            phase: OnboardPhase::Climb,
            settle: Settle::default(),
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

    fn decide(&mut self, obs: &Observation, senses: &mut dyn Senses) -> Decision {
        loop {
            match self.phase {
                OnboardPhase::Done => return stop(true),
                OnboardPhase::Climb => {
                    let mut climb = OnboardGradient {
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
                    let Some(((n1, r1), (n2, r2))) = nearest_two(crew) else {
                        return stop(false);
                    };
                    crew.set_beacon(Beacon {
                        first: (n1.min(n2), if n1 < n2 { r1 } else { r2 }),
                        second: (n1.max(n2), if n1 < n2 { r2 } else { r1 }),
                    });
                    let mine = self.balanced(r1, r2);
                    let others = crew
                        .heard()
                        .iter()
                        .filter(|(s, _)| **s != holder)
                        .all(|(_, h)| self.balanced(h.distance_first, h.distance_second));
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The vertex assignment for a square and a pentagon: the holders' side plus the movers'
    /// vertices form a regular polygon (all sides equal to the holders' distance).
    #[test]
    fn assigned_vertices_form_a_regular_polygon() {
        for team in [3usize, 4, 5, 7] {
            let side = 0.8;
            let movers: Vec<(RobotId, f64, f64)> = (0..team - 2)
                .map(|k| {
                    // Movers scattered above the holders' line.
                    let p = Point::new(0.2 * k as f64 - 0.3, 0.5 + 0.1 * k as f64);
                    let da = p.coords.norm();
                    let db = (p - Point::new(side, 0.0)).norm();
                    (RobotId(k as u16 + 2), da, db)
                })
                .collect();
            let v = SurroundSNet::assignment(team, side, &movers);
            assert_eq!(v.len(), team - 2);
            let mut ring = vec![Point::new(side, 0.0)];
            ring.extend(v.iter().map(|x| x.1));
            ring.push(Point::origin());
            for w in ring.windows(2) {
                approx::assert_relative_eq!((w[1] - w[0]).norm(), side, epsilon = 1e-9);
            }
            let ids: std::collections::BTreeSet<_> = v.iter().map(|x| x.0).collect();
            assert_eq!(ids.len(), team - 2);
        }
    }

    #[test]
    fn the_holder_is_closest_to_the_others() {
        let r = RobotId;
        let table = BTreeMap::from([
            ((r(0), r(1)), 1.0),
            ((r(0), r(2)), 1.0),
            ((r(1), r(2)), 1.9),
        ]);
        assert_eq!(closest_to_others(&table), Some(r(0)));
    }
}
