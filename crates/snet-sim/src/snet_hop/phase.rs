//! The S-Net hop's goals and phases, and the clique→odometry map of its three fixes
//! (eq. 3.12–3.23, §3.1.2).

use crate::link::FrameInfo;
use snet_core::frames::transform_from_two_points;
use snet_core::ids::SElementId;
use snet_core::math::{Point, Pose};

/// Where a hop stands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Phase {
    /// Ask who is there, choose a clique.
    Start,
    /// Taking the first fix in the chosen clique.
    Fix1 {
        /// The clique (its origin's answer).
        f: FrameInfo,
    },
    /// Driving the first leg (until odometry has covered [`super::LEG`]).
    Leg1 {
        /// The clique.
        f: FrameInfo,
        /// First fix (clique frame) and odometry.
        fix: (Point, Point),
    },
    /// Taking the second fix.
    Fix2 {
        /// The clique.
        f: FrameInfo,
        /// First fix.
        fix: (Point, Point),
    },
    /// Turning a quarter turn counter-clockwise (until this heading).
    Turn {
        /// The clique.
        f: FrameInfo,
        /// Two fixes.
        fixes: [(Point, Point); 2],
        /// Heading to reach, rad.
        heading: f64,
    },
    /// Driving the second leg.
    Leg2 {
        /// The clique.
        f: FrameInfo,
        /// Two fixes.
        fixes: [(Point, Point); 2],
        /// Odometry at the start of the leg.
        from: Point,
    },
    /// Taking the third fix.
    Fix3 {
        /// The clique.
        f: FrameInfo,
        /// Two fixes.
        fixes: [(Point, Point); 2],
    },
    /// Driving to the goal point, in odometry coordinates.
    Go {
        /// The clique whose frame located it.
        f: FrameInfo,
        /// The s-element (none when the goal is a clique point).
        target: Option<SElementId>,
        /// Its position in the clique frame.
        q: Point,
        /// Its odometry position.
        at: Point,
        /// The clique→odometry map, kept for the gradient walk.
        t: (Pose, bool),
    },
    /// Checking the arrival with a fix in the same frame.
    Check {
        /// The clique.
        f: FrameInfo,
        /// The s-element reached (none for a clique point).
        target: Option<SElementId>,
        /// The goal in the clique frame.
        q: Point,
        /// The clique→odometry map.
        t: (Pose, bool),
    },
    /// Asking the origin for the gradient at the robot's position `c` in its frame (the
    /// gradient walk, [`Goal::Gradient`]).
    Ask {
        /// The clique.
        f: FrameInfo,
        /// The clique→odometry map.
        t: (Pose, bool),
        /// The robot's position in the clique frame.
        c: Point,
    },
    /// Arrived at `target`: is it the hottest that answers from here?
    Last {
        /// The s-element reached.
        target: SElementId,
    },
    /// No clique answering here could be fixed: turn a quarter turn…
    ExploreTurn {
        /// Heading to reach, rad.
        heading: f64,
    },
    /// …and drive a leg, then ask again (a square spiral, legs growing by [`super::EXPLORE`]).
    Explore {
        /// Odometry at the start of the leg.
        from: Point,
        /// Its length, m.
        length: f64,
    },
    /// Finished.
    Done,
    /// Nothing answers at all, or the hop budget is spent.
    Lost,
}

impl Phase {
    /// The variant's name (a robot's task in snapshots and traces).
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Phase::Start => "Start",
            Phase::Fix1 { .. } => "Fix1",
            Phase::Leg1 { .. } => "Leg1",
            Phase::Fix2 { .. } => "Fix2",
            Phase::Turn { .. } => "Turn",
            Phase::Leg2 { .. } => "Leg2",
            Phase::Fix3 { .. } => "Fix3",
            Phase::Go { .. } => "Go",
            Phase::Check { .. } => "Check",
            Phase::Ask { .. } => "Ask",
            Phase::Last { .. } => "Last",
            Phase::ExploreTurn { .. } => "ExploreTurn",
            Phase::Explore { .. } => "Explore",
            Phase::Done => "Done",
            Phase::Lost => "Lost",
        }
    }
}

/// The clique→odometry transform from three fixes `(clique point, odometry point)`: eq.
/// (3.12)–(3.23) from the first two, for the frame as given and mirrored; the third fix picks
/// the handedness (§3.1.2). Returns the map as a closure-ready pair `(pose, mirrored)`.
#[must_use]
pub fn clique_to_odometry(fixes: [(Point, Point); 3]) -> Option<(Pose, bool)> {
    let m = |p: Point| Point::new(p.x, -p.y);
    let [(c1, o1), (c2, o2), (c3, o3)] = fixes;
    let plain = transform_from_two_points([o1, o2], [c1, c2]).ok()?;
    let mirror = transform_from_two_points([o1, o2], [m(c1), m(c2)]).ok()?;
    let e_plain = (plain * c3 - o3).norm();
    let e_mirror = (mirror * m(c3) - o3).norm();
    Some(if e_plain <= e_mirror {
        (plain, false)
    } else {
        (mirror, true)
    })
}

/// Maps a clique point into odometry with the result of [`clique_to_odometry`].
#[must_use]
pub fn map_point(t: &(Pose, bool), p: Point) -> Point {
    let q = if t.1 { Point::new(p.x, -p.y) } else { p };
    t.0 * q
}

/// What an S-Net robot is after.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Goal {
    /// The hottest s-element it can reach, hop by hop (`to-source-snet`).
    HottestSElement,
    /// Up the gradient the origins give (`X1000100`, `to-source-snet-gradient`; §4.1 "with
    /// the S-Nets, the robot will obtain the gradient information from the scattered
    /// s-elements"): steps of [`super::GRADIENT_STEP`] along it; each time the gradient turns back
    /// (the walk passed the maximum) the step halves, and the walk ends when it would be
    /// shorter than [`super::MIN_GRADIENT_STEP`].
    Gradient,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The name is the variant's, as `Debug` spells it.
    #[test]
    fn names_are_the_variants() {
        let p = Point::new(1.0, 2.0);
        for phase in [
            Phase::Start,
            Phase::ExploreTurn { heading: 1.0 },
            Phase::Explore {
                from: p,
                length: 2.0,
            },
            Phase::Done,
            Phase::Lost,
        ] {
            let debug = format!("{phase:?}");
            assert!(
                debug == phase.name()
                    || debug.starts_with(&format!("{} ", phase.name()))
                    || debug.starts_with(&format!("{}(", phase.name())),
                "{debug} vs {}",
                phase.name()
            );
        }
    }
}
