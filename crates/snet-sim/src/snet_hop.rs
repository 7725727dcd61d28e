//! The S-Net way to the source (§5 "overview of methodology", §3.1.3): a robot without a
//! temperature sensor hops from s-clique to s-clique towards the hottest s-element.
//!
//! Each hop: among the cliques the robot can hear (three located members in range, the origin
//! at most one relay away), pick the one whose hottest member reads highest; fix the robot's
//! position in that
//! clique's local frame by multilateration from measured ranges to its located members; drive
//! a short leg along the robot's own x-axis and fix again (the two common points of eq.
//! 3.12–3.23); turn a quarter turn, drive another leg and fix a third time, which decides the
//! frame's handedness (the §3.1.2 exploration); map the clique's hottest s-element into the
//! robot's odometry frame and drive there. The robot stops when the s-element it reached is
//! the hottest of every clique it can hear (a local maximum of the s-elements' readings).
//!
//! The cliques come from `snet_core::clique::form_cliques` on the s-elements' measured ranges:
//! the reference rule, which [`crate::programs`] reproduces as radio messages. Ranges come
//! from the robot's true position through [`Senses`] (with the scenario's ranging noise); the
//! robot's pose is its odometry estimate. The robot's exchanges with the s-elements (clique
//! data, readings) are modelled as direct reads of the clique data within radio range (the
//! message-level version comes with the gradient service).
//!
//! The same localisation drives [`Goal::CliquePoint`]: go to a point given in an s-clique's
//! local frame (§4.1).

use crate::behaviour::Senses;
use snet_core::clique::CliqueSet;
use snet_core::frames::{multilaterate, transform_from_two_points};
use snet_core::ids::SElementId;
use snet_core::math::{Point, Pose};
use std::collections::BTreeMap;

/// Length of each localisation leg, m.
pub const LEG: f64 = 0.3;

/// The S-Net as a robot sees it: cliques, s-element positions (for range measurement) and the
/// s-elements' temperature readings.
pub struct SNetView {
    /// The cliques.
    pub cliques: CliqueSet,
    /// True positions (world frame), used only to measure ranges.
    pub positions: BTreeMap<SElementId, Point>,
    /// Each s-element's temperature reading.
    pub readings: BTreeMap<SElementId, f64>,
    /// Radio range, m.
    pub range: f64,
}

impl SNetView {
    /// Among the cliques that can fix the robot at `p` (three located members in radio range)
    /// and whose origin is at most two radio ranges away (one member relays the robot's
    /// messages to it), the one whose hottest member reads highest (ties: the nearer origin).
    fn best_clique(&self, senses: &mut dyn Senses) -> Option<usize> {
        self.cliques
            .cliques()
            .iter()
            .enumerate()
            .filter(|(_, c)| c.frame.is_some())
            .filter_map(|(i, c)| {
                let d = senses.range_to(c.origin, 2.0 * self.range)?;
                self.fix(i, senses)?;
                let (id, _) = self.hottest(i)?;
                Some((i, *self.readings.get(&id)?, d))
            })
            .max_by(|a, b| a.1.total_cmp(&b.1).then(b.2.total_cmp(&a.2)))
            .map(|(i, _, _)| i)
    }

    /// The robot's position in clique `k`'s frame from its measured ranges to the located
    /// members in radio range.
    fn fix(&self, k: usize, senses: &mut dyn Senses) -> Option<Point> {
        let frame = self.cliques.cliques().get(k)?.frame.as_ref()?;
        let (anchors, d): (Vec<Point>, Vec<f64>) = frame
            .coordinates
            .iter()
            .filter_map(|(id, q)| Some((*q, senses.range_to(*id, self.range)?)))
            .unzip();
        if anchors.len() < 3 {
            return None;
        }
        multilaterate(&anchors, &d).ok().map(|f| f.position)
    }

    /// The index of the clique whose origin is `origin`.
    fn clique_of(&self, origin: SElementId) -> Option<usize> {
        self.cliques
            .cliques()
            .iter()
            .position(|c| c.origin == origin && c.frame.is_some())
    }

    /// The hottest located member of clique `k` and its coordinates in that frame.
    fn hottest(&self, k: usize) -> Option<(SElementId, Point)> {
        let frame = self.cliques.cliques().get(k)?.frame.as_ref()?;
        frame
            .coordinates
            .iter()
            .filter_map(|(id, q)| Some((*id, *q, *self.readings.get(id)?)))
            .max_by(|a, b| a.2.total_cmp(&b.2))
            .map(|(id, q, _)| (id, q))
    }
}

/// Where a hop stands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Phase {
    /// Choose a clique and take the first fix.
    Start,
    /// Driving the first leg (until odometry has covered [`LEG`]).
    Leg1 {
        /// Clique index.
        k: usize,
        /// First fix (clique frame) and odometry.
        fix: (Point, Point),
    },
    /// Turning a quarter turn counter-clockwise (until this heading).
    Turn {
        /// Clique index.
        k: usize,
        /// Two fixes.
        fixes: [(Point, Point); 2],
        /// Heading to reach, rad.
        heading: f64,
    },
    /// Driving the second leg.
    Leg2 {
        /// Clique index.
        k: usize,
        /// Two fixes.
        fixes: [(Point, Point); 2],
        /// Odometry at the start of the leg.
        from: Point,
    },
    /// Driving to an s-element, in odometry coordinates.
    Go {
        /// The clique whose frame located it.
        k: usize,
        /// The s-element (none when the goal is a clique point).
        target: Option<SElementId>,
        /// Its position in the clique frame.
        q: Point,
        /// Its odometry position.
        at: Point,
    },
    /// Finished.
    Done,
    /// No clique in range, or too few members to fix.
    Lost,
}

/// The clique→odometry transform from three fixes `(clique point, odometry point)`: eq.
/// (3.12)–(3.23) from the first two, for the frame as given and mirrored; the third fix picks
/// the handedness (§3.1.2). Returns the map as a closure-ready pair `(pose, mirrored)`.
#[must_use]
pub fn clique_to_odometry(fixes: [(Point, Point); 3]) -> Option<(Pose, bool)> {
    let m = |p: Point| Point::new(p.x, -p.y);
    let [(c1, o1), (c2, o2), (c3, o3)] = fixes;
    let plain = transform_from_two_points([o1, o2], [c1, c2]).ok()?;
    let mirror = transform_from_two_points([o1, o2], [m(c1), m(c2)]).ok()?;
    let e_plain = (plain * c3 - o3).norm();
    let e_mirror = (mirror * m(c3) - o3).norm();
    Some(if e_plain <= e_mirror {
        (plain, false)
    } else {
        (mirror, true)
    })
}

/// Maps a clique point into odometry with the result of [`clique_to_odometry`].
#[must_use]
pub fn map_point(t: &(Pose, bool), p: Point) -> Point {
    let q = if t.1 { Point::new(p.x, -p.y) } else { p };
    t.0 * q
}

/// What an S-Net robot is after.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Goal {
    /// The hottest s-element it can reach, hop by hop (`to-source-snet`).
    HottestSElement,
    /// A point given in the local frame of the s-clique whose origin is `origin`
    /// (`go-to-clique-point`).
    CliquePoint {
        /// The clique's origin s-element.
        origin: SElementId,
        /// The point in that clique's frame, m.
        point: Point,
    },
}

/// The S-Net hop behaviour (`to-source-snet`, `go-to-clique-point`).
pub struct SNetHop {
    view: std::rc::Rc<SNetView>,
    goal: Goal,
    phase: Phase,
    hops: u32,
}

/// Hops after which the robot gives up.
pub const MAX_HOPS: u32 = 60;

/// An arrival counts when a fix puts the robot within this distance of the target, m.
pub const ARRIVAL_CHECK: f64 = 0.25;

impl SNetHop {
    /// A robot using `view` to go to the hottest s-element.
    #[must_use]
    pub fn new(view: std::rc::Rc<SNetView>) -> Self {
        Self::with_goal(view, Goal::HottestSElement)
    }

    /// A robot using `view` to reach `goal`.
    #[must_use]
    pub fn with_goal(view: std::rc::Rc<SNetView>, goal: Goal) -> Self {
        Self {
            view,
            goal,
            phase: Phase::Start,
            hops: 0,
        }
    }

    /// The clique to localise in from here, and the goal's point in its frame (with the
    /// s-element it is, for the hottest-s-element goal).
    fn choose(&self, senses: &mut dyn Senses) -> Option<usize> {
        match self.goal {
            Goal::HottestSElement => self.view.best_clique(senses),
            Goal::CliquePoint { origin, .. } => self.view.clique_of(origin),
        }
    }

    fn goal_in(&self, k: usize) -> Option<(Option<SElementId>, Point)> {
        match self.goal {
            Goal::HottestSElement => self.view.hottest(k).map(|(id, q)| (Some(id), q)),
            Goal::CliquePoint { point, .. } => Some((None, point)),
        }
    }

    /// The current phase.
    #[must_use]
    pub fn phase(&self) -> Phase {
        self.phase
    }
}

use crate::behaviour::{Behaviour, Decision, Observation, Primitives};
use crate::world::{Primitive, TurnDirection};

fn stop(done: bool) -> Decision {
    Decision {
        primitives: Primitives::of([Primitive::StopGo, Primitive::StopTurn]),
        done,
    }
}

fn drive() -> Decision {
    Decision {
        primitives: Primitives::of([Primitive::StopTurn, Primitive::GoForward]),
        done: false,
    }
}

impl Behaviour for SNetHop {
    fn decide(&mut self, obs: &Observation, senses: &mut dyn Senses) -> Decision {
        // Odometry is the pose estimate; ranges are measured from where the robot is.
        let odo = obs.position;
        loop {
            match self.phase {
                Phase::Done => return stop(true),
                // Lost: stopped, but the task is not over (its time runs to the limit).
                Phase::Lost => return stop(false),
                Phase::Start => {
                    self.hops += 1;
                    let fix = self
                        .choose(senses)
                        .and_then(|k| Some((k, self.view.fix(k, senses)?)));
                    let Some((k, c)) = fix.filter(|_| self.hops <= MAX_HOPS) else {
                        self.phase = Phase::Lost;
                        continue;
                    };
                    self.phase = Phase::Leg1 { k, fix: (c, odo) };
                    return drive();
                }
                Phase::Leg1 { k, fix } => {
                    if (odo - fix.1).norm() < LEG {
                        return drive();
                    }
                    let Some(c2) = self.view.fix(k, senses) else {
                        self.phase = Phase::Lost;
                        continue;
                    };
                    let heading = obs.heading() + std::f64::consts::FRAC_PI_2;
                    self.phase = Phase::Turn {
                        k,
                        fixes: [fix, (c2, odo)],
                        heading,
                    };
                    return Decision {
                        primitives: Primitives::of([
                            Primitive::StopGo,
                            Primitive::Turn(TurnDirection::CounterClockwise),
                        ]),
                        done: false,
                    };
                }
                Phase::Turn { k, fixes, heading } => {
                    let e = crate::behaviour::heading_error(obs.heading(), heading);
                    if e > 0.03 {
                        return Decision {
                            primitives: Primitives::of([
                                Primitive::StopGo,
                                Primitive::Turn(TurnDirection::CounterClockwise),
                            ]),
                            done: false,
                        };
                    }
                    self.phase = Phase::Leg2 {
                        k,
                        fixes,
                        from: odo,
                    };
                    return drive();
                }
                Phase::Leg2 { k, fixes, from } => {
                    if (odo - from).norm() < LEG {
                        return drive();
                    }
                    let target = self.view.fix(k, senses).and_then(|c3| {
                        let t = clique_to_odometry([fixes[0], fixes[1], (c3, odo)])?;
                        let (id, q) = self.goal_in(k)?;
                        Some((id, q, map_point(&t, q)))
                    });
                    let Some((target, q, at)) = target else {
                        self.phase = Phase::Lost;
                        continue;
                    };
                    self.phase = Phase::Go { k, target, q, at };
                }
                Phase::Go { k, target, q, at } => {
                    let mut go = crate::behaviour::GoTo {
                        target: at,
                        tolerance: 0.05,
                    };
                    let d = go.decide(obs, senses);
                    if !d.done {
                        return d;
                    }
                    // Check the arrival with a fix in the same frame: a wrong handedness or a
                    // poor fix shows here, and the robot localises again.
                    let here = self.view.fix(k, senses);
                    if here.is_none_or(|p| (p - q).norm() > ARRIVAL_CHECK) {
                        self.phase = Phase::Start;
                        continue;
                    }
                    if target.is_none() {
                        // A clique point: reached.
                        self.phase = Phase::Done;
                        continue;
                    }
                    // Arrived: done if this s-element is the hottest the robot can reach from here.
                    let best = self
                        .view
                        .best_clique(senses)
                        .and_then(|k| self.view.hottest(k));
                    self.phase = if best.is_some_and(|(id, _)| Some(id) == target) {
                        Phase::Done
                    } else {
                        Phase::Start
                    };
                    if self.phase == Phase::Done {
                        continue;
                    }
                }
            }
        }
    }
}
