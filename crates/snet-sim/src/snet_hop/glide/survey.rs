//! What a survey's answers do to the glide: which clique it takes (the one whose hottest
//! member reads highest; for a clique point only the named clique, its point standing in for
//! the hottest member), the arrival check at the goal, and the search from a local maximum of
//! the s-clique graph.

use super::{Aim, Glide, MAX_HOPS, SEARCH_MARGIN, Stage, explore};
use crate::link::FrameInfo;
use snet_core::math::Point;

impl Glide {
    /// A survey's answers, and the hottest plain reading heard with them.
    pub(super) fn on_survey(&mut self, heard: &[FrameInfo], reading: Option<f64>, odo: Point) {
        self.surveyed = Some(odo);
        let heard: Vec<FrameInfo> = match self.aim {
            Aim::CliquePoint(origin, point) => heard
                .iter()
                .filter(|f| f.origin == origin)
                .map(|f| FrameInfo {
                    hottest: (origin, point, f64::INFINITY),
                    ..*f
                })
                .collect(),
            _ => heard.to_vec(),
        };
        self.on_heard(&heard, reading, odo);
        self.heard = heard;
    }

    /// [`Glide::on_survey`] on the answers that count.
    fn on_heard(&mut self, heard: &[FrameInfo], reading: Option<f64>, odo: Point) {
        if !heard.is_empty() && heard.iter().all(|f| self.excluded.contains(&f.origin)) {
            // Every clique that answers failed its fixes (answers lost, or the robot was
            // where too few of its anchors reach): try them again from here rather than
            // explore away from them.
            self.excluded.clear();
        }
        let best = heard
            .iter()
            .filter(|f| !self.excluded.contains(&f.origin))
            // Ties: the lower origin, wherever the robot stands (teammates at the same
            // s-element then tend to pick the same clique: the surround's shared frame).
            .max_by(|a, b| {
                a.hottest
                    .2
                    .total_cmp(&b.hottest.2)
                    .then(b.origin.cmp(&a.origin))
            })
            .copied();
        let Some(b) = best else {
            self.silent += 1;
            if self.stage == Stage::Check {
                // Nobody answers at the goal: the goal stands.
                self.stage = Stage::Done;
            }
            return;
        };
        self.silent = 0;
        if self.stage != Stage::Search {
            self.explore = None;
        }
        let hotter = self
            .frame
            .is_none_or(|f| b.hottest.0 != f.hottest.0 && b.hottest.2 > f.hottest.2);
        if !hotter {
            let target = self.frame.map_or(f64::INFINITY, |f| f.hottest.2);
            let reads_hotter = reading.is_some_and(|r| r > target + SEARCH_MARGIN * target.abs());
            if !reads_hotter {
                self.confirmed = self.frame.map(|f| (f.hottest.0, odo));
            }
            if self.stage == Stage::Check {
                self.stage = if !self.searched && reads_hotter {
                    self.explore = None;
                    self.hot = None;
                    Stage::Search
                } else {
                    Stage::Done
                };
            }
            return;
        }
        self.hops += 1;
        if self.hops > MAX_HOPS {
            self.stage = Stage::Lost;
            return;
        }
        if self.stage == Stage::Search
            && let Some(at) = self.hot.as_ref().and_then(explore::HotTrack::at)
        {
            // The search found the hotter s-element's clique: on towards that s-element while
            // the fixes place it (turned back to the local maximum, the robot leaves the new
            // clique's anchors and its fixes fail).
            self.goal = Some(at);
        }
        self.explore = None;
        self.localise_in(b, false);
    }
}
