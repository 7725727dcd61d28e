//! Moving between local frames, thesis §3.1.3.

use super::error::{GeometryError, check_finite};
use crate::math::{Point, Pose, Vector};

/// Separations at or below `COINCIDENT_TOL·max(1, |p|)` (m) count as coincident points.
const COINCIDENT_TOL: f64 = 1e-12;

/// The rigid transform `T` with `pᵢ = T·p′ᵢ` from two points known in both frames,
/// thesis eq. (3.12)–(3.23).
///
/// `unprimed` are the two points in the target frame (x, y), `primed` the same two points in
/// the source frame (x′, y′). Eq. (3.21): `θ = atan2(A, B)` with
/// `A = (x′₁ − x′₂)(y₁ − y₂) − (y′₁ − y′₂)(x₁ − x₂)`,
/// `B = (x′₁ − x′₂)(x₁ − x₂) + (y′₁ − y′₂)(y₁ − y₂)`; eq. (3.22)–(3.23):
/// `d_x = x₁ − x′₁cos θ + y′₁sin θ`, `d_y = y₁ − x′₁sin θ − y′₁cos θ`.
///
/// Both frames must have the same handedness (see [`super::Handedness`]); with noisy
/// coordinates the rotation is the least-squares one for the two points and the translation
/// makes point 1 exact, as in the thesis. Errors when the two points coincide in either frame.
pub fn transform_from_two_points(
    unprimed: [Point; 2],
    primed: [Point; 2],
) -> Result<Pose, GeometryError> {
    for p in unprimed.iter().chain(primed.iter()) {
        check_finite(p.x, "point x")?;
        check_finite(p.y, "point y")?;
    }
    let d = unprimed[0] - unprimed[1];
    let dp = primed[0] - primed[1];
    for (sep, p) in [(d.norm(), unprimed[0]), (dp.norm(), primed[0])] {
        if sep <= COINCIDENT_TOL * p.coords.norm().max(1.0) {
            return Err(GeometryError::CoincidentPoints { separation: sep });
        }
    }
    let a = dp.x * d.y - dp.y * d.x;
    let b = dp.x * d.x + dp.y * d.y;
    let theta = a.atan2(b);
    let (s, c) = theta.sin_cos();
    let (x1, y1) = (unprimed[0].x, unprimed[0].y);
    let (xp, yp) = (primed[0].x, primed[0].y);
    let dx = x1 - xp * c + yp * s;
    let dy = y1 - xp * s - yp * c;
    Ok(Pose::new(Vector::new(dx, dy), theta))
}

/// Composes a chain of frame transforms: with `chain[k]` mapping frame `k + 1` into frame `k`,
/// the result maps the last frame into frame 0 (`chain[0]·chain[1]·…`). An empty chain is the
/// identity.
#[must_use]
pub fn compose_chain<'a>(chain: impl IntoIterator<Item = &'a Pose>) -> Pose {
    chain.into_iter().fold(Pose::identity(), |acc, t| acc * t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    const EXACT_TOL: f64 = 1e-9;

    #[test]
    fn pure_translation() {
        let t = transform_from_two_points(
            [Point::new(1.0, 2.0), Point::new(2.0, 2.0)],
            [Point::new(0.0, 0.0), Point::new(1.0, 0.0)],
        )
        .expect("ok");
        assert_relative_eq!(t.rotation.angle(), 0.0, epsilon = EXACT_TOL);
        assert_relative_eq!(
            t.translation.vector,
            Vector::new(1.0, 2.0),
            epsilon = EXACT_TOL
        );
    }

    #[test]
    fn quarter_turn() {
        // The primed x-axis is the unprimed y-axis: θ = π/2.
        let t = transform_from_two_points(
            [Point::new(0.0, 0.0), Point::new(0.0, 1.0)],
            [Point::new(0.0, 0.0), Point::new(1.0, 0.0)],
        )
        .expect("ok");
        assert_relative_eq!(
            t.rotation.angle(),
            std::f64::consts::FRAC_PI_2,
            epsilon = EXACT_TOL
        );
        assert_relative_eq!(
            t * Point::new(2.0, 0.0),
            Point::new(0.0, 2.0),
            epsilon = EXACT_TOL
        );
    }

    #[test]
    fn half_turn_with_offset() {
        let t = transform_from_two_points(
            [Point::new(5.0, 5.0), Point::new(4.0, 5.0)],
            [Point::new(0.0, 0.0), Point::new(1.0, 0.0)],
        )
        .expect("ok");
        assert_relative_eq!(
            t.rotation.angle().abs(),
            std::f64::consts::PI,
            epsilon = EXACT_TOL
        );
        assert_relative_eq!(
            t * Point::new(0.0, 1.0),
            Point::new(5.0, 4.0),
            epsilon = EXACT_TOL
        );
    }

    #[test]
    fn coincident_points() {
        let p = Point::new(1.0, 1.0);
        assert!(matches!(
            transform_from_two_points([p, p], [Point::origin(), Point::new(1.0, 0.0)]),
            Err(GeometryError::CoincidentPoints { .. })
        ));
        assert!(matches!(
            transform_from_two_points([Point::origin(), Point::new(1.0, 0.0)], [p, p]),
            Err(GeometryError::CoincidentPoints { .. })
        ));
    }

    #[test]
    fn empty_chain_is_identity() {
        assert_relative_eq!(
            compose_chain(&[]) * Point::new(3.0, 4.0),
            Point::new(3.0, 4.0)
        );
    }

    fn pose(x: f64, y: f64, th: f64) -> Pose {
        Pose::new(Vector::new(x, y), th)
    }

    proptest! {
        /// Recover a random rigid motion from two of its point pairs, and map a third point.
        #[test]
        fn recovers_random_motion(
            x in -100.0..100.0f64, y in -100.0..100.0f64, th in -3.1..3.1f64,
            ax in -10.0..10.0f64, ay in -10.0..10.0f64, bx in -10.0..10.0f64, by in -10.0..10.0f64,
            cx in -10.0..10.0f64, cy in -10.0..10.0f64,
        ) {
            let a = Point::new(ax, ay);
            let b = Point::new(bx, by);
            prop_assume!((a - b).norm() > 1e-3);
            let truth = pose(x, y, th);
            let t = transform_from_two_points([truth * a, truth * b], [a, b]);
            prop_assert!(t.is_ok());
            let t = t.unwrap_or_default();
            let c = Point::new(cx, cy);
            prop_assert!((t * c - truth * c).norm() < 1e-7 * (1.0 + 10.0 / (a - b).norm()));
        }

        /// Chaining the transforms of a chain of frames equals mapping through each in turn,
        /// and the inverse chain brings points back (frame round trip).
        #[test]
        fn chain_round_trip(
            p in proptest::collection::vec((-5.0..5.0f64, -5.0..5.0f64, -3.1..3.1f64), 1..6),
            qx in -5.0..5.0f64, qy in -5.0..5.0f64,
        ) {
            let chain: Vec<Pose> = p.iter().map(|&(x, y, th)| pose(x, y, th)).collect();
            let q = Point::new(qx, qy);
            let stepwise = chain.iter().rev().fold(q, |acc, t| t * acc);
            let composed = compose_chain(&chain);
            prop_assert!((composed * q - stepwise).norm() < 1e-9);
            prop_assert!((composed.inverse() * (composed * q) - q).norm() < 1e-9);
        }
    }
}
