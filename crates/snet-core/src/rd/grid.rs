//! Eq. (3.25) on a regular grid: explicit Euler, 5-point Laplacian, zero-flux boundaries.

use super::thomas::{CentreWeights, EulerStep, RdError, Thomas};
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
        for _ in 0..steps / 2 {
            self.two_steps_unchecked(dt);
        }
        if steps % 2 == 1 {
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
        let p = EulerStep::new(&self.params, dt, 1.0 / (self.dx * self.dx));
        let centre = p.centre_weights(4.0);
        let row = |r: usize| r * nx..(r + 1) * nx;
        for j in 0..ny {
            // Zero flux: the missing neighbour mirrors the boundary site.
            let (up, dn) = (j.saturating_sub(1), (j + 1).min(ny - 1));
            let (ou, ov) = (&mut self.u2[row(j)], &mut self.v2[row(j)]);
            row_step(
                &p,
                &centre,
                [&self.u[row(up)], &self.u[row(j)], &self.u[row(dn)]],
                [&self.v[row(up)], &self.v[row(j)], &self.v[row(dn)]],
                ou,
                ov,
            );
        }
        std::mem::swap(&mut self.u, &mut self.u2);
        std::mem::swap(&mut self.v, &mut self.v2);
    }

    /// Two steps in one sweep (temporal blocking): the first step's rows go to a ring of three
    /// row buffers and the second step reads them while they are still in cache, so each pair
    /// of steps streams the grid through memory once. Bitwise equal to two single steps.
    fn two_steps_unchecked(&mut self, dt: f64) {
        let (nx, ny) = (self.nx, self.ny);
        let p = EulerStep::new(&self.params, dt, 1.0 / (self.dx * self.dx));
        let centre = p.centre_weights(4.0);
        let row = |r: usize| r * nx..(r + 1) * nx;
        let mut ring_u = vec![0.0; 3 * nx];
        let mut ring_v = vec![0.0; 3 * nx];
        let slot = |r: usize| (r % 3) * nx..(r % 3 + 1) * nx;
        for j in 0..=ny {
            if j < ny {
                let (up, dn) = (j.saturating_sub(1), (j + 1).min(ny - 1));
                let mut ou = std::mem::take(&mut ring_u);
                let mut ov = std::mem::take(&mut ring_v);
                row_step(
                    &p,
                    &centre,
                    [&self.u[row(up)], &self.u[row(j)], &self.u[row(dn)]],
                    [&self.v[row(up)], &self.v[row(j)], &self.v[row(dn)]],
                    &mut ou[slot(j)],
                    &mut ov[slot(j)],
                );
                ring_u = ou;
                ring_v = ov;
            }
            if j >= 1 {
                let r = j - 1;
                let (up, dn) = (r.saturating_sub(1), (r + 1).min(ny - 1));
                row_step(
                    &p,
                    &centre,
                    [&ring_u[slot(up)], &ring_u[slot(r)], &ring_u[slot(dn)]],
                    [&ring_v[slot(up)], &ring_v[slot(r)], &ring_v[slot(dn)]],
                    &mut self.u2[row(r)],
                    &mut self.v2[row(r)],
                );
            }
        }
        std::mem::swap(&mut self.u, &mut self.u2);
        std::mem::swap(&mut self.v, &mut self.v2);
    }
}

/// One row of one step: `u`/`v` are the rows above, at and below (mirrored at the grid's
/// edges), `ou`/`ov` the new row.
#[inline]
fn row_step(
    p: &EulerStep,
    centre: &CentreWeights,
    u: [&[f64]; 3],
    v: [&[f64]; 3],
    ou: &mut [f64],
    ov: &mut [f64],
) {
    let [uu, uc, ud] = u;
    let [vu, vc, vd] = v;
    let nx = uc.len();
    if nx == 1 {
        let lu = uu[0] + ud[0] - 2.0 * uc[0];
        let lv = vu[0] + vd[0] - 2.0 * vc[0];
        (ou[0], ov[0]) = p.apply(uc[0], vc[0], lu, lv);
        return;
    }
    let edge = |i: usize, l: usize, r: usize| {
        let lu = uu[i] + ud[i] + uc[l] + uc[r] - 4.0 * uc[i];
        let lv = vu[i] + vd[i] + vc[l] + vc[r] - 4.0 * vc[i];
        p.apply(uc[i], vc[i], lu, lv)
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
        let nu = (uu[k] + ud[k]) + (ul[k] + ur[k]);
        let nv = (vu[k] + vd[k]) + (vl[k] + vr[k]);
        (ou[k], ov[k]) = p.apply_neighbour_sums(um[k], vm[k], nu, nv, centre);
    }
}
