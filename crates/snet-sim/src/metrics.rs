//! The measures of chapter 5: per robot (time, distance, final distance, contacts, energy,
//! messages) and per run (totals, the radio of every channel, and for teams the evenness of
//! the §5.2 surround).

use serde::Serialize;
use snet_core::math::Point;

/// How a robot's task ended.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Outcome {
    /// The behaviour finished its task (reached its goal, holds its place…).
    Done,
    /// Still working normally when the time ran out.
    #[default]
    TimeLimit,
    /// The behaviour gave up (e.g. the S-Net hop found no clique to fix itself in).
    Lost,
    /// Still waiting for answers or teammates when the time ran out: the radio did not
    /// bring them (loss, corruption, range).
    LostContact,
}

impl Outcome {
    /// The outcome's name in results (`done`, `time-limit`, `lost`, `lost-contact`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Done => "done",
            Self::TimeLimit => "time-limit",
            Self::Lost => "lost",
            Self::LostContact => "lost-contact",
        }
    }
}

/// What a robot is doing during one step, for the split of its time (issue 10: where the
/// S-Net robot's time goes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Activity {
    /// Driving (forward or backward, turning or not) toward a goal.
    Moving,
    /// Turning on the spot.
    Turning,
    /// Standing, waiting for answers on the radio (the S-Net service, teammates).
    Waiting,
    /// Searching for s-elements or cliques that answer (the S-Net hop's exploration legs).
    Exploring,
    /// Standing for any other reason (a controller that stops).
    Idle,
}

impl Activity {
    /// The activity a robot's commanded motion shows: forward speed `go` and turn rate
    /// `turn` (signs of the held primitives).
    #[must_use]
    pub fn of_motion(go: f64, turn: f64) -> Self {
        if go != 0.0 {
            Self::Moving
        } else if turn != 0.0 {
            Self::Turning
        } else {
            Self::Idle
        }
    }
}

/// A robot's time split by [`Activity`], s: the parts add up to [`RobotMetrics::time`]
/// (each step's length is counted once, for what the robot does during it).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct TimeSplit {
    /// Time moving, s.
    pub moving: f64,
    /// Time turning on the spot, s.
    pub turning: f64,
    /// Time waiting for radio answers, s.
    pub waiting: f64,
    /// Time exploring, s.
    pub exploring: f64,
    /// Time standing otherwise, s.
    pub idle: f64,
}

impl TimeSplit {
    /// Counts `dt` seconds of `activity`.
    pub fn add(&mut self, activity: Activity, dt: f64) {
        let slot = match activity {
            Activity::Moving => &mut self.moving,
            Activity::Turning => &mut self.turning,
            Activity::Waiting => &mut self.waiting,
            Activity::Exploring => &mut self.exploring,
            Activity::Idle => &mut self.idle,
        };
        *slot += dt;
    }

    /// The sum of the parts, s.
    #[must_use]
    pub fn total(&self) -> f64 {
        self.moving + self.turning + self.waiting + self.exploring + self.idle
    }
}

/// Metrics of one robot (chapter 5).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct RobotMetrics {
    /// The behaviour finished before the time limit.
    pub finished: bool,
    /// How the task ended ([`Outcome::Done`] exactly when `finished`).
    pub outcome: Outcome,
    /// Time used, s (the time limit if unfinished).
    pub time: f64,
    /// Distance travelled, m.
    pub distance: f64,
    /// Final distance to the task's goal, m: the point a `go-to-clique-point` robot was sent
    /// to (where the clique's frame, fitted to its members' true positions, puts it), else
    /// the `[path]` target, else the nearest source.
    pub final_distance: f64,
    /// Contact onsets with obstacles, walls or robots.
    pub collisions: u64,
    /// Of those, onsets of contact with other robots.
    pub robot_contacts: u64,
    /// Source visits the behaviour reported ([`crate::behaviour::Behaviour::visits`]); each
    /// lowered the source by its `decay_per_visit`.
    pub visits: u32,
    /// The farthest a source visit was from the first source (the robot's true position
    /// when its behaviour counted the visit), m: a trip that turned short of the source
    /// shows here. `None` before any visit.
    pub visit_miss: Option<f64>,
    /// Round trips completed ([`crate::behaviour::Behaviour::trips`]).
    pub trips: u32,
    /// The farthest a return Home was from Home (the robot's start in a world without one;
    /// its true position when its behaviour counted the round trip), m: odometry that
    /// drifted shows here. `None` before any round trip.
    pub home_miss: Option<f64>,
    /// Energy of motion, J: distance travelled × the scenario's `energy.motion_per_metre`.
    pub motion_energy: f64,
    /// Messages the robot put on the air (service and robot-to-robot channels).
    pub messages: u64,
    /// Bits the robot put on the air.
    pub bits: u64,
    /// Radio energy, J: bits × the scenario's `energy.radio_per_bit`.
    pub radio_energy: f64,
    /// Where the time went (its parts add up to `time`).
    pub split: TimeSplit,
    /// The physical limit of its task, s ([`crate::limit`]): what a robot with perfect
    /// knowledge would need; `None` where the behaviour's task has none.
    pub limit: Option<f64>,
}

/// Success radius of the go-to-source tasks, m: a robot that ends within it of the source
/// succeeded (§5.1: it goes "to a place close to the temperature source").
pub const SUCCESS_RADIUS: f64 = 0.5;

impl RobotMetrics {
    /// `time / limit`: 1 for a perfect controller (a little under where it stops within a
    /// tolerance of its goal); `None` without a limit.
    #[must_use]
    pub fn time_over_limit(&self) -> Option<f64> {
        self.limit.filter(|l| *l > 0.0).map(|l| self.time / l)
    }

    /// Finished within [`SUCCESS_RADIUS`] of the source.
    #[must_use]
    pub fn success(&self) -> bool {
        self.finished && self.final_distance <= SUCCESS_RADIUS
    }
}

/// §5.2's "evenly": a surround succeeds when every robot is done and the final polygon's
/// sides are equal within this share of their mean ([`Evenness::side_spread`]).
pub const EVEN: f64 = 0.10;

/// A surround also *surrounds the source* when, seen from the source, the largest angular gap
/// between robots exceeds the smallest by at most this share of an even gap 2π/N
/// ([`Evenness::angle_spread`]): an equilateral triangle off to one side of the source is even
/// but does not surround it.
pub const AROUND: f64 = 0.5;

/// How evenly a team surrounds a point (§5.2 "surround … evenly").
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Evenness {
    /// The polygon's side lengths (robots in angular order around their centroid):
    /// (longest − shortest) / mean. 0 for a regular polygon.
    pub side_spread: f64,
    /// The angular gaps between robots seen from the source: (largest − smallest) / (2π/N).
    /// 0 when the robots are evenly spread around the source.
    pub angle_spread: f64,
    /// Mean side length, m.
    pub mean_side: f64,
    /// The point lies inside the polygon (robots in angular order around their centroid):
    /// the team surrounds it.
    pub encloses: bool,
}

/// Sorted angles of `points` around `c`.
fn angles_around(points: &[Point], c: Point) -> Vec<f64> {
    let mut a: Vec<f64> = points
        .iter()
        .map(|p| (p.y - c.y).atan2(p.x - c.x))
        .collect();
    a.sort_by(f64::total_cmp);
    a
}

/// Whether `p` lies inside the closed polygon `ring` (even–odd rule: a ray to +x crosses its
/// sides an odd number of times).
#[must_use]
pub fn inside(ring: &[Point], p: Point) -> bool {
    let n = ring.len();
    let mut odd = false;
    for k in 0..n {
        let (a, b) = (ring[k], ring[(k + 1) % n]);
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if x > p.x {
                odd = !odd;
            }
        }
    }
    odd
}

/// The evenness of `points` (N ≥ 3) around `source`; `None` for fewer points.
#[must_use]
pub fn evenness(points: &[Point], source: Point) -> Option<Evenness> {
    let n = points.len();
    if n < 3 {
        return None;
    }
    let centroid = Point::from(
        points
            .iter()
            .map(|p| p.coords)
            .sum::<snet_core::math::Vector>()
            / n as f64,
    );
    let mut order: Vec<(f64, Point)> = points
        .iter()
        .map(|p| ((p.y - centroid.y).atan2(p.x - centroid.x), *p))
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    let sides: Vec<f64> = (0..n)
        .map(|k| (order[(k + 1) % n].1 - order[k].1).norm())
        .collect();
    let mean = sides.iter().sum::<f64>() / n as f64;
    let (lo, hi) = sides.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), s| {
        (lo.min(*s), hi.max(*s))
    });
    let a = angles_around(points, source);
    let gaps: Vec<f64> = (0..n)
        .map(|k| {
            if k + 1 < n {
                a[k + 1] - a[k]
            } else {
                a[0] + std::f64::consts::TAU - a[n - 1]
            }
        })
        .collect();
    let (glo, ghi) = gaps.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), s| {
        (lo.min(*s), hi.max(*s))
    });
    // Inside a polygon ordered around its centroid: the point is on the left of every side
    // (counter-clockwise order), for a convex polygon; a non-convex one counts the crossings.
    let ring: Vec<Point> = order.iter().map(|x| x.1).collect();
    Some(Evenness {
        side_spread: if mean > 0.0 { (hi - lo) / mean } else { 0.0 },
        angle_spread: (ghi - glo) / (std::f64::consts::TAU / n as f64),
        mean_side: mean,
        encloses: inside(&ring, source),
    })
}

/// The radio counters of each channel of a run (zero for a channel the run has not).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ChannelTotals {
    /// In-loop s-clique formation.
    pub formation: crate::radio::RadioCounters,
    /// Robot ↔ s-element service.
    pub service: crate::radio::RadioCounters,
    /// The distributed Eikonal.
    pub eikonal: crate::radio::RadioCounters,
    /// The stripes layer: the flood that finds Home, and the reaction–diffusion growth.
    pub stripes: crate::radio::RadioCounters,
    /// Robot ↔ robot.
    pub crew: crate::radio::RadioCounters,
}

/// Metrics of a whole run: the robots' totals and the radio (chapter 5's measures plus the
/// cost side of §5.3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct RunMetrics {
    /// Robots in the run.
    pub robots: usize,
    /// Robots that succeeded ([`RobotMetrics::success`]).
    pub successes: usize,
    /// Simulated time so far, s.
    pub time: f64,
    /// Distance travelled by all robots, m.
    pub distance: f64,
    /// Energy of motion of all robots, J.
    pub motion_energy: f64,
    /// Radio counters of every channel together: the in-loop formation channel
    /// (`selements.form_cliques_in_loop`), the robot service channel ([`crate::link`]), the
    /// robot-to-robot channel ([`crate::crew`]), the distributed Eikonal and the flood that
    /// finds Home ([`crate::home_net`]); zero when the run has none.
    pub radio: crate::radio::RadioCounters,
    /// The robot-to-robot channel alone.
    pub crew_radio: crate::radio::RadioCounters,
    /// Each channel's counters (the channels are separate: on the shared medium each has
    /// its own frequency, so they do not interfere with one another).
    pub channels: ChannelTotals,
    /// What the devices' radios spend sending and listening on a named chip
    /// ([`crate::radio::energy`]).
    pub device: crate::radio::energy::DeviceEnergy,
    /// Motion plus radio energy, J.
    pub energy: f64,
    /// The robots' final evenness around the first source (runs of ≥ 3 robots).
    pub evenness: Option<Evenness>,
    /// The same around the hottest s-element (§4.2: the S-Net robots surround "the s-element
    /// with the highest temperature"), on runs with s-elements.
    pub around_hottest: Option<Evenness>,
    /// The run's physical limit, s: the largest of its robots' ([`RobotMetrics::limit`]), the
    /// yardstick of the time the last robot finished; `None` if a robot has none.
    pub limit: Option<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_regular_polygon_around_its_centre_is_perfectly_even() {
        for n in 3..8 {
            let pts: Vec<Point> = (0..n)
                .map(|k| {
                    let a = 0.3 + std::f64::consts::TAU * k as f64 / n as f64;
                    Point::new(3.0 + 0.7 * a.cos(), 2.0 + 0.7 * a.sin())
                })
                .collect();
            let e = evenness(&pts, Point::new(3.0, 2.0)).unwrap_or_else(|| panic!("n {n}"));
            assert!(e.side_spread < 1e-12 && e.angle_spread < 1e-12, "{e:?}");
            let side = 2.0 * 0.7 * (std::f64::consts::PI / n as f64).sin();
            approx::assert_relative_eq!(e.mean_side, side, epsilon = 1e-12);
            assert!(e.encloses);
            // A point beyond the circumradius lies outside.
            let far = evenness(&pts, Point::new(3.71, 2.0)).unwrap_or_else(|| panic!("n {n}"));
            assert!(!far.encloses);
        }
    }

    /// The even–odd test against a unit square and an L shape (non-convex).
    #[test]
    fn inside_follows_the_even_odd_rule() {
        let sq = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(1.0, 1.0),
            Point::new(0.0, 1.0),
        ];
        assert!(inside(&sq, Point::new(0.5, 0.5)));
        assert!(!inside(&sq, Point::new(1.5, 0.5)));
        assert!(!inside(&sq, Point::new(0.5, -0.1)));
        let l = [
            Point::new(0.0, 0.0),
            Point::new(2.0, 0.0),
            Point::new(2.0, 1.0),
            Point::new(1.0, 1.0),
            Point::new(1.0, 2.0),
            Point::new(0.0, 2.0),
        ];
        assert!(inside(&l, Point::new(0.5, 1.5)));
        assert!(!inside(&l, Point::new(1.5, 1.5)));
    }

    #[test]
    fn an_isosceles_triangle_has_the_closed_form_spread() {
        // Sides 1, 1, 1.2: spread (1.2 − 1) / (3.2 / 3).
        let h = (1.0f64 - 0.36).sqrt();
        let pts = [
            Point::new(-0.6, 0.0),
            Point::new(0.6, 0.0),
            Point::new(0.0, h),
        ];
        let e = evenness(&pts, Point::new(0.0, 0.3)).unwrap_or_else(|| panic!("3 points"));
        approx::assert_relative_eq!(e.side_spread, 0.2 / (3.2 / 3.0), epsilon = 1e-12);
        assert!(evenness(&pts[..2], Point::origin()).is_none());
    }
}
