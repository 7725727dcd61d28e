//! Stripe following (§4.2, §5.3; issue 22): where across the stripes a robot is, from the
//! pattern bits of the s-elements that answer "is Home around".
//!
//! Decision: an *edge follower* on ranges and bits. The lanes lie on either side of the edge
//! between the white stripe and the black stripe on its right (out [`lane_out`] in white, back
//! [`lane_back`] in black, [`inset`] from the edge). The nearest answer's colour says on which
//! side of the edge the robot is; the nearest answer of the other colour, how far: for
//! s-elements spread with density `ρ` the nearest one beyond an edge `d` away lies at the
//! range `r` where `ρ·cap(d, r) = ln 2` in the median case ([`edge_distance`]; `cap` is the
//! circular segment `r²·acos(d/r) − d·√(r² − d²)`), which inverts to `d`. Only the s-elements
//! near the edge count, so a disc cut by the layout's border reads as well as a full one.
//! Tried first: the white share of all answers against the share of the disc in white (the
//! same segments): biased by a few metres where the border cut the disc, and the followers
//! missed Home by more than open-loop lanes did.
//!
//! Odometry predicts; the stripes correct: the robot's offset by odometry minus the measured
//! one is its odometry's lateral error ([`LateralBias`]), which shifts the lanes and Home.
//! With the readings switched off the error stays 0: the open-loop lanes of the ablation.
//!
//! [`Lanes`] lays the road out in odometry: Home, the unit direction to the source, the
//! lanes' offsets and the diagonals that join them to Home and to the source.
//!
//! The thesis's alternative, a line follower with a downward colour sensor, needs a sensor on
//! the s-element under the robot; radio answers carry ranges, not bearings.

use snet_core::math::{Point, Vector};

/// Fewest answers that make a reading (fewer say little about the colour mix).
pub const MIN_ANSWERS: usize = 6;
/// Area of the part of a disc of radius `r` beyond a chord at signed distance `c` from its
/// centre (the circular segment; `πr²` for `c ≤ −r`, 0 for `c ≥ r`).
#[must_use]
pub fn cap(c: f64, r: f64) -> f64 {
    if c >= r {
        0.0
    } else if c <= -r {
        std::f64::consts::PI * r * r
    } else {
        r * r * (c / r).acos() - c * (r * r - c * c).sqrt()
    }
}

/// The distance from the edge at which the nearest s-element of the other colour lies at
/// range `r` as the median case, for s-elements of density `rho` per m²: the `d` where
/// `rho · cap(d, r) = ln 2` (the chance that no s-element lies in the circular segment of
/// the radius-`r` disc beyond the edge is `exp(−rho · cap)`, a half at the median),
/// by bisection on `[0, r]`; 0 when even `d = 0` leaves the segment too small.
#[must_use]
pub fn edge_distance(r: f64, rho: f64) -> f64 {
    if rho <= 0.0 || r <= 0.0 {
        return 0.0;
    }
    let target = std::f64::consts::LN_2 / rho;
    if cap(0.0, r) <= target {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0, r);
    for _ in 0..48 {
        let mid = 0.5 * (lo + hi);
        if cap(mid, r) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// How far the lanes lie from the edge, m: 0.3 stripe widths, at most half the range (the
/// disc then reaches the edge with half its radius to spare).
#[must_use]
pub fn inset(width: f64, r: f64) -> f64 {
    (0.3 * width).min(0.5 * r)
}

/// The out lane's offset (in the white stripe, `inset` from its right edge), m.
#[must_use]
pub fn lane_out(width: f64, r: f64) -> f64 {
    -0.5 * width + inset(width, r)
}

/// The back lane's offset (in the black stripe on the right, `inset` from the same edge), m.
#[must_use]
pub fn lane_back(width: f64, r: f64) -> f64 {
    -0.5 * width - inset(width, r)
}

/// The robot's offset across the stripes from one round of answers (each s-element's
/// `(white, range)`, nearest first) heard over broadcast range `range`: the nearest answer's
/// colour says on which side of the edge the robot is, the nearest answer of the other colour
/// how far from it ([`edge_distance`], the density `usual` answers over the disc: the robot's
/// mean count, which a round cut by the layout's border does not lower much). `None` with
/// fewer than [`MIN_ANSWERS`] or no answer of the other colour.
#[must_use]
pub fn measure(answers: &[(bool, f64)], width: f64, range: f64, usual: f64) -> Option<f64> {
    if answers.len() < MIN_ANSWERS {
        return None;
    }
    let own = answers.first()?.0;
    let other = answers.iter().find(|a| a.0 != own)?.1;
    let rho = usual / (std::f64::consts::PI * range * range);
    let d = edge_distance(other, rho);
    Some(if own {
        -0.5 * width + d
    } else {
        -0.5 * width - d
    })
}

/// The odometry's lateral error, the mean of the last [`WINDOW`] readings of
/// `odometry offset − measured offset`.
///
/// Decision: a local mean, no slope. Tried: a least-squares line along the lane (a heading
/// error makes the error grow linearly), over a window, and per leg anchored at each turn
/// with the old slope as prior. The readings' errors are correlated over a disc's width of
/// travel and the slope extrapolated them: with exact odometry, 10 trips, seeds 1–12, the
/// window line missed Home by 12.9 m in one run, the anchored line lost one robot. The mean
/// lags a heading error `ε` by about `ε ·` half the window's travel. A reading more than
/// [`REJECT`] off the mean is an outlier (a mirror image across a stripe's centre line reads
/// the same) unless [`REJECT_RUN`] come in a row.
#[derive(Clone, Debug, Default)]
pub struct LateralBias {
    samples: std::collections::VecDeque<f64>,
    rejected: u32,
}

/// Readings the mean is over (at 10 m/s and a reading every 5 radio periods, 4 m of travel).
pub const WINDOW: usize = 8;
/// Readings this far off the mean are outliers, m.
pub const REJECT: f64 = 1.5;
/// …unless this many come in a row.
pub const REJECT_RUN: u32 = 6;

impl LateralBias {
    /// No readings yet: no correction.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a reading where odometry said offset `odo` and the stripes said `measured`;
    /// `false` when it was rejected as an outlier.
    pub fn add(&mut self, odo: f64, measured: f64) -> bool {
        let b = odo - measured;
        if (b - self.now()).abs() > REJECT && self.rejected + 1 < REJECT_RUN {
            self.rejected += 1;
            return false;
        }
        self.rejected = 0;
        if self.samples.len() == WINDOW {
            self.samples.pop_front();
        }
        self.samples.push_back(b);
        true
    }

    /// The current lateral error, m (0 without readings).
    #[must_use]
    pub fn now(&self) -> f64 {
        if self.samples.is_empty() {
            return 0.0;
        }
        self.samples.iter().sum::<f64>() / self.samples.len() as f64
    }
}

/// The lanes in odometry: Home `h`, the unit direction `u` to the source and its left
/// normal `n`, where the lanes end (`end` m along `u`), and their offsets and diagonals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lanes {
    /// Home (odometry).
    pub h: Point,
    /// Unit vector Home → source.
    pub u: Vector,
    /// Its left normal.
    pub n: Vector,
    /// Along-lane position of the far end (the source), m.
    pub end: f64,
    /// Offset of the out lane across the stripes, m.
    pub out: f64,
    /// Offset of the back lane, m.
    pub back: f64,
    /// Length of the diagonals that join Home and the far end to the lanes, m.
    pub join: f64,
}

impl Lanes {
    /// The lanes from Home `h` to the source `s` on stripes `width` m wide heard over `range`.
    #[must_use]
    pub fn new(h: Point, s: Point, width: f64, range: f64) -> Self {
        let d = s - h;
        let u = if d.norm() > 0.0 {
            d / d.norm()
        } else {
            Vector::new(1.0, 0.0)
        };
        let end = d.norm();
        Self {
            h,
            u,
            n: Vector::new(-u.y, u.x),
            end,
            out: lane_out(width, range),
            back: lane_back(width, range),
            join: width.min(0.5 * end),
        }
    }

    /// Along-lane position and offset of odometry point `p`.
    #[must_use]
    pub fn coords(&self, p: Point) -> (f64, f64) {
        let d = p - self.h;
        (self.u.dot(&d), self.n.dot(&d))
    }

    /// The odometry point at along-lane position `s` and offset `y`.
    #[must_use]
    pub fn point(&self, s: f64, y: f64) -> Point {
        self.h + self.u * s + self.n * y
    }

    /// The planned offset at along-lane position `s`, going out or `back`: the lane, ramped
    /// to 0 (the white stripe's centre line, where Home and the source lie) over
    /// [`Self::join`] at both ends.
    #[must_use]
    pub fn offset(&self, back: bool, s: f64) -> f64 {
        let j = self.join.max(1e-9);
        let ramp = (s / j).min((self.end - s) / j).clamp(0.0, 1.0);
        if back { self.back } else { self.out }.min(0.0) * ramp
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_cap_has_its_closed_form_values() {
        let r: f64 = 3.0;
        assert_relative_eq!(
            cap(0.0, r),
            0.5 * std::f64::consts::PI * r * r,
            epsilon = 1e-12
        );
        assert_relative_eq!(
            cap(-1.0, r) + cap(1.0, r),
            std::f64::consts::PI * r * r,
            epsilon = 1e-12
        );
        assert_eq!(cap(3.5, r), 0.0);
    }

    /// The median nearest point beyond the edge, sampled: uniform points of density 0.77
    /// per m² in a disc of radius 3 m about a robot 1.5 m from the edge; the sampled median
    /// of the nearest range beyond it inverts to 1.5 m within 0.15 m (601 draws).
    #[test]
    fn the_edge_distance_inverts_the_median_nearest_range() {
        use rand::{RngExt, SeedableRng};
        let mut rng = crate::rng::AgentRng::seed_from_u64(7);
        let (rho, r, d) = (0.77, 3.0, 1.5);
        let area = std::f64::consts::PI * r * r;
        let mut nearest = Vec::new();
        while nearest.len() < 601 {
            let n = rand_distr::Distribution::sample(
                &rand_distr::Poisson::new(rho * area).unwrap_or_else(|e| panic!("{e}")),
                &mut rng,
            ) as usize;
            let mut best = f64::INFINITY;
            for _ in 0..n {
                let (x, y) = loop {
                    let (x, y): (f64, f64) = (rng.random_range(-r..r), rng.random_range(-r..r));
                    if x * x + y * y <= r * r {
                        break (x, y);
                    }
                };
                if y < -d {
                    best = best.min(x.hypot(y));
                }
            }
            if best.is_finite() {
                nearest.push(best);
            }
        }
        nearest.sort_by(f64::total_cmp);
        let back = edge_distance(nearest[300], rho);
        assert!((back - d).abs() < 0.15, "{back}");
    }

    #[test]
    fn the_side_comes_from_the_nearest_answer() {
        let mut a = vec![(true, 0.3), (true, 0.8), (false, 2.2)];
        a.extend([(true, 2.5); 20]);
        let y = measure(&a, 5.0, 3.0, 22.0).unwrap_or(f64::NAN);
        assert!(y > -2.5 && y < 0.0, "{y}");
        for x in &mut a {
            x.0 = !x.0;
        }
        let z = measure(&a, 5.0, 3.0, 22.0).unwrap_or(f64::NAN);
        assert_relative_eq!(y + z, -5.0, epsilon = 1e-12);
    }

    #[test]
    fn the_lanes_straddle_the_edge_symmetrically() {
        let (w, r) = (5.0, 3.0);
        assert_relative_eq!(lane_out(w, r), -1.0);
        assert_relative_eq!(lane_back(w, r), -4.0);
    }

    #[test]
    fn too_few_answers_make_no_reading() {
        assert_eq!(measure(&[(true, 1.0); 5], 5.0, 3.0, 22.0), None);
        assert_eq!(measure(&[(true, 1.0); 8], 5.0, 3.0, 22.0), None);
    }

    #[test]
    fn the_bias_is_the_mean_and_rejects_a_lone_outlier() {
        let mut b = LateralBias::new();
        assert_eq!(b.now(), 0.0);
        assert!(b.add(0.5, 0.0));
        assert!(b.add(0.7, 0.0));
        assert_relative_eq!(b.now(), 0.6, epsilon = 1e-12);
        for _ in 1..REJECT_RUN {
            assert!(!b.add(3.0, 0.0));
        }
        assert!(b.add(3.0, 0.0));
        for _ in 0..WINDOW {
            b.add(1.0, 0.0);
        }
        assert_relative_eq!(b.now(), 1.0, epsilon = 1e-12);
    }
}
