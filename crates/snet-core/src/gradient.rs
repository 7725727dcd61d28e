//! The gradient an origin gives a robot (thesis §2.2, `X1000100`; §4.1: "with the S-Nets, the
//! robot will obtain the gradient information from the scattered s-elements").
//!
//! The thesis does not say how an origin computes it. snet fits a plane to the readings of the
//! s-clique's located members around the robot's position `q` (local frame): weighted linear
//! least squares,
//!
//! `min over (a, g) of Σᵢ wᵢ (a + g·(pᵢ − q) − vᵢ)²`,  `wᵢ = exp(−|pᵢ − q|² / h²)`,
//!
//! solved on positions and values centred at their weighted means (the slope is then the
//! weighted covariance system, 2 × 2). For a field that is linear over the samples the fit is
//! exact at any `h`; for eq. (2.1) it is the slope of the field smoothed over about `h` around
//! `q`.

use crate::math::{Point, Vector};
use nalgebra::Matrix2;
use thiserror::Error;

/// Why no gradient could be fitted.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum GradientError {
    /// A plane needs three samples.
    #[error("{0} samples; a gradient needs at least 3")]
    TooFewSamples(usize),
    /// The bandwidth `h` is not a positive finite number.
    #[error("bandwidth h = {0} must be positive and finite")]
    Bandwidth(f64),
    /// The weighted samples lie (nearly) on one line, or a value is not finite.
    #[error("the samples do not span the plane around the query point")]
    Degenerate,
}

/// The fitted gradient at `q` (value units per metre, in the samples' frame) from `samples`
/// `(position, value)`, weights `exp(−d²/h²)` (module docs).
pub fn local_gradient(samples: &[(Point, f64)], q: Point, h: f64) -> Result<Vector, GradientError> {
    if samples.len() < 3 {
        return Err(GradientError::TooFewSamples(samples.len()));
    }
    if !(h.is_finite() && h > 0.0) {
        return Err(GradientError::Bandwidth(h));
    }
    // Relative weights (scaled so the nearest sample weighs 1: no underflow far from q).
    let nearest = samples
        .iter()
        .map(|(p, _)| (p - q).norm_squared())
        .fold(f64::INFINITY, f64::min);
    let w: Vec<f64> = samples
        .iter()
        .map(|(p, _)| (-((p - q).norm_squared() - nearest) / (h * h)).exp())
        .collect();
    let total: f64 = w.iter().sum();
    if !(total.is_finite() && total > 0.0) {
        return Err(GradientError::Degenerate);
    }
    // Centred on the weighted means, the intercept drops out and the slope solves the 2 × 2
    // weighted covariance system (far better conditioned than the 3 × 3 normal equations).
    let mut mean = Vector::zeros();
    let mut vbar = 0.0;
    for ((p, v), wi) in samples.iter().zip(&w) {
        mean += *wi * (p - q);
        vbar += wi * v;
    }
    mean /= total;
    vbar /= total;
    let mut c = Matrix2::zeros();
    let mut rhs = Vector::zeros();
    for ((p, v), wi) in samples.iter().zip(&w) {
        let d = (p - q) - mean;
        c += *wi * d * d.transpose();
        rhs += *wi * (v - vbar) * d;
    }
    let trace = c.trace();
    let det = c.determinant();
    if !(det.is_finite() && trace > 0.0 && det > 1e-12 * trace * trace) {
        return Err(GradientError::Degenerate);
    }
    let g = c.lu().solve(&rhs).ok_or(GradientError::Degenerate)?;
    if !(g.x.is_finite() && g.y.is_finite()) {
        return Err(GradientError::Degenerate);
    }
    Ok(g)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::Source;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    fn ring(n: usize, r: f64, c: Point) -> Vec<Point> {
        (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64 + 0.3;
                Point::new(c.x + r * a.cos(), c.y + r * (1.7 * a).sin())
            })
            .collect()
    }

    #[test]
    fn errors_are_named() {
        let p = Point::origin();
        assert_eq!(
            local_gradient(&[(p, 1.0); 2], p, 1.0),
            Err(GradientError::TooFewSamples(2))
        );
        let three = [
            (p, 1.0),
            (Point::new(1.0, 0.0), 2.0),
            (Point::new(0.0, 1.0), 3.0),
        ];
        assert_eq!(
            local_gradient(&three, p, 0.0),
            Err(GradientError::Bandwidth(0.0))
        );
        let line: Vec<(Point, f64)> = (0..5)
            .map(|i| (Point::new(f64::from(i), 2.0 * f64::from(i)), 1.0))
            .collect();
        assert_eq!(
            local_gradient(&line, p, 1.0),
            Err(GradientError::Degenerate)
        );
        let mut nan = three;
        nan[1].1 = f64::NAN;
        assert_eq!(local_gradient(&nan, p, 1.0), Err(GradientError::Degenerate));
    }

    /// On eq. (2.1) with members 0.4 m around q and h = 0.5 m the fit is within 6 % (in
    /// direction within 0.05 rad) of the exact gradient 2 m from the source.
    #[test]
    fn follows_the_source_field() {
        let s = Source::new(Point::new(3.0, 2.0), 100.0).expect("source");
        let q = Point::new(1.0, 1.0);
        let samples: Vec<(Point, f64)> = ring(12, 0.4, q)
            .into_iter()
            .map(|p| (p, s.value(&p)))
            .collect();
        let g = local_gradient(&samples, q, 0.5).expect("fit");
        let exact = s.gradient(&q);
        assert!((g - exact).norm() < 0.06 * exact.norm(), "{g} vs {exact}");
        assert!(g.angle(&exact) < 0.05);
    }

    proptest! {
        /// A linear field is fitted exactly (to 1e-6 relative) anywhere around the samples and
        /// for any h from half to five times the ring radius.
        #[test]
        fn linear_fields_exactly(
            a in -50.0..50.0f64, gx in -20.0..20.0f64, gy in -20.0..20.0f64,
            qx in -1.5..1.5f64, qy in -1.5..1.5f64, h in 0.5..5.0f64,
        ) {
            let q = Point::new(qx, qy);
            let samples: Vec<(Point, f64)> = ring(9, 1.0, Point::new(0.2, -0.1))
                .into_iter()
                .map(|p| (p, a + gx * p.x + gy * p.y))
                .collect();
            let g = local_gradient(&samples, q, h).expect("fit");
            assert_relative_eq!(g.x, gx, epsilon = 1e-6 * (1.0 + gx.abs()));
            assert_relative_eq!(g.y, gy, epsilon = 1e-6 * (1.0 + gy.abs()));
        }
    }
}
