//! The s-element side of the robot service: announce the reading, answer "is anybody there",
//! "talk to one" and "local position" (the gradient, `X1000100`).

use crate::link::timing::Timing;
use crate::rng::AgentRng;
use rand::RngExt;
use snet_core::clique::CliqueFrame;
use snet_core::gradient::local_gradient;
use snet_core::ids::{RobotId, SElementId};
use snet_core::math::Point;
use snet_core::protocol::{
    Coord, GradientComponent, HomeCoord, Message, Reading, RobotCommand, SElementCommand,
};
use std::collections::{BTreeMap, VecDeque};

/// What an s-element of the §5.3 stripe pattern knows of it ([`crate::stripes`]): its bit,
/// whether it belongs to Home's s-clique, whether it is the hottest s-element the flood found,
/// and the frame the pattern is laid out in (Home's: `x` along the Home → hottest line, `y`
/// across it, positive on the left), in which it knows its own position and the far end's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StripeState {
    /// The pattern bit: white (1).
    pub white: bool,
    /// It belongs to Home's s-clique.
    pub home: bool,
    /// It is the hottest s-element the flood found.
    pub hottest: bool,
    /// Its position in Home's frame, m.
    pub at: Point,
    /// The hottest s-element's distance from Home along the line, m.
    pub far: f64,
}

/// Periods an s-element announces its reading when the service starts (the first with the
/// new-message bit set): renewals make up for losses.
pub const ANNOUNCEMENTS: u64 = 3;

/// One s-element's service program.
pub struct SElementService {
    id: SElementId,
    reading: Reading,
    /// The local frame, when this s-element is an origin.
    frame: Option<CliqueFrame>,
    /// Readings heard from the located members (and its own).
    member_readings: BTreeMap<SElementId, Reading>,
    /// Gradient bandwidth `h`, m.
    bandwidth: f64,
    /// Replies owed, oldest first; one goes out per period.
    replies: VecDeque<Owed>,
    announced: u64,
    /// Its part of the stripe pattern, on a `[stripes]` run.
    stripe: Option<StripeState>,
    /// The located members a robot ranges to beside the origin.
    anchors: Vec<SElementId>,
    /// On the shared medium: the windows of [`Timing`], the jitter's stream, the period
    /// count, the periods at which to announce, and the answers owed with the period each
    /// is due (ascending). `None`: the ideal radio's immediate answers.
    jitter: Option<Box<Jitter>>,
}

/// Anchors are chosen among the located members within this share of the broadcast range
/// of the origin.
pub const ANCHOR_REACH: f64 = 0.75;

/// Directions an origin picks anchors in (evenly spaced), hence the most anchors it names.
pub const ANCHOR_DIRECTIONS: usize = 8;

/// The anchors of `f`: in each of [`ANCHOR_DIRECTIONS`] directions around the origin, the
/// located member within `reach` of it that lies farthest along that direction (once each,
/// ascending ID). A robot anywhere within range of the origin is then within range of the
/// anchors on its side.
#[must_use]
pub fn anchors(f: &CliqueFrame, origin: SElementId, reach: f64) -> Vec<SElementId> {
    let near: Vec<(SElementId, Point)> = f
        .coordinates
        .iter()
        .filter(|(id, p)| **id != origin && p.coords.norm() <= reach)
        .map(|(id, p)| (*id, *p))
        .collect();
    let mut out: Vec<SElementId> = (0..ANCHOR_DIRECTIONS)
        .filter_map(|k| {
            let a = std::f64::consts::TAU * k as f64 / ANCHOR_DIRECTIONS as f64;
            let (c, s) = (a.cos(), a.sin());
            near.iter()
                .map(|(id, p)| (*id, c * p.x + s * p.y))
                .filter(|(_, along)| *along > 0.0)
                .max_by(|x, y| x.1.total_cmp(&y.1).then(y.0.cmp(&x.0)))
                .map(|(id, _)| id)
        })
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

impl SElementService {
    /// The service of s-element `id` reading `value` (eq. 2.2, once), origin of `frame` if
    /// given, for broadcast range `range` (m); gradients are fitted with bandwidth
    /// `range / 4` (local enough for the gradient walk: with `range / 2` it stopped short).
    #[must_use]
    pub fn new(id: SElementId, value: f64, frame: Option<CliqueFrame>, range: f64) -> Self {
        let reading = Reading::saturating(value);
        let mut member_readings = BTreeMap::new();
        if frame
            .as_ref()
            .is_some_and(|f| f.coordinates.contains_key(&id))
        {
            member_readings.insert(id, reading);
        }
        Self {
            id,
            reading,
            anchors: frame
                .as_ref()
                .map(|f| anchors(f, id, ANCHOR_REACH * range))
                .unwrap_or_default(),
            frame,
            member_readings,
            bandwidth: 0.25 * range,
            replies: VecDeque::new(),
            announced: 0,
            stripe: None,
            jitter: None,
        }
    }

    /// Speaks with `timing` (not [`Timing::IDEAL`]: the shared medium's windows), drawing
    /// its delays from `rng`.
    pub(crate) fn set_timing(&mut self, timing: Timing, mut rng: AgentRng) {
        if timing == Timing::IDEAL {
            self.jitter = None;
            return;
        }
        let mut announce_at: Vec<u64> = (0..ANNOUNCEMENTS)
            .map(|_| rng.random_range(0..timing.announce_window))
            .collect();
        announce_at.sort_unstable();
        self.jitter = Some(Box::new(Jitter {
            timing,
            rng,
            now: 0,
            announce_at,
            owed: Vec::new(),
        }));
    }

    /// This s-element holds a stripe pattern (§5.3, [`StripeState`]); it then answers "is
    /// Home around".
    #[must_use]
    pub fn with_stripe(mut self, stripe: StripeState) -> Self {
        self.stripe = Some(stripe);
        self
    }

    /// This s-element's ID.
    #[must_use]
    pub fn id(&self) -> SElementId {
        self.id
    }

    /// This s-element is the origin of a frame it serves.
    #[must_use]
    pub fn is_origin(&self) -> bool {
        self.frame.is_some()
    }

    /// The readings this origin knows of its located members.
    #[must_use]
    pub fn member_readings(&self) -> &BTreeMap<SElementId, Reading> {
        &self.member_readings
    }

    /// Nothing to send now or later.
    #[must_use]
    pub fn is_quiet(&self) -> bool {
        self.announced >= ANNOUNCEMENTS
            && self.replies.is_empty()
            && self.jitter.as_ref().is_none_or(|j| j.owed.is_empty())
    }

    /// Sets the period count (the service channel's) before this period's
    /// [`SElementService::on_period`] and receptions.
    pub(crate) fn set_now(&mut self, now: u64) {
        if let Some(j) = self.jitter.as_deref_mut() {
            j.now = now;
        }
    }

    /// The message for this period, if any, with the robot it answers: an announcement
    /// while they last (to everyone), else the oldest reply owed (to the robot that asked,
    /// or to everyone when several robots asked for the same answer). The address is the
    /// MAC frame's ([`crate::radio::Outgoing`]): the shared medium acknowledges and retries
    /// an answer to one robot.
    pub fn on_period(&mut self) -> Option<(Message, Option<RobotId>)> {
        let owed = if let Some(j) = self.jitter.as_deref_mut() {
            j.next(&mut self.announced, self.reading)?
        } else if self.announced < ANNOUNCEMENTS {
            self.announced += 1;
            Owed::announcement(self.reading)
        } else {
            self.replies.pop_front()?
        };
        let m = Message::SElement {
            new: true,
            sender: self.id,
            command: owed.command,
        };
        Some((m, owed.to))
    }

    /// Owes `command` to `robot` (once: a second robot asking for an answer still owed
    /// makes it an answer to everyone).
    fn owe(&mut self, command: SElementCommand, robot: RobotId) {
        if let Some(j) = self.jitter.as_deref_mut() {
            j.owe(command, robot);
            return;
        }
        if let Some(o) = self.replies.iter_mut().find(|o| o.command == command) {
            o.also(robot);
        } else {
            self.replies.push_back(Owed {
                command,
                to: Some(robot),
            });
        }
    }

    /// Handles a received message.
    pub fn on_receive(&mut self, m: &Message) {
        match m {
            Message::SElement {
                sender,
                command: SElementCommand::Reading { value },
                ..
            } => {
                if self
                    .frame
                    .as_ref()
                    .is_some_and(|f| f.coordinates.contains_key(sender))
                {
                    self.member_readings.insert(*sender, *value);
                }
            }
            Message::Robot {
                sender, command, ..
            } => self.on_robot(*sender, command),
            Message::SElement { .. } => {}
        }
    }

    fn on_robot(&mut self, robot: RobotId, command: &RobotCommand) {
        match command {
            RobotCommand::IsAnybodyThere => {
                if self.frame.is_none()
                    && self.jitter.as_ref().is_some_and(|j| j.timing.origins_only)
                {
                    return;
                }
                let reply = self.frame_reply().unwrap_or(SElementCommand::Reading {
                    value: self.reading,
                });
                self.owe(reply, robot);
            }
            RobotCommand::TalkToOne { targets } if targets.contains(&self.id) => {
                self.owe(
                    SElementCommand::Reading {
                        value: self.reading,
                    },
                    robot,
                );
            }
            RobotCommand::IsHomeAround => {
                if let Some(st) = self.stripe {
                    let stripe = SElementCommand::Stripe {
                        white: st.white,
                        home: st.home,
                        hottest: st.hottest,
                        at: (
                            HomeCoord::saturating(st.at.x),
                            HomeCoord::saturating(st.at.y),
                        ),
                        far: HomeCoord::saturating(st.far),
                    };
                    self.owe(stripe, robot);
                }
            }
            RobotCommand::LocalPosition { origin, x, y } if *origin == self.id => {
                if let Some((gx, gy)) = self.gradient_at(Point::new(x.metres(), y.metres())) {
                    self.owe(SElementCommand::Gradient { robot, gx, gy }, robot);
                }
            }
            _ => {}
        }
    }

    /// The frame message: the hottest located member whose reading is known, and the
    /// anchors ([`anchors`]).
    fn frame_reply(&self) -> Option<SElementCommand> {
        let f = self.frame.as_ref()?;
        let c = |id: &SElementId| {
            let p = f.coordinates.get(id)?;
            Some((Coord::from_metres(p.x).ok()?, Coord::from_metres(p.y).ok()?))
        };
        let (hot, value) = self
            .member_readings
            .iter()
            .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(a.0)))?;
        let (hx, hy) = c(hot)?;
        let anchors = self
            .anchors
            .iter()
            .filter_map(|id| c(id).map(|(x, y)| (*id, x, y)))
            .collect();
        Some(SElementCommand::Frame {
            hottest: (*hot, hx, hy, *value),
            anchors,
        })
    }

    /// The gradient at `q` (local frame) fitted to the members' readings.
    fn gradient_at(&self, q: Point) -> Option<(GradientComponent, GradientComponent)> {
        let f = self.frame.as_ref()?;
        let samples: Vec<(Point, f64)> = self
            .member_readings
            .iter()
            .filter_map(|(id, r)| Some((*f.coordinates.get(id)?, r.value())))
            .collect();
        let g = local_gradient(&samples, q, self.bandwidth).ok()?;
        Some((
            GradientComponent::from_per_metre(g.x).ok()?,
            GradientComponent::from_per_metre(g.y).ok()?,
        ))
    }
}

/// The shared medium's side of a service: when it announces and answers.
struct Jitter {
    timing: Timing,
    rng: AgentRng,
    now: u64,
    /// Periods (from the channel's start) of the announcements not yet made, ascending.
    announce_at: Vec<u64>,
    /// Answers owed: (due period, answer), ascending by due period then order owed.
    owed: Vec<(u64, Owed)>,
}

/// An answer owed and the robot it is for (`None`: several robots asked, or an
/// announcement: everyone).
#[derive(Clone, Debug, PartialEq)]
struct Owed {
    command: SElementCommand,
    to: Option<RobotId>,
}

impl Owed {
    fn announcement(value: Reading) -> Self {
        Self {
            command: SElementCommand::Reading { value },
            to: None,
        }
    }

    /// `robot` asks for the same answer: it goes to everyone unless `robot` already has it
    /// coming.
    fn also(&mut self, robot: RobotId) {
        if self.to != Some(robot) {
            self.to = None;
        }
    }
}

impl Jitter {
    /// The message due now: an announcement, else the earliest answer due.
    fn next(&mut self, announced: &mut u64, reading: Reading) -> Option<Owed> {
        if self.announce_at.first().is_some_and(|&t| t <= self.now) {
            self.announce_at.remove(0);
            *announced += 1;
            return Some(Owed::announcement(reading));
        }
        if self.owed.first().is_some_and(|(t, _)| *t <= self.now) {
            return Some(self.owed.remove(0).1);
        }
        None
    }

    /// Owes `c` after a random delay in the reply window (once: a repeated request for an
    /// answer still owed keeps its delay).
    fn owe(&mut self, command: SElementCommand, robot: RobotId) {
        if let Some((_, o)) = self.owed.iter_mut().find(|(_, o)| o.command == command) {
            o.also(robot);
            return;
        }
        let due = self.now + self.rng.random_range(0..self.timing.reply_window);
        let at = self.owed.partition_point(|(t, _)| *t <= due);
        let to = Some(robot);
        self.owed.insert(at, (due, Owed { command, to }));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ask(s: &mut SElementService, robot: u32, command: RobotCommand) {
        s.on_receive(&Message::Robot {
            new: true,
            sender: RobotId(robot),
            command,
        });
    }

    /// Announcements go to everyone; an answer to the robot that asked; an answer two robots
    /// asked for, to everyone (one frame serves both, as on the ideal radio).
    #[test]
    fn answers_are_addressed_to_the_robot_that_asked() {
        let mut s = SElementService::new(SElementId(4), 30.0, None, 2.0);
        let talk = || RobotCommand::TalkToOne {
            targets: vec![SElementId(4)],
        };
        ask(&mut s, 7, talk());
        for _ in 0..ANNOUNCEMENTS {
            let (m, to) = s.on_period().unwrap_or_else(|| panic!("an announcement"));
            assert!(matches!(
                m,
                Message::SElement {
                    command: SElementCommand::Reading { .. },
                    ..
                }
            ));
            assert_eq!(to, None);
        }
        assert_eq!(s.on_period().map(|(_, to)| to), Some(Some(RobotId(7))));
        assert_eq!(s.on_period(), None);
        ask(&mut s, 7, talk());
        ask(&mut s, 7, talk());
        assert_eq!(s.on_period().map(|(_, to)| to), Some(Some(RobotId(7))));
        assert_eq!(s.on_period(), None, "the same robot's repeat is one answer");
        ask(&mut s, 7, talk());
        ask(&mut s, 9, talk());
        assert_eq!(s.on_period().map(|(_, to)| to), Some(None));
        assert_eq!(s.on_period(), None);
    }
}
