//! The shared medium's load arithmetic, in one place for the robot service's reply windows
//! (`link::timing`) and the node programs' dilation (`node_net`): how many agents contend
//! around one, what share of the air one frame takes, and over how many periods a number of
//! frames must spread to offer [`TARGET_LOAD`].

use crate::scenario::RadioSpec;
use snet_core::math::Point;

/// Offered load the windows aim for, frames per frame time: the low-load regime where
/// CSMA/CA delivers nearly all frames.
pub const TARGET_LOAD: f64 = 0.25;

/// Mean agents within `radius` of one: the density over the bounding box of `points`
/// (at least `floor_area` m²) times the disc's area.
#[must_use]
pub fn within(points: &[Point], floor_area: f64, radius: f64) -> f64 {
    let Some(first) = points.first() else {
        return 0.0;
    };
    let (mut lo, mut hi) = (*first, *first);
    for p in points {
        lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    let area = ((hi.x - lo.x) * (hi.y - lo.y)).max(floor_area);
    points.len() as f64 / area * std::f64::consts::PI * radius * radius
}

/// A frame of `bytes`' share of the air, s: its airtime, the mean first backoff, the clear
/// channel assessment and the turnaround (IEEE 802.15.4 at `spec`'s bandwidth, symbol = 4
/// bits).
#[must_use]
pub fn frame_slot(spec: &RadioSpec, bytes: usize) -> f64 {
    let symbol = 4.0 / spec.bandwidth;
    let backoff = 0.5 * f64::from((1u32 << spec.mac.min_be) - 1) * 20.0 * symbol;
    (8 * bytes) as f64 / spec.bandwidth + backoff + 20.0 * symbol
}

/// Periods over which `frames` frames of `bytes` must spread to offer [`TARGET_LOAD`].
#[must_use]
pub fn spread(spec: &RadioSpec, frames: f64, bytes: usize) -> u64 {
    (frames * frame_slot(spec, bytes) / (TARGET_LOAD * spec.period)).ceil() as u64
}
