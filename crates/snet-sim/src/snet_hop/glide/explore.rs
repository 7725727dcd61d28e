//! The glide's exploration: the square spiral of a robot that hears no clique, and the
//! search spiral at a local maximum of the s-clique graph.

use super::{EXPLORE_LIMIT, Glide, SEARCH_LIMIT, Stage};
use crate::behaviour::{Decision, Observation, Primitives};
use crate::world::{Primitive, TurnDirection};

impl Glide {
    /// Nothing answers: a square spiral, legs growing by [`crate::snet_hop::EXPLORE`] (the hop's
    /// §3.1.2 exploration), surveying on the way; lost once a leg would pass
    /// [`EXPLORE_LIMIT`].
    pub(super) fn exploring(&mut self, obs: &Observation) -> Decision {
        let odo = obs.position;
        let (from, length, heading) =
            *self
                .explore
                .get_or_insert((odo, crate::snet_hop::EXPLORE, obs.heading()));
        if crate::behaviour::heading_error(obs.heading(), heading).abs() > 0.03 {
            return Decision {
                primitives: Primitives::of([
                    Primitive::StopGo,
                    Primitive::Turn(TurnDirection::CounterClockwise),
                ]),
                done: false,
            };
        }
        if (odo - from).norm() >= length {
            if self.stage == Stage::Search && length + crate::snet_hop::EXPLORE > SEARCH_LIMIT {
                // Nothing hotter found: back to the local maximum, where the task ends.
                self.searched = true;
                self.explore = None;
                self.stage = Stage::Go;
                return Decision::stop(false);
            }
            if length + crate::snet_hop::EXPLORE > EXPLORE_LIMIT {
                self.stage = Stage::Lost;
                return Decision::stop(false);
            }
            self.explore = Some((
                odo,
                length + crate::snet_hop::EXPLORE,
                heading + std::f64::consts::FRAC_PI_2,
            ));
        }
        Decision {
            primitives: Primitives::of([Primitive::StopTurn, Primitive::GoForward]),
            done: false,
        }
    }
}
