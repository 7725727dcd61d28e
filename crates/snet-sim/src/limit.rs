//! The physical limit of a robot's task (issue 22): the time a robot with perfect knowledge
//! of the world would need — straight segments at `max_speed` between the points its task must
//! visit, plus the turns on the spot at `max_turn_rate` (the §2.1 primitives: a robot turns or
//! drives), from its start pose. It is the yardstick of every controller: a run's
//! `time / limit` says how much of its time a controller wastes.
//!
//! Each behaviour declares its [`Task`] once, in its [`crate::registry::BehaviourDecl`]; the
//! simulation resolves the task's points from the world as it is ([`Known`]) and reports the
//! limit beside the time ([`crate::metrics::RobotMetrics::limit`]).
//!
//! The points are exact: a controller that stops within an arrival tolerance of a point (the
//! on-board robot stops where the reading reaches 0.95·C, r = 0.33 m from the source) can end
//! a little under its limit.

use snet_core::math::Point;
use std::f64::consts::{PI, TAU};

/// A point a task visits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// The scenario's first source.
    Source,
    /// The s-element with the highest reading (on a `[stripes]` run, the one the flood found):
    /// §5.1 "the s-element with the highest temperature".
    HottestSElement,
    /// Home: the `[stripes]` run's Home (the coldest s-clique's origin), else `[home]`.
    Home,
}

/// What a behaviour's task must do, for its limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Task {
    /// No limit is defined (e.g. a point given in an s-clique's frame; a library user's
    /// behaviour that says nothing).
    Open,
    /// Reach one point: start → target.
    Reach(Target),
    /// Take a place in a formation (§5.2 surround): start → where the robot ended (its final
    /// vertex).
    FinalPlace,
    /// Round trips between Home and `out` (§5.3): start → out → Home, then Home → out → Home
    /// for each further trip; the number of trips is the behaviour's parameter `trips_param`.
    RoundTrips {
        /// The far end of a trip.
        out: Target,
        /// The parameter that holds the number of round trips.
        trips_param: &'static str,
    },
    /// Reach the `[path]` target along the fastest path round obstacles and through the
    /// speed regions (§3.3): the grid fast-marching reference time from the start, plus the
    /// turn onto the path.
    PathTarget,
    /// Reach a point given in an s-clique's local frame (`go-to-clique-point`): start → the
    /// point where that frame, as the s-elements formed it, lies in the world (the rigid fit,
    /// either handedness, of the clique's located members' local coordinates to their true
    /// positions, eq. 3.21 generalised). The parameters name the clique's origin and the
    /// point's local coordinates.
    CliquePoint {
        /// The parameter that holds the clique's origin ID.
        origin_param: &'static str,
        /// The parameters that hold the point's local `x` and `y`, m.
        x_param: &'static str,
        /// See `x_param`.
        y_param: &'static str,
    },
}

/// The points of the world a task may name, as they are (perfect knowledge); `None` where the
/// run has none.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Known {
    /// The first source.
    pub source: Option<Point>,
    /// The hottest s-element ([`Target::HottestSElement`]).
    pub hottest: Option<Point>,
    /// Home ([`Target::Home`]).
    pub home: Option<Point>,
}

impl Known {
    /// Where `t` is.
    #[must_use]
    pub fn of(&self, t: Target) -> Option<Point> {
        match t {
            Target::Source => self.source,
            Target::HottestSElement => self.hottest,
            Target::Home => self.home,
        }
    }
}

/// A robot's speed limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// `max_speed`, m/s.
    pub speed: f64,
    /// `max_turn_rate`, rad/s.
    pub turn_rate: f64,
}

/// Grid cell of the [`Task::PathTarget`] reference, m (the path figures' and tests' grid).
pub const PATH_CELL: f64 = 0.05;

/// One robot's task as a run resolves it at the start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plan {
    /// The task.
    pub task: Task,
    /// The true start position.
    pub start: Point,
    /// The true start heading, rad.
    pub heading: f64,
    /// Its speed limits.
    pub motion: Motion,
    /// Round trips wanted ([`Task::RoundTrips`]; 1 otherwise).
    pub trips: u32,
    /// The reference time of a [`Task::PathTarget`], turn included (`None` otherwise or when
    /// the target cannot be reached).
    pub path_time: Option<f64>,
    /// The world point of a [`Task::CliquePoint`] (`None` otherwise, or when the run has no
    /// such clique frame).
    pub clique_point: Option<Point>,
}

impl Plan {
    /// The limit, s, for a robot that ended at `ended` in a world of `known` points.
    #[must_use]
    pub fn limit(&self, known: &Known, ended: Point) -> Option<f64> {
        match self.task {
            Task::PathTarget => return self.path_time,
            Task::CliquePoint { .. } => {
                let p = self.clique_point?;
                return Some(route_time(self.start, self.heading, &[p], self.motion));
            }
            _ => {}
        }
        let points = route(self.task, known, self.trips, ended)?;
        Some(route_time(self.start, self.heading, &points, self.motion))
    }
}

/// The angle from heading `a` to heading `b`, rad, in [0, π].
fn turn_angle(a: f64, b: f64) -> f64 {
    let d = (b - a).rem_euclid(TAU);
    if d > PI { TAU - d } else { d }
}

/// The time to drive from `start` with `heading` (rad) through `points` in order: each
/// segment straight at `m.speed` after turning on the spot onto it at `m.turn_rate`
/// (zero-length segments need no turn).
#[must_use]
pub fn route_time(start: Point, heading: f64, points: &[Point], m: Motion) -> f64 {
    let (mut at, mut facing, mut time) = (start, heading, 0.0);
    for &p in points {
        let d = p - at;
        let len = d.norm();
        if len == 0.0 {
            continue;
        }
        let dir = d.y.atan2(d.x);
        time += turn_angle(facing, dir) / m.turn_rate + len / m.speed;
        (at, facing) = (p, dir);
    }
    time
}

/// The points `task` visits after the start, with `trips` round trips and the robot's final
/// position `ended`; `None` for [`Task::Open`], [`Task::PathTarget`] and
/// [`Task::CliquePoint`] (resolved per robot, [`Plan`]), or when a point is unknown.
#[must_use]
pub fn route(task: Task, known: &Known, trips: u32, ended: Point) -> Option<Vec<Point>> {
    match task {
        Task::Open | Task::PathTarget | Task::CliquePoint { .. } => None,
        Task::Reach(t) => Some(vec![known.of(t)?]),
        Task::FinalPlace => Some(vec![ended]),
        Task::RoundTrips { out, .. } => {
            let (far, home) = (known.of(out)?, known.home?);
            Some((0..trips.max(1)).flat_map(|_| [far, home]).collect())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const M: Motion = Motion {
        speed: 2.0,
        turn_rate: PI,
    };

    #[test]
    fn a_straight_segment_ahead_is_its_length_over_the_speed() {
        let t = route_time(Point::new(1.0, 1.0), 0.0, &[Point::new(4.0, 1.0)], M);
        assert_relative_eq!(t, 1.5, epsilon = 1e-12);
    }

    #[test]
    fn turns_take_the_shorter_way_at_the_turn_rate() {
        // Facing +x, the target straight behind: a half turn (1 s at π rad/s), then 3 m.
        let t = route_time(Point::origin(), 0.0, &[Point::new(-3.0, 0.0)], M);
        assert_relative_eq!(t, 1.0 + 1.5, epsilon = 1e-12);
        // Facing 170°, a target at −170°: 20° the short way, not 340°.
        let h = 170f64.to_radians();
        let p = Point::new((-170f64).to_radians().cos(), (-170f64).to_radians().sin());
        let t = route_time(Point::origin(), h, &[p], M);
        assert_relative_eq!(t, 20f64.to_radians() / PI + 0.5, epsilon = 1e-12);
    }

    #[test]
    fn a_round_trip_reverses_twice() {
        // Home (0,0) facing the source at (4, 3): 2 × 5 m and one half turn at the source per
        // trip, one more at Home between trips (none after the last).
        let known = Known {
            source: Some(Point::new(4.0, 3.0)),
            hottest: None,
            home: Some(Point::origin()),
        };
        let task = Task::RoundTrips {
            out: Target::Source,
            trips_param: "trips",
        };
        let heading = 3f64.atan2(4.0);
        for trips in 1..4u32 {
            let pts =
                route(task, &known, trips, Point::origin()).unwrap_or_else(|| panic!("a route"));
            assert_eq!(pts.len(), 2 * trips as usize);
            let t = route_time(Point::origin(), heading, &pts, M);
            let n = f64::from(trips);
            assert_relative_eq!(t, n * 10.0 / 2.0 + (2.0 * n - 1.0), epsilon = 1e-9);
        }
        assert!(route(task, &Known::default(), 1, Point::origin()).is_none());
    }

    #[test]
    fn zero_length_segments_cost_nothing() {
        let p = Point::new(2.0, 0.0);
        let t = route_time(Point::origin(), 0.0, &[p, p, p], M);
        assert_relative_eq!(t, 1.0, epsilon = 1e-12);
        assert_eq!(route_time(p, 1.0, &[p], M), 0.0);
    }
}
