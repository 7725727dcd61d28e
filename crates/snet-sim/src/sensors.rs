//! Sensor models of thesis §2.1.
//!
//! - Temperature, eq. (2.2): `T̂ = T + N(μ, σ)`, where the scenario's `noise_variance` is σ²
//!   (the thesis calls σ the variance loosely; snet draws with standard deviation √σ²). Each
//!   reading averages [`SAMPLES_PER_READING`] draws (§5.1).
//! - Four on-board sensors on the robot's ±x and ±y axes at a set distance from its centre
//!   (fig. 2.1); their readings give a central-difference gradient in the world frame.

use rand::{Rng, RngExt};
use snet_core::field::SourceField;
use snet_core::math::{Point, Vector};

/// Draws averaged per temperature reading.
pub const SAMPLES_PER_READING: usize = 10;

/// A temperature sensor with Gaussian noise of mean `mean` and variance `variance`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TemperatureSensor {
    /// μ of eq. (2.2).
    pub mean: f64,
    /// σ² of eq. (2.2).
    pub variance: f64,
}

impl TemperatureSensor {
    /// One reading at `p` (world frame): the mean of [`SAMPLES_PER_READING`] noisy samples.
    /// The mean of n independent `N(μ, σ)` draws is exactly `N(μ, σ/√n)`, so one draw with
    /// that deviation is taken (the same distribution at a tenth of the cost).
    pub fn read(&self, field: &SourceField, p: &Point, rng: &mut impl Rng) -> f64 {
        let t = field.value(p);
        if self.variance <= 0.0 && self.mean == 0.0 {
            return t;
        }
        let sd = (self.variance.max(0.0) / SAMPLES_PER_READING as f64).sqrt();
        t + self.mean + sd * standard_normal(rng)
    }
}

/// A standard normal draw (ziggurat, `rand_distr`).
fn standard_normal(rng: &mut impl Rng) -> f64 {
    rng.sample(rand_distr::StandardNormal)
}

/// A range sensor, eq. (2.3): `R̂ = R + N(μ, σ)` on the true range of a ray cast
/// ([`crate::world::World::range`]), clamped at 0; no echo stays no echo.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RangeSensor {
    /// μ of eq. (2.3), m.
    pub mean: f64,
    /// σ² of eq. (2.3), m².
    pub variance: f64,
}

impl RangeSensor {
    /// A noisy reading of `true_range` (m).
    pub fn read(&self, true_range: Option<f64>, rng: &mut impl Rng) -> Option<f64> {
        let r = true_range?;
        let sd = self.variance.max(0.0).sqrt();
        Some((r + self.mean + sd * standard_normal(rng)).max(0.0))
    }
}

/// The world positions of the four on-board sensors of a robot at `centre` with unit heading
/// vector `unit = (cos θ, sin θ)`: on its +x, +y, −x and −y axes at `offset` (m).
#[must_use]
pub fn onboard_positions(centre: &Point, unit: Vector, offset: f64) -> [Point; 4] {
    let (c, s) = (unit.x, unit.y);
    let ex = Vector::new(c, s) * offset;
    let ey = Vector::new(-s, c) * offset;
    [centre + ex, centre + ey, centre - ex, centre - ey]
}

/// The gradient (world frame, per m) from the four readings `[+x, +y, −x, −y]` taken at
/// `offset` on the axes of a robot with unit heading vector `unit = (cos θ, sin θ)`: central
/// differences in the robot frame, rotated into the world frame.
#[must_use]
pub fn onboard_gradient(readings: [f64; 4], unit: Vector, offset: f64) -> Vector {
    let gx = (readings[0] - readings[2]) / (2.0 * offset);
    let gy = (readings[1] - readings[3]) / (2.0 * offset);
    let (c, s) = (unit.x, unit.y);
    Vector::new(c * gx - s * gy, s * gx + c * gy)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{Purpose, stream};
    use snet_core::field::Source;

    fn field() -> SourceField {
        SourceField::new(vec![
            Source::new(Point::new(3.0, 2.0), 100.0).expect("valid"),
        ])
    }

    #[test]
    fn noiseless_reading_is_the_field() {
        let s = TemperatureSensor {
            mean: 0.0,
            variance: 0.0,
        };
        let mut rng = stream(1, None, Purpose::Sensing);
        let p = Point::new(0.0, 0.0);
        assert_eq!(s.read(&field(), &p, &mut rng), field().value(&p));
    }

    #[test]
    fn averaged_noise_has_variance_over_ten() {
        let s = TemperatureSensor {
            mean: 0.0,
            variance: 10.0,
        };
        let mut rng = stream(2, None, Purpose::Sensing);
        let p = Point::new(1.0, 1.0);
        let t = field().value(&p);
        let n = 20_000;
        let xs: Vec<f64> = (0..n).map(|_| s.read(&field(), &p, &mut rng) - t).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        // Mean 0 ± 3·√(1/20000); variance σ²/10 = 1 within 5 %.
        assert!(mean.abs() < 0.03, "mean {mean}");
        assert!((var - 1.0).abs() < 0.05, "variance {var}");
    }

    #[test]
    fn onboard_gradient_matches_the_exact_gradient() {
        let f = field();
        for heading in [0.0, 0.7, 2.0, -2.5] {
            let c = Point::new(0.5, -0.3);
            let offset = 0.01;
            let unit = Vector::new(f64::cos(heading), f64::sin(heading));
            let pos = onboard_positions(&c, unit, offset);
            let g = onboard_gradient(pos.map(|p| f.value(&p)), unit, offset);
            let exact = f.gradient(&c);
            assert!(
                (g - exact).norm() < 1e-4 * exact.norm(),
                "heading {heading}: {g} vs {exact}"
            );
        }
    }

    #[test]
    fn range_noise_has_the_given_moments() {
        let s = RangeSensor {
            mean: 0.1,
            variance: 0.04,
        };
        let mut rng = stream(3, None, Purpose::Sensing);
        let n = 20_000;
        let xs: Vec<f64> = (0..n).filter_map(|_| s.read(Some(5.0), &mut rng)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        assert!((mean - 5.1).abs() < 0.005, "{mean}");
        assert!((var - 0.04).abs() < 0.002, "{var}");
        assert_eq!(s.read(None, &mut rng), None);
        assert_eq!(
            RangeSensor {
                mean: -10.0,
                variance: 0.0
            }
            .read(Some(1.0), &mut rng),
            Some(0.0)
        );
    }

    #[test]
    fn sensors_sit_on_the_robot_axes() {
        let p = onboard_positions(&Point::new(1.0, 1.0), Vector::new(0.0, 1.0), 0.05);
        assert!((p[0] - Point::new(1.0, 1.05)).norm() < 1e-12);
        assert!((p[1] - Point::new(0.95, 1.0)).norm() < 1e-12);
    }
}
