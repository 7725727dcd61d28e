//! Collision prediction on the robot-to-robot channel (§5.3: "when robots predict a
//! collision, they slow down"), two ways:
//!
//! - [`Watch`], from ranges alone: every robot beacons ([`crate::crew`]); a receiver measures
//!   its range at each reception. When two receptions from the same teammate show it closing
//!   in and the range extrapolated over [`HORIZON`] falls below the clearance (two radii and a
//!   margin), a collision is predicted. It cannot tell a teammate ahead from one behind.
//! - [`PlaceWatch`], from places: robots that know their positions in one frame announce them
//!   ([`crate::crew::CrewLink::track_place`]); a receiver estimates each teammate's velocity
//!   from two places, extrapolates both tracks and predicts a collision when their closest
//!   approach within [`HORIZON`] is under the clearance. Of two robots on a collision course
//!   the one behind gives way (the teammate lies ahead along its velocity and it does not lie
//!   ahead along the teammate's); head on, the smaller ID gives way.

use crate::crew::{CrewLink, FRESH_PERIODS};
use snet_core::ids::RobotId;
use snet_core::math::{Point, Vector};
use std::collections::BTreeMap;

/// Look-ahead of the collision prediction, s.
pub const HORIZON: f64 = 0.25;

/// The clearance between two discs of `radius`, m: two radii and 0.1 m.
fn clearance(radius: f64) -> f64 {
    2.0 * radius + 0.1
}

/// Predicts collisions from the ranges measured on the robot-to-robot channel.
#[derive(Clone, Debug, Default)]
pub struct Watch {
    /// Per teammate: the last range and the channel period it was measured in.
    last: BTreeMap<RobotId, (f64, u64)>,
    /// Radio period, s.
    period: f64,
    /// Range below which a collision counts as predicted, m.
    clearance: f64,
}

impl Watch {
    /// A watch on a channel of `period` s for discs of `radius` m.
    #[must_use]
    pub fn new(period: f64, radius: f64) -> Self {
        Self {
            last: BTreeMap::new(),
            period,
            clearance: clearance(radius),
        }
    }

    /// Beacons this robot (a cooperation message naming only itself: shuttling robots do
    /// not pair up) and returns the teammates it predicts a collision with: heard closing in,
    /// their range extrapolated over [`HORIZON`] below the clearance. A teammate that
    /// announces its place instead of a beacon is ranged at its places' receptions.
    pub fn predicted(&mut self, me: RobotId, crew: &mut CrewLink) -> Vec<RobotId> {
        if crew.beacon().is_none() {
            crew.set_beacon(crate::crew::Beacon {
                first: (me, 0.0),
                second: (me, 0.0),
            });
        }
        let mut latest: BTreeMap<RobotId, (f64, u64)> = crew
            .recent()
            .map(|(id, h)| (id, (h.range, h.period)))
            .collect();
        let now = crew.periods();
        for (&id, p) in crew.places() {
            let fresher = latest.get(&id).is_none_or(|&(_, at)| p.period > at);
            if p.period + FRESH_PERIODS >= now && fresher {
                latest.insert(id, (p.range, p.period));
            }
        }
        let mut hit = Vec::new();
        for (id, (range, period)) in latest {
            let closing = match self.last.get(&id) {
                Some(&(r0, p0)) if period > p0 => {
                    let rate = (r0 - range) / ((period - p0) as f64 * self.period);
                    rate > 0.0 && range - rate * HORIZON < self.clearance
                }
                Some(_) => continue,
                None => range < self.clearance,
            };
            if closing {
                hit.push(id);
            }
            self.last.insert(id, (range, period));
        }
        hit
    }
}

/// Predicts collisions from the places teammates announce in the frame this robot knows its
/// own position in (see the module doc).
#[derive(Clone, Debug, Default)]
pub struct PlaceWatch {
    /// Per teammate: its last place and the period it arrived in, and its track.
    tracks: BTreeMap<RobotId, (Point, u64, Track)>,
    /// Radio period, s.
    period: f64,
    /// Closest approach below which a collision counts as predicted, m.
    clearance: f64,
}

impl PlaceWatch {
    /// A watch on a channel of `period` s for discs of `radius` m.
    #[must_use]
    pub fn new(period: f64, radius: f64) -> Self {
        Self {
            tracks: BTreeMap::new(),
            period,
            clearance: clearance(radius),
        }
    }

    /// The teammates robot `me`, at `at` with `velocity` (the frame of the places), must give
    /// way to: a collision with them predicted within [`HORIZON`] and they ahead of it.
    pub fn give_way(
        &mut self,
        me: RobotId,
        at: Point,
        velocity: Vector,
        crew: &CrewLink,
    ) -> Vec<RobotId> {
        let now = crew.periods();
        let mut hit = Vec::new();
        for (&id, p) in crew.places() {
            if id == me || p.period + FRESH_PERIODS < now {
                continue;
            }
            let track = match self.tracks.get(&id) {
                Some(&(a, t, old)) if p.period > t => {
                    let v = (p.at - a) / ((p.period - t) as f64 * self.period);
                    Track {
                        velocity: v,
                        heading: if v.norm_squared() > 0.0 {
                            v
                        } else {
                            old.heading
                        },
                    }
                }
                Some(&(_, _, old)) => old,
                None => Track::default(),
            };
            self.tracks.insert(id, (p.at, p.period, track));
            let there = p.at + track.velocity * ((now - p.period) as f64 * self.period);
            let dp = there - at;
            if closest_approach(dp, track.velocity - velocity, HORIZON) < self.clearance
                && behind((me, velocity), (id, track.heading), dp)
            {
                hit.push(id);
            }
        }
        hit
    }
}

/// A teammate's motion as its places show it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Track {
    /// From its last two places (zero until there are two), m/s.
    velocity: Vector,
    /// The last nonzero velocity: where a stopped teammate was going (zero until it moved).
    heading: Vector,
}

impl Default for Track {
    fn default() -> Self {
        Self {
            velocity: Vector::zeros(),
            heading: Vector::zeros(),
        }
    }
}

/// Whether robot `me`, going along `mine`, gives way to teammate `other` going along
/// `theirs` (its last direction of travel: a stopped robot keeps the way it faced), `dp`
/// from `me` to it: it does when the teammate lies ahead of it and it does not lie ahead of
/// the teammate; when each lies ahead of the other (head on), the smaller ID gives way. So of
/// two robots exactly one gives way, whether they move or stand.
#[must_use]
pub fn behind(me: (RobotId, Vector), other: (RobotId, Vector), dp: Vector) -> bool {
    let ahead_of_me = dp.dot(&me.1) > 0.0;
    let me_ahead = (-dp).dot(&other.1) > 0.0;
    ahead_of_me && (!me_ahead || other.0.0 > me.0.0)
}

/// The smallest distance over `[0, horizon]` s between two points `dp` apart whose relative
/// velocity is `dv`: `|dp + dv·t*|` with `t* = clamp(−dp·dv / |dv|², 0, horizon)`.
#[must_use]
pub fn closest_approach(dp: Vector, dv: Vector, horizon: f64) -> f64 {
    let vv = dv.norm_squared();
    let t = if vv > 0.0 {
        (-dp.dot(&dv) / vv).clamp(0.0, horizon)
    } else {
        0.0
    };
    (dp + dv * t).norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn of_two_robots_on_a_collision_course_exactly_one_gives_way() {
        let (a, b) = (RobotId(1), RobotId(2));
        let east = Vector::new(1.0, 0.0);
        let west = -east;
        let dp = Vector::new(0.4, 0.0); // b is 0.4 m east of a
        // Following: a behind b, both going east: a gives way, b does not.
        assert!(behind((a, east), (b, east), dp));
        assert!(!behind((b, east), (a, east), -dp));
        // The same with the robot behind holding the larger ID.
        assert!(behind((b, east), (a, east), dp));
        assert!(!behind((a, east), (b, east), -dp));
        // Head on (a east, b west), moving or standing: the smaller ID gives way.
        assert!(behind((a, east), (b, west), dp));
        assert!(!behind((b, west), (a, east), -dp));
        // A teammate behind, or one not yet seen moving that lies behind: no giving way.
        assert!(!behind((a, west), (b, Vector::zeros()), dp));
        // Not yet seen moving, ahead: give way (it may be standing in the lane).
        assert!(behind((a, east), (b, Vector::zeros()), dp));
    }

    #[test]
    fn closest_approach_of_crossing_and_parallel_tracks() {
        // Head on, 2 m apart, closing at 4 m/s: they meet at t = 0.5 s.
        let (dp, dv) = (Vector::new(2.0, 0.0), Vector::new(-4.0, 0.0));
        assert_relative_eq!(closest_approach(dp, dv, 1.0), 0.0, epsilon = 1e-12);
        // …but within 0.25 s they only close to 1 m.
        assert_relative_eq!(closest_approach(dp, dv, 0.25), 1.0, epsilon = 1e-12);
        // Passing 3 m apart sideways: the perpendicular distance.
        let (dp, dv) = (Vector::new(2.0, 3.0), Vector::new(-4.0, 0.0));
        assert_relative_eq!(closest_approach(dp, dv, 1.0), 3.0, epsilon = 1e-12);
        // Same velocity: the gap stays.
        assert_relative_eq!(
            closest_approach(Vector::new(0.7, 0.0), Vector::zeros(), 1.0),
            0.7,
            epsilon = 1e-12
        );
        // Moving apart: the distance now.
        assert_relative_eq!(
            closest_approach(Vector::new(1.0, 0.0), Vector::new(1.0, 0.0), 1.0),
            1.0,
            epsilon = 1e-12
        );
    }
}
