//! Constructing a local frame from pairwise distances only, thesis §3.1.2.

use super::COLLINEAR_TOL;
use super::error::{GeometryError, check_distance};
use super::global::Anchors3;
use crate::math::Point;

/// Which of the two mirror-image solutions of eq. (3.11) a frame uses for its third point.
///
/// The thesis picks `y₃ > 0` ([`Handedness::PositiveY3`]). If the real third s-element lies
/// clockwise of the ray p₁p₂, every coordinate of that frame is the mirror image (`y → −y`) of
/// a right-handed one; §3.1.2 resolves this by robot exploration and then switches to the
/// negative root ([`Handedness::NegativeY3`], see [`LocalFrame::flipped`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Handedness {
    /// `y₃ = +√(d₁₃² − x₃²)`, the thesis's default.
    PositiveY3,
    /// `y₃ = −√(d₁₃² − x₃²)`, the other handedness.
    NegativeY3,
}

impl Handedness {
    /// The other one.
    #[must_use]
    pub fn flipped(self) -> Self {
        match self {
            Self::PositiveY3 => Self::NegativeY3,
            Self::NegativeY3 => Self::PositiveY3,
        }
    }
}

/// The local frame of three s-elements p₁, p₂, p₃ built from their pairwise distances:
/// p₁ is the origin, p₂ = (d₁₂, 0) defines the x-axis and p₃ = (x₃, ±y₃), eq. (3.10)–(3.11).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalFrame {
    d12: f64,
    x3: f64,
    y3_abs: f64,
    handedness: Handedness,
    anchors: Anchors3,
}

impl LocalFrame {
    /// Builds the frame from `d₁₂`, `d₁₃`, `d₂₃` (m, each > 0) with the thesis's `y₃ > 0`.
    ///
    /// Eq. (3.10): `x₃ = (d₁₂² + d₁₃² − d₂₃²)/(2·d₁₂)`; eq. (3.11): `y₃ = ±√(d₁₃² − x₃²)`.
    ///
    /// Errors: a non-positive distance, a violation of the non-collinearity condition
    /// `d_ij < d_ik + d_jk` of step 1 (for every permutation), a negative discriminant in
    /// eq. (3.11) (possible only through rounding), or a triangle too flat to locate other
    /// points in ([`GeometryError::CollinearAnchors`]).
    pub fn from_distances(d12: f64, d13: f64, d23: f64) -> Result<Self, GeometryError> {
        Self::with_handedness(d12, d13, d23, Handedness::PositiveY3)
    }

    /// As [`Self::from_distances`], choosing the sign of `y₃`.
    pub fn with_handedness(
        d12: f64,
        d13: f64,
        d23: f64,
        handedness: Handedness,
    ) -> Result<Self, GeometryError> {
        check_distance(d12, "d12", false)?;
        check_distance(d13, "d13", false)?;
        check_distance(d23, "d23", false)?;
        if !(d12 < d13 + d23 && d13 < d12 + d23 && d23 < d12 + d13) {
            return Err(GeometryError::TriangleInequality { d12, d13, d23 });
        }
        let x3 = (d12 * d12 + d13 * d13 - d23 * d23) / (2.0 * d12);
        let disc = d13 * d13 - x3 * x3;
        if disc < 0.0 {
            return Err(GeometryError::NegativeDiscriminant(disc));
        }
        let y3_abs = disc.sqrt();
        let longest = d12.max(d13).max(d23);
        // Twice the area is d₁₂·|y₃|; the same flatness bound as Anchors3 uses.
        if d12 * y3_abs <= COLLINEAR_TOL * longest * longest {
            return Err(GeometryError::CollinearAnchors {
                area2: d12 * y3_abs,
                bound: COLLINEAR_TOL * longest * longest,
            });
        }
        let sign = match handedness {
            Handedness::PositiveY3 => 1.0,
            Handedness::NegativeY3 => -1.0,
        };
        let anchors = Anchors3::new(&[
            Point::origin(),
            Point::new(d12, 0.0),
            Point::new(x3, sign * y3_abs),
        ])?;
        Ok(Self {
            d12,
            x3,
            y3_abs,
            handedness,
            anchors,
        })
    }

    /// The frame's handedness.
    #[must_use]
    pub fn handedness(&self) -> Handedness {
        self.handedness
    }

    /// The same three s-elements with the other root of eq. (3.11). Coordinates located in the
    /// flipped frame are the mirror images `(x, −y)` of those in this one.
    #[must_use]
    pub fn flipped(&self) -> Self {
        let sign = match self.handedness {
            Handedness::PositiveY3 => -1.0,
            Handedness::NegativeY3 => 1.0,
        };
        let p = [
            Point::origin(),
            Point::new(self.d12, 0.0),
            Point::new(self.x3, sign * self.y3_abs),
        ];
        Self {
            handedness: self.handedness.flipped(),
            // The flipped triangle has the same area and sides, so it is as well conditioned.
            anchors: Anchors3::new(&p).unwrap_or(self.anchors),
            ..*self
        }
    }

    /// p₁ = (0, 0), p₂ = (d₁₂, 0), p₃ = (x₃, ±y₃), in this local frame (m).
    #[must_use]
    pub fn points(&self) -> [Point; 3] {
        self.anchors.points()
    }

    /// Step 5 of §3.1.2: the position in this frame of a point at distances
    /// `[d₁, d₂, d₃]` (m) from p₁, p₂, p₃, by eq. (3.4)–(3.9).
    pub fn locate(&self, d: [f64; 3]) -> Result<Point, GeometryError> {
        self.anchors.locate(d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::transform_from_two_points;
    use crate::math::{Vector, orientation};
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    const EXACT_TOL: f64 = 1e-9;

    #[test]
    fn three_four_five() {
        let f = LocalFrame::from_distances(4.0, 3.0, 5.0).expect("valid");
        let [p1, p2, p3] = f.points();
        assert_relative_eq!(p1, Point::origin());
        assert_relative_eq!(p2, Point::new(4.0, 0.0));
        assert_relative_eq!(p3, Point::new(0.0, 3.0), epsilon = EXACT_TOL);
    }

    #[test]
    fn equilateral() {
        let f = LocalFrame::from_distances(2.0, 2.0, 2.0).expect("valid");
        assert_relative_eq!(
            f.points()[2],
            Point::new(1.0, 3f64.sqrt()),
            epsilon = EXACT_TOL
        );
    }

    #[test]
    fn flip_mirrors_located_points() {
        let f = LocalFrame::from_distances(4.0, 3.0, 5.0).expect("valid");
        let g = f.flipped();
        assert_eq!(g.handedness(), Handedness::NegativeY3);
        assert_relative_eq!(g.points()[2], Point::new(0.0, -3.0), epsilon = EXACT_TOL);
        // (4, 3) in f is (4, −3) in g: distances 5, 3, 4 from p1, p2, p3 of f.
        let p = f.locate([5.0, 3.0, 4.0]).expect("ok");
        let q = g.locate([5.0, 3.0, 4.0]).expect("ok");
        assert_relative_eq!(p, Point::new(q.x, -q.y), epsilon = EXACT_TOL);
        assert_eq!(g.flipped().handedness(), Handedness::PositiveY3);
    }

    #[test]
    fn collinear_distances() {
        // 1 + 2 = 3: the strict inequality fails.
        assert!(matches!(
            LocalFrame::from_distances(1.0, 2.0, 3.0),
            Err(GeometryError::TriangleInequality { .. })
        ));
        assert!(matches!(
            LocalFrame::from_distances(3.0, 1.0, 2.0),
            Err(GeometryError::TriangleInequality { .. })
        ));
    }

    #[test]
    fn impossible_triangle() {
        assert!(matches!(
            LocalFrame::from_distances(1.0, 1.0, 5.0),
            Err(GeometryError::TriangleInequality { .. })
        ));
    }

    #[test]
    fn zero_and_negative_distances() {
        assert!(matches!(
            LocalFrame::from_distances(0.0, 1.0, 1.0),
            Err(GeometryError::BadDistance { .. })
        ));
        assert!(matches!(
            LocalFrame::from_distances(1.0, -1.0, 1.0),
            Err(GeometryError::BadDistance { .. })
        ));
        assert!(LocalFrame::from_distances(1.0, 1.0, f64::NAN).is_err());
    }

    proptest! {
        /// World → distances → local frame → world: the local coordinates of every point equal
        /// its world coordinates under one rigid motion (plus a mirror when p₃ is clockwise).
        #[test]
        fn frame_round_trip(
            p1x in -20.0..20.0f64, p1y in -20.0..20.0f64, r12 in 0.5..3.0f64, th in 0.0..std::f64::consts::TAU,
            a3 in 0.5..2.6f64, r13 in 0.5..3.0f64, cw in any::<bool>(),
            qx in -3.0..3.0f64, qy in -3.0..3.0f64,
        ) {
            let p1 = Point::new(p1x, p1y);
            let p2 = p1 + Vector::new(r12 * th.cos(), r12 * th.sin());
            let a = if cw { th - a3 } else { th + a3 };
            let p3 = p1 + Vector::new(r13 * a.cos(), r13 * a.sin());
            let q = p1 + Vector::new(qx, qy);
            let d = |a: &Point, b: &Point| (a - b).norm();
            let f = LocalFrame::from_distances(d(&p1, &p2), d(&p1, &p3), d(&p2, &p3));
            prop_assert!(f.is_ok());
            let mut f = f.unwrap_or_else(|_| unreachable!());
            if orientation(&p1, &p2, &p3) < 0.0 {
                f = f.flipped();
            }
            let lq = f.locate([d(&q, &p1), d(&q, &p2), d(&q, &p3)]);
            prop_assert!(lq.is_ok());
            let lq = lq.unwrap_or(Point::origin());
            let [l1, l2, l3] = f.points();
            let t = transform_from_two_points([p1, p2], [l1, l2]);
            prop_assert!(t.is_ok());
            let t = t.unwrap_or_default();
            prop_assert!((t * l3 - p3).norm() < 1e-8, "p3");
            prop_assert!((t * lq - q).norm() < 1e-8, "q: {} vs {}", t * lq, q);
        }
    }
}
