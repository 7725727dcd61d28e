//! Eq. (3.25) on a regular grid: explicit Euler, 5-point Laplacian, zero-flux boundaries.

use super::thomas::{RdError, Thomas};
use rand::{Rng, RngExt};

/// A grid of `nx × ny` sites at spacing `dx` (m), row-major, with two buffers per morphogen.
pub struct GridSolver {
    params: Thomas,
    nx: usize,
    ny: usize,
    dx: f64,
    u: Vec<f64>,
    v: Vec<f64>,
    u2: Vec<f64>,
    v2: Vec<f64>,
}

impl GridSolver {
    /// A grid at the homogeneous steady state.
    pub fn new(params: Thomas, nx: usize, ny: usize, dx: f64) -> Result<Self, RdError> {
        if nx == 0 || ny == 0 {
            return Err(RdError::Shape {
                what: "grid size",
                expected: 1,
                got: 0,
            });
        }
        if !(dx.is_finite() && dx > 0.0) {
            return Err(RdError::BadParameter {
                name: "dx",
                value: dx,
            });
        }
        let (u0, v0) = params.steady_state()?;
        let n = nx * ny;
        Ok(Self {
            params,
            nx,
            ny,
            dx,
            u: vec![u0; n],
            v: vec![v0; n],
            u2: vec![0.0; n],
            v2: vec![0.0; n],
        })
    }

    /// Multiplies every site of both morphogens by `1 + ε`, `ε` uniform in
    /// `[−amplitude, amplitude]`.
    pub fn perturb(&mut self, amplitude: f64, rng: &mut impl Rng) {
        for x in self.u.iter_mut().chain(self.v.iter_mut()) {
            *x *= 1.0 + amplitude * (2.0 * rng.random::<f64>() - 1.0);
        }
    }

    /// Sets the state (row-major, `nx·ny` values each).
    pub fn set_state(&mut self, u: &[f64], v: &[f64]) -> Result<(), RdError> {
        let n = self.nx * self.ny;
        for (what, s) in [("u", u), ("v", v)] {
            if s.len() != n {
                return Err(RdError::Shape {
                    what,
                    expected: n,
                    got: s.len(),
                });
            }
        }
        self.u.copy_from_slice(u);
        self.v.copy_from_slice(v);
        Ok(())
    }

    /// The current `(u, v)`, row-major.
    #[must_use]
    pub fn state(&self) -> (&[f64], &[f64]) {
        (&self.u, &self.v)
    }

    /// Sites along x and y.
    #[must_use]
    pub fn shape(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// The largest stable explicit-Euler step of the diffusion terms,
    /// `dx²/(4·max(1, d))` (the 5-point Laplacian's spectrum lies in `[−8/dx², 0]`).
    #[must_use]
    pub fn stability_limit(&self) -> f64 {
        self.dx * self.dx / (4.0 * self.params.d().max(1.0))
    }

    /// Advances `steps` steps of `dt` (s); errors before any step when `dt` is beyond
    /// [`Self::stability_limit`].
    pub fn run(&mut self, steps: usize, dt: f64) -> Result<(), RdError> {
        let limit = self.stability_limit();
        if !(dt.is_finite() && dt > 0.0 && dt <= limit) {
            return Err(RdError::UnstableStep { dt, limit });
        }
        for _ in 0..steps {
            self.step_unchecked(dt);
        }
        Ok(())
    }

    /// One step; see [`Self::run`].
    pub fn step(&mut self, dt: f64) -> Result<(), RdError> {
        self.run(1, dt)
    }

    fn step_unchecked(&mut self, dt: f64) {
        let (nx, ny) = (self.nx, self.ny);
        let inv = 1.0 / (self.dx * self.dx);
        let p = self.params;
        for j in 0..ny {
            // Zero flux: the missing neighbour mirrors the boundary site.
            let up = j.saturating_sub(1);
            let dn = (j + 1).min(ny - 1);
            let row = |r: usize| r * nx..(r + 1) * nx;
            let (uc, uu, ud) = (&self.u[row(j)], &self.u[row(up)], &self.u[row(dn)]);
            let (vc, vu, vd) = (&self.v[row(j)], &self.v[row(up)], &self.v[row(dn)]);
            let ou = &mut self.u2[j * nx..(j + 1) * nx];
            let ov = &mut self.v2[j * nx..(j + 1) * nx];
            if nx == 1 {
                let lu = (uu[0] + ud[0] - 2.0 * uc[0]) * inv;
                let lv = (vu[0] + vd[0] - 2.0 * vc[0]) * inv;
                (ou[0], ov[0]) = p.euler(uc[0], vc[0], lu, lv, dt);
                continue;
            }
            let edge = |i: usize, l: usize, r: usize| {
                let lu = (uu[i] + ud[i] + uc[l] + uc[r] - 4.0 * uc[i]) * inv;
                let lv = (vu[i] + vd[i] + vc[l] + vc[r] - 4.0 * vc[i]) * inv;
                p.euler(uc[i], vc[i], lu, lv, dt)
            };
            (ou[0], ov[0]) = edge(0, 0, 1);
            (ou[nx - 1], ov[nx - 1]) = edge(nx - 1, nx - 2, nx - 1);
            // Interior: equal-length slices so that the loop vectorises without bounds checks.
            let m = nx - 2;
            let (ul, um, ur) = (&uc[..m], &uc[1..=m], &uc[2..]);
            let (vl, vm, vr) = (&vc[..m], &vc[1..=m], &vc[2..]);
            let (uu, ud, vu, vd) = (&uu[1..=m], &ud[1..=m], &vu[1..=m], &vd[1..=m]);
            let (ou, ov) = (&mut ou[1..=m], &mut ov[1..=m]);
            for k in 0..m {
                let lu = (uu[k] + ud[k] + ul[k] + ur[k] - 4.0 * um[k]) * inv;
                let lv = (vu[k] + vd[k] + vl[k] + vr[k] - 4.0 * vm[k]) * inv;
                (ou[k], ov[k]) = p.euler(um[k], vm[k], lu, lv, dt);
            }
        }
        std::mem::swap(&mut self.u, &mut self.u2);
        std::mem::swap(&mut self.v, &mut self.v2);
    }
}
