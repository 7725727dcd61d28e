//! The source field of thesis §2.1.
//!
//! One source at `s` with intensity `C` produces the temperature, eq. (2.1) = eq. (4.1):
//!
//! `T(p) = C/√(|p − s|² + 1)`
//!
//! and several sources produce the pointwise maximum of their fields (§2.1: "the temperature in
//! a given location will be the maximum of all the temperature sources").
//!
//! The exact gradient of eq. (2.1) is `∇T(p) = −C·(p − s)/(|p − s|² + 1)^{3/2}`.
//!
//! **Erratum.** The thesis's eq. (4.2) gives the gradient as if the field were `C/(1 + r)`;
//! that is not the gradient of eq. (2.1). snet uses the exact gradient above; the tests check
//! it against central finite differences of the field and show that eq. (4.2) disagrees.
//!
//! Intensities can be lowered over time: the back-and-forth task of §4.2 depletes a source a
//! little on every visit ([`Source::deplete`]).

use crate::math::{Point, Vector};
use thiserror::Error;

/// Invalid source parameters.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum FieldError {
    /// A coordinate of the source position is NaN or infinite.
    #[error("source position ({x}, {y}) is not finite")]
    NonFinitePosition {
        /// x coordinate, m.
        x: f64,
        /// y coordinate, m.
        y: f64,
    },
    /// The intensity is negative, NaN or infinite.
    #[error("source intensity {0} must be finite and ≥ 0")]
    BadIntensity(f64),
    /// A depletion amount is negative, NaN or infinite.
    #[error("depletion {0} must be finite and ≥ 0")]
    BadDepletion(f64),
}

/// One point source in the world frame, thesis eq. (2.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Source {
    position: Point,
    intensity: f64,
}

impl Source {
    /// A source at `position` (world frame, m) with intensity `C ≥ 0` (temperature units).
    pub fn new(position: Point, intensity: f64) -> Result<Self, FieldError> {
        if !(position.x.is_finite() && position.y.is_finite()) {
            return Err(FieldError::NonFinitePosition {
                x: position.x,
                y: position.y,
            });
        }
        if !(intensity.is_finite() && intensity >= 0.0) {
            return Err(FieldError::BadIntensity(intensity));
        }
        Ok(Self {
            position,
            intensity,
        })
    }

    /// Where the source is, world frame, m.
    #[must_use]
    pub fn position(&self) -> Point {
        self.position
    }

    /// The intensity `C`.
    #[must_use]
    pub fn intensity(&self) -> f64 {
        self.intensity
    }

    /// Temperature at `p`, eq. (2.1): `C/√(r² + 1)`. The maximum `C` is at the source.
    #[must_use]
    pub fn value(&self, p: &Point) -> f64 {
        let r2 = (p - self.position).norm_squared();
        self.intensity / (r2 + 1.0).sqrt()
    }

    /// Exact gradient of eq. (2.1) at `p`: `−C·(p − s)/(r² + 1)^{3/2}` (per m).
    #[must_use]
    pub fn gradient(&self, p: &Point) -> Vector {
        let d = p - self.position;
        let q = d.norm_squared() + 1.0;
        d * (-self.intensity / (q * q.sqrt()))
    }

    /// Lowers the intensity by `amount`, never below zero (§4.2: a source is used up by
    /// visits). Returns the new intensity.
    pub fn deplete(&mut self, amount: f64) -> Result<f64, FieldError> {
        if !(amount.is_finite() && amount >= 0.0) {
            return Err(FieldError::BadDepletion(amount));
        }
        self.intensity = (self.intensity - amount).max(0.0);
        Ok(self.intensity)
    }
}

/// Several sources; the field is their pointwise maximum (§2.1). With no source the field is 0
/// everywhere.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SourceField {
    sources: Vec<Source>,
}

impl SourceField {
    /// A field made of `sources`.
    #[must_use]
    pub fn new(sources: Vec<Source>) -> Self {
        Self { sources }
    }

    /// The sources, in the order given.
    #[must_use]
    pub fn sources(&self) -> &[Source] {
        &self.sources
    }

    /// Mutable access, e.g. to [`Source::deplete`] one of them.
    pub fn sources_mut(&mut self) -> &mut [Source] {
        &mut self.sources
    }

    /// Index of the source whose field is largest at `p` (the first one on a tie), or `None`
    /// when there is no source.
    #[must_use]
    pub fn dominant(&self, p: &Point) -> Option<usize> {
        let mut best: Option<(usize, f64)> = None;
        for (i, s) in self.sources.iter().enumerate() {
            let v = s.value(p);
            if best.is_none_or(|(_, b)| v > b) {
                best = Some((i, v));
            }
        }
        best.map(|(i, _)| i)
    }

    /// Temperature at `p`: the maximum over the sources (0 with none).
    #[must_use]
    pub fn value(&self, p: &Point) -> f64 {
        self.sources.iter().map(|s| s.value(p)).fold(0.0, f64::max)
    }

    /// Gradient at `p`: that of the dominant source. Where two sources tie the maximum is not
    /// differentiable; the first dominant source's gradient is returned.
    #[must_use]
    pub fn gradient(&self, p: &Point) -> Vector {
        self.dominant(p)
            .map_or_else(Vector::zeros, |i| self.sources[i].gradient(p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Step of the central finite difference, m.
    const FD_STEP: f64 = 1e-5;
    /// Tolerance of a central difference with that step (error ~ h²·T''' ≈ 1e-10·C).
    const FD_TOL: f64 = 1e-7;

    fn src(x: f64, y: f64, c: f64) -> Source {
        Source::new(Point::new(x, y), c).expect("valid source")
    }

    fn central_difference(f: impl Fn(&Point) -> f64, p: &Point) -> Vector {
        let dx = Vector::new(FD_STEP, 0.0);
        let dy = Vector::new(0.0, FD_STEP);
        Vector::new(
            (f(&(p + dx)) - f(&(p - dx))) / (2.0 * FD_STEP),
            (f(&(p + dy)) - f(&(p - dy))) / (2.0 * FD_STEP),
        )
    }

    #[test]
    fn peak_at_source_is_intensity() {
        assert_relative_eq!(src(3.0, 2.0, 10.0).value(&Point::new(3.0, 2.0)), 10.0);
    }

    #[test]
    fn unit_distance_is_c_over_sqrt2() {
        let s = src(3.0, 2.0, 10.0);
        assert_relative_eq!(
            s.value(&Point::new(4.0, 2.0)),
            10.0 / 2f64.sqrt(),
            epsilon = 1e-15
        );
        // Thesis §5.1 setup: source at (3, 2), robot at the origin, r² = 13.
        assert_relative_eq!(
            s.value(&Point::origin()),
            10.0 / 14f64.sqrt(),
            epsilon = 1e-15
        );
    }

    #[test]
    fn gradient_matches_finite_differences() {
        let s = src(3.0, 2.0, 10.0);
        for &(x, y) in &[(0.0, 0.0), (3.5, 2.0), (2.0, 5.0), (-4.0, 1.0), (3.0, 2.7)] {
            let p = Point::new(x, y);
            let fd = central_difference(|q| s.value(q), &p);
            let g = s.gradient(&p);
            assert_relative_eq!(g.x, fd.x, epsilon = FD_TOL);
            assert_relative_eq!(g.y, fd.y, epsilon = FD_TOL);
        }
    }

    #[test]
    fn erratum_eq_4_2_is_not_the_gradient_of_eq_2_1() {
        // Eq. (4.2) differentiates C/(1 + r): −C·(p − s)/(r·(1 + r)²).
        let s = src(0.0, 0.0, 10.0);
        let p = Point::new(1.0, 0.0);
        let r = 1.0;
        let eq_4_2 = -10.0 * p.x / (r * (1.0 + r) * (1.0 + r));
        let fd = central_difference(|q| s.value(q), &p);
        assert!(
            (eq_4_2 - fd.x).abs() > 0.5,
            "eq. 4.2 {eq_4_2} vs fd {}",
            fd.x
        );
        assert_relative_eq!(s.gradient(&p).x, fd.x, epsilon = FD_TOL);
    }

    #[test]
    fn gradient_points_uphill_and_vanishes_at_peak() {
        let s = src(3.0, 2.0, 10.0);
        let g = s.gradient(&Point::origin());
        assert!(g.x > 0.0 && g.y > 0.0);
        assert_relative_eq!(s.gradient(&Point::new(3.0, 2.0)).norm(), 0.0);
    }

    #[test]
    fn several_sources_take_the_maximum() {
        let f = SourceField::new(vec![src(0.0, 0.0, 10.0), src(10.0, 0.0, 20.0)]);
        let near_first = Point::new(0.5, 0.0);
        let near_second = Point::new(9.0, 0.0);
        assert_eq!(f.dominant(&near_first), Some(0));
        assert_eq!(f.dominant(&near_second), Some(1));
        assert_relative_eq!(f.value(&near_first), f.sources()[0].value(&near_first));
        assert_relative_eq!(f.value(&near_second), 20.0 / 2f64.sqrt());
        let fd = central_difference(|q| f.value(q), &near_second);
        assert_relative_eq!(f.gradient(&near_second).x, fd.x, epsilon = FD_TOL);
    }

    #[test]
    fn empty_field_is_zero() {
        let f = SourceField::default();
        assert_eq!(f.dominant(&Point::origin()), None);
        assert_relative_eq!(f.value(&Point::origin()), 0.0);
        assert_relative_eq!(f.gradient(&Point::origin()).norm(), 0.0);
    }

    #[test]
    fn depletion_lowers_and_clamps_at_zero() {
        let mut s = src(0.0, 0.0, 1.0);
        assert_relative_eq!(s.deplete(0.25).expect("ok"), 0.75);
        assert_relative_eq!(s.deplete(5.0).expect("ok"), 0.0);
        assert_eq!(s.deplete(-1.0), Err(FieldError::BadDepletion(-1.0)));
        assert!(s.deplete(f64::NAN).is_err());
    }

    #[test]
    fn bad_sources_are_rejected() {
        assert!(matches!(
            Source::new(Point::new(f64::NAN, 0.0), 1.0),
            Err(FieldError::NonFinitePosition { .. })
        ));
        assert_eq!(
            Source::new(Point::origin(), -1.0),
            Err(FieldError::BadIntensity(-1.0))
        );
        assert!(Source::new(Point::origin(), f64::INFINITY).is_err());
    }
}
