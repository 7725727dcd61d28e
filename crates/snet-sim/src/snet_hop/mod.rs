//! The S-Net way to the source (§5 "overview of methodology", §3.1.3): a robot without a
//! temperature sensor hops from s-clique to s-clique towards the hottest s-element.
//!
//! Everything the robot learns of the S-Net comes over the radio through its
//! [`RobotLink`](crate::link::RobotLink). Each hop: ask "is anybody there"; among the origins
//! that answer, pick the one whose hottest member reads highest; fix the robot's position in
//! that clique's local frame from its measured ranges to the origin, p₂ and p₃ (talk to one);
//! drive a short leg along the robot's own x-axis and fix again (the two common points of
//! eq. 3.12–3.23); turn a quarter turn, drive another leg and fix a third time, which decides
//! the frame's handedness (the §3.1.2 exploration); map the clique's hottest s-element into
//! the robot's odometry frame and drive there. The robot stops when the s-element it reached
//! is the hottest of every clique that answers (a local maximum of the s-elements' readings).
//! While it waits for answers it stands still.
//!
//! The same localisation drives [`Goal::Gradient`]: walk up the gradient the origins give
//! (`X1000100`). `to-source-snet` and `go-to-clique-point` drive on one smooth path instead
//! ([`Glide`]); the hop is `follow-path-snet`'s and the gradient walk's.

pub mod glide;
mod phase;
pub mod steer;

pub use glide::Glide;

pub use phase::{Goal, Phase, clique_to_odometry, map_point};

use crate::behaviour::Senses;
use crate::layers::Layer;
use crate::link::{FrameInfo, Poll};
use crate::registry::{BehaviourDecl, ParamDecl, ParamDefault};
use snet_core::ids::SElementId;
use snet_core::math::Point;

/// Length of each localisation leg, m.
pub const LEG: f64 = 0.3;

/// Growth of the exploration legs, m.
pub const EXPLORE: f64 = 0.25;

/// Length of the first steps of the gradient walk, m.
pub const GRADIENT_STEP: f64 = 0.3;

/// The gradient walk ends when its step would be shorter than this, m.
pub const MIN_GRADIENT_STEP: f64 = 0.07;

/// What the S-Net hop behaviours need: the service channel (over the s-elements).
const HOP_NEEDS: crate::registry::Requirements = crate::registry::Requirements {
    layers: &[Layer::Service],
    ..crate::registry::Requirements::NONE
};

/// `to-source-snet`: [`Glide`].
pub const TO_SOURCE_DECL: BehaviourDecl = BehaviourDecl {
    name: "to-source-snet",
    summary: "Drive on one smooth path to the hottest s-element, fixing the robot in s-clique frames over the radio while it moves (§3.1.3, §5.1 with the S-Net).",
    params: &[],
    requires: HOP_NEEDS,
    task: crate::limit::Task::Reach(crate::limit::Target::HottestSElement),
    build: |_| Box::new(Glide::new()),
};

/// `to-source-snet-gradient`: [`SNetHop`] with [`Goal::Gradient`].
pub const GRADIENT_DECL: BehaviourDecl = BehaviourDecl {
    name: "to-source-snet-gradient",
    summary: "Localise in an s-clique and walk up the gradient its origin fits (X1000100; §4.1 with the S-Net).",
    params: &[],
    requires: HOP_NEEDS,
    task: crate::limit::Task::Reach(crate::limit::Target::HottestSElement),
    build: |_| Box::new(SNetHop::with_goal(Goal::Gradient)),
};

/// `follow-path-snet`: [`SNetHop`] with [`Goal::HottestSElement`] on the s-elements' `−T`.
pub const FOLLOW_PATH_DECL: BehaviourDecl = BehaviourDecl {
    name: "follow-path-snet",
    summary: "Descend the arrival time T that the s-elements compute from the [path] target by the distributed Eikonal over the radio, s-clique to s-clique (§3.3, §4.1 \"go along constrained path\").",
    params: &[],
    requires: crate::registry::Requirements {
        layers: &[Layer::Service, Layer::Eikonal],
        ..HOP_NEEDS
    },
    task: crate::limit::Task::PathTarget,
    build: |_| Box::new(SNetHop::with_goal(Goal::HottestSElement)),
};

/// `go-to-clique-point`: [`Glide::to_clique_point`].
pub const CLIQUE_POINT_DECL: BehaviourDecl = BehaviourDecl {
    name: "go-to-clique-point",
    summary: "Go to a point given in an s-clique's local frame (§4.1 \"go to a certain location\"); that origin must answer where the robot starts.",
    params: &[
        ParamDecl {
            integer: true,
            ..ParamDecl::real(
                "origin",
                "id",
                "ID of the s-clique's origin s-element",
                ParamDefault::Required,
                0.0,
                4_294_967_295.0,
            )
        },
        ParamDecl::real(
            "x",
            "m",
            "x of the point in that clique's local frame",
            ParamDefault::Value(0.0),
            -1e6,
            1e6,
        ),
        ParamDecl::real(
            "y",
            "m",
            "y of the point in that clique's local frame",
            ParamDefault::Value(0.0),
            -1e6,
            1e6,
        ),
    ],
    requires: HOP_NEEDS,
    task: crate::limit::Task::CliquePoint {
        origin_param: "origin",
        x_param: "x",
        y_param: "y",
    },
    build: |c| {
        Box::new(Glide::to_clique_point(
            SElementId(c.params.get("origin") as u32),
            Point::new(c.params.get("x"), c.params.get("y")),
        ))
    },
};

/// The S-Net hop behaviour (`follow-path-snet`, `to-source-snet-gradient`).
pub struct SNetHop {
    goal: Goal,
    phase: Phase,
    hops: u32,
    /// Origins whose fix failed since the last survey.
    failed: Vec<SElementId>,
    /// The last survey's answers.
    heard: Vec<FrameInfo>,
    /// Surveys in a row that gave no usable clique.
    silent: u32,
    /// The gradient walk's last direction (odometry frame, unit) and step length, m.
    last_direction: Option<snet_core::math::Vector>,
    step: f64,
    /// Exploration legs driven.
    explored: u32,
    /// The motion being tracked (a goal, or a leg's start), its best progress, and when.
    progress: Option<(Point, f64, f64)>,
}

/// A robot in the Go phase that came no closer to its goal by [`PROGRESS`] for this long is
/// blocked (by another robot or an obstacle) and checks its arrival where it is; a blocked
/// leg ends where it is, s.
pub const STALL: f64 = 1.0;

/// The progress that counts in the Go phase, m.
pub const PROGRESS: f64 = 0.01;

/// Surveys in a row without a usable answer after which the robot is lost.
pub const SURVEYS: u32 = 3;

/// Hops after which the robot gives up.
pub const MAX_HOPS: u32 = 60;

/// An arrival counts when a fix puts the robot within this distance of the target, m.
pub const ARRIVAL_CHECK: f64 = 0.25;

impl SNetHop {
    /// A robot going to the hottest s-element.
    #[must_use]
    pub fn new() -> Self {
        Self::with_goal(Goal::HottestSElement)
    }

    /// A robot going for `goal`.
    #[must_use]
    pub fn with_goal(goal: Goal) -> Self {
        Self {
            goal,
            phase: Phase::Start,
            hops: 0,
            failed: Vec::new(),
            heard: Vec::new(),
            silent: 0,
            last_direction: None,
            step: GRADIENT_STEP,
            explored: 0,
            progress: None,
        }
    }

    /// The clique to localise in among the last survey's answers (not yet failed): for the
    /// hottest s-element, the one whose hottest member reads highest (ties: the nearer origin,
    /// then the lower ID).
    fn choose(&self) -> Option<FrameInfo> {
        let open = self
            .heard
            .iter()
            .filter(|f| !self.failed.contains(&f.origin));
        match self.goal {
            Goal::HottestSElement | Goal::Gradient => open
                .max_by(|a, b| {
                    a.hottest
                        .2
                        .total_cmp(&b.hottest.2)
                        .then(b.range.total_cmp(&a.range))
                        .then(b.origin.cmp(&a.origin))
                })
                .copied(),
        }
    }

    fn goal_in(&self, f: &FrameInfo) -> (Option<SElementId>, Point) {
        match self.goal {
            Goal::HottestSElement => (Some(f.hottest.0), f.hottest.1),
            // Not reached: the gradient walk asks for the gradient instead.
            Goal::Gradient => (None, Point::origin()),
        }
    }

    /// The next exploration leg: a quarter turn left, then a leg [`EXPLORE`] longer than the
    /// last.
    fn explore(&mut self, obs: &Observation) -> Phase {
        self.explored += 1;
        self.silent = 0;
        Phase::ExploreTurn {
            heading: obs.heading() + std::f64::consts::FRAC_PI_2,
        }
    }

    /// Whether the motion keyed by `key` has been stalled for [`STALL`]: `metric` (smaller is
    /// better: the distance to a goal, or minus the distance covered) improved by less than
    /// [`PROGRESS`] since then.
    fn stalled(&mut self, key: Point, metric: f64, time: f64) -> bool {
        match self.progress {
            Some((k, best, since)) if k == key && metric > best - PROGRESS => time - since >= STALL,
            _ => {
                self.progress = Some((key, metric, time));
                false
            }
        }
    }

    /// The current phase.
    #[must_use]
    pub fn phase(&self) -> Phase {
        self.phase
    }
}

impl Default for SNetHop {
    fn default() -> Self {
        Self::new()
    }
}

use crate::behaviour::{Behaviour, Decision, Observation, Primitives};
use crate::world::{Primitive, TurnDirection};

fn stop(done: bool) -> Decision {
    Decision::stop(done)
}

fn drive() -> Decision {
    Decision {
        primitives: Primitives::of([Primitive::StopTurn, Primitive::GoForward]),
        done: false,
    }
}

fn turn_left() -> Decision {
    Decision {
        primitives: Primitives::of([
            Primitive::StopGo,
            Primitive::Turn(TurnDirection::CounterClockwise),
        ]),
        done: false,
    }
}

impl Behaviour for SNetHop {
    fn task(&self) -> String {
        self.phase.name().to_string()
    }

    fn planned(&self) -> Vec<Point> {
        match self.phase {
            Phase::Go { at, .. } => vec![at],
            _ => Vec::new(),
        }
    }

    fn activity(&self) -> Option<crate::metrics::Activity> {
        use crate::metrics::Activity;
        match self.phase {
            Phase::Start
            | Phase::Fix1 { .. }
            | Phase::Fix2 { .. }
            | Phase::Fix3 { .. }
            | Phase::Check { .. }
            | Phase::Ask { .. }
            | Phase::Last { .. } => Some(Activity::Waiting),
            Phase::ExploreTurn { .. } | Phase::Explore { .. } => Some(Activity::Exploring),
            _ => None,
        }
    }

    fn unfinished(&self) -> crate::metrics::Outcome {
        use crate::metrics::Outcome;
        match self.phase {
            Phase::Lost => Outcome::Lost,
            // Waiting on the service channel's answers.
            Phase::Start
            | Phase::Fix1 { .. }
            | Phase::Fix2 { .. }
            | Phase::Fix3 { .. }
            | Phase::Check { .. }
            | Phase::Ask { .. }
            | Phase::Last { .. } => Outcome::LostContact,
            _ => Outcome::TimeLimit,
        }
    }

    fn decide(&mut self, obs: &Observation, senses: &mut dyn Senses) -> Decision {
        // Odometry is the pose estimate; ranges are measured from where the robot is.
        let odo = obs.position;
        // No service channel (yet: with in-loop formation it opens once the cliques are
        // formed): wait.
        let Some(link) = senses.link() else {
            return stop(false);
        };
        loop {
            match self.phase {
                Phase::Done => return stop(true),
                // Lost: stopped, but the task is not over (its time runs to the limit).
                Phase::Lost => return stop(false),
                Phase::Start => {
                    let Poll::Ready(heard) = link.survey() else {
                        return stop(false);
                    };
                    self.hops += 1;
                    self.heard = heard;
                    self.failed.clear();
                    self.phase = match self.choose().filter(|_| self.hops <= MAX_HOPS) {
                        Some(f) => Phase::Fix1 { f },
                        // Nobody useful answered: ask again (answers may have been lost or
                        // still be on their way), a few times.
                        None if self.hops <= MAX_HOPS && self.silent < SURVEYS => {
                            self.silent += 1;
                            Phase::Start
                        }
                        None if self.hops <= MAX_HOPS => self.explore(obs),
                        None => Phase::Lost,
                    };
                    if let Phase::Fix1 { .. } = self.phase {
                        self.silent = 0;
                    } else if self.phase == Phase::Start {
                        return stop(false);
                    }
                }
                Phase::Fix1 { f } => match link.fix(&f) {
                    Poll::Pending => return stop(false),
                    Poll::Ready(Some(c)) => {
                        self.phase = Phase::Leg1 { f, fix: (c, odo) };
                        return drive();
                    }
                    Poll::Ready(None) => {
                        // Try the next clique that answered, else move and ask again.
                        self.failed.push(f.origin);
                        self.phase = match self.choose() {
                            Some(f) => Phase::Fix1 { f },
                            None => self.explore(obs),
                        };
                    }
                },
                Phase::ExploreTurn { heading } => {
                    if crate::behaviour::heading_error(obs.heading(), heading) > 0.03 {
                        return turn_left();
                    }
                    self.phase = Phase::Explore {
                        from: odo,
                        length: EXPLORE * f64::from(self.explored),
                    };
                    return drive();
                }
                Phase::Explore { from, length } => {
                    let covered = (odo - from).norm();
                    if covered < length && !self.stalled(from, -covered, obs.time) {
                        return drive();
                    }
                    self.phase = Phase::Start;
                    return stop(false);
                }
                Phase::Leg1 { f, fix } => {
                    // A leg blocked by a wall or a robot ends where it is; a leg too short
                    // for the fixes makes the localisation fail and the hop start again,
                    // a quarter turn further round.
                    let covered = (odo - fix.1).norm();
                    if covered < LEG && !self.stalled(fix.1, -covered, obs.time) {
                        return drive();
                    }
                    self.phase = Phase::Fix2 { f, fix };
                }
                Phase::Fix2 { f, fix } => match link.fix(&f) {
                    Poll::Pending => return stop(false),
                    Poll::Ready(Some(c2)) => {
                        let heading = obs.heading() + std::f64::consts::FRAC_PI_2;
                        self.phase = Phase::Turn {
                            f,
                            fixes: [fix, (c2, odo)],
                            heading,
                        };
                        return turn_left();
                    }
                    Poll::Ready(None) => self.phase = Phase::Start,
                },
                Phase::Turn { f, fixes, heading } => {
                    let e = crate::behaviour::heading_error(obs.heading(), heading);
                    if e > 0.03 {
                        return turn_left();
                    }
                    self.phase = Phase::Leg2 {
                        f,
                        fixes,
                        from: odo,
                    };
                    return drive();
                }
                Phase::Leg2 { f, fixes, from } => {
                    let covered = (odo - from).norm();
                    if covered < LEG && !self.stalled(from, -covered, obs.time) {
                        return drive();
                    }
                    self.phase = Phase::Fix3 { f, fixes };
                }
                Phase::Fix3 { f, fixes } => match link.fix(&f) {
                    Poll::Pending => return stop(false),
                    Poll::Ready(c3) => {
                        let t =
                            c3.and_then(|c3| clique_to_odometry([fixes[0], fixes[1], (c3, odo)]));
                        self.phase = match (t, c3) {
                            (Some(t), Some(c)) if self.goal == Goal::Gradient => {
                                Phase::Ask { f, t, c }
                            }
                            (Some(t), _) => {
                                let (target, q) = self.goal_in(&f);
                                Phase::Go {
                                    f,
                                    target,
                                    q,
                                    at: map_point(&t, q),
                                    t,
                                }
                            }
                            _ => Phase::Start,
                        };
                    }
                },
                Phase::Ask { f, t, c } => match link.gradient(f.origin, c) {
                    Poll::Pending => return stop(false),
                    Poll::Ready(None) => self.phase = Phase::Start,
                    Poll::Ready(Some(g)) => {
                        let n = g.norm();
                        // The gradient's direction in odometry (the map is rigid or mirrored).
                        let dir = (n > 0.0).then(|| map_point(&t, c + g / n) - map_point(&t, c));
                        let back = match (dir, self.last_direction) {
                            (Some(d), Some(prev)) => d.dot(&prev) < 0.0,
                            (None, _) => true,
                            _ => false,
                        };
                        // Past the maximum: halve the step and turn back, until it is short.
                        if back {
                            self.step *= 0.5;
                        }
                        self.phase = match dir {
                            Some(d) if self.step >= MIN_GRADIENT_STEP => {
                                self.last_direction = Some(d);
                                let q = c + g * (self.step / n);
                                Phase::Go {
                                    f,
                                    target: None,
                                    q,
                                    at: map_point(&t, q),
                                    t,
                                }
                            }
                            _ => Phase::Done,
                        };
                    }
                },
                Phase::Go {
                    f,
                    target,
                    q,
                    at,
                    t,
                } => {
                    let mut go = crate::onboard::GoTo {
                        target: at,
                        tolerance: 0.05,
                    };
                    let d = go.decide(obs, &mut crate::behaviour::NoSenses);
                    let stalled = self.stalled(at, (at - odo).norm(), obs.time);
                    if !d.done && !stalled {
                        return d;
                    }
                    self.phase = Phase::Check { f, target, q, t };
                }
                // Check the arrival with a fix in the same frame: a wrong handedness or a
                // poor fix shows here, and the robot localises again.
                Phase::Check { f, target, q, t } => match link.fix(&f) {
                    Poll::Pending => return stop(false),
                    Poll::Ready(here) => {
                        // An s-element far from its origin may leave the anchors out of
                        // range: no fix is no evidence against the arrival.
                        self.phase = match (here, target) {
                            (Some(p), _) if (p - q).norm() > ARRIVAL_CHECK => Phase::Start,
                            (None, None) => Phase::Start,
                            (Some(c), None) if self.goal == Goal::Gradient => {
                                Phase::Ask { f, t, c }
                            }
                            (_, None) => Phase::Done,
                            (_, Some(target)) => Phase::Last { target },
                        };
                    }
                },
                Phase::Last { target } => {
                    let Poll::Ready(heard) = link.survey() else {
                        return stop(false);
                    };
                    self.heard = heard;
                    self.failed.clear();
                    let best = self.choose();
                    self.phase = match best {
                        Some(b) if b.hottest.0 == target => Phase::Done,
                        Some(f) if self.hops < MAX_HOPS => {
                            self.hops += 1;
                            Phase::Fix1 { f }
                        }
                        _ => Phase::Lost,
                    };
                }
            }
        }
    }
}
