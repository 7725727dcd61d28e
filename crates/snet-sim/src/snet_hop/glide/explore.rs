//! The glide's exploration: the square spiral of a robot that hears no clique, and the
//! search at a local maximum of the s-clique graph — homing on the s-element that reads
//! hotter by the ranges measured to it ([`hot_position`]), the spiral while they do not
//! place it yet.

use super::{ARRIVAL, EXPLORE_LIMIT, Glide, SEARCH_LIMIT, Stage};
use crate::behaviour::{Decision, Observation, Primitives};
use crate::world::{Primitive, TurnDirection};
use snet_core::ids::SElementId;
use snet_core::math::{Point, Vector};

/// The s-element that reads hotter at a local maximum of the s-clique graph, as a search
/// tracks it.
#[derive(Clone, Debug)]
pub(super) struct HotTrack {
    id: SElementId,
    /// `(odometry, range)` of each search survey that heard it hottest.
    samples: Vec<(Point, f64)>,
    /// Where the samples place it ([`hot_position`]).
    at: Option<Point>,
}

impl HotTrack {
    /// Where the search's range samples place the s-element (odometry).
    pub(super) fn at(&self) -> Option<Point> {
        self.at
    }
}

/// Odometry span the range samples must cover before they place the hotter s-element, m.
pub const HOT_BASELINE: f64 = 0.1;

/// Where the ranges `samples` `(odometry, range)` place an s-element: the intersection of the
/// circles of the two samples farthest apart that fits every sample best (least squares of
/// the range residuals; the left one of the travel while they fit alike, e.g. with two
/// samples); `None` under [`HOT_BASELINE`].
#[must_use]
pub fn hot_position(samples: &[(Point, f64)]) -> Option<Point> {
    let mut pair = None;
    let mut far = HOT_BASELINE;
    for (i, a) in samples.iter().enumerate() {
        for b in &samples[i + 1..] {
            let d = (b.0 - a.0).norm();
            if d >= far {
                far = d;
                pair = Some((*a, *b));
            }
        }
    }
    let ((p1, r1), (p2, r2)) = pair?;
    let u: Vector = (p2 - p1) / far;
    let along = (r1 * r1 - r2 * r2 + far * far) / (2.0 * far);
    let across = (r1 * r1 - along * along).max(0.0).sqrt();
    let base = p1 + u * along;
    let left = Vector::new(-u.y, u.x);
    let cost = |c: Point| -> f64 {
        samples
            .iter()
            .map(|(p, r)| ((c - p).norm() - r).powi(2))
            .sum()
    };
    let (a, b) = (base + left * across, base - left * across);
    Some(if cost(b) < cost(a) - 1e-9 { b } else { a })
}

impl Glide {
    /// A search survey's hottest plain reading: its sender and the range to it, kept with
    /// the odometry point while the same s-element reads hottest.
    pub(super) fn sample_hot(&mut self, hot: Option<(SElementId, f64, f64)>, odo: Point) {
        let Some((id, _, range)) = hot else { return };
        match &mut self.hot {
            Some(h) if h.id == id => {
                h.samples.push((odo, range));
                h.at = hot_position(&h.samples);
            }
            _ => {
                self.hot = Some(HotTrack {
                    id,
                    samples: vec![(odo, range)],
                    at: None,
                });
            }
        }
    }

    /// The search found nothing hotter: back to the local maximum, where the task ends.
    fn end_search(&mut self) -> Decision {
        self.searched = true;
        self.explore = None;
        self.hot = None;
        self.stage = Stage::Go;
        Decision::stop(false)
    }

    /// At a local maximum of the s-clique graph: towards the s-element that reads hotter,
    /// once the ranges place it (there its clique's origin is in range and answers the
    /// surveys); at it with nothing hotter answering, back to the local maximum, where the
    /// task ends. The spiral while the ranges do not place it.
    pub(super) fn searching(&mut self, obs: &Observation) -> Decision {
        let odo = obs.position;
        let Some((at, first)) = self
            .hot
            .as_ref()
            .and_then(|h| Some((h.at?, h.samples.first()?.0)))
        else {
            return self.exploring(obs);
        };
        let d = at - odo;
        let travelled = (odo - first).norm();
        if d.norm() <= ARRIVAL.max(self.stride) || travelled > SEARCH_LIMIT {
            return self.end_search();
        }
        // Tried: backing when the s-element lies behind, and arcs without stops (the
        // estimate moves as ranges come): §5.1 and §5.2 means within ±0.01 but one 5-robot
        // run lost, or two runs 1.2 s slower; plain tracking kept.
        Decision {
            primitives: super::track(obs.heading_unit, d),
            done: false,
        }
    }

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
                return self.end_search();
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

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Exact ranges from three points off one line place the s-element exactly; from two
    /// points the two mirror images fit alike and the left one is taken; under the baseline
    /// nothing is placed.
    #[test]
    fn ranges_place_the_hotter_s_element() {
        let s = Point::new(1.3, -0.7);
        let r = |p: Point| (s - p).norm();
        let pts = [
            Point::new(0.0, 0.0),
            Point::new(0.3, 0.0),
            Point::new(0.5, 0.2),
        ];
        let samples: Vec<(Point, f64)> = pts.iter().map(|p| (*p, r(*p))).collect();
        let at = hot_position(&samples).unwrap_or_else(|| panic!("placed"));
        assert_relative_eq!(at.x, s.x, epsilon = 1e-9);
        assert_relative_eq!(at.y, s.y, epsilon = 1e-9);
        let two = hot_position(&samples[..2]).unwrap_or_else(|| panic!("placed"));
        assert_relative_eq!(two.x, s.x, epsilon = 1e-9);
        assert_relative_eq!(two.y, 0.7, epsilon = 1e-9);
        assert!(hot_position(&[(Point::origin(), 1.0), (Point::new(0.05, 0.0), 0.99)]).is_none());
    }
}
