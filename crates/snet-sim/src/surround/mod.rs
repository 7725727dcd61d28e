//! Robots that surround a source together (§4.2, §5.2), N ≥ 3, over the robot-to-robot
//! channel ([`crate::crew`]).
//!
//! - **With the S-Net** ([`SurroundSNet`], `surround-snet`): each robot drives to the hottest
//!   s-element on one smooth path ([`crate::snet_hop::Glide`]), announces its place in an
//!   s-clique's local frame to its teammates, and once every place is in one frame takes its
//!   vertex of the regular N-gon centred on that s-element (N = 3: the thesis's equilateral
//!   triangle; N > 3 is snet's extension); see [`snet`](SurroundSNet) for the protocol.
//! - **Without the S-Net** ([`SurroundOnboard`], `surround-onboard`): on-board gradient
//!   ascent until the mean reading reaches `level` (or a gathered teammate is in contact);
//!   robots gather: a robot that has arrived beacons the §2.2 cooperation message naming its
//!   two nearest teammates and its measured distances to them; once it has heard every
//!   teammate's beacon, each naming two teammates, and nothing changed for [`STABLE_PERIODS`],
//!   every robot builds the same table of pairwise distances ([`pair_table`]), and
//!   the robot with the smallest sum of distances to the others holds (§5 overview: "one
//!   robot, which is closer to the others will maintain its position"); the others move
//!   along the isotherm, perpendicular to the measured gradient (with a small correction
//!   towards the level, since a straight step along the tangent drifts outwards), each
//!   balancing its distances to its two nearest teammates: it keeps a direction along the
//!   isotherm while the imbalance shrinks and reverses it when the imbalance grew over a
//!   segment of [`SEGMENT`]. A mover is done when it and every other mover (from their
//!   beacons) are balanced within `tolerance` for [`CALM`].

mod onboard;
mod snet;

pub use onboard::{OnboardPhase, SurroundOnboard, closest_to_others};
pub use snet::{SNetPhase, SurroundSNet, team_frame, vertices};

use crate::behaviour::Decision;
use crate::crew::{Beacon, CrewLink};
use crate::layers::Layer;
use crate::registry::{BehaviourDecl, ParamDecl, ParamDefault, Requirements};
use snet_core::ids::RobotId;
use snet_core::math::Vector;
use std::collections::BTreeMap;

/// Channel periods the gathering must stay unchanged before the robots decide.
pub const STABLE_PERIODS: u64 = 3 * crate::crew::BEACON_PERIODS;

/// How long an on-board mover drives one way before it compares the imbalance, s.
pub const SEGMENT: f64 = 0.3;

/// How long every mover must be balanced before an on-board mover is done, s.
pub const CALM: f64 = 1.0;

/// Arrival tolerance of the S-Net mover at its vertex, m.
pub const VERTEX_TOLERANCE: f64 = 0.01;

/// Pairwise distances reported in the beacons `heard` (sender → message) and in this robot's
/// own `mine`: the mean of the reports of each unordered pair, keyed `(lower, higher)`.
#[must_use]
pub fn pair_table(
    me: RobotId,
    mine: Option<Beacon>,
    heard: &BTreeMap<RobotId, crate::crew::Heard>,
) -> BTreeMap<(RobotId, RobotId), f64> {
    let mut sums: BTreeMap<(RobotId, RobotId), (f64, u32)> = BTreeMap::new();
    let mut add = |a: RobotId, b: RobotId, d: f64| {
        if a != b {
            let e = sums.entry((a.min(b), a.max(b))).or_insert((0.0, 0));
            e.0 += d;
            e.1 += 1;
        }
    };
    if let Some(b) = mine {
        add(me, b.first.0, b.first.1);
        add(me, b.second.0, b.second.1);
    }
    for (s, h) in heard {
        for (o, d) in h.reports(*s) {
            add(*s, o, d);
        }
    }
    sums.into_iter()
        .map(|(k, (s, n))| (k, s / f64::from(n)))
        .collect()
}

/// The two teammates nearest by measured range, `(id, range)`, nearest first, among those
/// heard recently.
pub(crate) fn nearest_two(crew: &CrewLink) -> Option<((RobotId, f64), (RobotId, f64))> {
    let mut v: Vec<(RobotId, f64)> = crew.recent().map(|(r, h)| (r, h.range)).collect();
    v.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    match v.as_slice() {
        [a, b, ..] => Some((*a, *b)),
        _ => None,
    }
}

/// The beacon of a gathered robot: its two nearest teammates (placeholders: itself, 0).
pub(crate) fn gathered_beacon(crew: &CrewLink) -> Beacon {
    let me = (crew.id(), 0.0);
    let mut v: Vec<(RobotId, f64)> = crew.heard().iter().map(|(r, h)| (*r, h.range)).collect();
    v.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    Beacon {
        first: v.first().copied().unwrap_or(me),
        second: v.get(1).copied().unwrap_or(me),
    }
}

/// The gathering is complete: `team − 1` teammates heard, every beacon (this robot's too)
/// names two teammates.
fn complete(crew: &CrewLink, team: usize) -> bool {
    let me = crew.id();
    let named = |s: RobotId, a: RobotId, b: RobotId| a != s && b != s && a != b;
    crew.heard().len() + 1 >= team
        && crew
            .beacon()
            .is_some_and(|b| named(me, b.first.0, b.second.0))
        && crew
            .heard()
            .iter()
            .all(|(s, h)| named(*s, h.first, h.second))
}

/// Tracks when the gathering last changed, and says when it has been stable long enough.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Settle {
    /// The gathering's signature (who is heard and named) and the period it was first seen.
    seen: Option<(u64, u64)>,
}

impl Settle {
    pub(crate) fn stable(&mut self, crew: &CrewLink, team: usize) -> bool {
        if !complete(crew, team) {
            self.seen = None;
            return false;
        }
        // A signature of who names whom (distances may jitter with ranging noise).
        let mut sig: u64 = 0xcbf2_9ce4_8422_2325;
        for (s, h) in crew.heard() {
            for x in [s.0, h.first.0, h.second.0] {
                sig = (sig ^ u64::from(x)).wrapping_mul(0x0100_0000_01b3);
            }
        }
        let now = crew.periods();
        match self.seen {
            Some((s, since)) if s == sig => now >= since + STABLE_PERIODS,
            _ => {
                self.seen = Some((sig, now));
                false
            }
        }
    }
}

pub(crate) fn stop(done: bool) -> Decision {
    Decision::stop(done)
}

pub(crate) fn perp(v: Vector) -> Vector {
    Vector::new(-v.y, v.x)
}

/// The robot-to-robot requirements of both modes.
const fn needs(selements: bool) -> Requirements {
    Requirements {
        layers: if selements {
            &[Layer::Service, Layer::Crew]
        } else {
            &[Layer::Crew]
        },
        home: false,
        min_robots: 3,
    }
}

/// `surround-snet`.
pub const SURROUND_SNET_DECL: BehaviourDecl = BehaviourDecl {
    name: "surround-snet",
    summary: "Drive to the hottest s-element, localising in s-clique frames on the way, share places in one clique frame with the teammates, and take the vertices of an equilateral triangle (N > 3: a regular polygon, snet's extension) centred on that s-element (§4.2, §5.2 with the S-Net).",
    params: &[ParamDecl::real(
        "radius",
        "m",
        "circumradius of the polygon about the hottest s-element",
        ParamDefault::Value(0.75),
        0.2,
        10.0,
    )],
    requires: needs(true),
    task: crate::limit::Task::FinalPlace,
    build: |c| {
        Box::new(SurroundSNet::new(
            c.robot,
            c.team,
            c.params.get("radius"),
            c.scenario.radio.range,
        ))
    },
};

/// `surround-onboard`.
pub const SURROUND_ONBOARD_DECL: BehaviourDecl = BehaviourDecl {
    name: "surround-onboard",
    summary: "Climb the gradient on board to a reading level, then one robot holds and the others spread evenly along the isotherm (§4.2, §5.2 without the S-Net).",
    params: &[
        ParamDecl::real(
            "level",
            "temperature",
            "mean on-board reading at which a robot stops climbing: the isotherm it spreads on (eq. 2.1: r = √((C/T)² − 1))",
            ParamDefault::Derived {
                text: "0.8·C of the strongest source (r = 0.75 m)",
                of: |s| 0.8 * s.sources.iter().map(|x| x.intensity).fold(0.0, f64::max),
            },
            0.0,
            1e12,
        ),
        ParamDecl::real(
            "tolerance",
            "1",
            "balance: abs(d₁ − d₂) ≤ tolerance · mean(d₁, d₂), the distances to the two nearest teammates",
            ParamDefault::Value(0.03),
            0.001,
            0.5,
        ),
    ],
    requires: needs(false),
    task: crate::limit::Task::FinalPlace,
    build: |c| {
        Box::new(SurroundOnboard::new(
            c.robot,
            c.team,
            c.params.get("level"),
            c.params.get("tolerance"),
            c.scenario.radio.range,
        ))
    },
};

/// The variant name of a phase's debug text.
pub(crate) fn variant(text: &str) -> String {
    text.split([' ', '{', '(']).next().unwrap_or("").to_string()
}

#[cfg(test)]
mod tests;
