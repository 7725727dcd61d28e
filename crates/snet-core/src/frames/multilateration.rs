//! Least-squares multilateration from n ≥ 3 noisy distances.
//!
//! The thesis locates points from exactly three s-elements (eq. 3.4–3.9). Real s-elements
//! often hear more; [`multilaterate`] uses all of them. It minimises the sum of squared range
//! residuals `Σ wᵢ(|p − aᵢ| − dᵢ)²` by Gauss–Newton with step halving, started from the
//! linear least-squares solution of the radical-line equations (eq. 3.4–3.5 written for every
//! anchor against anchor 1). With Gaussian range noise of known σᵢ and weights `wᵢ = 1/σᵢ²`
//! this is the maximum-likelihood estimate; its covariance approaches the Cramér–Rao bound
//! `(Σ uᵢuᵢᵀ/σᵢ²)⁻¹` (`uᵢ` the unit vector from anchor i to the point; see Kay,
//! *Fundamentals of Statistical Signal Processing: Estimation Theory*, 1993, ch. 3), which
//! [`cramer_rao_rms`] evaluates.

use super::error::{GeometryError, check_distance, check_finite};
use crate::math::{Point, Vector};
use nalgebra::Matrix2;

/// Singular normal equations: `det M ≤ SINGULAR_TOL·(tr M)²`. For three anchors this is the
/// square of the [`super::COLLINEAR_TOL`] area bound.
const SINGULAR_TOL: f64 = 1e-20;
/// Gauss–Newton stops when a step is shorter than this times the anchor spread (m).
const STEP_TOL: f64 = 1e-13;
/// At most this many Gauss–Newton iterations.
const MAX_ITER: usize = 50;

/// A least-squares position fix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fix {
    /// The estimated position, in the anchors' frame (m).
    pub position: Point,
    /// Root mean square of the range residuals `|p − aᵢ| − dᵢ` at the fix (m, unweighted).
    pub residual_rms: f64,
    /// Covariance estimate of the position (m²): `(JᵀWJ)⁻¹` when weights `1/σᵢ²` were given
    /// ([`multilaterate_weighted`]), `σ̂²(JᵀJ)⁻¹` with `σ̂² = SSR/(n − 2)` otherwise.
    pub covariance: Matrix2<f64>,
    /// Gauss–Newton iterations used.
    pub iterations: usize,
}

/// Least-squares fix from `anchors` (any frame, m) and the measured distances `d` (m, ≥ 0) to
/// them, all weighted equally. Needs n ≥ 3 anchors, not all on one line.
pub fn multilaterate(anchors: &[Point], d: &[f64]) -> Result<Fix, GeometryError> {
    solve(anchors, d, None)
}

/// As [`multilaterate`], with a range standard deviation `sigma[i] > 0` (m) per anchor:
/// weights `1/σᵢ²`, the maximum-likelihood fix under Gaussian range noise.
pub fn multilaterate_weighted(
    anchors: &[Point],
    d: &[f64],
    sigma: &[f64],
) -> Result<Fix, GeometryError> {
    if sigma.len() != anchors.len() {
        return Err(GeometryError::LengthMismatch {
            what: "anchors and sigma",
            a: anchors.len(),
            b: sigma.len(),
        });
    }
    let mut w = Vec::with_capacity(sigma.len());
    for &s in sigma {
        check_distance(s, "sigma", false)?;
        w.push(1.0 / (s * s));
    }
    solve(anchors, d, Some(&w))
}

/// The Cramér–Rao bound on the RMS position error, `√tr((Σ uᵢuᵢᵀ)⁻¹)·σ` (m), for a point at
/// `point` seen from `anchors` with independent Gaussian range noise of standard deviation
/// `sigma` (m).
pub fn cramer_rao_rms(anchors: &[Point], point: &Point, sigma: f64) -> Result<f64, GeometryError> {
    check_distance(sigma, "sigma", false)?;
    let mut fim = Matrix2::zeros();
    for a in anchors {
        let v = point - a;
        let r = v.norm();
        if r.is_nan() || r == 0.0 {
            return Err(GeometryError::CoincidentPoints { separation: r });
        }
        let u = v / r;
        fim += u * u.transpose();
    }
    let inv = invert(&fim).ok_or(GeometryError::CollinearAnchors {
        area2: fim.determinant(),
        bound: SINGULAR_TOL * fim.trace().powi(2),
    })?;
    Ok(sigma * inv.trace().sqrt())
}

fn invert(m: &Matrix2<f64>) -> Option<Matrix2<f64>> {
    let det = m.determinant();
    let tr = m.trace();
    if det.is_nan() || det <= SINGULAR_TOL * tr * tr {
        return None;
    }
    Some(Matrix2::new(m[(1, 1)], -m[(0, 1)], -m[(1, 0)], m[(0, 0)]) / det)
}

fn validate(anchors: &[Point], d: &[f64]) -> Result<(), GeometryError> {
    if anchors.len() != d.len() {
        return Err(GeometryError::LengthMismatch {
            what: "anchors and distances",
            a: anchors.len(),
            b: d.len(),
        });
    }
    if anchors.len() < 3 {
        return Err(GeometryError::TooFewAnchors {
            got: anchors.len(),
            need: 3,
        });
    }
    for (a, &di) in anchors.iter().zip(d) {
        check_finite(a.x, "anchor x")?;
        check_finite(a.y, "anchor y")?;
        check_distance(di, "distance", true)?;
    }
    Ok(())
}

/// Linear least squares on `2(aᵢ − a₁)·q = d₁² − dᵢ² + |aᵢ − a₁|²`, `q = p − a₁`.
fn linear_start(anchors: &[Point], d: &[f64], w: Option<&[f64]>) -> Result<Point, GeometryError> {
    let a0 = anchors[0];
    let mut m = Matrix2::zeros();
    let mut rhs = Vector::zeros();
    for i in 1..anchors.len() {
        let u = anchors[i] - a0;
        let b = d[0] * d[0] - d[i] * d[i] + u.norm_squared();
        let wi = w.map_or(1.0, |w| w[i].min(w[0]));
        m += (u * u.transpose()) * (4.0 * wi);
        rhs += u * (2.0 * b * wi);
    }
    let inv = invert(&m).ok_or(GeometryError::CollinearAnchors {
        area2: m.determinant(),
        bound: SINGULAR_TOL * m.trace().powi(2),
    })?;
    Ok(a0 + inv * rhs)
}

fn weighted_ssr(anchors: &[Point], d: &[f64], w: Option<&[f64]>, p: &Point) -> f64 {
    anchors
        .iter()
        .zip(d)
        .enumerate()
        .map(|(i, (a, di))| {
            let r = (p - a).norm() - di;
            w.map_or(1.0, |w| w[i]) * r * r
        })
        .sum()
}

fn solve(anchors: &[Point], d: &[f64], w: Option<&[f64]>) -> Result<Fix, GeometryError> {
    validate(anchors, d)?;
    let spread = anchors
        .iter()
        .map(|a| (a - anchors[0]).norm())
        .fold(0.0, f64::max);
    let mut p = linear_start(anchors, d, w)?;
    let mut ssr = weighted_ssr(anchors, d, w, &p);
    let mut iterations = 0;
    let mut jtj = Matrix2::zeros();
    while iterations < MAX_ITER {
        iterations += 1;
        jtj = Matrix2::zeros();
        let mut jtr = Vector::zeros();
        for (i, (a, di)) in anchors.iter().zip(d).enumerate() {
            let v = p - a;
            let r = v.norm();
            if r == 0.0 {
                continue; // The residual's gradient is undefined on an anchor; skip that row.
            }
            let u = v / r;
            let wi = w.map_or(1.0, |w| w[i]);
            jtj += (u * u.transpose()) * wi;
            jtr += u * ((r - di) * wi);
        }
        let Some(inv) = invert(&jtj) else { break };
        let step = -(inv * jtr);
        // Step halving keeps the sum of squares from growing.
        let mut t = 1.0;
        let mut accepted = false;
        for _ in 0..40 {
            let q = p + step * t;
            let s = weighted_ssr(anchors, d, w, &q);
            if s <= ssr {
                p = q;
                ssr = s;
                accepted = true;
                break;
            }
            t *= 0.5;
        }
        if !accepted || step.norm() * t <= STEP_TOL * spread.max(1.0) {
            break;
        }
    }
    let n = anchors.len() as f64;
    let plain_ssr = weighted_ssr(anchors, d, None, &p);
    let jinv = invert(&jtj).unwrap_or_else(|| Matrix2::from_diagonal_element(f64::INFINITY));
    let covariance = match w {
        Some(_) => jinv,
        None => jinv * (plain_ssr / (n - 2.0)),
    };
    Ok(Fix {
        position: p,
        residual_rms: (plain_ssr / n).sqrt(),
        covariance,
        iterations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::trilaterate_three;
    use approx::assert_relative_eq;
    use proptest::prelude::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, Normal};

    const EXACT_TOL: f64 = 1e-9;
    /// The bound on RMS error / Cramér–Rao RMS for n ≥ 4 anchors.
    const CRB_RATIO_MAX: f64 = 1.2;

    fn ring(n: usize, centre: Point, radius: f64, phase: f64) -> Vec<Point> {
        (0..n)
            .map(|k| {
                let a = phase + std::f64::consts::TAU * k as f64 / n as f64;
                centre + Vector::new(radius * a.cos(), radius * (1.3 * a).sin().abs() + 0.2 * a)
            })
            .collect()
    }

    #[test]
    fn exact_distances_four_anchors() {
        let a = [
            Point::new(0.0, 0.0),
            Point::new(2.0, 0.0),
            Point::new(2.0, 2.0),
            Point::new(0.0, 2.0),
        ];
        let p = Point::new(0.7, 1.3);
        let d: Vec<f64> = a.iter().map(|q| (q - p).norm()).collect();
        let fix = multilaterate(&a, &d).expect("ok");
        assert_relative_eq!(fix.position, p, epsilon = EXACT_TOL);
        assert!(fix.residual_rms < 1e-12);
    }

    #[test]
    fn too_few_and_mismatched() {
        let a = [Point::new(0.0, 0.0), Point::new(1.0, 0.0)];
        assert!(matches!(
            multilaterate(&a, &[1.0, 1.0]),
            Err(GeometryError::TooFewAnchors { got: 2, need: 3 })
        ));
        assert!(matches!(
            multilaterate(&a, &[1.0]),
            Err(GeometryError::LengthMismatch { .. })
        ));
    }

    #[test]
    fn collinear_anchors() {
        let a: Vec<Point> = (0..5)
            .map(|i| Point::new(i as f64, 2.0 * i as f64))
            .collect();
        assert!(matches!(
            multilaterate(&a, &[1.0; 5]),
            Err(GeometryError::CollinearAnchors { .. })
        ));
    }

    #[test]
    fn bad_sigma() {
        let a = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(0.0, 1.0),
        ];
        assert!(multilaterate_weighted(&a, &[1.0; 3], &[1.0, 0.0, 1.0]).is_err());
        assert!(multilaterate_weighted(&a, &[1.0; 3], &[1.0]).is_err());
    }

    #[test]
    fn crb_closed_form_square() {
        // Four anchors at the corners of a square around the point: FIM = 2·I, so the bound
        // is σ·√(tr(I/2)) = σ.
        let a = [
            Point::new(1.0, 1.0),
            Point::new(-1.0, 1.0),
            Point::new(-1.0, -1.0),
            Point::new(1.0, -1.0),
        ];
        assert_relative_eq!(
            cramer_rao_rms(&a, &Point::origin(), 0.5).expect("ok"),
            0.5,
            epsilon = 1e-12
        );
    }

    /// RMS error over `draws` noisy draws of the same geometry: (LSQ, three-anchor closed form).
    fn monte_carlo(
        anchors: &[Point],
        p: &Point,
        sigma: f64,
        draws: usize,
        seed: u64,
    ) -> (f64, f64) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let noise = Normal::new(0.0, sigma).expect("sigma > 0");
        let three = [anchors[0], anchors[1], anchors[2]];
        let (mut e_lsq, mut e_cf) = (0.0, 0.0);
        for _ in 0..draws {
            let d: Vec<f64> = anchors
                .iter()
                .map(|a| ((a - p).norm() + noise.sample(&mut rng)).max(0.0))
                .collect();
            let fix = multilaterate(anchors, &d).expect("well posed");
            e_lsq += (fix.position - p).norm_squared();
            let cf = trilaterate_three(&three, [d[0], d[1], d[2]]).expect("well posed");
            e_cf += (cf - p).norm_squared();
        }
        ((e_lsq / draws as f64).sqrt(), (e_cf / draws as f64).sqrt())
    }

    #[test]
    fn lsq_no_worse_than_closed_form_with_three_anchors() {
        for (k, phase) in [0.1, 0.9, 2.0].into_iter().enumerate() {
            let a = ring(3, Point::new(1.0, 2.0), 1.5, phase);
            let p = Point::new(1.2, 2.1);
            let (lsq, cf) = monte_carlo(&a, &p, 0.02, 4000, 7 + k as u64);
            eprintln!("three anchors, geometry {k}: RMS lsq {lsq:.5} m, closed form {cf:.5} m");
            assert!(lsq <= cf * 1.0001, "lsq {lsq} > closed form {cf}");
        }
    }

    #[test]
    fn lsq_reaches_cramer_rao_with_more_anchors() {
        let sigma = 0.01;
        for n in [4, 6, 10] {
            let a = ring(n, Point::new(0.0, 0.0), 2.0, 0.3);
            let p = Point::new(0.4, 0.9);
            let (lsq, cf) = monte_carlo(&a, &p, sigma, 4000, n as u64);
            let crb = cramer_rao_rms(&a, &p, sigma).expect("ok");
            let ratio = lsq / crb;
            eprintln!(
                "n = {n}: RMS lsq {lsq:.5} m, CRB {crb:.5} m, ratio {ratio:.3}; 3-anchor closed form {cf:.5} m"
            );
            assert!(ratio <= CRB_RATIO_MAX, "n = {n}: ratio {ratio}");
            assert!(lsq <= cf, "n = {n}: lsq {lsq} worse than closed form {cf}");
        }
    }

    #[test]
    fn covariance_matches_scatter() {
        // The weighted covariance estimate (JᵀWJ)⁻¹ is the CRB at the fix: check its trace.
        let sigma = 0.01;
        let a = ring(6, Point::origin(), 2.0, 0.3);
        let p = Point::new(0.4, 0.9);
        let d: Vec<f64> = a.iter().map(|q| (q - p).norm()).collect();
        let fix = multilaterate_weighted(&a, &d, &[sigma; 6]).expect("ok");
        let crb = cramer_rao_rms(&a, &p, sigma).expect("ok");
        assert_relative_eq!(fix.covariance.trace().sqrt(), crb, max_relative = 1e-9);
    }

    proptest! {
        #[test]
        fn exact_distances_any_count(
            n in 3usize..12, phase in 0.0..std::f64::consts::TAU, r in 0.5..5.0f64,
            px in -1.0..1.0f64, py in -1.0..1.0f64,
        ) {
            let a = ring(n, Point::new(3.0, -2.0), r, phase);
            let p = Point::new(3.0 + px * r, -2.0 + py * r);
            let d: Vec<f64> = a.iter().map(|q| (q - p).norm()).collect();
            let fix = multilaterate(&a, &d);
            prop_assert!(fix.is_ok());
            let fix = fix.unwrap_or_else(|e| panic!("{e}"));
            prop_assert!((fix.position - p).norm() < 1e-7 * r, "{} vs {p}", fix.position);
        }
    }
}
