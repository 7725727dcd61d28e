//! The glide down a field's local gradient (`follow-path-snet` on the arrival time `T`, §3.3;
//! `to-source-snet-gradient` on the temperature, §4.1 "the robot will obtain the gradient
//! information from the scattered s-elements").
//!
//! The plain glide steers straight at its clique's hottest member. On a constrained path that
//! member (least `T`) often lies round a corner or across mud, and the straight line to it is
//! not the path `T` describes: the path is the characteristic of the Eikonal equation,
//! `−∇T` (§3.3). So while the target is farther than [`END`], the robot steers [`LOOK`]
//! ahead along the gradient its clique's origin fits at the robot's own place
//! (`X0000100` "local position", answered by `X1000100`: a kernel fit over the members near
//! that place), asked after every fix and mapped into odometry by the fix's clique→odometry
//! map; within [`END`] it drives to the target itself, as the glide does.

use super::{Aim, Glide};
use crate::link::{Poll, RobotLink};
use snet_core::math::{Point, Vector};

/// Within this distance of its target (odometry) the robot drives straight to it, m: the
/// gradient's fit blurs near the field's extremum (`T`'s kink at the target, the
/// temperature's peak), where its direction turns round the robot; the straight line does
/// not. (Tried: up the temperature, the gradient all the way to the peak it passes: near the
/// peak the robot turned on the spot after a direction that turned with it, 3 of 12 §5.1
/// layouts out of time.)
pub const END: f64 = 0.5;

/// How far ahead along the gradient the robot steers, m (only the direction matters to the
/// steering; the point is where the planned path is drawn).
pub const LOOK: f64 = 0.3;

/// A gradient steers the robot for this much travel from the fix it was fitted at, m; beyond
/// it (the robot localising in a new clique, or its answers lost) the robot steers at its
/// goal as the plain glide does, instead of driving on along a stale direction.
pub const STALE: f64 = 0.5;

/// The descent's state.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Descent {
    /// `(clique frame, odometry)` of the last fix, whose gradient is to be asked.
    pub(super) owed: Option<(Point, Point)>,
    /// The gradient's direction in odometry (unit), and the odometry of the fix it was
    /// fitted at.
    pub(super) along: Option<(Vector, Point)>,
    /// A gradient turned back against the one before: the robot passed the field's peak,
    /// which lies between the two fixes (their midpoint, odometry); the robot ends its
    /// descent there (the walk's end, as the hop's halving steps end at the maximum) unless
    /// it takes another clique.
    pub(super) peak: Option<Point>,
}

impl Glide {
    /// Asks (or polls) the gradient owed at the last fix; `true` while it is in flight.
    pub(super) fn ask_gradient(&mut self, link: &mut RobotLink) -> bool {
        // `T` has no ridge or peak short of the target (§3.3: the arrival time of one front):
        // on a path a gradient that turns back is noise by a wall, not a passed peak.
        let peaks = self.aim == Aim::Gradient;
        let (true, Some(f), Some(m)) = (self.aim.descends(), self.frame, self.map) else {
            return false;
        };
        let d = &mut self.descent;
        let Some((c, odo)) = d.owed else {
            return false;
        };
        match link.gradient(f.origin, c) {
            Poll::Pending => true,
            Poll::Ready(g) => {
                d.owed = None;
                if let Some(g) = g.filter(|g| g.norm() > 0.0) {
                    let along: Vector = m.map(c + g / g.norm()) - m.map(c);
                    if let Some((before, at)) = d.along
                        && peaks
                        && d.peak.is_none()
                        && before.dot(&along) < 0.0
                    {
                        d.peak = Some(at + 0.5 * (odo - at));
                    }
                    d.along = Some((along, odo));
                }
                false
            }
        }
    }

    /// Where to steer: [`LOOK`] ahead along the last gradient while the target `goal` is
    /// farther than [`END`] and the gradient is not [`STALE`], and the odometry of the fix
    /// that gradient was fitted at; else the target itself (`None`): the peak the gradient
    /// turned back at, or `goal`.
    pub(super) fn descent_goal(&self, odo: Point, goal: Point) -> (Point, Option<Point>) {
        let d = self.descent;
        if !self.aim.descends() {
            return (goal, None);
        }
        if let Some(peak) = d.peak {
            return (peak, None);
        }
        match d.along {
            Some((along, at)) if (goal - odo).norm() > END && (odo - at).norm() <= STALE => {
                (odo + LOOK * along, Some(at))
            }
            _ => (goal, None),
        }
    }
}
