//! `back-and-forth-snet`: the §5.3 robots with the S-Net (see [`super`]).
//!
//! The robots start at Home, the origin of the coldest s-clique ([`crate::stripes`]; the
//! copies queue at it). They follow the stripes from the first trip (issue 22): the network
//! already knows Home and the hottest s-element (the flood found both), and every s-element
//! that answers "is Home around" says where it lies in Home's frame, the frame the pattern is
//! laid out in ([`crate::stripes::HomeFrame`]: `x` along the Home → hottest line, `y` to its
//! left), and how far along that line the hottest s-element is. So the first trip begins
//! with *orienting*: the robot drives straight on from where it stands while it fixes its
//! position in Home's frame from the answers' positions and measured ranges
//! (`snet_core::frames::multilaterate`), and once its fixes span [`ORIENT_BASELINE`] of
//! odometry the least-squares rigid fit of (Home frame, odometry) pairs
//! (`snet_core::frames::fit_rigid`, eq. 3.21 generalised) places the hottest s-element in
//! its odometry (Home is where it started). Decision: the fit's handedness is not tested (§3.1.2's test):
//! Home's frame is right-handed by construction, like odometry. Tried before (stops 20–23):
//! a gradient walk (1 × 1: 6.52× the physical limit), then the S-Net glide of §4.1 from
//! clique to clique (1.37–1.42×, with presses past local maxima of the cliques' knowledge).
//!
//! From then on every leg follows the stripes ([`super::follow`]): out in the white stripe,
//! back in the black stripe on its right, each lane [`super::follow::inset`] from the edge
//! between them (a two-way road along that edge), joined to Home and to the source (both on
//! the white stripe's centre line) by diagonals one stripe width long; a visit counts at the
//! source itself. Odometry predicts the lanes; the pattern bits of the s-elements in range
//! correct them: every round of "is Home around" answers gives the robot's offset across the
//! stripes, and the difference from odometry's is its lateral error ([`LateralBias`]), which
//! shifts the lanes and Home. With `follow = 0` the readings are off (open-loop lanes: the
//! ablation). Home in odometry is where the orienting fit puts Home's origin, not where the
//! robot started: the copies queue from Home towards the source, and every trip ends at Home
//! itself (the limit's Home; up to bd025e8 each robot's trips ended at its place in the
//! queue, up to 5.4 m short of Home in a team of ten, under the limit it was measured by).
//!
//! Collisions (§5.3: "slow down" on a predicted collision): while orienting, by ranges
//! ([`super::Watch`]) to the teammates that left Home before it (a larger ID: the front of
//! the queue leaves first); once oriented the robot announces its place in Home's frame and
//! stops for [`SLOW`] when [`super::PlaceWatch`] predicts a collision with a teammate ahead
//! of it (head on: the smaller ID gives way). Decision (issue 22): give way by position, not
//! by ID. Measured (seeds 1–12, mean over robots of time / limit, contact onsets in the 12
//! runs): ten robots × ten trips 1.178× and 924 contacts with the range rule (a robot ahead
//! with the smaller ID stopped and was run into from behind; at the queue's wrap the front
//! robot caught up with the last one) → 1.100× and 10 with places; at noise variance 10
//! 1.111×.

use super::follow::{Lanes, LateralBias, measure};
use super::{PlaceWatch, TRIPS, Watch};
use crate::behaviour::{Behaviour, Decision, Observation, Senses, steer};
use crate::layers::Layer;
use crate::link::Poll;
use crate::metrics::Outcome;
use crate::registry::{BehaviourDecl, ParamDecl, ParamDefault, Requirements};
use crate::world::Primitive;
use snet_core::frames::{fit_rigid, multilaterate};
use snet_core::ids::{RobotId, SElementId};
use snet_core::math::Point;

/// Arrival radius at a lane's end points, m.
pub const WAYPOINT: f64 = 0.3;
/// How long a slowed robot waits before it checks again, s.
pub const SLOW: f64 = 0.05;
/// Head start of each robot over the next one leaving Home, in stripe widths of travel (the
/// departure spacing is this distance over the robots' speed, [`BackAndForthSNet::new`]).
pub const HEAD_START_STRIPES: f64 = 0.5;
/// The carrot the robot steers at lies this far ahead along the lane, m.
pub const LOOK: f64 = 1.5;
/// Odometry extent the orienting fixes must span before their fit places Home and the
/// source, m (at 10 m/s, 0.05 s of travel; a fix's error over this baseline turns the line by
/// about error / baseline).
pub const ORIENT_BASELINE: f64 = 0.5;
/// How far the robot drives between "is Home around" rounds while it orients when the answers
/// come spread over time (it stands still for each), m: three rounds span
/// [`ORIENT_BASELINE`].
pub const ORIENT_STEP: f64 = ORIENT_BASELINE / 2.0;
/// Fixes the orienting fit is over at most (the latest).
pub const ORIENT_FIXES: usize = 8;
/// Farthest the robot drives straight on while it orients before it turns back along the
/// leg, m.
pub const ORIENT_LEG: f64 = 2.0;

/// Where a shuttling S-Net robot is going.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SNetLeg {
    /// The start: fixing its position in Home's frame to place Home and the source.
    Discover,
    /// Out along the white lane.
    Out,
    /// Back along the black lane to Home.
    Back,
}

/// `back-and-forth-snet`.
pub struct BackAndForthSNet {
    me: RobotId,
    team: usize,
    trips_wanted: u32,
    width: f64,
    lost_after: f64,
    stagger: f64,
    leg: SNetLeg,
    home: Option<Point>,
    source: Option<Point>,
    watch: Watch,
    /// The collision prediction once the robot knows its place in Home's frame.
    places: PlaceWatch,
    /// The s-element the place announcements name: the answer nearest Home's origin when
    /// the orienting fit was made.
    anchor: Option<SElementId>,
    /// `max_speed`, m/s.
    speed: f64,
    slow_until: f64,
    visits: u32,
    trips: u32,
    done: bool,
    /// Time of the last visit or return Home, s.
    progress: f64,
    lost: bool,
    /// Broadcast range, m (the disc the stripe answers sample).
    range: f64,
    /// Stripe readings on (`follow = 1`) or off (the ablation).
    follow: bool,
    /// The odometry's lateral error, from the readings.
    bias: LateralBias,
    /// The last position seen (odometry).
    last: Option<Point>,
    /// Stripe readings taken.
    readings: u32,
    /// Mean number of answers per round, and the rounds it is over.
    answers: (f64, u32),
    /// Orienting: `(Home frame, odometry)` pairs of the fixes, the latest [`ORIENT_FIXES`],
    /// and where the robot started driving (odometry).
    fixes: Vec<(Point, Point)>,
    orient_from: Option<Point>,
    /// Orienting on the way back along the leg ([`ORIENT_LEG`]).
    orient_back: bool,
    /// Where the last "is Home around" round ended (odometry), when the answers come
    /// spread over time ([`crate::link::RobotLink::answers_spread`]).
    round_end: Option<Point>,
}

impl BackAndForthSNet {
    /// Robot `me` of a team of `team`, built as `spec` (its radius and speed), on `radio` (its
    /// period and broadcast range), for `trips` round trips on stripes `width` m wide; it
    /// counts as lost after `lost_after` s without a visit or a return Home; the stripe
    /// readings are on ([`Self::following`] switches them off). Departures from Home are
    /// [`HEAD_START_STRIPES`] stripe widths of travel at full speed apart (issue 22: derived
    /// from the speed; the collision rule, [`Watch`], handles the rest): 0.25 s in §5.3, where
    /// a fixed 5 s made the tenth robot of a team wait 45 s. Measured before the trips ended
    /// at Home and before the place rule, so those figures flatter (seeds 1–12, time / limit,
    /// contact onsets summed over the 12 runs): 3 robots × 1 trip
    /// 0.05 s 1.13× 4 contacts, 0.25 s 1.17× none; 10 × 1 1.23× 38 and 1.37× 6; 10 × 10
    /// 1.06× and 1.08×, all 120 robots done in each. Tried before it (the glide's first trip):
    /// 1 s (2 widths) lost none of 120, 0.2 s lost 2 in the crowd at Home.
    #[must_use]
    pub fn new(
        me: RobotId,
        team: usize,
        trips: u32,
        width: f64,
        lost_after: f64,
        radio: &crate::scenario::RadioSpec,
        spec: &crate::scenario::RobotSpec,
    ) -> Self {
        let (period, range) = (radio.period, radio.range);
        let (radius, max_speed) = (spec.radius, spec.max_speed);
        let stagger = if max_speed > 0.0 {
            HEAD_START_STRIPES * width / max_speed
        } else {
            0.0
        };
        Self {
            me,
            team,
            trips_wanted: trips,
            width,
            lost_after,
            stagger,
            leg: SNetLeg::Discover,
            home: None,
            source: None,
            watch: Watch::new(period, radius),
            places: PlaceWatch::new(period, radius),
            anchor: None,
            speed: max_speed,
            slow_until: f64::NEG_INFINITY,
            visits: 0,
            trips: 0,
            done: false,
            progress: 0.0,
            lost: false,
            range,
            follow: true,
            bias: LateralBias::new(),
            last: None,
            readings: 0,
            answers: (0.0, 0),
            fixes: Vec::new(),
            orient_from: None,
            orient_back: false,
            round_end: None,
        }
    }

    /// Orients at the start: drives straight on while each round of "is Home around" answers
    /// with three or more positions fixes the robot in Home's frame; once the fixes span
    /// [`ORIENT_BASELINE`] their rigid fit places the hottest s-element in odometry
    /// ([`Self::lanes`]). At the end of an [`ORIENT_LEG`] without enough fixes it drives the
    /// leg back (and so on): where fewer than three stripe s-elements answer (at the leg's far
    /// end on some layouts, or where answers were lost) waiting brings no fix. `Some`
    /// decision while orienting.
    fn orient(&mut self, obs: &Observation, senses: &mut dyn Senses) -> Option<Decision> {
        let odo = obs.position;
        let from = *self.orient_from.get_or_insert(odo);
        if (odo - from).norm() >= ORIENT_LEG {
            self.orient_from = Some(odo);
            self.orient_back = !self.orient_back;
        }
        let go = if self.orient_back {
            Primitive::GoBackward
        } else {
            Primitive::GoForward
        };
        let drive = Decision {
            primitives: crate::behaviour::Primitives::of([Primitive::StopTurn, go]),
            done: false,
        };
        let Some(link) = senses.link() else {
            return Some(Decision::stop(false));
        };
        // Answers spread over time (the shared medium): a round from one place, standing
        // still, every ORIENT_STEP of the leg (driving through a round, its ranges came from
        // points up to a metre apart at 10 m/s and the fixes turned the lanes by up to 90°).
        let spread = link.answers_spread();
        if spread
            && self
                .round_end
                .is_some_and(|p| (odo - p).norm() < ORIENT_STEP)
        {
            return Some(drive);
        }
        let Poll::Ready(answers) = link.stripes_around() else {
            return Some(if spread { Decision::stop(false) } else { drive });
        };
        if spread {
            self.round_end = Some(odo);
        }
        let far = answers.first().map(|a| a.far);
        let anchor = answers
            .iter()
            .min_by(|a, b| a.at.coords.norm().total_cmp(&b.at.coords.norm()))
            .map(|a| a.id);
        let (at, ranges): (Vec<Point>, Vec<f64>) = answers.iter().map(|a| (a.at, a.range)).unzip();
        let Some(fix) = (at.len() >= 3)
            .then(|| multilaterate(&at, &ranges).ok())
            .flatten()
        else {
            return Some(drive);
        };
        if self.fixes.len() == ORIENT_FIXES {
            self.fixes.remove(0);
        }
        self.fixes.push((fix.position, odo));
        let (home_frame, odometry): (Vec<Point>, Vec<Point>) = self.fixes.iter().copied().unzip();
        let extent = match (odometry.first(), odometry.last()) {
            (Some(a), Some(b)) => (b - a).norm(),
            _ => 0.0,
        };
        if extent < ORIENT_BASELINE {
            return Some(drive);
        }
        let (Ok(map), Some(far)) = (fit_rigid(&odometry, &home_frame, false), far) else {
            return Some(drive);
        };
        self.home = Some(map.map(Point::origin()));
        self.source = Some(map.map(Point::new(far, 0.0)));
        self.anchor = anchor;
        None
    }

    /// Whether the robot gives way to a teammate now. Before it knows its place in Home's
    /// frame (orienting), by ranges ([`Watch`]) to the teammates that left Home before it (a
    /// larger ID); then by places ([`PlaceWatch`]): it announces its own (its odometry in the
    /// lanes' frame, the lateral error taken off) and gives way to those ahead of it.
    fn give_way(&mut self, obs: &Observation, senses: &mut dyn Senses) -> bool {
        let me = self.me;
        let Some(crew) = senses.crew() else {
            return false;
        };
        let (Some(lanes), Some(anchor)) = (self.lanes(), self.anchor) else {
            return self.watch.predicted(me, crew).iter().any(|r| r.0 > me.0);
        };
        let (s, y) = lanes.coords(obs.position);
        let at = Point::new(s, y - self.bias.now());
        let h = obs.heading_unit;
        let velocity = snet_core::math::Vector::new(lanes.u.dot(&h), lanes.n.dot(&h)) * self.speed;
        crew.track_place(anchor, at);
        !self.places.give_way(me, at, velocity, crew).is_empty()
    }

    /// With the stripe readings on (`true`, the default) or off (open-loop lanes).
    #[must_use]
    pub fn following(mut self, follow: bool) -> Self {
        self.follow = follow;
        self
    }

    /// Stripe readings taken so far.
    #[must_use]
    pub fn readings(&self) -> u32 {
        self.readings
    }

    /// The current leg.
    #[must_use]
    pub fn leg(&self) -> SNetLeg {
        self.leg
    }

    /// The lanes, once the first trip has found the source.
    fn lanes(&self) -> Option<Lanes> {
        Some(Lanes::new(self.home?, self.source?, self.width, self.range))
    }

    /// The point the robot steers at from odometry point `p`: [`LOOK`] further along the leg's
    /// planned offsets, shifted by the lateral error; the leg's end point once that is nearer.
    /// Also whether that is the end.
    fn carrot(&self, p: Point) -> Option<(Point, bool)> {
        let lanes = self.lanes()?;
        let (s, _) = lanes.coords(p);
        let (ahead, end) = match self.leg {
            SNetLeg::Discover => return None,
            SNetLeg::Out => ((s + LOOK).min(lanes.end), lanes.end),
            SNetLeg::Back => ((s - LOOK).max(0.0), 0.0),
        };
        let b = self.bias.now();
        let at = |x: f64| lanes.point(x, lanes.offset(self.leg == SNetLeg::Back, x) + b);
        let last = at(end);
        if (last - p).norm() <= LOOK {
            Some((last, true))
        } else {
            Some((at(ahead), false))
        }
    }

    /// Asks the s-elements around for their bits, and on each complete round adds a reading
    /// of the odometry's lateral error at `p` (off with `follow = 0`).
    fn read_stripes(&mut self, p: Point, senses: &mut dyn Senses) {
        if !self.follow {
            return;
        }
        let Some(lanes) = self.lanes() else {
            return;
        };
        let Some(link) = senses.link() else {
            return;
        };
        let Poll::Ready(answers) = link.stripes_around() else {
            return;
        };
        let white: Vec<(bool, f64)> = answers.iter().map(|a| (a.white, a.range)).collect();
        // The usual number of answers: the mean of the robot's rounds so far.
        let (mean, rounds) = self.answers;
        let n = white.len() as f64;
        let mean = mean + (n - mean) / f64::from(rounds + 1);
        self.answers = (mean, rounds + 1);
        let (s, odo) = lanes.coords(p);
        // Between the lanes only: nearer the white stripe's centre line the nearest black
        // s-element may lie beyond its other edge (the mirror image reads the same).
        if lanes.offset(self.leg == SNetLeg::Back, s) > lanes.out + 1e-9 {
            return;
        }
        if let Some(y) = measure(&white, self.width, self.range, mean)
            && self.bias.add(odo, y)
        {
            self.readings += 1;
        }
    }
}

impl Behaviour for BackAndForthSNet {
    fn task(&self) -> String {
        match self.leg {
            SNetLeg::Discover => format!("Discover/{} fixes", self.fixes.len()),
            SNetLeg::Out => format!("Out {}", self.trips + 1),
            SNetLeg::Back => format!("Back {}", self.trips + 1),
        }
    }

    fn planned(&self) -> Vec<Point> {
        match self.leg {
            SNetLeg::Discover => Vec::new(),
            _ => self
                .last
                .and_then(|p| self.carrot(p))
                .map(|(c, _)| c)
                .into_iter()
                .collect(),
        }
    }

    fn activity(&self) -> Option<crate::metrics::Activity> {
        None
    }

    fn unfinished(&self) -> Outcome {
        if self.lost {
            Outcome::Lost
        } else if self.leg == SNetLeg::Discover {
            Outcome::LostContact
        } else {
            Outcome::TimeLimit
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
        // Departures from Home one `stagger` apart, the front of the queue first (the
        // simulator queues the team from Home towards the source, the highest ID in front;
        // §5.3: the robots leave Home one after another), so no robot passes a waiting one.
        let place = self.team.saturating_sub(1 + self.me.0 as usize) as f64;
        if self.leg == SNetLeg::Discover && obs.time < place * self.stagger {
            self.progress = obs.time;
            return Decision::stop(false);
        }
        if obs.time - self.progress > self.lost_after {
            // Lost control: no visit and no return Home for `lost_after` seconds.
            self.lost = true;
        }
        if self.give_way(obs, senses) {
            self.slow_until = obs.time + SLOW;
        }
        if obs.time < self.slow_until {
            return Decision::stop(false);
        }
        self.last = Some(obs.position);
        if self.leg == SNetLeg::Discover {
            if let Some(d) = self.orient(obs, senses) {
                return d;
            }
            self.progress = obs.time;
            self.leg = SNetLeg::Out;
        }
        self.read_stripes(obs.position, senses);
        let Some((target, end)) = self.carrot(obs.position) else {
            return Decision::stop(false);
        };
        if !end || (target - obs.position).norm() > WAYPOINT {
            return Decision {
                primitives: steer(obs.heading_unit, target - obs.position),
                done: false,
            };
        }
        self.progress = obs.time;
        self.leg = match self.leg {
            SNetLeg::Out => {
                self.visits += 1;
                SNetLeg::Back
            }
            _ => {
                self.trips += 1;
                if self.trips >= self.trips_wanted {
                    self.done = true;
                    return Decision::stop(true);
                }
                SNetLeg::Out
            }
        };
        Decision::stop(false)
    }
}

/// `back-and-forth-snet`: [`BackAndForthSNet`].
pub const BACK_AND_FORTH_SNET_DECL: BehaviourDecl = BehaviourDecl {
    name: "back-and-forth-snet",
    summary: "Shuttle between Home (the coldest s-clique's origin) and the source (the hottest s-element the flood found), placed in odometry by fixes in Home's frame at the start: out in the white stripe and back in the black one, following their edge by the s-elements' pattern bits, slowing down on a predicted collision (§4.2, §5.3 with the S-Net).",
    params: &[
        TRIPS,
        ParamDecl::whole(
            "follow",
            "1",
            "1: the stripe readings correct odometry's lanes; 0: open-loop lanes (the ablation)",
            ParamDefault::Value(1.0),
            0.0,
            1.0,
        ),
        ParamDecl::real(
            "lost_after",
            "s",
            "time without a visit or a return Home after which the robot has lost control",
            ParamDefault::Value(60.0),
            1.0,
            1e6,
        ),
    ],
    requires: Requirements {
        layers: &[Layer::Service, Layer::Crew, Layer::Stripes],
        ..Requirements::NONE
    },
    task: crate::limit::Task::RoundTrips {
        out: crate::limit::Target::HottestSElement,
        trips_param: "trips",
    },
    build: |c| {
        Box::new(
            BackAndForthSNet::new(
                c.robot,
                c.team,
                c.params.get("trips") as u32,
                c.scenario.stripes.map_or(5.0, |s| s.width),
                c.params.get("lost_after"),
                &c.scenario.radio,
                c.spec,
            )
            .following(c.params.get("follow") > 0.5),
        )
    },
};
