//! Sample statistics for replicated experiments, thesis §5.1.
//!
//! The thesis reports each data point as the mean of n = 10 replications with an approximate
//! 90 % confidence interval `X̄(n) ± t_{n−1, 1−α/2}·√(S²(n)/n)` (Law & Kelton, *Simulation
//! Modeling and Analysis*, 3rd ed., 2000, eq. 4.12), with `t₉,₀.₉₅ = 1.833`.

use statrs::distribution::{ContinuousCDF, StudentsT};
use thiserror::Error;

/// Invalid input to a statistic.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum StatsError {
    /// The statistic needs more samples.
    #[error("{got} samples given, at least {need} needed")]
    TooFewSamples {
        /// Samples given.
        got: usize,
        /// Samples needed.
        need: usize,
    },
    /// A sample is NaN or infinite.
    #[error("sample {index} = {value} is not finite")]
    NonFinite {
        /// Index of the sample.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The confidence level is not strictly between 0 and 1.
    #[error("confidence level {0} must lie strictly between 0 and 1")]
    BadLevel(f64),
}

/// Mean, sample variance and count of a set of samples (Welford's one-pass algorithm, which
/// avoids the cancellation of `Σx² − n·x̄²`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// Number of samples.
    pub n: usize,
    /// Sample mean `X̄(n)`.
    pub mean: f64,
    /// Unbiased sample variance `S²(n) = Σ(xᵢ − X̄)²/(n − 1)` (0 for one sample).
    pub variance: f64,
}

impl Summary {
    /// Summarises `samples` (at least one, all finite).
    pub fn of(samples: &[f64]) -> Result<Self, StatsError> {
        if samples.is_empty() {
            return Err(StatsError::TooFewSamples { got: 0, need: 1 });
        }
        let (mut mean, mut m2) = (0.0, 0.0);
        for (i, &x) in samples.iter().enumerate() {
            if !x.is_finite() {
                return Err(StatsError::NonFinite { index: i, value: x });
            }
            let delta = x - mean;
            mean += delta / (i + 1) as f64;
            m2 += delta * (x - mean);
        }
        let n = samples.len();
        let variance = if n > 1 { m2 / (n - 1) as f64 } else { 0.0 };
        Ok(Self { n, mean, variance })
    }

    /// Sample standard deviation `S(n)`.
    #[must_use]
    pub fn std_dev(&self) -> f64 {
        self.variance.sqrt()
    }

    /// The two-sided Student-t confidence interval for the mean at `level` (e.g. 0.90).
    pub fn confidence_interval(&self, level: f64) -> Result<ConfidenceInterval, StatsError> {
        if self.n < 2 {
            return Err(StatsError::TooFewSamples {
                got: self.n,
                need: 2,
            });
        }
        let t = t_quantile(self.n - 1, level)?;
        let half_width = t * (self.variance / self.n as f64).sqrt();
        Ok(ConfidenceInterval {
            level,
            mean: self.mean,
            half_width,
            t,
        })
    }
}

/// A confidence interval `mean ± half_width` for an expected value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConfidenceInterval {
    /// Confidence level, e.g. 0.90.
    pub level: f64,
    /// Sample mean.
    pub mean: f64,
    /// `t_{n−1, 1−α/2}·√(S²/n)`.
    pub half_width: f64,
    /// The Student-t quantile used.
    pub t: f64,
}

impl ConfidenceInterval {
    /// Lower bound.
    #[must_use]
    pub fn lower(&self) -> f64 {
        self.mean - self.half_width
    }

    /// Upper bound.
    #[must_use]
    pub fn upper(&self) -> f64 {
        self.mean + self.half_width
    }
}

/// Mean of `samples`.
pub fn mean(samples: &[f64]) -> Result<f64, StatsError> {
    Summary::of(samples).map(|s| s.mean)
}

/// Unbiased sample variance of `samples` (at least two).
pub fn sample_variance(samples: &[f64]) -> Result<f64, StatsError> {
    if samples.len() < 2 {
        return Err(StatsError::TooFewSamples {
            got: samples.len(),
            need: 2,
        });
    }
    Summary::of(samples).map(|s| s.variance)
}

/// Two-sided interval at `level` for the mean of `samples` (at least two).
pub fn confidence_interval(samples: &[f64], level: f64) -> Result<ConfidenceInterval, StatsError> {
    Summary::of(samples)?.confidence_interval(level)
}

/// `t_{dof, 1−α/2}` with `α = 1 − level`: the Student-t quantile of a two-sided interval.
pub fn t_quantile(dof: usize, level: f64) -> Result<f64, StatsError> {
    if !(level > 0.0 && level < 1.0) {
        return Err(StatsError::BadLevel(level));
    }
    if dof == 0 {
        return Err(StatsError::TooFewSamples { got: 1, need: 2 });
    }
    let dist = StudentsT::new(0.0, 1.0, dof as f64).map_err(|_| StatsError::TooFewSamples {
        got: dof + 1,
        need: 2,
    })?;
    Ok(dist.inverse_cdf(0.5 + level / 2.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Printed tables give three decimals.
    const TABLE_TOL: f64 = 5e-4;

    #[test]
    fn thesis_t_value() {
        // §5.1: t₉,₀.₉₅ = 1.833.
        assert_relative_eq!(t_quantile(9, 0.90).expect("ok"), 1.833, epsilon = TABLE_TOL);
    }

    #[test]
    fn table_values() {
        assert_relative_eq!(
            t_quantile(1, 0.95).expect("ok"),
            12.706,
            epsilon = TABLE_TOL
        );
        assert_relative_eq!(t_quantile(4, 0.99).expect("ok"), 4.604, epsilon = TABLE_TOL);
        assert_relative_eq!(
            t_quantile(29, 0.95).expect("ok"),
            2.045,
            epsilon = TABLE_TOL
        );
        // Large dof approaches the normal quantile 1.645.
        assert_relative_eq!(
            t_quantile(100_000, 0.90).expect("ok"),
            1.6449,
            epsilon = TABLE_TOL
        );
    }

    #[test]
    fn mean_and_variance_closed_form() {
        let x = [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0];
        assert_relative_eq!(mean(&x).expect("ok"), 5.0);
        // Σ(x − 5)² = 32, n − 1 = 7.
        assert_relative_eq!(
            sample_variance(&x).expect("ok"),
            32.0 / 7.0,
            epsilon = 1e-12
        );
    }

    #[test]
    fn welford_is_stable_far_from_zero() {
        let x: Vec<f64> = [4.0, 7.0, 13.0, 16.0].iter().map(|v| v + 1e9).collect();
        assert_relative_eq!(sample_variance(&x).expect("ok"), 30.0, epsilon = 1e-6);
    }

    #[test]
    fn interval_of_ten_replications() {
        let x: Vec<f64> = (1..=10).map(f64::from).collect();
        let ci = confidence_interval(&x, 0.90).expect("ok");
        // mean 5.5, S² = 55/6, half width 1.833·√(55/60).
        let half = 1.833_113 * (55.0f64 / 60.0).sqrt();
        assert_relative_eq!(ci.mean, 5.5);
        assert_relative_eq!(ci.half_width, half, epsilon = 1e-5);
        assert_relative_eq!(ci.lower(), 5.5 - half, epsilon = 1e-5);
        assert_relative_eq!(ci.upper(), 5.5 + half, epsilon = 1e-5);
    }

    #[test]
    fn bad_input() {
        assert_eq!(
            mean(&[]),
            Err(StatsError::TooFewSamples { got: 0, need: 1 })
        );
        assert!(sample_variance(&[1.0]).is_err());
        assert!(confidence_interval(&[1.0], 0.9).is_err());
        assert!(matches!(
            mean(&[1.0, f64::NAN]),
            Err(StatsError::NonFinite { index: 1, .. })
        ));
        assert_eq!(t_quantile(9, 1.0), Err(StatsError::BadLevel(1.0)));
        assert!(t_quantile(9, f64::NAN).is_err());
        assert!(t_quantile(0, 0.9).is_err());
    }
}
