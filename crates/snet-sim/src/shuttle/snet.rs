//! `back-and-forth-snet`: the §5.3 robots with the S-Net (see [`super`]).
//!
//! The robots start at Home, the origin of the coldest s-clique ([`crate::stripes`]; the
//! copies queue at it). The first trip out is the smooth S-Net approach of §4.1 ([`Glide`]:
//! localising in clique frames while it drives to the hottest s-element the cliques know),
//! which ends at the source, on the Home → hottest line in the middle of the white stripe;
//! there the robot knows that line in its own odometry frame (Home is where it started).
//! Decision (issue 22): the glide, not the gradient walk it replaced (one robot, one trip,
//! seeds 1–12: 1.37× the physical limit against 6.52×); like the clique hop before the walk it
//! can stop at a local maximum of the cliques' knowledge (seeds 1–20: 4 trips ended short of
//! the hottest s-element, time / limit < 1; the walk missed in 2 of 20, the hop in 9), which
//! each row's `visit_miss_m` shows. From then on it drives the stripes' lanes: out along the white
//! stripe's centre line, back along the centre of the black stripe on its right (one stripe
//! width to the side), crossing over at both ends. On a predicted collision ([`Watch`]) with a
//! teammate of smaller ID the robot slows down (stops) until the prediction clears.

use super::{TRIPS, Watch};
use crate::behaviour::{Behaviour, Decision, Observation, Senses, steer};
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
/// The lanes end this far before the source the first trip found, m.
pub const SHORT: f64 = 1.0;
/// Times the black lane moves half a stripe further when the pattern says white there.
pub const CORRECTIONS: u32 = 2;

/// Where a shuttling S-Net robot is going.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SNetLeg {
    /// The first trip out, the smooth S-Net approach to the hottest s-element.
    Discover,
    /// Out along the white lane.
    Out,
    /// Back: to the black lane, along it, then over to Home (waypoint index 0–2).
    Back(usize),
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
    /// The black lane's offset to the right of the out lane, in stripe widths (1 at first;
    /// [`Self::check_lane`] moves it).
    black: f64,
    corrections: u32,
    lost: bool,
}

impl BackAndForthSNet {
    /// Robot `me` of a team of `team`, built as `spec` (its radius and speed), on a channel of
    /// `period` s, for `trips` round trips on stripes `width` m wide; it counts as lost after
    /// `lost_after` s without a visit or a return Home. Departures from Home are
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
        period: f64,
        spec: &crate::scenario::RobotSpec,
    ) -> Self {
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
            black: 1.0,
            corrections: 0,
            lost: false,
        }
    }

    /// The current leg.
    #[must_use]
    pub fn leg(&self) -> SNetLeg {
        self.leg
    }

    /// The lane end points: Home and the source in odometry, and the black lane's offset
    /// (one stripe width to the right of the out direction).
    fn lanes(&self) -> Option<(Point, Point, Vector)> {
        let (h, s) = (self.home?, self.source?);
        let u = s - h;
        let u = if u.norm() > 0.0 {
            u / u.norm()
        } else {
            Vector::new(1.0, 0.0)
        };
        // The lanes turn `SHORT` before the point the first trip found, where teammates on
        // their first trip gather.
        Some((h, s - u * SHORT, Vector::new(u.y, -u.x) * self.width))
    }

    fn target(&self) -> Option<Point> {
        let (h, s, right) = self.lanes()?;
        let right = right * self.black;
        match self.leg {
            SNetLeg::Discover => None,
            SNetLeg::Out => Some(s),
            SNetLeg::Back(0) => Some(s + right),
            SNetLeg::Back(1) => Some(h + right),
            SNetLeg::Back(_) => Some(h),
        }
    }

    /// At the black lane's near end: asks the s-elements around for their bits ("is Home
    /// around"); if the nearest one is white the robot is not in the black stripe yet and the
    /// lane moves half a stripe further right (at most [`CORRECTIONS`] times). `Some(true)`
    /// once the lane is settled, `None` while the answers are on their way.
    fn check_lane(&mut self, senses: &mut dyn Senses) -> Option<bool> {
        let Some(link) = senses.link() else {
            return Some(true);
        };
        let Poll::Ready(answers) = link.stripes_around() else {
            return None;
        };
        let nearest_white = answers.first().is_some_and(|a| a.white);
        if nearest_white && self.corrections < CORRECTIONS {
            self.corrections += 1;
            self.black += 0.5;
            return Some(false);
        }
        Some(true)
    }
}

impl Behaviour for BackAndForthSNet {
    fn task(&self) -> String {
        match self.leg {
            SNetLeg::Discover => format!("Discover/{}", self.hop.task()),
            SNetLeg::Out => format!("Out {}", self.trips + 1),
            SNetLeg::Back(k) => format!("Back {} ({k})", self.trips + 1),
        }
    }

    fn planned(&self) -> Vec<Point> {
        match self.leg {
            SNetLeg::Discover => self.hop.planned(),
            _ => self.target().into_iter().collect(),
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
        if self.leg == SNetLeg::Discover {
            let d = self.hop.decide(obs, senses);
            if self.hop.stage() != GlideStage::Done {
                return d;
            }
            self.source = Some(obs.position);
            self.visits += 1;
            self.progress = obs.time;
            self.leg = SNetLeg::Back(0);
        }
        let Some(target) = self.target() else {
            return Decision::stop(false);
        };
        if (target - obs.position).norm() > WAYPOINT {
            return Decision {
                primitives: steer(obs.heading_unit, target - obs.position),
                done: false,
            };
        }
        self.leg = match self.leg {
            SNetLeg::Out => {
                self.visits += 1;
                self.progress = obs.time;
                SNetLeg::Back(0)
            }
            SNetLeg::Back(0) => match self.check_lane(senses) {
                None => return Decision::stop(false),
                Some(false) => SNetLeg::Back(0),
                Some(true) => SNetLeg::Back(1),
            },
            SNetLeg::Back(1) => SNetLeg::Back(2),
            _ => {
                self.trips += 1;
                self.progress = obs.time;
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
    summary: "Shuttle between Home (the coldest s-clique's origin) and the source: the first trip out on one smooth path to the hottest s-element the s-cliques know, then out along the white stripe and back along the black one, slowing down on a predicted collision (§4.2, §5.3 with the S-Net).",
    params: &[
        TRIPS,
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
        selements: true,
        service: true,
        crew: true,
        stripes: true,
        ..Requirements::NONE
    },
    task: crate::limit::Task::RoundTrips {
        out: crate::limit::Target::HottestSElement,
        trips_param: "trips",
    },
    build: |c| {
        Box::new(BackAndForthSNet::new(
            c.robot,
            c.team,
            c.params.get("trips") as u32,
            c.scenario.stripes.map_or(5.0, |s| s.width),
            c.params.get("lost_after"),
            c.scenario.radio.period,
            c.spec,
        ))
    },
};
