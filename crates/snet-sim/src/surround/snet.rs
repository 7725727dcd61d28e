//! `surround-snet`: the S-Net mode of the surround (see [`super`]).
//!
//! Every robot drives to the hottest s-element on one smooth path ([`Glide`]). Once its
//! glide is mapped in an s-clique's local frame and a survey made near the target
//! ([`early_within`]) found nothing hotter ([`Glide::confirmed`], the arrival check made on
//! the way in), or at the latest [`STANDOFF`] short of the target, it announces its place
//! in that frame to its teammates ([`CrewLink::set_place`]) — its angle about the centre is
//! all the polygon needs. The team's frame is the clique most robots announced (ties: the
//! lower origin ID); a robot localised in another clique localises afresh in the team's
//! ([`Glide::adopt`]) and announces again. Once every teammate's place is in the team's
//! frame, each robot computes the same polygon from the same announced numbers
//! ([`vertices`]): the regular N-gon of circumradius `radius` centred on the team clique's
//! hottest member, rotated to the robots' angular order about it, each robot to the vertex of
//! its rank; it maps its vertex into odometry through its clique map and drives straight
//! there, backing (the §2.1 Go Backward primitive) when the vertex lay behind it. While it
//! waits for its teammates it drives to the polygon's circle along the ray through its
//! announced place (a robot whose place is not yet in every teammate's frame goes on to
//! [`STANDOFF`] from the centre, where the team's clique answers). No robot holds or backs
//! off: the polygon is centred on the s-element with the highest temperature by
//! construction (§4.2 "surround the s-element with the highest temperature"), and its sides
//! are equal up to the fixes' and odometry's errors.

use super::{VERTEX_TOLERANCE, stop, variant};
use crate::behaviour::{Behaviour, Decision, Observation, Senses};
use crate::crew::CrewLink;
use crate::snet_hop::Glide;
use crate::snet_hop::glide::Stage as GlideStage;
use crate::snet_hop::steer;
use snet_core::frames::RigidFit;
use snet_core::ids::{RobotId, SElementId};
use snet_core::math::{Point, Vector};
use std::collections::BTreeMap;

/// How far short of the hottest s-element the approach stops, m: room for the teammates
/// (robots are 0.1 m discs) without stopping where the survey would miss the cliques beyond it.
pub const STANDOFF: f64 = 0.3;

/// Where an S-Net surround robot stands.
#[derive(Clone, Debug, PartialEq)]
pub enum SNetPhase {
    /// Driving to the hottest s-element.
    Approach,
    /// Announcing its place in a clique's frame; waiting for every teammate's.
    Announce {
        /// The clique's origin.
        origin: SElementId,
        /// Its place as announced (clique frame, 1 mm), m.
        at: Point,
        /// The clique's hottest member (clique frame), the polygon's centre, m.
        centre: Point,
        /// The clique→odometry map.
        map: RigidFit,
    },
    /// Localising afresh in the team's clique.
    Relocalise {
        /// The team clique's origin.
        origin: SElementId,
    },
    /// Going to its vertex along the polygon's circle (odometry).
    Go {
        /// The vertex, odometry (by the latest map).
        to: Point,
        /// The vertex, the team clique's frame.
        vertex: Point,
        /// Backing to the vertex (decided on the first step: the vertex lay behind).
        reverse: Option<bool>,
    },
    /// At its vertex.
    Done,
}

/// `surround-snet`: see the module docs.
pub struct SurroundSNet {
    me: RobotId,
    team: usize,
    radius: f64,
    /// How near the target a robot announces ([`early_within`]), m.
    early: f64,
    glide: Glide,
    phase: SNetPhase,
    /// Every place heard so far is in this robot's frame.
    agreed: bool,
    /// The team's clique was not among the last answers: survey again.
    need_survey: bool,
    /// The answers of this robot's own surveys after its approach.
    heard: Vec<crate::link::FrameInfo>,
    /// Since when (simulated time, s) the robot has waited in [`SNetPhase::Announce`] with
    /// fewer teammates' places heard than the team has.
    waiting_since: Option<f64>,
}

impl SurroundSNet {
    /// Robot `me` of a team of `team`, the polygon's circumradius `radius` m, the radio's
    /// range `range` m.
    #[must_use]
    pub fn new(me: RobotId, team: usize, radius: f64, range: f64) -> Self {
        Self {
            me,
            team,
            radius,
            early: early_within(radius, range),
            glide: Glide::new().with_standoff(STANDOFF),
            phase: SNetPhase::Approach,
            agreed: false,
            need_survey: false,
            heard: Vec::new(),
            waiting_since: None,
        }
    }

    /// The current phase.
    #[must_use]
    pub fn phase(&self) -> &SNetPhase {
        &self.phase
    }

    /// Announces the place the glide's decided clique map gives at `odo`.
    fn announce(&self, crew: &mut CrewLink, odo: Point) -> Option<SNetPhase> {
        let (f, map) = self.glide.frame()?;
        let map = map?;
        let at = crew.set_place(f.origin, map.unmap(odo))?;
        Some(SNetPhase::Announce {
            origin: f.origin,
            at,
            centre: f.hottest.1,
            map,
        })
    }

    /// With every place heard: the next phase (relocalise, go, or keep waiting).
    fn decide_places(
        &mut self,
        crew: &CrewLink,
        origin: SElementId,
        at: Point,
        centre: Point,
        map: RigidFit,
    ) -> Option<SNetPhase> {
        let mut places: BTreeMap<RobotId, (SElementId, Point)> = crew
            .places()
            .iter()
            .map(|(r, p)| (*r, (p.origin, p.at)))
            .collect();
        places.insert(self.me, (origin, at));
        // Out to the circle only while every place heard is in this robot's frame (a robot
        // that may have to localise in another clique stays among the s-elements near the
        // centre, where the teammates' clique answers).
        self.agreed = places.values().all(|p| p.0 == origin);
        if places.len() < self.team {
            return None;
        }
        let team_origin = team_frame(places.values().map(|p| p.0))?;
        if team_origin != origin {
            let Some(f) = self
                .glide
                .heard()
                .iter()
                .chain(&self.heard)
                .find(|f| f.origin == team_origin)
                .copied()
            else {
                // Not heard in the last survey: ask again (the caller surveys).
                self.need_survey = true;
                return None;
            };
            // Along the polygon's circle (this robot's clique map): a bent baseline that
            // stays among the s-elements that answered here and out of the teammates' way.
            let ray = at - centre;
            let turned = rotate(ray, RELOCALISE_ARC);
            let toward = centre + turned * (self.radius / ray.norm().max(1e-9));
            self.glide.adopt(f, map.map(toward));
            return Some(SNetPhase::Relocalise {
                origin: team_origin,
            });
        }
        if places.values().any(|p| p.0 != team_origin) {
            self.agreed = false;
            return None;
        }
        let robots: Vec<(RobotId, Point)> = places.iter().map(|(r, p)| (*r, p.1)).collect();
        let v = vertices(&robots, centre, self.radius);
        let mine = v.iter().find(|(r, _)| *r == self.me)?.1;
        Some(SNetPhase::Go {
            to: map.map(mine),
            vertex: mine,
            reverse: None,
        })
    }
}

/// `v` turned by `angle` (rad, counter-clockwise).
fn rotate(v: Vector, angle: f64) -> Vector {
    let (s, c) = angle.sin_cos();
    Vector::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// How far outside the polygon's circle an approaching robot announces its place at most,
/// m: its angle about the centre is all the polygon needs, and from there it drives straight
/// to its vertex.
pub const EARLY: f64 = 0.5;

/// How near its target a robot announces its place, m: `radius +` [`EARLY`], but within
/// `range − radius` of the target, from where its confirming survey still reaches the
/// s-elements on the polygon circle's far side (at a short range a survey far from the
/// target hears too few cliques to know that the target is the hottest: at range 1.5 m and
/// `radius + EARLY`, 4 of 12 §5.2 runs announced a local maximum and never agreed); never
/// nearer than the approach's own [`STANDOFF`].
#[must_use]
pub fn early_within(radius: f64, range: f64) -> f64 {
    (range - radius).clamp(STANDOFF, radius + EARLY)
}

/// How long a robot that announced its place waits for teammates it has not heard before it
/// searches on for a hotter clique, s. A robot at a local maximum of the s-clique graph
/// that the search did not catch (on the shared medium only origins answer surveys, so no
/// plain reading shows a hotter s-element in range) waits there for teammates that gathered
/// elsewhere, out of its radio range. A margin over the announcements' spread, not a
/// derived bound: in the §5.2 layout where it was found (seed 4638043754431676516 on the
/// shared medium) the team's announcements spread over 0.61–3.58 s, about 3 s; a robot
/// unheard by all its teammates for 4 s is taken to be elsewhere (a wrong call costs one
/// search spiral, ≤ 1 m legs).
pub const PATIENCE: f64 = 4.0;

/// How far round the circle a relocalising robot drives to bend its baseline, rad.
pub const RELOCALISE_ARC: f64 = 0.4;

/// The clique most places name; ties: the lower origin ID. `None` for no places.
#[must_use]
pub fn team_frame(origins: impl Iterator<Item = SElementId>) -> Option<SElementId> {
    let mut count: BTreeMap<SElementId, usize> = BTreeMap::new();
    for o in origins {
        *count.entry(o).or_default() += 1;
    }
    count
        .into_iter()
        .max_by(|a, b| a.1.cmp(&b.1).then(b.0.cmp(&a.0)))
        .map(|(o, _)| o)
}

/// The regular N-gon of circumradius `radius` about `centre` for the robots at `robots` (one
/// frame), each robot to one vertex: the robots in angular order about the centre take the
/// vertices in the same order, the polygon turned by the circular mean of the robots' angular
/// offsets from them (least squares on the circle). The same numbers give the same polygon
/// on every robot.
#[must_use]
pub fn vertices(robots: &[(RobotId, Point)], centre: Point, radius: f64) -> Vec<(RobotId, Point)> {
    let n = robots.len();
    if n == 0 {
        return Vec::new();
    }
    let step = std::f64::consts::TAU / n as f64;
    let mut by_angle: Vec<(f64, RobotId)> = robots
        .iter()
        .map(|(r, p)| ((p.y - centre.y).atan2(p.x - centre.x), *r))
        .collect();
    by_angle.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let (mut s, mut c) = (0.0, 0.0);
    for (k, (a, _)) in by_angle.iter().enumerate() {
        let off = a - step * k as f64;
        s += off.sin();
        c += off.cos();
    }
    let phi = s.atan2(c);
    by_angle
        .iter()
        .enumerate()
        .map(|(k, (_, r))| {
            let t = phi + step * k as f64;
            (
                *r,
                Point::new(centre.x + radius * t.cos(), centre.y + radius * t.sin()),
            )
        })
        .collect()
}

impl Behaviour for SurroundSNet {
    fn task(&self) -> String {
        match &self.phase {
            SNetPhase::Approach => format!("Approach/{}", self.glide.task()),
            SNetPhase::Relocalise { .. } => format!("Relocalise/{}", self.glide.task()),
            p => variant(&format!("{p:?}")),
        }
    }

    fn unfinished(&self) -> crate::metrics::Outcome {
        use crate::metrics::Outcome;
        match &self.phase {
            SNetPhase::Approach | SNetPhase::Relocalise { .. } => self.glide.unfinished(),
            SNetPhase::Announce { .. } => Outcome::LostContact,
            _ => Outcome::TimeLimit,
        }
    }

    fn activity(&self) -> Option<crate::metrics::Activity> {
        use crate::metrics::Activity;
        match &self.phase {
            SNetPhase::Approach | SNetPhase::Relocalise { .. } => self.glide.activity(),
            SNetPhase::Announce { .. } => Some(Activity::Waiting),
            _ => None,
        }
    }

    fn planned(&self) -> Vec<Point> {
        match &self.phase {
            SNetPhase::Approach | SNetPhase::Relocalise { .. } => self.glide.planned(),
            SNetPhase::Go { to, .. } => vec![*to],
            _ => Vec::new(),
        }
    }

    fn decide(&mut self, obs: &Observation, senses: &mut dyn Senses) -> Decision {
        let odo = obs.position;
        loop {
            match self.phase.clone() {
                SNetPhase::Done => return stop(true),
                SNetPhase::Approach => {
                    let d = self.glide.decide(obs, senses);
                    if self.glide.stage() != GlideStage::Done {
                        let within = self.early;
                        let near = self.glide.confirmed(within)
                            && self
                                .glide
                                .target()
                                .is_some_and(|(_, t)| (t - odo).norm() <= within);
                        if near && let Some(p) = senses.crew().and_then(|c| self.announce(c, odo)) {
                            self.phase = p;
                            continue;
                        }
                        return Decision { done: false, ..d };
                    }
                    match senses.crew().and_then(|c| self.announce(c, odo)) {
                        Some(p) => self.phase = p,
                        None => return stop(false),
                    }
                }
                SNetPhase::Relocalise { origin } => {
                    let d = self.glide.decide(obs, senses);
                    let (frame, map) = match self.glide.frame() {
                        Some((f, m)) => (f.origin, m),
                        None => (origin, None),
                    };
                    if frame != origin {
                        // The team's clique failed here: approach again.
                        self.phase = SNetPhase::Approach;
                        return Decision { done: false, ..d };
                    }
                    if map.is_none() {
                        return Decision { done: false, ..d };
                    }
                    match senses.crew().and_then(|c| self.announce(c, odo)) {
                        Some(p) => self.phase = p,
                        None => return stop(false),
                    }
                    return stop(false);
                }
                SNetPhase::Announce {
                    origin,
                    at,
                    centre,
                    map,
                } => {
                    let Some(crew) = senses.crew() else {
                        return stop(false);
                    };
                    if let Some(p) = self.decide_places(crew, origin, at, centre, map) {
                        self.waiting_since = None;
                        self.phase = p;
                        continue;
                    }
                    if crew.places().len() + 1 < self.team {
                        let since = *self.waiting_since.get_or_insert(obs.time);
                        if obs.time - since > PATIENCE {
                            // Teammates unheard this long: this robot's clique is a local
                            // maximum the others did not reach (out of their radio range).
                            self.waiting_since = None;
                            self.glide.search_on();
                            self.phase = SNetPhase::Approach;
                            continue;
                        }
                    } else {
                        self.waiting_since = None;
                    }
                    if std::mem::take(&mut self.need_survey) {
                        if let Some(crate::link::Poll::Ready(h)) =
                            senses.link().map(crate::link::RobotLink::survey)
                        {
                            self.heard = h;
                        }
                        // The team's clique is not heard here: survey again on the way to
                        // this robot's own centre (the teammates clear it for the circle,
                        // and a clique of the same s-element has its origin in radio range
                        // of it).
                        let to = map.map(centre);
                        if (to - odo).norm() <= VERTEX_TOLERANCE {
                            return stop(false);
                        }
                        return Decision {
                            primitives: steer::track(obs.heading_unit, to - odo),
                            done: false,
                        };
                    }
                    let ray = at - centre;
                    let goal = if self.agreed && ray.norm() > 1e-9 {
                        // While the teammates come: to the polygon's circle along the ray
                        // through the announced place (its angle, all the polygon depends
                        // on).
                        centre + ray * (self.radius / ray.norm())
                    } else if ray.norm() > STANDOFF {
                        // A robot that may have to localise in another clique goes on to
                        // the s-elements near the centre, where the teammates' clique
                        // answers.
                        centre + ray * (STANDOFF / ray.norm())
                    } else {
                        return stop(false);
                    };
                    let d = map.map(goal) - odo;
                    if d.norm() <= VERTEX_TOLERANCE {
                        return stop(false);
                    }
                    return Decision {
                        primitives: steer::track(obs.heading_unit, d),
                        done: false,
                    };
                }
                SNetPhase::Go {
                    to,
                    vertex,
                    reverse,
                } => {
                    // Fixes go on while it drives: the leg off the approach's line decides
                    // a handedness that was taken for the centre alone, and the vertex
                    // follows the map.
                    self.glide.keep_fixing(obs, senses);
                    let to = match self.glide.frame() {
                        Some((_, Some(m))) => m.map(vertex),
                        _ => to,
                    };
                    if (to - odo).norm() <= VERTEX_TOLERANCE {
                        self.phase = SNetPhase::Done;
                        continue;
                    }
                    // Straight to the vertex, backing when it lay behind at the start
                    // (the robot faced the centre); the leading end changes only where the
                    // one leading would have to turn on the spot (the vertex moved with the
                    // map): then the end nearer the vertex's side leads.
                    let d = to - odo;
                    let back = match reverse {
                        Some(b) if !steer::turns_on_the_spot(obs.heading_unit, d, b) => b,
                        _ => steer::behind(obs.heading_unit, d),
                    };
                    self.phase = SNetPhase::Go {
                        to,
                        vertex,
                        reverse: Some(back),
                    };
                    return Decision {
                        primitives: steer::track_end(obs.heading_unit, d, back),
                        done: false,
                    };
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The polygon is regular and centred, each robot gets one vertex, the robots' angular
    /// order is kept, and robots already on a regular polygon stay where they are.
    #[test]
    fn vertices_form_the_regular_polygon_in_the_robots_order() {
        let c = Point::new(1.0, -2.0);
        for n in [3usize, 4, 5, 7] {
            let robots: Vec<(RobotId, Point)> = (0..n)
                .map(|k| {
                    let a = 0.3 + 1.7 * k as f64;
                    (RobotId(k as u32), c + 0.4 * Vector::new(a.cos(), a.sin()))
                })
                .collect();
            let v = vertices(&robots, c, 0.75);
            assert_eq!(v.len(), n);
            let mut around: Vec<(f64, Point)> = v
                .iter()
                .map(|(_, p)| ((p.y - c.y).atan2(p.x - c.x), *p))
                .collect();
            around.sort_by(|a, b| a.0.total_cmp(&b.0));
            let side = 2.0 * 0.75 * (std::f64::consts::PI / n as f64).sin();
            for k in 0..n {
                let (a, b) = (around[k].1, around[(k + 1) % n].1);
                assert_relative_eq!((a - c).norm(), 0.75, epsilon = 1e-12);
                assert_relative_eq!((b - a).norm(), side, epsilon = 1e-9);
            }
            // The robots' angular order is the vertices' order.
            let angle = |p: Point| (p.y - c.y).atan2(p.x - c.x);
            let mut by_robot: Vec<(f64, RobotId)> =
                robots.iter().map(|(r, p)| (angle(*p), *r)).collect();
            let mut by_vertex: Vec<(f64, RobotId)> =
                v.iter().map(|(r, p)| (angle(*p), *r)).collect();
            by_robot.sort_by(|a, b| a.0.total_cmp(&b.0));
            by_vertex.sort_by(|a, b| a.0.total_cmp(&b.0));
            let cyc = |v: &[(f64, RobotId)]| {
                let k = v.iter().position(|x| x.1 == RobotId(0)).unwrap_or(0);
                (0..v.len())
                    .map(|i| v[(k + i) % v.len()].1)
                    .collect::<Vec<_>>()
            };
            assert_eq!(cyc(&by_robot), cyc(&by_vertex), "n = {n}");
        }
        let on: Vec<(RobotId, Point)> = (0..4)
            .map(|k| {
                let a = 0.2 + std::f64::consts::FRAC_PI_2 * f64::from(k);
                (RobotId(k as u32), c + 0.75 * Vector::new(a.cos(), a.sin()))
            })
            .collect();
        let v = vertices(&on, c, 0.75);
        for (r, p) in &on {
            let q = v.iter().find(|x| x.0 == *r).map(|x| x.1);
            assert!(
                q.is_some_and(|q| (q - p).norm() < 1e-9),
                "{r:?}: {p:?} vs {q:?}"
            );
        }
    }

    #[test]
    fn the_announcement_waits_for_a_survey_that_reaches_across_the_circle() {
        // Range 2 m, radius 0.75: radius + EARLY (1.25) = range − radius.
        assert_relative_eq!(early_within(0.75, 2.0), 1.25, epsilon = 1e-12);
        assert_relative_eq!(early_within(0.75, 1.5), 0.75, epsilon = 1e-12);
        assert_relative_eq!(early_within(0.75, 3.0), 0.75 + EARLY, epsilon = 1e-12);
        assert_relative_eq!(early_within(0.75, 0.5), STANDOFF, epsilon = 1e-12);
    }

    #[test]
    fn the_team_frame_is_the_most_named_then_the_lowest() {
        let o = SElementId;
        assert_eq!(team_frame([o(5), o(3), o(5)].into_iter()), Some(o(5)));
        assert_eq!(team_frame([o(5), o(3)].into_iter()), Some(o(3)));
        assert_eq!(team_frame(std::iter::empty()), None);
    }
}
