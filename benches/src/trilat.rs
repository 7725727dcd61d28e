//! The trilateration workload of `shared/peers/bench_trilat.py` ("batched"/"cramer" variants):
//! N points uniform in the unit square, each with its own three anchors at angles about 2.1 rad
//! apart (±0.3 rad jitter) and radii 0.1–0.3, distances with 1 % multiplicative Gaussian
//! noise.

use nalgebra::Point2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use snet_core::frames::{Anchors3, GeometryError, trilaterate_batch};

/// Relative range noise of the peer (1 %).
pub const NOISE: f64 = 0.01;

/// One batch: true points, their anchors and the measured distances.
pub struct Problem {
    /// True positions.
    pub points: Vec<Point2<f64>>,
    /// Three anchors per point.
    pub anchors: Vec<[Point2<f64>; 3]>,
    /// Measured distances to the anchors.
    pub distances: Vec<[f64; 3]>,
}

impl Problem {
    /// A batch of `n` points with noise `noise` (relative), seeded.
    pub fn generate(n: usize, noise: f64, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut points = Vec::with_capacity(n);
        let mut anchors = Vec::with_capacity(n);
        let mut distances = Vec::with_capacity(n);
        for _ in 0..n {
            let p = Point2::new(rng.random::<f64>(), rng.random::<f64>());
            let base = rng.random::<f64>() * std::f64::consts::TAU;
            let mut a = [p; 3];
            let mut d = [0.0; 3];
            for (k, offset) in [0.0, 2.1, 4.2].into_iter().enumerate() {
                let ang = base + offset + (rng.random::<f64>() - 0.5) * 0.6;
                let rad = 0.1 + 0.2 * rng.random::<f64>();
                a[k] = Point2::new(p.x + rad * ang.cos(), p.y + rad * ang.sin());
                let z: f64 = StandardNormal.sample(&mut rng);
                d[k] = rad * (1.0 + noise * z);
            }
            points.push(p);
            anchors.push(a);
            distances.push(d);
        }
        Self {
            points,
            anchors,
            distances,
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether the batch is empty.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Solves every point with the closed form of eq. (3.4)–(3.9) into `out`, checking every
    /// point's anchors (a collinear triple is an error naming its index).
    pub fn solve_closed_form(
        &self,
        out: &mut Vec<Point2<f64>>,
    ) -> Result<(), (usize, GeometryError)> {
        out.clear();
        out.reserve(self.len());
        for (i, (a, d)) in self.anchors.iter().zip(&self.distances).enumerate() {
            let p = Anchors3::new(a)
                .and_then(|s| s.locate(*d))
                .map_err(|e| (i, e))?;
            out.push(p);
        }
        Ok(())
    }

    /// Solves the batch with [`trilaterate_batch`] into `out` (resized to the batch).
    pub fn solve_batch(&self, out: &mut Vec<Point2<f64>>) -> Result<(), (usize, GeometryError)> {
        out.resize(self.len(), Point2::origin());
        trilaterate_batch(&self.anchors, &self.distances, out)
    }

    /// RMS position error of `estimates` against the true points.
    pub fn rms_error(&self, estimates: &[Point2<f64>]) -> f64 {
        let s: f64 = self
            .points
            .iter()
            .zip(estimates)
            .map(|(p, q)| (p - q).norm_squared())
            .sum();
        (s / self.len().max(1) as f64).sqrt()
    }
}
