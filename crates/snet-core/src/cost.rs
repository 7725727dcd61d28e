//! The system cost model of thesis §5.3.
//!
//! `C = C_s + C_p`, with the infrastructure cost `C_s = N_r·C_r + N_s·C_s-el` and the
//! performance cost `C_p = a_t·tᵏ + a_d·dᵏ`, `k = 1` (linear) or `k = 2` (quadratic). Two
//! systems are compared case by case (same task cell, e.g. robots × round trips) and the
//! share of cases in which system A costs less than system B is reported as a function of the
//! coefficient `a_t = a_d` (thesis figs. 5.43–5.44).

use thiserror::Error;

/// Invalid cost-model input.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum CostError {
    /// A parameter or measured quantity is negative, NaN or infinite.
    #[error("{what} = {value} must be finite and ≥ 0")]
    BadValue {
        /// Which value.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// The two systems were measured on different numbers of cases.
    #[error("system A has {a} cases, system B {b}: cases are compared pairwise")]
    CaseCountMismatch {
        /// Cases of A.
        a: usize,
        /// Cases of B.
        b: usize,
    },
    /// No case to compare.
    #[error("no cases to compare")]
    NoCases,
}

/// The exponent `k` of the performance term.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Exponent {
    /// `k = 1`.
    Linear,
    /// `k = 2`.
    Quadratic,
}

impl Exponent {
    fn apply(self, x: f64) -> f64 {
        match self {
            Self::Linear => x,
            Self::Quadratic => x * x,
        }
    }
}

fn check(value: f64, what: &'static str) -> Result<f64, CostError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(CostError::BadValue { what, value })
    }
}

/// What one system did in one case: its size and its measured performance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    /// Number of robots `N_r`.
    pub robots: u32,
    /// Number of s-elements `N_s` (0 for a system without an S-Net).
    pub selements: u32,
    /// Time used `t` (s).
    pub time: f64,
    /// Distance travelled `d` (m).
    pub distance: f64,
}

/// The unit costs and coefficients of §5.3.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CostModel {
    robot_cost: f64,
    selement_cost: f64,
    a_t: f64,
    a_d: f64,
    exponent: Exponent,
}

impl CostModel {
    /// A model with unit costs `C_r` per robot and `C_s-el` per s-element, coefficients
    /// `a_t`, `a_d` and exponent `k`; all values finite and ≥ 0.
    pub fn new(
        robot_cost: f64,
        selement_cost: f64,
        a_t: f64,
        a_d: f64,
        exponent: Exponent,
    ) -> Result<Self, CostError> {
        Ok(Self {
            robot_cost: check(robot_cost, "robot cost")?,
            selement_cost: check(selement_cost, "s-element cost")?,
            a_t: check(a_t, "a_t")?,
            a_d: check(a_d, "a_d")?,
            exponent,
        })
    }

    /// The same model with `a_t = a_d = coefficient`.
    pub fn with_coefficient(&self, coefficient: f64) -> Result<Self, CostError> {
        let c = check(coefficient, "coefficient")?;
        Ok(Self {
            a_t: c,
            a_d: c,
            ..*self
        })
    }

    /// Infrastructure cost `C_s = N_r·C_r + N_s·C_s-el`.
    #[must_use]
    pub fn infrastructure(&self, o: &Outcome) -> f64 {
        f64::from(o.robots) * self.robot_cost + f64::from(o.selements) * self.selement_cost
    }

    /// Performance cost `C_p = a_t·tᵏ + a_d·dᵏ`.
    pub fn performance(&self, o: &Outcome) -> Result<f64, CostError> {
        let t = check(o.time, "time")?;
        let d = check(o.distance, "distance")?;
        Ok(self.a_t * self.exponent.apply(t) + self.a_d * self.exponent.apply(d))
    }

    /// Total cost `C = C_s + C_p`.
    pub fn cost(&self, o: &Outcome) -> Result<f64, CostError> {
        Ok(self.infrastructure(o) + self.performance(o)?)
    }

    /// Share (0–1) of paired cases in which system A costs strictly less than system B.
    pub fn share_a_beats_b(&self, a: &[Outcome], b: &[Outcome]) -> Result<f64, CostError> {
        if a.len() != b.len() {
            return Err(CostError::CaseCountMismatch {
                a: a.len(),
                b: b.len(),
            });
        }
        if a.is_empty() {
            return Err(CostError::NoCases);
        }
        let mut wins = 0usize;
        for (x, y) in a.iter().zip(b) {
            if self.cost(x)? < self.cost(y)? {
                wins += 1;
            }
        }
        Ok(wins as f64 / a.len() as f64)
    }

    /// The curve of figs. 5.43–5.44: for each coefficient `a_t = a_d = c`, the share of cases
    /// in which A beats B. Returns `(c, share)` pairs in the order given.
    pub fn share_curve(
        &self,
        coefficients: &[f64],
        a: &[Outcome],
        b: &[Outcome],
    ) -> Result<Vec<(f64, f64)>, CostError> {
        coefficients
            .iter()
            .map(|&c| Ok((c, self.with_coefficient(c)?.share_a_beats_b(a, b)?)))
            .collect()
    }

    /// The coefficient `c* = (C_s(A) − C_s(B)) / (P(B) − P(A))`, `P = tᵏ + dᵏ`, at which the
    /// two systems cost the same in one case (`a_t = a_d = c`). `None` when their performance
    /// terms are equal (then the coefficient never changes the winner).
    pub fn break_even_coefficient(
        &self,
        a: &Outcome,
        b: &Outcome,
    ) -> Result<Option<f64>, CostError> {
        let unit = self.with_coefficient(1.0)?;
        let dp = unit.performance(b)? - unit.performance(a)?;
        if dp == 0.0 {
            return Ok(None);
        }
        Ok(Some((self.infrastructure(a) - self.infrastructure(b)) / dp))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn snet(t: f64, d: f64) -> Outcome {
        Outcome {
            robots: 2,
            selements: 200,
            time: t,
            distance: d,
        }
    }

    fn plain(t: f64, d: f64) -> Outcome {
        Outcome {
            robots: 2,
            selements: 0,
            time: t,
            distance: d,
        }
    }

    fn model(k: Exponent) -> CostModel {
        CostModel::new(1000.0, 1.0, 0.0, 0.0, k).expect("valid")
    }

    #[test]
    fn closed_form_costs() {
        let m = CostModel::new(1000.0, 1.0, 2.0, 3.0, Exponent::Linear).expect("valid");
        // 2·1000 + 200·1 + 2·10 + 3·12
        assert_relative_eq!(m.cost(&snet(10.0, 12.0)).expect("ok"), 2256.0);
        let q = CostModel::new(1000.0, 1.0, 2.0, 3.0, Exponent::Quadratic).expect("valid");
        // 2000 + 200 + 2·100 + 3·144
        assert_relative_eq!(q.cost(&snet(10.0, 12.0)).expect("ok"), 2832.0);
    }

    #[test]
    fn share_curve_steps_at_break_even() {
        // The S-Net costs 200 more up front and saves performance in two of three cases.
        let a = [snet(10.0, 10.0), snet(20.0, 20.0), snet(30.0, 30.0)];
        let b = [plain(60.0, 60.0), plain(30.0, 30.0), plain(25.0, 25.0)];
        let m = model(Exponent::Linear);
        // Break-even: 200/100 = 2, 200/20 = 10, and none in case 3 (A is slower: negative c*).
        assert_relative_eq!(
            m.break_even_coefficient(&a[0], &b[0])
                .expect("ok")
                .expect("some"),
            2.0
        );
        assert_relative_eq!(
            m.break_even_coefficient(&a[1], &b[1])
                .expect("ok")
                .expect("some"),
            10.0
        );
        assert!(
            m.break_even_coefficient(&a[2], &b[2])
                .expect("ok")
                .expect("some")
                < 0.0
        );
        let curve = m
            .share_curve(&[0.0, 1.0, 2.0, 2.5, 10.0, 11.0, 1e6], &a, &b)
            .expect("ok");
        let shares: Vec<f64> = curve.iter().map(|&(_, s)| s).collect();
        let third = 1.0 / 3.0;
        let expect = [0.0, 0.0, 0.0, third, third, 2.0 * third, 2.0 * third];
        for (s, e) in shares.iter().zip(expect) {
            assert_relative_eq!(*s, e, epsilon = 1e-12);
        }
    }

    #[test]
    fn quadratic_threshold_is_lower_for_long_tasks() {
        let a = [snet(10.0, 10.0)];
        let b = [plain(20.0, 20.0)];
        let lin = model(Exponent::Linear)
            .break_even_coefficient(&a[0], &b[0])
            .expect("ok");
        let quad = model(Exponent::Quadratic)
            .break_even_coefficient(&a[0], &b[0])
            .expect("ok");
        // 200/20 = 10 versus 200/600.
        assert_relative_eq!(lin.expect("some"), 10.0);
        assert_relative_eq!(quad.expect("some"), 200.0 / 600.0);
    }

    #[test]
    fn equal_performance_has_no_break_even() {
        let m = model(Exponent::Linear);
        assert_eq!(
            m.break_even_coefficient(&snet(5.0, 5.0), &plain(5.0, 5.0)),
            Ok(None)
        );
    }

    #[test]
    fn bad_input() {
        assert!(CostModel::new(-1.0, 1.0, 0.0, 0.0, Exponent::Linear).is_err());
        assert!(CostModel::new(1.0, f64::NAN, 0.0, 0.0, Exponent::Linear).is_err());
        let m = model(Exponent::Linear);
        assert!(m.cost(&snet(-1.0, 1.0)).is_err());
        assert_eq!(
            m.share_a_beats_b(&[snet(1.0, 1.0)], &[]),
            Err(CostError::CaseCountMismatch { a: 1, b: 0 })
        );
        assert_eq!(m.share_a_beats_b(&[], &[]), Err(CostError::NoCases));
        assert!(m.with_coefficient(-2.0).is_err());
    }
}
