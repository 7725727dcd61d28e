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

/// Which end of the robot leads: [`track`] with the back leading when `reverse` (the §2.1
/// Go Backward primitive): a target behind the robot is reached without the half turn.
#[must_use]
pub fn track_end(unit: Vector, d: Vector, reverse: bool) -> Primitives {
    if reverse {
        // The back's heading is −unit; a turn turns the back the same way.
        backward(track(-unit, d))
    } else {
        track(unit, d)
    }
}

/// `p` with Go Forward replaced by Go Backward.
fn backward(p: Primitives) -> Primitives {
    let mut items = [Primitive::StopGo; Primitives::CAPACITY];
    let mut n = 0;
    for (slot, x) in items.iter_mut().zip(p.iter()) {
        *slot = match x {
            Primitive::GoForward => Primitive::GoBackward,
            other => other,
        };
        n += 1;
    }
    Primitives::from_slice(&items[..n]).unwrap_or(p)
}

/// Whether [`track_end`] to `d` with the back leading when `reverse` turns on the spot: the
/// leading end is more than [`ALIGNED`] off `d`.
#[must_use]
pub fn turns_on_the_spot(unit: Vector, d: Vector, reverse: bool) -> bool {
    let lead = if reverse { -unit } else { unit };
    lead.dot(&d) < ALIGNED.cos() * d.norm()
}

/// Whether the back should lead to `d`: the target lies behind the robot's side line.
#[must_use]
pub fn behind(unit: Vector, d: Vector) -> bool {
    unit.dot(&d) < 0.0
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Backing: the back leads, so a target straight behind needs no turn, and one behind and
    /// to the left turns the back towards it (clockwise for a robot facing +x).
    #[test]
    fn backing_turns_the_back_towards_the_target() {
        let unit = Vector::new(1.0, 0.0);
        let behind_ = Vector::new(-1.0, 0.0);
        assert!(behind(unit, behind_));
        assert!(!behind(unit, Vector::new(0.1, 1.0)));
        assert_eq!(
            track_end(unit, behind_, true),
            Primitives::of([Primitive::StopTurn, Primitive::GoBackward])
        );
        // 153° off the heading: 27° off the back, beyond ALIGNED: turn on the spot.
        assert_eq!(
            track_end(unit, Vector::new(-1.0, 0.5), true),
            Primitives::of([Primitive::StopGo, Primitive::Turn(TurnDirection::Clockwise)])
        );
        // 174° off the heading: within ALIGNED of the back, beyond TRACK: an arc backwards.
        assert_eq!(
            track_end(unit, Vector::new(-1.0, 0.1), true),
            Primitives::of([
                Primitive::GoBackward,
                Primitive::Turn(TurnDirection::Clockwise)
            ])
        );
        // Forward is plain `track`.
        let ahead = Vector::new(1.0, 0.05);
        assert_eq!(track_end(unit, ahead, false), track(unit, ahead));
    }
}
