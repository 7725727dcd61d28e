//! `back-and-forth-snet`: the §5.3 robots with the S-Net (see [`super`]).
//!
//! The robots start at Home, the origin of the coldest s-clique ([`crate::stripes`]; the
//! copies queue at it). The first trip out is the smooth S-Net approach of §4.1 ([`Glide`]:
//! localising in clique frames while it drives to the hottest s-element the cliques know),
//! which ends at the source, on the Home → hottest line in the middle of the white stripe;
//! there the robot knows that line in its own odometry frame (Home is where it started).
//! Decision (issue 22): the glide, not the gradient walk it replaced (one robot, one trip,
//! seeds 1–12: 1.37× the physical limit against 6.52×). Like the clique hop before the walk it
//! can stop at a local maximum of the cliques' knowledge (seeds 1–8: 3 of 8 first trips ended
//! 7–15 m short of the hottest s-element); so where it ends the robot asks "is Home around",
//! and unless an s-element in range says it is the flood's hottest it presses on along
//! Home → there, surveying, until a clique knows a hotter member ([`PRESS`]; seeds 1–12: 12 of
//! 12 first trips then end within 1.3 m of the source), as
//! each row's `visit_miss_m` shows. From then on it follows the stripes ([`super::follow`]):
//! out in the white stripe, back in the black stripe on its right, each lane
//! [`super::follow::inset`] from the edge between them (a two-way road along that edge), joined
//! to Home and to the source (both on the white stripe's centre line) by diagonals one stripe
//! width long; a visit counts at the source itself. Odometry predicts the
//! lanes (Home is where the robot started, the source where the first trip ended); the pattern
//! bits of the s-elements in range correct them: every round of "is Home around" answers gives
//! the robot's offset across the stripes, and the difference from odometry's is its lateral
//! error ([`LateralBias`]), which shifts the lanes and Home. With `follow = 0` the readings are
//! off (open-loop lanes: the ablation). On a predicted collision ([`Watch`]) with a
//! teammate of smaller ID the robot slows down (stops) until the prediction clears.

use super::follow::{Lanes, LateralBias, measure};
use super::{TRIPS, Watch};
use crate::behaviour::{Behaviour, Decision, Observation, Senses, steer};
use crate::layers::Layer;
use crate::link::Poll;
use crate::metrics::Outcome;
use crate::registry::{BehaviourDecl, ParamDecl, ParamDefault, Requirements};
use crate::snet_hop::Glide;
use crate::snet_hop::glide::Stage as GlideStage;
use snet_core::ids::RobotId;
use snet_core::math::{Point, Vector};

/// Arrival radius at a lane's end points, m.
pub const WAYPOINT: f64 = 0.3;
/// How long a slowed robot waits before it checks again, s.
pub const SLOW: f64 = 0.05;
/// Head start of each robot over the next one leaving Home, in stripe widths of travel (the
/// departure spacing is this distance over the robots' speed, [`BackAndForthSNet::new`]).
pub const HEAD_START_STRIPES: f64 = 2.0;
/// The carrot the robot steers at lies this far ahead along the lane, m.
pub const LOOK: f64 = 1.5;
/// Farthest the first trip presses on past a local maximum of the cliques' knowledge, m.
pub const PRESS: f64 = 12.0;
/// Local maxima the first trip presses past at most.
pub const PRESSES: u32 = 3;
/// Surveys while pressing on, one per this much travel, m.
pub const PRESS_SURVEY: f64 = 0.5;

/// Where a shuttling S-Net robot is going.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SNetLeg {
    /// The first trip out, the smooth S-Net approach to the hottest s-element.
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
    hop: Glide,
    leg: SNetLeg,
    home: Option<Point>,
    source: Option<Point>,
    watch: Watch,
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
    /// Pressing on past a local maximum: where it started, the reading to beat, the
    /// direction (odometry), and where the last survey was sent.
    press: Option<Press>,
    /// Local maxima pressed past.
    presses: u32,
}

/// The first trip pressing on past a local maximum of the cliques' knowledge.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Press {
    from: Point,
    beat: f64,
    dir: Vector,
    surveyed: Option<Point>,
}

impl BackAndForthSNet {
    /// Robot `me` of a team of `team`, built as `spec` (its radius and speed), on `radio` (its
    /// period and broadcast range), for `trips` round trips on stripes `width` m wide; it
    /// counts as lost after `lost_after` s without a visit or a return Home; the stripe
    /// readings are on ([`Self::following`] switches them off). Departures from Home are
    /// [`HEAD_START_STRIPES`] stripe widths of travel at full speed apart (issue 22: derived
    /// from the speed; the collision rule, [`Watch`], handles the rest): 1 s in §5.3, where
    /// a fixed 5 s made the tenth robot of a team wait 45 s. Measured: 12 layouts of 10 robots
    /// × 10 trips, 0.2 s lost 2 robots of 120 in the crowd at Home, 0.5 s and 1 s none; two
    /// robots × two trips, seeds 1–5, 0.5 s touched in 2 runs, 1 s in 1.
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
            hop: Glide::new(),
            leg: SNetLeg::Discover,
            home: None,
            source: None,
            watch: Watch::new(period, radius),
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
            press: None,
            presses: 0,
        }
    }

    /// Local maxima of the cliques' knowledge the first trip pressed past.
    #[must_use]
    pub fn presses(&self) -> u32 {
        self.presses
    }

    /// The first trip's glide is done at `p`: the source when an s-element in range says it
    /// is the hottest the flood found (or nothing answers); otherwise a local maximum of the
    /// cliques' knowledge, and the robot presses on along Home → here. `None` while the
    /// answers are on their way.
    fn confirm(&mut self, p: Point, senses: &mut dyn Senses) -> Option<bool> {
        let Some(link) = senses.link() else {
            return Some(true);
        };
        let Poll::Ready(answers) = link.stripes_around() else {
            return None;
        };
        if answers.is_empty() || answers.iter().any(|a| a.hottest) {
            return Some(true);
        }
        let home = self.home.unwrap_or(p);
        let d = p - home;
        let beat = self
            .hop
            .frame()
            .map_or(f64::NEG_INFINITY, |(f, _)| f.hottest.2);
        if d.norm() == 0.0 || self.presses >= PRESSES {
            return Some(true);
        }
        self.presses += 1;
        self.press = Some(Press {
            from: p,
            beat,
            dir: d / d.norm(),
            surveyed: None,
        });
        Some(false)
    }

    /// Presses on: drives along the press direction, surveying every [`PRESS_SURVEY`]; a
    /// clique whose hottest member beats the local maximum starts a new glide there; past
    /// [`PRESS`] the robot gives up and the local maximum is the source.
    fn press_on(&mut self, obs: &Observation, senses: &mut dyn Senses) -> Option<Decision> {
        let mut press = self.press?;
        let p = obs.position;
        if (p - press.from).norm() > PRESS {
            self.press = None;
            self.source = Some(press.from);
            return None;
        }
        let link = senses.link()?;
        let due = press
            .surveyed
            .is_none_or(|q| (p - q).norm() >= PRESS_SURVEY);
        if due {
            match link.survey() {
                Poll::Ready(heard) => {
                    if heard.iter().any(|f| f.hottest.2 > press.beat) {
                        self.press = None;
                        self.hop = Glide::new();
                        return Some(Decision::stop(false));
                    }
                    press.surveyed = Some(p);
                }
                Poll::Pending => {}
            }
        }
        self.press = Some(press);
        let ahead = p + press.dir * LOOK;
        Some(Decision {
            primitives: steer(obs.heading_unit, ahead - p),
            done: false,
        })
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
            SNetLeg::Discover => format!("Discover/{}", self.hop.task()),
            SNetLeg::Out => format!("Out {}", self.trips + 1),
            SNetLeg::Back => format!("Back {}", self.trips + 1),
        }
    }

    fn planned(&self) -> Vec<Point> {
        match self.leg {
            SNetLeg::Discover => self.hop.planned(),
            _ => self
                .last
                .and_then(|p| self.carrot(p))
                .map(|(c, _)| c)
                .into_iter()
                .collect(),
        }
    }

    fn activity(&self) -> Option<crate::metrics::Activity> {
        match self.leg {
            SNetLeg::Discover => self.hop.activity(),
            _ => None,
        }
    }

    fn unfinished(&self) -> Outcome {
        if self.lost {
            Outcome::Lost
        } else if self.leg == SNetLeg::Discover {
            self.hop.unfinished()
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
        self.home.get_or_insert(obs.position);
        // Departures from Home one `stagger` apart, the front of the queue first (the
        // simulator queues the team from Home towards the source, the highest ID in front;
        // §5.3: the robots leave Home one after another), so no robot passes a waiting one.
        let place = self.team.saturating_sub(1 + usize::from(self.me.0)) as f64;
        if self.leg == SNetLeg::Discover && obs.time < place * self.stagger {
            self.progress = obs.time;
            return Decision::stop(false);
        }
        if obs.time - self.progress > self.lost_after {
            // Lost control: no visit and no return Home for `lost_after` seconds.
            self.lost = true;
        }
        let me = self.me;
        let yield_to = senses
            .crew()
            .map_or(Vec::new(), |c| self.watch.predicted(me, c));
        if yield_to.iter().any(|r| r.0 < me.0) {
            self.slow_until = obs.time + SLOW;
        }
        if obs.time < self.slow_until {
            return Decision::stop(false);
        }
        self.last = Some(obs.position);
        if self.leg == SNetLeg::Discover {
            if self.press.is_some() {
                if let Some(d) = self.press_on(obs, senses) {
                    return d;
                }
            } else {
                let d = self.hop.decide(obs, senses);
                if self.hop.stage() != GlideStage::Done {
                    return d;
                }
                match self.confirm(obs.position, senses) {
                    None | Some(false) => return Decision::stop(false),
                    Some(true) => {}
                }
            }
            self.source.get_or_insert(obs.position);

            self.visits += 1;
            self.progress = obs.time;
            self.leg = SNetLeg::Back;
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
    summary: "Shuttle between Home (the coldest s-clique's origin) and the source: the first trip out on one smooth path to the hottest s-element the s-cliques know, then out in the white stripe and back in the black one, following their edge by the s-elements' pattern bits, slowing down on a predicted collision (§4.2, §5.3 with the S-Net).",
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
