//! Steering towards a point in odometry with the robot primitives (§2.3: turn, go, stop):
//! the glide's and the S-Net surround's way of driving to a moving goal.

use crate::behaviour::{ALIGNED, Primitives};
use crate::world::{Primitive, TurnDirection};
use snet_core::math::Vector;

/// Heading error below which the robot drives straight; between this and
/// [`ALIGNED`] it drives and turns at once (an arc), rad.
pub const TRACK: f64 = 0.03;

/// Drive towards `d` (odometry, from the robot): turn on the spot beyond [`ALIGNED`], drive
/// and turn at once beyond [`TRACK`], else drive straight.
#[must_use]
pub fn track(unit: Vector, d: Vector) -> Primitives {
    let n = d.norm();
    let dot = unit.dot(&d);
    let cross = unit.x * d.y - unit.y * d.x;
    let sense = if cross > 0.0 {
        TurnDirection::CounterClockwise
    } else {
        TurnDirection::Clockwise
    };
    if dot < ALIGNED.cos() * n {
        Primitives::of([Primitive::StopGo, Primitive::Turn(sense)])
    } else if dot < TRACK.cos() * n {
        Primitives::of([Primitive::GoForward, Primitive::Turn(sense)])
    } else {
        Primitives::of([Primitive::StopTurn, Primitive::GoForward])
    }
}

/// Drive forward, turning towards `d`'s side unless it is within [`TRACK`] ahead.
pub(crate) fn arc(unit: Vector, d: Vector) -> Primitives {
    let cross = unit.x * d.y - unit.y * d.x;
    if unit.dot(&d) >= TRACK.cos() * d.norm() {
        return Primitives::of([Primitive::StopTurn, Primitive::GoForward]);
    }
    let sense = if cross > 0.0 {
        TurnDirection::CounterClockwise
    } else {
        TurnDirection::Clockwise
    };
    Primitives::of([Primitive::GoForward, Primitive::Turn(sense)])
}
