//! Global frame calculation by trilateration from three anchors, thesis §3.1.1.

use super::COLLINEAR_TOL;
use super::error::{GeometryError, check_distance, check_finite};
use crate::math::{Point, Vector};

/// Three non-collinear anchors, checked once so that many points can be located against them.
///
/// The anchors are stored relative to the first one: shifting the origin to anchor 1 before
/// forming `C₁`, `C₂` of eq. (3.4)–(3.5) avoids the cancellation of `x₁² − x₂²`-type terms
/// when the anchors are far from the frame origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Anchors3 {
    origin: Point,
    u: Vector,
    v: Vector,
    u2: f64,
    v2: f64,
    inv_det: f64,
}

impl Anchors3 {
    /// Checks that `anchors` (any frame, m) are finite and not collinear
    /// (twice their area > [`COLLINEAR_TOL`]·L²).
    pub fn new(anchors: &[Point; 3]) -> Result<Self, GeometryError> {
        for a in anchors {
            check_finite(a.x, "anchor x")?;
            check_finite(a.y, "anchor y")?;
        }
        let origin = anchors[0];
        let u = anchors[1] - origin;
        let v = anchors[2] - origin;
        // det = x₂y₃ − x₃y₂ in the shifted frame: the denominator of eq. (3.8)–(3.9).
        let det = u.x * v.y - u.y * v.x;
        let (u2, v2) = (u.norm_squared(), v.norm_squared());
        let longest2 = u2.max(v2).max((u - v).norm_squared());
        let bound = COLLINEAR_TOL * longest2;
        if det.abs() <= bound {
            return Err(GeometryError::CollinearAnchors { area2: det, bound });
        }
        Ok(Self {
            origin,
            u,
            v,
            u2,
            v2,
            inv_det: 1.0 / det,
        })
    }

    /// The anchors, in the frame they were given in.
    #[must_use]
    pub fn points(&self) -> [Point; 3] {
        [self.origin, self.origin + self.u, self.origin + self.v]
    }

    /// Locates the point at distances `d = [d₁, d₂, d₃]` (m, each ≥ 0) from the anchors,
    /// eq. (3.9) and (3.8):
    ///
    /// `xᵢ = ((y₃ − y₁)C₁ + (y₁ − y₂)C₂)/D`, `yᵢ = ((x₁ − x₃)C₁ + (x₂ − x₁)C₂)/D`,
    /// `D = y₁(x₃ − x₂) + y₂(x₁ − x₃) + y₃(x₂ − x₁)`,
    /// `C₁ = ½(d₁² − d₂² − x₁² + x₂² − y₁² + y₂²)`, `C₂ = ½(d₁² − d₃² − x₁² + x₃² − y₁² + y₃²)`.
    ///
    /// With inconsistent (noisy) distances this is the point where the two radical lines of
    /// eq. (3.4)–(3.5) cross; it is exact for consistent distances.
    pub fn locate(&self, d: [f64; 3]) -> Result<Point, GeometryError> {
        check_distance(d[0], "d1", true)?;
        check_distance(d[1], "d2", true)?;
        check_distance(d[2], "d3", true)?;
        Ok(self.locate_unchecked(d))
    }

    /// [`Self::locate`] without the distance checks: garbage in, garbage out, but no panic.
    #[inline]
    #[must_use]
    pub fn locate_unchecked(&self, d: [f64; 3]) -> Point {
        let d1 = d[0] * d[0];
        let c1 = 0.5 * (d1 - d[1] * d[1] + self.u2);
        let c2 = 0.5 * (d1 - d[2] * d[2] + self.v2);
        let x = (self.v.y * c1 - self.u.y * c2) * self.inv_det;
        let y = (self.u.x * c2 - self.v.x * c1) * self.inv_det;
        Point::new(self.origin.x + x, self.origin.y + y)
    }
}

/// Closed-form trilateration from exactly three anchors, thesis eq. (3.4)–(3.9).
///
/// `anchors` are in any frame (the result is in the same frame); `d` are the distances (m,
/// each ≥ 0) from the unknown point to each anchor. Errors on collinear anchors
/// ([`GeometryError::CollinearAnchors`]) and on negative or non-finite input.
pub fn trilaterate_three(anchors: &[Point; 3], d: [f64; 3]) -> Result<Point, GeometryError> {
    Anchors3::new(anchors)?.locate(d)
}

/// Trilaterates a batch: point `i` from its own three `anchors[i]` and distances `d[i]`,
/// eq. (3.4)–(3.9), written to `out[i]` (all slices of one length).
///
/// The loop is branch-free over the batch (every check is folded into one flag) so that it
/// vectorises; when the flag trips, the batch is scanned again to report the first bad point
/// as `(index, error)`, with exactly the error [`trilaterate_three`] gives for it. `out` is
/// then partly written.
pub fn trilaterate_batch(
    anchors: &[[Point; 3]],
    d: &[[f64; 3]],
    out: &mut [Point],
) -> Result<(), (usize, GeometryError)> {
    let n = anchors.len();
    if d.len() != n || out.len() != n {
        let e = GeometryError::LengthMismatch {
            what: "anchors, distances and output",
            a: n,
            b: if d.len() != n { d.len() } else { out.len() },
        };
        return Err((0, e));
    }
    let mut ok = true;
    for ((a, di), o) in anchors.iter().zip(d).zip(out.iter_mut()) {
        let (ux, uy) = (a[1].x - a[0].x, a[1].y - a[0].y);
        let (vx, vy) = (a[2].x - a[0].x, a[2].y - a[0].y);
        let det = ux * vy - uy * vx;
        let (u2, v2) = (ux * ux + uy * uy, vx * vx + vy * vy);
        let (wx, wy) = (ux - vx, uy - vy);
        let longest2 = u2.max(v2).max(wx * wx + wy * wy);
        let d1 = di[0] * di[0];
        let c1 = 0.5 * (d1 - di[1] * di[1] + u2);
        let c2 = 0.5 * (d1 - di[2] * di[2] + v2);
        let inv = 1.0 / det;
        let x = (vy * c1 - uy * c2) * inv;
        let y = (ux * c2 - vx * c1) * inv;
        *o = Point::new(a[0].x + x, a[0].y + y);
        // Non-finite inputs make x or y non-finite (or det NaN); negative distances are
        // caught by the sign test. `&` (not `&&`) keeps the loop branch-free.
        ok &= (det.abs() > COLLINEAR_TOL * longest2)
            & (x + y).is_finite()
            & (di[0] >= 0.0)
            & (di[1] >= 0.0)
            & (di[2] >= 0.0);
    }
    if ok {
        return Ok(());
    }
    for (i, (a, di)) in anchors.iter().zip(d).enumerate() {
        trilaterate_three(a, *di).map_err(|e| (i, e))?;
    }
    // The fast loop flagged a point the careful path accepts (an overflow in x + y): report
    // it as non-finite rather than return silently wrong output.
    let i = out
        .iter()
        .position(|p| !(p.x + p.y).is_finite())
        .unwrap_or(0);
    Err((
        i,
        GeometryError::NonFinite {
            what: "trilaterated point",
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    /// Exact data: the only error is rounding, relative to the scale of the triangle.
    const EXACT_TOL: f64 = 1e-9;

    fn dist(a: &Point, b: &Point) -> f64 {
        (a - b).norm()
    }

    #[test]
    fn unit_triangle() {
        let a = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(0.0, 1.0),
        ];
        let p = Point::new(0.3, 0.4);
        let d = a.map(|q| dist(&q, &p));
        let got = trilaterate_three(&a, d).expect("non-collinear");
        assert_relative_eq!(got, p, epsilon = EXACT_TOL);
    }

    #[test]
    fn far_from_origin() {
        // Shifting by anchor 1 keeps full accuracy 10 km from the frame origin.
        let o = Vector::new(1e4, -2e4);
        let a = [
            Point::new(0.0, 0.0) + o,
            Point::new(2.0, 0.5) + o,
            Point::new(0.5, 1.5) + o,
        ];
        let p = Point::new(1.0, 1.0) + o;
        let got = trilaterate_three(&a, a.map(|q| dist(&q, &p))).expect("ok");
        assert_relative_eq!(got, p, epsilon = 1e-8);
    }

    #[test]
    fn point_on_an_anchor() {
        let a = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(0.0, 1.0),
        ];
        let got = trilaterate_three(&a, [0.0, 1.0, 1.0]).expect("ok");
        assert_relative_eq!(got, a[0], epsilon = EXACT_TOL);
    }

    #[test]
    fn collinear_anchors() {
        let a = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 1.0),
            Point::new(2.0, 2.0),
        ];
        assert!(matches!(
            trilaterate_three(&a, [1.0, 1.0, 1.0]),
            Err(GeometryError::CollinearAnchors { .. })
        ));
    }

    #[test]
    fn coincident_anchors() {
        let a = [
            Point::new(1.0, 1.0),
            Point::new(1.0, 1.0),
            Point::new(0.0, 2.0),
        ];
        assert!(matches!(
            Anchors3::new(&a),
            Err(GeometryError::CollinearAnchors { .. })
        ));
    }

    #[test]
    fn negative_and_nan_distances() {
        let a = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(0.0, 1.0),
        ];
        assert!(matches!(
            trilaterate_three(&a, [-1.0, 1.0, 1.0]),
            Err(GeometryError::BadDistance { .. })
        ));
        assert!(matches!(
            trilaterate_three(&a, [1.0, f64::NAN, 1.0]),
            Err(GeometryError::NonFinite { .. })
        ));
        let bad = [Point::new(f64::INFINITY, 0.0), a[1], a[2]];
        assert!(matches!(
            Anchors3::new(&bad),
            Err(GeometryError::NonFinite { .. })
        ));
    }

    #[test]
    fn batch_matches_single_and_reports_first_bad_point() {
        let good = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(0.0, 1.0),
        ];
        let flat = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 1.0),
            Point::new(2.0, 2.0),
        ];
        let p = Point::new(0.2, 0.7);
        let d = good.map(|q| dist(&q, &p));
        let mut out = vec![Point::origin(); 3];
        trilaterate_batch(&[good, good, good], &[d, d, d], &mut out).expect("ok");
        for q in &out {
            assert_relative_eq!(*q, p, epsilon = EXACT_TOL);
        }
        let r = trilaterate_batch(&[good, flat, good], &[d, d, d], &mut out);
        assert!(
            matches!(r, Err((1, GeometryError::CollinearAnchors { .. }))),
            "{r:?}"
        );
        let r = trilaterate_batch(&[good, good, good], &[d, d, [1.0, -1.0, 1.0]], &mut out);
        assert!(
            matches!(r, Err((2, GeometryError::BadDistance { .. }))),
            "{r:?}"
        );
        let r = trilaterate_batch(&[good, good, good], &[d, [f64::NAN, 1.0, 1.0], d], &mut out);
        assert!(
            matches!(r, Err((1, GeometryError::NonFinite { .. }))),
            "{r:?}"
        );
        let r = trilaterate_batch(&[good], &[d, d], &mut out);
        assert!(
            matches!(r, Err((0, GeometryError::LengthMismatch { .. }))),
            "{r:?}"
        );
    }

    proptest! {
        /// Random non-collinear triples locate random points exactly (eq. 3.8–3.9).
        #[test]
        fn random_triples_trilaterate_exactly(
            ax in -50.0..50.0f64, ay in -50.0..50.0f64,
            r in 0.5..10.0f64, t1 in 0.0..std::f64::consts::TAU, t2 in 0.6..2.5f64,
            r2 in 0.5..10.0f64,
            px in -20.0..20.0f64, py in -20.0..20.0f64,
        ) {
            // Anchors on rays from anchor 1 separated by angles in [0.6, 2.5] rad: never collinear.
            let a1 = Point::new(ax, ay);
            let a2 = a1 + Vector::new(r * t1.cos(), r * t1.sin());
            let a3 = a1 + Vector::new(r2 * (t1 + t2).cos(), r2 * (t1 + t2).sin());
            let anchors = [a1, a2, a3];
            let p = a1 + Vector::new(px, py);
            let got = trilaterate_three(&anchors, anchors.map(|q| dist(&q, &p)));
            prop_assert!(got.is_ok());
            let got = got.unwrap_or(Point::origin());
            let scale = 1.0 + (p - a1).norm() + r.max(r2);
            prop_assert!((got - p).norm() <= 1e-8 * scale * scale, "{got} vs {p}");
        }
    }
}
