//! Reaction–diffusion patterns of thesis §3.2: the Thomas system, its Turing space, grid and
//! graph solvers, and the analytic patterns (box, stripe, Haar combinations).
//!
//! Eq. (3.25): `∂u/∂t = γ·f(u, v) + ∇²u`, `∂v/∂t = γ·g(u, v) + d·∇²v`; eq. (3.26), the Thomas
//! kinetics: `f = a − u − h`, `g = α(b − v) − h`, `h = ρuv/(1 + u + Ku²)` (Murray,
//! *Mathematical Biology II*, 3rd ed., 2003, §2.3 and §2.4).
//!
//! - [`Thomas`] holds the parameters, finds the homogeneous steady state and answers whether
//!   the parameters lie in Turing space and which wavenumbers grow ([`TuringAnalysis`]).
//! - [`GridSolver`] integrates on a regular grid: explicit Euler, 5-point Laplacian, zero-flux
//!   boundaries, one fused pass per step.
//! - [`GraphSolver`] integrates on an irregular s-element layout with a distance-weighted graph
//!   Laplacian over radio neighbours; [`RdNode`] is the same rule as a node-local program and
//!   [`run_rounds`] its synchronous driver.
//! - [`patterns`] thresholds a stable state into one bit per s-element and gives the
//!   analytic patterns.
//!
//! All three integrators call the one local rule [`EulerStep::apply`] ([`Thomas::euler`]).

mod graph;
mod grid;
pub mod patterns;
mod sell;
mod thomas;

pub use graph::{GraphSolver, RdNode, run_rounds};
pub use grid::GridSolver;
pub use thomas::{CentreWeights, EulerStep, RdError, Thomas, TuringAnalysis};

#[cfg(test)]
mod tests;

/// Grows the analytic example of the tests: a 48 × 48 grid (dx = 1) from 1 % noise for 2 s of
/// model time, thresholded at the mean; [`RdError::NotTuring`] outside Turing space.
#[cfg(test)]
fn patterns_or_error(params: Thomas) -> Result<Vec<bool>, RdError> {
    form_pattern(
        params,
        48,
        48,
        1.0,
        400,
        &mut <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(1),
    )
}

/// Grows a pattern on an `nx × ny` grid of spacing `dx` from 1 % noise for `steps` steps at
/// 90 % of the stability limit, and thresholds `u` at its mean. Errors with
/// [`RdError::NotTuring`] when the parameters cannot form a pattern.
pub fn form_pattern(
    params: Thomas,
    nx: usize,
    ny: usize,
    dx: f64,
    steps: usize,
    rng: &mut impl rand::Rng,
) -> Result<Vec<bool>, RdError> {
    let t = params.turing()?;
    if !t.stable_without_diffusion {
        return Err(RdError::NotTuring(
            "the steady state is unstable without diffusion",
        ));
    }
    if !t.unstable_with_diffusion {
        return Err(RdError::NotTuring(
            "diffusion does not destabilise the steady state",
        ));
    }
    let mut g = GridSolver::new(params, nx, ny, dx)?;
    g.perturb(0.01, rng);
    g.run(steps, 0.9 * g.stability_limit())?;
    Ok(patterns::threshold(g.state().0))
}
