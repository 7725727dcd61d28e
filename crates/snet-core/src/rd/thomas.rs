//! The Thomas kinetics, eq. (3.26), its steady state and linear (Turing) stability.

use thiserror::Error;

/// Invalid reaction–diffusion input.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum RdError {
    /// A parameter is not finite and > 0.
    #[error("parameter {name} = {value} must be finite and > 0")]
    BadParameter {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// No positive homogeneous steady state exists (`a − α·b ≥ a`, i.e. none with u, v > 0).
    #[error("the kinetics have no positive homogeneous steady state")]
    NoSteadyState,
    /// The time step exceeds the explicit-Euler stability limit of the diffusion term.
    #[error("time step {dt} exceeds the stability limit {limit} of explicit Euler")]
    UnstableStep {
        /// The step given.
        dt: f64,
        /// The largest stable step.
        limit: f64,
    },
    /// A pattern was requested from parameters outside Turing space.
    #[error("parameters are outside Turing space: {0}")]
    NotTuring(&'static str),
    /// Array lengths or grid sizes that do not fit.
    #[error("{what}: expected {expected}, got {got}")]
    Shape {
        /// Which input.
        what: &'static str,
        /// Expected size.
        expected: usize,
        /// Size given.
        got: usize,
    },
    /// A neighbour index or distance is invalid.
    #[error("node {node}: neighbour {neighbour} at distance {distance} is invalid")]
    BadNeighbour {
        /// The node.
        node: usize,
        /// The neighbour index given.
        neighbour: usize,
        /// The distance given, m.
        distance: f64,
    },
}

/// Parameters of eq. (3.25)–(3.26).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thomas {
    a: f64,
    b: f64,
    alpha: f64,
    rho: f64,
    k: f64,
    gamma: f64,
    d: f64,
}

/// What the linearisation about the homogeneous steady state says (Murray §2.3, conditions
/// 2.33–2.36, with the scale γ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TuringAnalysis {
    /// The steady state `(u₀, v₀)`.
    pub steady_state: (f64, f64),
    /// Partial derivatives `[f_u, f_v, g_u, g_v]` at the steady state.
    pub jacobian: [f64; 4],
    /// Stable without diffusion: `f_u + g_v < 0` and `f_u·g_v − f_v·g_u > 0`.
    pub stable_without_diffusion: bool,
    /// Unstable with diffusion: `d·f_u + g_v > 0` and `(d·f_u + g_v)² > 4d(f_u·g_v − f_v·g_u)`.
    pub unstable_with_diffusion: bool,
    /// The band `k² ∈ (k²₋, k²₊)` of growing wavenumbers, when unstable with diffusion:
    /// `γ·[(d·f_u + g_v) ∓ √((d·f_u + g_v)² − 4d·det J)]/(2d)`.
    pub band: Option<(f64, f64)>,
    /// The fastest-growing `k²` and its growth rate (1/s), when the band exists.
    pub fastest: Option<(f64, f64)>,
}

impl TuringAnalysis {
    /// Both Turing conditions hold.
    #[must_use]
    pub fn in_turing_space(&self) -> bool {
        self.stable_without_diffusion && self.unstable_with_diffusion
    }

    /// Wavelength `2π/k` of the fastest-growing mode (m), in Turing space.
    #[must_use]
    pub fn fastest_wavelength(&self) -> Option<f64> {
        self.fastest
            .map(|(k2, _)| std::f64::consts::TAU / k2.sqrt())
    }
}

impl Thomas {
    /// Murray's Thomas parameters as used by the peers: a = 150, b = 100, α = 1.5, ρ = 13,
    /// K = 0.05, γ = 1, d = 30.
    pub const MURRAY: Thomas = Thomas {
        a: 150.0,
        b: 100.0,
        alpha: 1.5,
        rho: 13.0,
        k: 0.05,
        gamma: 1.0,
        d: 30.0,
    };

    /// Checks that every parameter is finite and > 0.
    pub fn new(
        a: f64,
        b: f64,
        alpha: f64,
        rho: f64,
        k: f64,
        gamma: f64,
        d: f64,
    ) -> Result<Self, RdError> {
        for (name, value) in [
            ("a", a),
            ("b", b),
            ("alpha", alpha),
            ("rho", rho),
            ("K", k),
            ("gamma", gamma),
            ("d", d),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(RdError::BadParameter { name, value });
            }
        }
        Ok(Self {
            a,
            b,
            alpha,
            rho,
            k,
            gamma,
            d,
        })
    }

    /// The same kinetics with another diffusion ratio `d`.
    pub fn with_d(self, d: f64) -> Result<Self, RdError> {
        Self::new(self.a, self.b, self.alpha, self.rho, self.k, self.gamma, d)
    }

    /// The same kinetics with another scale `γ`.
    pub fn with_gamma(self, gamma: f64) -> Result<Self, RdError> {
        Self::new(self.a, self.b, self.alpha, self.rho, self.k, gamma, self.d)
    }

    /// The diffusion ratio `d`.
    #[must_use]
    pub fn d(&self) -> f64 {
        self.d
    }

    /// The scale `γ`.
    #[must_use]
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// `(f, g)` of eq. (3.26).
    #[inline]
    #[must_use]
    pub fn kinetics(&self, u: f64, v: f64) -> (f64, f64) {
        let h = self.rho * u * v / (1.0 + u * (1.0 + self.k * u));
        (self.a - u - h, self.alpha * (self.b - v) - h)
    }

    /// One explicit-Euler step of eq. (3.25) for one site, given its Laplacians:
    /// `u' = u + dt·(γ·f + ∇²u)`, `v' = v + dt·(γ·g + d·∇²v)`. The one local rule of every
    /// integrator in this module (they call it through [`EulerStep`]).
    #[inline(always)]
    #[must_use]
    pub fn euler(&self, u: f64, v: f64, lap_u: f64, lap_v: f64, dt: f64) -> (f64, f64) {
        EulerStep::new(self, dt, 1.0).apply(u, v, lap_u, lap_v)
    }

    /// The homogeneous steady state `(u₀, v₀)`: `f = g = 0` gives `v = b − (a − u)/α` and
    /// `a − u = h(u, v)`, solved by bisection on `u ∈ (a − αb, a)` (u, v > 0).
    pub fn steady_state(&self) -> Result<(f64, f64), RdError> {
        let v_of = |u: f64| self.b - (self.a - u) / self.alpha;
        let f = |u: f64| (self.a - u) - self.rho * u * v_of(u) / (1.0 + u + self.k * u * u);
        let mut lo = (self.a - self.alpha * self.b).max(0.0);
        let mut hi = self.a;
        let (flo, fhi) = (f(lo), f(hi));
        if flo.is_nan() || fhi.is_nan() || flo * fhi > 0.0 {
            return Err(RdError::NoSteadyState);
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(lo) * f(mid) <= 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let u = 0.5 * (lo + hi);
        Ok((u, v_of(u)))
    }

    /// Linear stability about the steady state (Murray §2.3).
    pub fn turing(&self) -> Result<TuringAnalysis, RdError> {
        let (u, v) = self.steady_state()?;
        // h = ρuv/q, q = 1 + u + Ku²: h_u = ρv(1 − Ku²)/q², h_v = ρu/q.
        let q = 1.0 + u + self.k * u * u;
        let hu = self.rho * v * (1.0 - self.k * u * u) / (q * q);
        let hv = self.rho * u / q;
        let (fu, fv, gu, gv) = (-1.0 - hu, -hv, -hu, -self.alpha - hv);
        let det = fu * gv - fv * gu;
        let stable = fu + gv < 0.0 && det > 0.0;
        let s = self.d * fu + gv;
        let disc = s * s - 4.0 * self.d * det;
        let unstable = s > 0.0 && disc > 0.0;
        let band = unstable.then(|| {
            let r = disc.sqrt();
            (
                self.gamma * (s - r) / (2.0 * self.d),
                self.gamma * (s + r) / (2.0 * self.d),
            )
        });
        let fastest = band.map(|(lo, hi)| {
            // Maximise the growth rate over k² in the band (golden-section search; the rate is
            // unimodal in k² there).
            let mut a = lo;
            let mut b = hi;
            let phi = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..100 {
                let c = b - phi * (b - a);
                let e = a + phi * (b - a);
                if self.growth_rate(fu, fv, gu, gv, c) > self.growth_rate(fu, fv, gu, gv, e) {
                    b = e;
                } else {
                    a = c;
                }
            }
            let k2 = 0.5 * (a + b);
            (k2, self.growth_rate(fu, fv, gu, gv, k2))
        });
        Ok(TuringAnalysis {
            steady_state: (u, v),
            jacobian: [fu, fv, gu, gv],
            stable_without_diffusion: stable,
            unstable_with_diffusion: unstable,
            band,
            fastest,
        })
    }

    /// Largest real part of the eigenvalues of `γJ − k²·diag(1, d)` (Murray eq. 2.24).
    fn growth_rate(&self, fu: f64, fv: f64, gu: f64, gv: f64, k2: f64) -> f64 {
        let g = self.gamma;
        let (m11, m12, m21, m22) = (g * fu - k2, g * fv, g * gu, g * gv - self.d * k2);
        let tr = m11 + m22;
        let det = m11 * m22 - m12 * m21;
        let disc = tr * tr - 4.0 * det;
        if disc >= 0.0 {
            0.5 * (tr + disc.sqrt())
        } else {
            0.5 * tr
        }
    }

    /// Public access to the dispersion relation: growth rate (1/s) of wavenumber² `k2`.
    pub fn dispersion(&self, k2: f64) -> Result<f64, RdError> {
        let t = self.turing()?;
        let [fu, fv, gu, gv] = t.jacobian;
        Ok(self.growth_rate(fu, fv, gu, gv, k2))
    }
}

/// The explicit-Euler update of eq. (3.25) with its constants folded for one time step `dt`
/// and Laplacian scale `s` (`1/dx²` on a grid, 1 on a weighted graph):
///
/// `u' = dt·γ·a + (1 − dt·γ)·u − dt·γ·h + dt·s·Σu`,
/// `v' = dt·γ·α·b + (1 − dt·γ·α)·v − dt·γ·h + dt·d·s·Σv`,
///
/// where `Σu` is the unscaled Laplacian sum (e.g. `u_N + u_S + u_W + u_E − 4u`). Algebraically
/// the same as `u + dt·(γ·f + s·Σu)`; folding saves a third of the arithmetic per site.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EulerStep {
    pub(super) a0: f64,
    pub(super) a1: f64,
    /// `dt·γ·ρ`: multiplies `uv/(1 + u + Ku²)`.
    pub(super) grho: f64,
    pub(super) su: f64,
    pub(super) b0: f64,
    pub(super) b1: f64,
    pub(super) sv: f64,
    pub(super) k: f64,
}

impl EulerStep {
    /// Folds `p`, the step `dt` and the Laplacian scale `scale`.
    #[must_use]
    pub fn new(p: &Thomas, dt: f64, scale: f64) -> Self {
        let g = dt * p.gamma;
        Self {
            a0: g * p.a,
            a1: 1.0 - g,
            grho: g * p.rho,
            su: dt * scale,
            b0: g * p.alpha * p.b,
            b1: 1.0 - g * p.alpha,
            sv: dt * p.d * scale,
            k: p.k,
        }
    }

    /// The new `(u, v)` of a site from its values and unscaled Laplacian sums.
    #[inline(always)]
    #[must_use]
    pub fn apply(&self, u: f64, v: f64, sum_u: f64, sum_v: f64) -> (f64, f64) {
        let gh = self.grho * u * v / (1.0 + u * (1.0 + self.k * u));
        (
            self.a0 + self.a1 * u - gh + self.su * sum_u,
            self.b0 + self.b1 * v - gh + self.sv * sum_v,
        )
    }

    /// [`Self::apply`] with the Laplacian given as the sum of the neighbours' values and the
    /// total weight `w` of the centre (`Σu = n_u − w·u`), folded into the `u` coefficient:
    /// the form the grid interior uses with `w = 4`.
    #[inline(always)]
    #[must_use]
    pub fn apply_neighbour_sums(
        &self,
        u: f64,
        v: f64,
        n_u: f64,
        n_v: f64,
        c: &CentreWeights,
    ) -> (f64, f64) {
        let gh = self.grho * u * v / (1.0 + u * (1.0 + self.k * u));
        (
            self.a0 + c.cu * u - gh + self.su * n_u,
            self.b0 + c.cv * v - gh + self.sv * n_v,
        )
    }

    /// The folded centre coefficients for a total neighbour weight `w`.
    #[must_use]
    pub fn centre_weights(&self, w: f64) -> CentreWeights {
        CentreWeights {
            cu: self.a1 - self.su * w,
            cv: self.b1 - self.sv * w,
        }
    }
}

/// `(1 − dt·γ) − dt·s·w` and its `v` counterpart: see [`EulerStep::apply_neighbour_sums`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CentreWeights {
    cu: f64,
    cv: f64,
}
