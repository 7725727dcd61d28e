//! The robot side of the service: requests as radio messages, answers collected as they
//! arrive, and the §3.1.3 fix from the measured ranges to an s-clique's origin, p₂ and p₃.

use crate::rng::AgentRng;
use snet_core::frames::multilaterate;
use snet_core::ids::{RobotId, SElementId};
use snet_core::math::{Point, Vector};
use snet_core::protocol::{Coord, Message, RobotCommand, SElementCommand};
use std::collections::BTreeMap;

/// An answer that may not have arrived yet.
#[derive(Clone, Debug, PartialEq)]
pub enum Poll<T> {
    /// Still waiting (the robot should hold still).
    Pending,
    /// The answer.
    Ready(T),
}

/// What an origin said of its s-clique ([`SElementCommand::Frame`]), with the robot's
/// measured range to it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameInfo {
    /// The origin.
    pub origin: SElementId,
    /// Measured range to the origin when its answer arrived, m.
    pub range: f64,
    /// The anchors and their local coordinates (the first `anchor_count`).
    pub anchors: [(SElementId, Point); ANCHORS],
    /// How many of `anchors` are given.
    pub anchor_count: usize,
    /// The hottest located member, its local coordinates and reading.
    pub hottest: (SElementId, Point, f64),
}

/// The most anchors a robot keeps of a frame answer.
pub const ANCHORS: usize = crate::link::service::ANCHOR_DIRECTIONS;

/// Times a gradient request is sent before the robot gives up on its answer (surveys and
/// fixes go out once: they use whatever answered in their window).
pub const TRIES: u8 = 2;

/// Extra periods a fix or gradient waits beyond the nominal round trip (corrupted answers
/// are resent up to [`crate::radio::MAX_RESENDS`] times).
pub const SLACK: u64 = 2;

/// Times a checked survey ([`RobotLink::survey_checked`]) goes out, first send included, once
/// answers get lost: each s-element answers a send with probability (1 − loss)² (request and
/// answer), so three sends miss one at loss 0.3 with probability 0.51³ ≈ 0.13 instead of 0.51.
pub const SURVEY_SENDS: u8 = 3;

/// An s-element is expected to answer when the robot heard it in the last this many seconds
/// before it asked…
pub const EXPECT_SECONDS: f64 = 0.2;

/// …at a range below this share of the radio range (a robot at 1 m/s moves a tenth of a 2 m
/// range in [`EXPECT_SECONDS`]: an expected s-element that is silent was lost, not left
/// behind, so a loss-free run never asks again).
pub const EXPECT_WITHIN: f64 = 0.8;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Ask {
    Survey,
    Stripes,
    Fix(SElementId, SElementId),
    Gradient(SElementId, Coord, Coord),
}

/// One s-element's answer to "is Home around", with the range the robot measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StripeAnswer {
    /// The s-element.
    pub id: SElementId,
    /// Its pattern bit: white (1).
    pub white: bool,
    /// It belongs to Home's s-clique.
    pub home: bool,
    /// It is the hottest s-element the flood found.
    pub hottest: bool,
    /// Measured range, m.
    pub range: f64,
    /// Its position in Home's frame (along the Home → hottest line, across it), m.
    pub at: Point,
    /// The hottest s-element's distance from Home along the line, m.
    pub far: f64,
}

/// One robot's radio client.
pub struct RobotLink {
    id: RobotId,
    /// Completed service periods.
    periods: u64,
    /// Nominal round trip of a request and a frame answer, periods…
    round_trip: u64,
    /// …and of a request and a reading or gradient answer.
    short_trip: u64,
    outbox: Option<RobotCommand>,
    asking: Option<(Ask, u64, u8)>,
    /// The survey's first send (answers count from then on).
    survey_first: u64,
    /// Ranges below this are expected to be heard again ([`EXPECT_WITHIN`] × the radio
    /// range), m.
    pub(super) expect_range: f64,
    /// [`EXPECT_SECONDS`] in periods.
    pub(super) expect_periods: u64,
    /// Latest measured range to each s-element heard, and the period it arrived in.
    ranges: BTreeMap<SElementId, (f64, u64)>,
    frames: BTreeMap<SElementId, (FrameInfo, u64)>,
    gradients: BTreeMap<SElementId, (Vector, u64)>,
    /// Latest reading each s-element answered with, and the period it arrived in.
    readings: BTreeMap<SElementId, (f64, u64)>,
    /// Latest stripe answer of each s-element: (white, home), and the period it arrived in.
    stripes: BTreeMap<SElementId, (StripeAnswer, u64)>,
    pub(super) ranging_sigma: f64,
    pub(super) rng: Option<Box<AgentRng>>,
    /// Periods over which the answers to one request arrive (the shared medium's reply
    /// window; 1 on the ideal radio).
    pub(super) answer_spread: u64,
}

impl RobotLink {
    /// The client of robot `id`; `round_trip` periods for a request and a frame answer,
    /// `short_trip` for a request and a reading or gradient answer.
    #[must_use]
    pub fn new(id: RobotId, round_trip: u64, short_trip: u64) -> Self {
        Self {
            id,
            periods: 0,
            round_trip,
            short_trip,
            outbox: None,
            asking: None,
            survey_first: 0,
            expect_range: 0.0,
            expect_periods: 0,
            ranges: BTreeMap::new(),
            frames: BTreeMap::new(),
            gradients: BTreeMap::new(),
            readings: BTreeMap::new(),
            stripes: BTreeMap::new(),
            ranging_sigma: 0.0,
            rng: None,
            answer_spread: 1,
        }
    }

    /// The answers to one request arrive over several periods (the shared medium's reply
    /// window): ranges measured while the robot drives then come from points up to the
    /// window's travel apart, and a robot that needs them from one place stands still for
    /// them.
    #[must_use]
    pub fn answers_spread(&self) -> bool {
        self.answer_spread > 1
    }

    /// The robot's message for this period, if any.
    pub(super) fn take_outbox(&mut self) -> Option<Message> {
        self.outbox.take().map(|command| Message::Robot {
            new: true,
            sender: self.id,
            command,
        })
    }

    /// Ends a period.
    pub(super) fn end_period(&mut self) {
        self.periods += 1;
    }

    /// Handles a message heard from an s-element at measured distance `range`.
    pub(super) fn on_receive(&mut self, m: &Message, range: f64) {
        let Message::SElement {
            sender, command, ..
        } = m
        else {
            return;
        };
        let now = self.periods;
        self.ranges.insert(*sender, (range, now));
        match command {
            SElementCommand::Frame { hottest, anchors } => {
                let at = |x: Coord, y: Coord| Point::new(x.metres(), y.metres());
                let mut list = [(SElementId(0), Point::origin()); ANCHORS];
                for (slot, (id, x, y)) in list.iter_mut().zip(anchors) {
                    *slot = (*id, at(*x, *y));
                }
                let info = FrameInfo {
                    origin: *sender,
                    range,
                    anchors: list,
                    anchor_count: anchors.len().min(ANCHORS),
                    hottest: (
                        hottest.0,
                        Point::new(hottest.1.metres(), hottest.2.metres()),
                        hottest.3.value(),
                    ),
                };
                self.frames.insert(*sender, (info, now));
            }
            SElementCommand::Stripe {
                white,
                home,
                hottest,
                at,
                far,
            } => {
                let answer = StripeAnswer {
                    id: *sender,
                    white: *white,
                    home: *home,
                    hottest: *hottest,
                    range: 0.0,
                    at: Point::new(at.0.metres(), at.1.metres()),
                    far: far.metres(),
                };
                self.stripes.insert(*sender, (answer, now));
            }
            SElementCommand::Reading { value } => {
                self.readings.insert(*sender, (value.value(), now));
            }
            SElementCommand::Gradient { robot, gx, gy } if *robot == self.id => {
                self.gradients
                    .insert(*sender, (Vector::new(gx.per_metre(), gy.per_metre()), now));
            }
            _ => {}
        }
    }

    /// Starts `ask` unless it is already in flight; returns the period it was sent in, or
    /// `None` when it timed out after [`TRIES`] sends (the request is then cleared).
    fn ask(&mut self, ask: Ask, command: impl FnOnce() -> RobotCommand, wait: u64) -> Option<u64> {
        match self.asking {
            Some((a, sent, tries)) if a == ask => {
                if self.periods < sent + wait {
                    return Some(sent);
                }
                if tries >= TRIES {
                    self.asking = None;
                    return None;
                }
                self.outbox = Some(command());
                self.asking = Some((ask, self.periods, tries + 1));
                Some(self.periods)
            }
            _ => {
                self.outbox = Some(command());
                self.asking = Some((ask, self.periods, 1));
                Some(self.periods)
            }
        }
    }

    /// "Is anybody there" (`X0000001`): every s-element in range answers; the origins'
    /// answers, collected for one round trip, are the s-cliques the robot can use here
    /// (ascending origin ID).
    pub fn survey(&mut self) -> Poll<Vec<FrameInfo>> {
        self.survey_sends(1)
    }

    /// A survey that decides something (is the robot at the hottest s-element?): while an
    /// s-element that is expected to answer (heard in the [`EXPECT_SECONDS`] before the
    /// survey, within [`EXPECT_WITHIN`] of the range) is silent, answers were lost, and the
    /// robot asks again, up to [`SURVEY_SENDS`] times, keeping every answer since the first.
    /// Loss-free, it is [`RobotLink::survey`].
    pub fn survey_checked(&mut self) -> Poll<Vec<FrameInfo>> {
        self.survey_sends(SURVEY_SENDS)
    }

    fn survey_sends(&mut self, sends: u8) -> Poll<Vec<FrameInfo>> {
        let Some((Ask::Survey, sent, tries)) = self.asking else {
            self.ask(Ask::Survey, || RobotCommand::IsAnybodyThere, 0);
            self.survey_first = self.periods;
            return Poll::Pending;
        };
        if self.periods < sent + self.round_trip + 1 {
            return Poll::Pending;
        }
        let first = self.survey_first;
        // An expected s-element that is silent: answers were lost.
        if tries < sends && self.ranges.values().any(|r| self.silent(r, first)) {
            self.outbox = Some(RobotCommand::IsAnybodyThere);
            self.asking = Some((Ask::Survey, self.periods, tries + 1));
            return Poll::Pending;
        }
        self.asking = None;
        Poll::Ready(
            self.frames
                .values()
                .filter(|(_, at)| *at >= first)
                .map(|(f, _)| *f)
                .collect(),
        )
    }

    /// The hottest reading that s-elements other than origins gave since the last survey
    /// began (readings carry no frame: one hotter than every clique's hottest member heard
    /// says that a hotter clique lies beyond radio range).
    #[must_use]
    pub fn survey_hottest(&self) -> Option<f64> {
        self.survey_hottest_at().map(|h| h.1)
    }

    /// [`RobotLink::survey_hottest`] with its sender and the range measured to it when the
    /// reading arrived: `(s-element, reading, range m)`; ties: the lower ID.
    #[must_use]
    pub fn survey_hottest_at(&self) -> Option<(SElementId, f64, f64)> {
        self.readings
            .iter()
            .filter(|(_, (_, at))| *at >= self.survey_first)
            .max_by(|a, b| a.1.0.total_cmp(&b.1.0).then(b.0.cmp(a.0)))
            .and_then(|(id, (r, _))| {
                let (d, at) = self.ranges.get(id)?;
                (*at >= self.survey_first).then_some((*id, *r, *d))
            })
    }

    /// Whether the range `r` (and the period it was heard in) belongs to an s-element that
    /// was expected to answer a request sent in period `first` and has not.
    fn silent(&self, &(d, at): &(f64, u64), first: u64) -> bool {
        at < first && at + self.expect_periods >= first && d < self.expect_range
    }

    /// "Is Home around" (`X0000101`, §4.2): every s-element in range that holds a stripe
    /// pattern answers with its bit and whether it belongs to Home's s-clique; the answers of
    /// one short round trip, nearest first ([`StripeAnswer`]).
    pub fn stripes_around(&mut self) -> Poll<Vec<StripeAnswer>> {
        let Some((Ask::Stripes, sent, _)) = self.asking else {
            self.ask(Ask::Stripes, || RobotCommand::IsHomeAround, 0);
            return Poll::Pending;
        };
        if self.periods < sent + self.short_trip + SLACK {
            return Poll::Pending;
        }
        self.asking = None;
        let mut out: Vec<StripeAnswer> = self
            .stripes
            .iter()
            .filter(|(_, (_, at))| *at >= sent)
            .filter_map(|(id, (answer, _))| {
                Some(StripeAnswer {
                    range: self.ranges.get(id)?.0,
                    ..*answer
                })
            })
            .collect();
        out.sort_by(|a, b| a.range.total_cmp(&b.range).then(a.id.cmp(&b.id)));
        Poll::Ready(out)
    }

    /// The robot's position in `frame`'s local frame: it talks to the origin and the anchors
    /// (`X0000011`), measures its range to each that answers within a round trip, and fixes
    /// its position from three or more (eq. 3.4–3.9 generalised to least squares,
    /// `snet_core::frames::multilaterate`). `Ready(None)` when fewer answer or they are
    /// collinear. (Tried: asking again the targets that were expected and missed, keeping the
    /// ranges heard: at loss 0.3 the ranges then come from points up to three windows apart,
    /// and §5.1 got slower and no more reliable.)
    pub fn fix(&mut self, frame: &FrameInfo) -> Poll<Option<Point>> {
        let given = &frame.anchors[..frame.anchor_count];
        let key = Ask::Fix(frame.origin, given.first().map_or(frame.origin, |a| a.0));
        let wait = self.short_trip + SLACK;
        let targets = std::iter::once((frame.origin, Point::origin())).chain(given.iter().copied());
        let sent = match self.asking {
            Some((a, sent, _)) if a == key => sent,
            _ => {
                self.outbox = Some(RobotCommand::TalkToOne {
                    targets: targets.clone().map(|a| a.0).collect(),
                });
                self.asking = Some((key, self.periods, 1));
                self.periods
            }
        };
        let fresh = |id: SElementId| {
            self.ranges
                .get(&id)
                .filter(|(_, at)| *at >= sent)
                .map(|(d, _)| *d)
        };
        let heard: Vec<(Point, f64)> = targets
            .clone()
            .filter_map(|(id, p)| Some((p, fresh(id)?)))
            .collect();
        if heard.len() < 1 + given.len() && self.periods < sent + wait {
            return Poll::Pending;
        }
        self.asking = None;
        if heard.len() < 3 {
            return Poll::Ready(None);
        }
        let (anchors, d): (Vec<Point>, Vec<f64>) = heard.into_iter().unzip();
        Poll::Ready(multilaterate(&anchors, &d).ok().map(|f| f.position))
    }

    /// The gradient at `at` in `origin`'s local frame (`X0000100` "local position", answered
    /// by `X1000100`), in that frame. `Ready(None)` when no answer comes or `at` does not fit
    /// the wire format.
    pub fn gradient(&mut self, origin: SElementId, at: Point) -> Poll<Option<Vector>> {
        let (Ok(x), Ok(y)) = (Coord::from_metres(at.x), Coord::from_metres(at.y)) else {
            return Poll::Ready(None);
        };
        let Some(sent) = self.ask(
            Ask::Gradient(origin, x, y),
            || RobotCommand::LocalPosition { origin, x, y },
            self.short_trip + SLACK,
        ) else {
            return Poll::Ready(None);
        };
        match self.gradients.get(&origin) {
            Some((g, at)) if *at >= sent => {
                self.asking = None;
                Poll::Ready(Some(*g))
            }
            _ => Poll::Pending,
        }
    }
}
