//! Robots' fading trails: the last positions of each robot, kept from the snapshots a viewer
//! has seen (a point is kept when the robot has moved [`SPACING`] since the last one).

use snet_sim::snapshot::Snapshot;
use std::collections::VecDeque;

/// Least distance between kept trail points, m.
pub const SPACING: f64 = 0.05;

/// The trails of a run's robots.
#[derive(Clone, Debug)]
pub struct Trails {
    length: usize,
    robots: Vec<VecDeque<[f64; 2]>>,
}

impl Trails {
    /// Trails of at most `length` points per robot.
    #[must_use]
    pub fn new(length: usize) -> Self {
        Self {
            length: length.max(2),
            robots: Vec::new(),
        }
    }

    /// Adds `snap`'s robot positions.
    pub fn push(&mut self, snap: &Snapshot) {
        if self.robots.len() != snap.robots.len() {
            self.robots.resize_with(snap.robots.len(), VecDeque::new);
        }
        for (trail, r) in self.robots.iter_mut().zip(&snap.robots) {
            let p = r.trail_point;
            let far = trail
                .back()
                .is_none_or(|q| (p[0] - q[0]).hypot(p[1] - q[1]) >= SPACING);
            if far {
                trail.push_back(p);
                while trail.len() > self.length {
                    trail.pop_front();
                }
            }
        }
    }

    /// Forgets every trail (a restart).
    pub fn clear(&mut self) {
        self.robots.clear();
    }

    /// Robot `i`'s trail, oldest first.
    pub fn of(&self, i: usize) -> impl Iterator<Item = &[f64; 2]> {
        self.robots.get(i).into_iter().flatten()
    }

    /// Robots with a trail.
    #[must_use]
    pub fn robots(&self) -> usize {
        self.robots.len()
    }

    /// Points kept per robot at most.
    #[must_use]
    pub fn length(&self) -> usize {
        self.length
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use snet_sim::snapshot::RobotSnap;

    fn at(x: f64) -> Snapshot {
        Snapshot {
            robots: vec![RobotSnap {
                trail_point: [x, 0.0],
                ..RobotSnap::default()
            }],
            ..Snapshot::default()
        }
    }

    #[test]
    fn trails_keep_spaced_points_up_to_their_length() {
        let mut t = Trails::new(5);
        for k in 0..100 {
            t.push(&at(f64::from(k) * 0.01));
        }
        let pts: Vec<_> = t.of(0).collect();
        assert_eq!(pts.len(), 5);
        for w in pts.windows(2) {
            assert!(w[1][0] - w[0][0] >= SPACING - 1e-12);
        }
        // The newest point is within one spacing of the last position pushed (0.99 m).
        assert!(pts[4][0] > 0.99 - SPACING - 1e-12);
        t.clear();
        assert_eq!(t.of(0).count(), 0);
    }
}
