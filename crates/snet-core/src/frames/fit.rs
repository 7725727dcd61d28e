//! The least-squares rigid transform from n ≥ 2 point pairs, and the handedness that fits
//! them best (§3.1.3 generalised; §3.1.2's handedness test).
//!
//! Eq. (3.21) takes the angle from two pairs; with more pairs measured along a robot's path
//! the least-squares angle about the two centroids is `θ = atan2(Σ(x′ᵢy″ᵢ − y′ᵢx″ᵢ),
//! Σ(x′ᵢx″ᵢ + y′ᵢy″ᵢ))`, with `p′ᵢ`, `p″ᵢ` the pairs relative to their centroids (the 2D
//! Procrustes solution), and the translation maps the source centroid onto the target one.
//! With two pairs this is eq. (3.21) exactly (the translation then makes the midpoint, not
//! point 1, exact).

use super::error::{GeometryError, check_finite};
use crate::math::{Point, Pose, Vector};

/// A rigid fit `pᵢ ≈ T·m(p′ᵢ)`, where `m` mirrors `y` when `mirrored`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidFit {
    /// The transform from the (possibly mirrored) source frame into the target frame.
    pub pose: Pose,
    /// Whether the source coordinates are mirrored (`y → −y`) before `pose`.
    pub mirrored: bool,
    /// Root-mean-square residual of the pairs, m.
    pub rms: f64,
}

impl RigidFit {
    /// Maps a source-frame point into the target frame.
    #[must_use]
    pub fn map(&self, p: Point) -> Point {
        self.pose * mirror_if(p, self.mirrored)
    }

    /// Maps a target-frame point back into the source frame (the inverse of [`Self::map`]).
    #[must_use]
    pub fn unmap(&self, p: Point) -> Point {
        mirror_if(self.pose.inverse() * p, self.mirrored)
    }
}

fn mirror_if(p: Point, mirrored: bool) -> Point {
    if mirrored { Point::new(p.x, -p.y) } else { p }
}

/// The least-squares rigid transform `T` with `unprimed[i] ≈ T·m(primed[i])`, `m` mirroring
/// `y` when `mirrored` (a known handedness), and its RMS residual. Errors when the slices
/// differ in length, hold fewer than two pairs or a non-finite coordinate, or when the primed
/// points all coincide.
pub fn fit_rigid(
    unprimed: &[Point],
    primed: &[Point],
    mirrored: bool,
) -> Result<RigidFit, GeometryError> {
    fit(unprimed, primed, mirrored)
}

/// [`fit_rigid`] for the source frame as given and mirrored; the fit with the smaller residual
/// decides the handedness (§3.1.2: the third point tells the two frames apart). The second
/// value is the other handedness's fit. Collinear source points fit both equally: callers
/// decide how far off a line their points must be ([`spread`]).
pub fn fit_either(
    unprimed: &[Point],
    primed: &[Point],
) -> Result<(RigidFit, RigidFit), GeometryError> {
    let plain = fit(unprimed, primed, false)?;
    let mirrored = fit(unprimed, primed, true)?;
    Ok(if plain.rms <= mirrored.rms {
        (plain, mirrored)
    } else {
        (mirrored, plain)
    })
}

/// How far a set of points is from a line: the root of the smaller eigenvalue of their
/// covariance (the RMS distance to their best-fit line), m. 0 for fewer than three points.
#[must_use]
pub fn spread(points: &[Point]) -> f64 {
    if points.len() < 3 {
        return 0.0;
    }
    let n = points.len() as f64;
    let c = points.iter().fold(Vector::zeros(), |a, p| a + p.coords) / n;
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for p in points {
        let d = p.coords - c;
        sxx += d.x * d.x;
        syy += d.y * d.y;
        sxy += d.x * d.y;
    }
    let (sxx, syy, sxy) = (sxx / n, syy / n, sxy / n);
    let half_trace = 0.5 * (sxx + syy);
    let root = (0.25 * (sxx - syy).powi(2) + sxy * sxy).sqrt();
    (half_trace - root).max(0.0).sqrt()
}

fn fit(unprimed: &[Point], primed: &[Point], mirrored: bool) -> Result<RigidFit, GeometryError> {
    if unprimed.len() != primed.len() {
        return Err(GeometryError::LengthMismatch {
            what: "fit_rigid points",
            a: unprimed.len(),
            b: primed.len(),
        });
    }
    if primed.len() < 2 {
        return Err(GeometryError::TooFewAnchors {
            got: primed.len(),
            need: 2,
        });
    }
    for p in unprimed.iter().chain(primed) {
        check_finite(p.x, "point x")?;
        check_finite(p.y, "point y")?;
    }
    let n = primed.len() as f64;
    let src: Vec<Point> = primed.iter().map(|p| mirror_if(*p, mirrored)).collect();
    let cs = src.iter().fold(Vector::zeros(), |a, p| a + p.coords) / n;
    let ct = unprimed.iter().fold(Vector::zeros(), |a, p| a + p.coords) / n;
    let (mut a, mut b, mut extent) = (0.0, 0.0, 0.0f64);
    for (p, q) in src.iter().zip(unprimed) {
        let (s, t) = (p.coords - cs, q.coords - ct);
        a += s.x * t.y - s.y * t.x;
        b += s.x * t.x + s.y * t.y;
        extent = extent.max(s.norm());
    }
    if extent <= 1e-12 * cs.norm().max(1.0) {
        return Err(GeometryError::CoincidentPoints { separation: extent });
    }
    let theta = a.atan2(b);
    let rotation = nalgebra::Rotation2::new(theta);
    let pose = Pose::new(ct - rotation * cs, theta);
    let sq: f64 = src
        .iter()
        .zip(unprimed)
        .map(|(p, q)| (pose * p - q).norm_squared())
        .sum();
    Ok(RigidFit {
        pose,
        mirrored,
        rms: (sq / n).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    const EXACT_TOL: f64 = 1e-9;

    #[test]
    fn two_pairs_give_eq_3_21s_angle() {
        let a = [Point::new(5.0, 5.0), Point::new(4.0, 5.0)];
        let b = [Point::new(0.0, 0.0), Point::new(1.0, 0.0)];
        let f = fit_rigid(&a, &b, false).expect("fit");
        let t = super::super::transform_from_two_points(a, b).expect("two points");
        // The same rotation (angles ±π compare as directions).
        let (u, v) = (f.pose.rotation * Vector::x(), t.rotation * Vector::x());
        assert_relative_eq!(u, v, epsilon = 1e-12);
        assert_relative_eq!(f.rms, 0.0, epsilon = EXACT_TOL);
        assert_relative_eq!(
            f.map(Point::new(0.0, 1.0)),
            Point::new(5.0, 4.0),
            epsilon = 1e-12
        );
    }

    #[test]
    fn degenerate_input_is_an_error() {
        let p = Point::new(1.0, 2.0);
        assert!(matches!(
            fit_rigid(&[p], &[p], false),
            Err(GeometryError::TooFewAnchors { got: 1, need: 2 })
        ));
        assert!(matches!(
            fit_rigid(&[p, p], &[p], false),
            Err(GeometryError::LengthMismatch { .. })
        ));
        assert!(matches!(
            fit_rigid(&[p, Point::origin()], &[p, p], true),
            Err(GeometryError::CoincidentPoints { .. })
        ));
        assert!(matches!(
            fit_rigid(
                &[p, Point::new(f64::NAN, 0.0)],
                &[p, Point::origin()],
                false
            ),
            Err(GeometryError::NonFinite { .. })
        ));
    }

    /// The spread of points on a line is 0; of the corners of a square of side 2 it is 1
    /// (covariance eigenvalues 1 and 1).
    #[test]
    fn spread_is_the_distance_from_the_best_line() {
        let line: Vec<Point> = (0..5)
            .map(|k| Point::new(f64::from(k), 2.0 * f64::from(k) + 1.0))
            .collect();
        assert_relative_eq!(spread(&line), 0.0, epsilon = 1e-7);
        let square = [
            Point::new(1.0, 1.0),
            Point::new(-1.0, 1.0),
            Point::new(-1.0, -1.0),
            Point::new(1.0, -1.0),
        ];
        assert_relative_eq!(spread(&square), 1.0, epsilon = 1e-12);
        assert_eq!(spread(&square[..2]), 0.0);
    }

    proptest! {
        /// A random rigid motion, applied to a mirrored or plain random non-collinear set, is
        /// recovered exactly with the right handedness, and the other handedness leaves a
        /// residual.
        #[test]
        fn recovers_motion_and_handedness(
            x in -50.0..50.0f64, y in -50.0..50.0f64, th in -3.1..3.1f64, mirrored: bool,
            pts in proptest::collection::vec((-5.0..5.0f64, -5.0..5.0f64), 3..9),
        ) {
            let primed: Vec<Point> = pts.iter().map(|&(a, b)| Point::new(a, b)).collect();
            prop_assume!(spread(&primed) > 0.1);
            let truth = RigidFit { pose: Pose::new(Vector::new(x, y), th), mirrored, rms: 0.0 };
            let unprimed: Vec<Point> = primed.iter().map(|p| truth.map(*p)).collect();
            let (best, other) = fit_either(&unprimed, &primed).expect("fit");
            prop_assert_eq!(best.mirrored, mirrored);
            prop_assert!(best.rms < 1e-9);
            prop_assert!(other.rms > 1e-3);
            for p in &primed {
                prop_assert!((best.map(*p) - truth.map(*p)).norm() < 1e-8);
                prop_assert!((best.unmap(best.map(*p)) - p).norm() < 1e-8);
            }
        }
    }
}
