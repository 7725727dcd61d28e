//! Back and forth (§4.2, §5.3): robots shuttle between Home and the source for a requested
//! number of round trips; each arrival at the source is a *visit* that lowers it by its
//! `decay_per_visit` (the simulator applies it, [`crate::behaviour::Behaviour::visits`]).
//!
//! - `back-and-forth-snet` ([`snet::BackAndForthSNet`]): with the S-Net, on its stripes.
//! - `back-and-forth-onboard` ([`onboard::BackAndForthOnboard`]): no S-Net. Out by on-board
//!   gradient ascent, back by the four on-board Home sensors; on a predicted collision with a
//!   teammate the robot turns right, drives on a little and rejoins its track (§5.3: "they make
//!   a right turn and then try get back on track again").
//!
//! Arrival at the source, without knowing its intensity (which visits lower): for eq. (2.1)
//! `T = C/√(r² + 1)` the ratio `|∇T|/T = r/(r² + 1)` does not depend on `C`; it rises to ½ at
//! `r = 1` on the way in and falls to 0 at the source, so a robot that has seen the ratio
//! above [`PEAKED`] and then sees it below [`ARRIVED`] is within `r ≈ 0.33` m of the source.
//!
//! Collision prediction ([`Watch`]): every robot beacons on the robot-to-robot channel
//! ([`crate::crew`]); a receiver measures its range at each reception. When two receptions
//! from the same teammate show it closing in and the range extrapolated over [`HORIZON`] falls
//! below the clearance (two radii and a margin), a collision is predicted.

pub mod follow;
pub mod onboard;
pub mod snet;

use crate::crew::{Beacon, CrewLink};
use crate::registry::{ParamDecl, ParamDefault};
use snet_core::ids::RobotId;
use std::collections::BTreeMap;

/// `|∇T|/T` above which the robot is near the source's peak region (`r` within 0.63–1.6 m).
pub const PEAKED: f64 = 0.45;
/// `|∇T|/T` below which, after [`PEAKED`], the robot has arrived (`r < 0.33` m).
pub const ARRIVED: f64 = 0.3;
/// Look-ahead of the collision prediction, s.
pub const HORIZON: f64 = 0.25;

/// The `trips` parameter both modes declare.
pub const TRIPS: ParamDecl = ParamDecl::whole(
    "trips",
    "1",
    "round trips (Home → source → Home) to complete",
    ParamDefault::Value(1.0),
    1.0,
    1000.0,
);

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
            clearance: 2.0 * radius + 0.1,
        }
    }

    /// Beacons this robot (a cooperation message naming only itself: shuttling robots do
    /// not pair up) and returns the teammates it predicts a collision with: heard closing in,
    /// their range extrapolated over [`HORIZON`] below the clearance.
    pub fn predicted(&mut self, me: RobotId, crew: &mut CrewLink) -> Vec<RobotId> {
        if crew.beacon().is_none() {
            crew.set_beacon(Beacon {
                first: (me, 0.0),
                second: (me, 0.0),
            });
        }
        let mut hit = Vec::new();
        for (id, h) in crew.recent() {
            let closing = match self.last.get(&id) {
                Some(&(r0, p0)) if h.period > p0 => {
                    let rate = (r0 - h.range) / ((h.period - p0) as f64 * self.period);
                    rate > 0.0 && h.range - rate * HORIZON < self.clearance
                }
                Some(_) => continue,
                None => h.range < self.clearance,
            };
            if closing {
                hit.push(id);
            }
            self.last.insert(id, (h.range, h.period));
        }
        hit
    }
}
