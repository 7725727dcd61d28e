//! The glide's fixes and the clique→odometry map fitted to them (eq. 3.21 generalised: the
//! least-squares rigid fit of either handedness, [`snet_core::frames::fit_either`]).

use super::{
    BASELINE, CLOSE, DECIDE, FIX_TRIES, FIXES, Glide, RESIDUAL, SPREAD, STEP, Stage, explore,
};
use snet_core::frames::{fit_either, fit_rigid, spread};
use snet_core::math::Point;

impl Glide {
    pub(super) fn on_fix(&mut self, fix: Option<Point>, odo: Point) {
        self.fixed = Some(odo);
        let Some(c) = fix else {
            self.failures += 1;
            if self.map.is_none() && self.failures >= FIX_TRIES {
                if let Some(at) = self.hot.as_ref().and_then(explore::HotTrack::at) {
                    self.hot = None;
                    // The clique a search found next to the s-element that reads hotter:
                    // its anchors are out of range where the robot is, so drive on to that
                    // s-element (where the search heard its origin) and try again, rather
                    // than return to the local maximum and search once more.
                    self.goal = Some(at);
                    self.failures = 0;
                    return;
                }
                if let Some(f) = self.frame.take() {
                    self.excluded.push(f.origin);
                }
                self.fixes.clear();
                self.stage = Stage::Survey;
            }
            return;
        };
        self.failures = 0;
        // A fix where the last one was (turning on the spot, waiting) replaces it: the window
        // keeps the track's length, not its time.
        match self.fixes.last_mut() {
            Some(last) if (last.1 - odo).norm() < STEP => *last = (c, odo),
            _ => {
                if self.fixes.len() == FIXES {
                    self.fixes.remove(0);
                }
                self.fixes.push((c, odo));
            }
        }
        self.refit();
    }

    /// Fits the clique→odometry map to the fixes and sets the goal.
    fn refit(&mut self) {
        let Some(f) = self.frame else { return };
        let (clique, odo): (Vec<Point>, Vec<Point>) = self.fixes.iter().copied().unzip();
        let extent = match (odo.first(), odo.last()) {
            (Some(a), Some(b)) => (b - a).norm(),
            _ => 0.0,
        };
        if extent < BASELINE {
            return;
        }
        let q = f.hottest.1;
        let Ok((best, other)) = fit_either(&odo, &clique) else {
            return;
        };
        let geometric =
            spread(&odo) >= SPREAD || other.rms - best.rms >= DECIDE.max(2.0 * best.rms);
        if let Some(m) = self.map {
            // A handedness taken for the target alone gives way once the fixes decide it.
            if self.by_target && geometric {
                self.by_target = false;
                self.map = Some(best);
                self.goal = Some(best.map(q));
                return;
            }
            // A decided handedness stands unless its fixes stop fitting it.
            let keep = if m.mirrored == best.mirrored || best.rms + RESIDUAL > other.rms {
                fit_rigid(&odo, &clique, m.mirrored).ok()
            } else {
                Some(best)
            };
            if let Some(fit) = keep {
                self.map = Some(fit);
                self.goal = Some(fit.map(q));
            }
            return;
        }
        let (a, b) = (best.map(q), other.map(q));
        if geometric || (a - b).norm() <= CLOSE {
            self.by_target = !geometric;
            self.map = Some(best);
            self.guess = None;
            self.excluded.clear();
            self.stage = Stage::Go;
            self.goal = Some(a);
            return;
        }
        // Open handedness: steer by one guess, kept until the fixes leave their line.
        let mirrored = *self.guess.get_or_insert(best.mirrored);
        self.goal = Some(if mirrored == best.mirrored { a } else { b });
    }
}
