//! Eq. (3.25) on an irregular s-element layout: a distance-weighted graph Laplacian over radio
//! neighbours, as a sliced-ELLPACK solver and as a node-local program with its driver.
//!
//! The Laplacian at s-element i is `Lᵢu = Σⱼ wᵢⱼ(uⱼ − uᵢ)` over its neighbours j at measured
//! distances `dᵢⱼ`, with `wᵢⱼ = 1/dᵢⱼ²`: on a square grid of spacing h with 4-neighbours this
//! is the 5-point Laplacian, and a missing neighbour is a zero-flux boundary. Explicit Euler is
//! stable for `dt ≤ 1/(max(1, d)·maxᵢ Σⱼ wᵢⱼ)` (Gershgorin: the spectrum of L lies in
//! `[−2·maxᵢ Σⱼ wᵢⱼ, 0]`).
//!
//! The Laplacian is stored in the sliced-ELLPACK layout of [`super::sell`] (which also runs
//! the sweeps); weights are stored as `f32` (7 significant digits of `1/d²`, far finer than
//! any range measurement) and accumulated in `f64`, and every value equals the node
//! program's ([`RdNode`]) to the bit.

use super::sell::{Kernels, LANES, Layout, Stencil};
use super::thomas::{EulerStep, RdError, Thomas};
use rand::{Rng, RngExt};

/// Sliced-ELLPACK graph Laplacian and the state of every s-element.
pub struct GraphSolver {
    params: Thomas,
    /// Number of s-elements (the state is padded to whole chunks).
    n: usize,
    layout: Layout,
    uv: Vec<[f64; 2]>,
    uv2: Vec<[f64; 2]>,
    /// Scratch of the two-step sweeps.
    ring: Vec<[f64; 2]>,
    limit: f64,
}

impl GraphSolver {
    /// Builds the Laplacian from each s-element's neighbour list `(index, distance m)`; the
    /// state starts at the homogeneous steady state. Neighbour lists need not be symmetric.
    pub fn new(params: Thomas, neighbours: &[Vec<(usize, f64)>]) -> Result<Self, RdError> {
        let n = neighbours.len();
        let too_many = |what, got| RdError::Shape {
            what,
            expected: u32::MAX as usize,
            got,
        };
        if n >= u32::MAX as usize - LANES {
            return Err(too_many("nodes", n));
        }
        let mut diag = Vec::with_capacity(n.next_multiple_of(LANES));
        let mut max_row = 0.0f64;
        let mut bandwidth = 0usize;
        for (i, list) in neighbours.iter().enumerate() {
            let mut row = 0.0;
            for &(j, d) in list {
                if j >= n || j == i || !(d.is_finite() && d > 0.0) {
                    return Err(RdError::BadNeighbour {
                        node: i,
                        neighbour: j,
                        distance: d,
                    });
                }
                bandwidth = bandwidth.max(i.abs_diff(j));
                row += f64::from((1.0 / (d * d)) as f32);
            }
            max_row = max_row.max(row);
            diag.push(row);
        }
        let padded = n.next_multiple_of(LANES);
        diag.resize(padded, 0.0);
        let mut chunk_start = vec![0u32];
        let (mut index, mut weight) = (Vec::new(), Vec::new());
        let (mut stencil, mut deltas) = (Vec::new(), Vec::new());
        for c in 0..padded / LANES {
            let lists = (0..LANES).map(|l| neighbours.get(c * LANES + l));
            let width = lists
                .clone()
                .map(|x| x.map_or(0, Vec::len))
                .max()
                .unwrap_or(0);
            for k in 0..width {
                for (l, list) in lists.clone().enumerate() {
                    match list.and_then(|x| x.get(k)) {
                        Some(&(j, d)) => {
                            index.push(j as u32);
                            weight.push((1.0 / (d * d)) as f32);
                        }
                        None => {
                            index.push((c * LANES + l) as u32);
                            weight.push(0.0);
                        }
                    }
                }
            }
            let start = *chunk_start.last().unwrap_or(&0) as usize;
            stencil.push(Stencil::detect(
                c,
                &index[start..],
                &weight[start..],
                diag[c * LANES],
                &mut deltas,
            ));
            chunk_start
                .push(u32::try_from(index.len()).map_err(|_| too_many("edges", index.len()))?);
        }
        let (u0, v0) = params.steady_state()?;
        let limit = if max_row > 0.0 {
            1.0 / (params.d().max(1.0) * max_row)
        } else {
            f64::INFINITY
        };
        Ok(Self {
            params,
            n,
            layout: Layout {
                chunk_start,
                index,
                weight,
                stencil,
                deltas,
                diag,
                bandwidth,
            },
            uv: vec![[u0, v0]; padded],
            uv2: vec![[u0, v0]; padded],
            ring: Vec::new(),
            limit,
        })
    }

    /// Multiplies every value by `1 + ε`, `ε` uniform in `[−amplitude, amplitude]`.
    pub fn perturb(&mut self, amplitude: f64, rng: &mut impl Rng) {
        for s in &mut self.uv[..self.n] {
            for x in s.iter_mut() {
                *x *= 1.0 + amplitude * (2.0 * rng.random::<f64>() - 1.0);
            }
        }
    }

    /// Sets the state, one `[u, v]` per s-element.
    pub fn set_state(&mut self, uv: &[[f64; 2]]) -> Result<(), RdError> {
        if uv.len() != self.n {
            return Err(RdError::Shape {
                what: "state",
                expected: self.n,
                got: uv.len(),
            });
        }
        self.uv[..self.n].copy_from_slice(uv);
        Ok(())
    }

    /// The state, one `[u, v]` per s-element.
    #[must_use]
    pub fn state(&self) -> &[[f64; 2]] {
        &self.uv[..self.n]
    }

    /// The largest stable explicit-Euler step.
    #[must_use]
    pub fn stability_limit(&self) -> f64 {
        self.limit
    }

    /// `maxᵢⱼ |i − j|` over the edges: how far apart neighbours are in the node order (number
    /// s-elements in spatial order, e.g. row by row, to keep it small and the gathers local).
    #[must_use]
    pub fn bandwidth(&self) -> usize {
        self.layout.bandwidth
    }

    /// The share of s-elements whose chunk runs as a stencil (one offset and one weight per
    /// column instead of eight indices and eight weights): 1 − O(1/n) on an `n × n` grid graph
    /// numbered row by row, 0 on an irregular layout.
    #[must_use]
    pub fn stencil_share(&self) -> f64 {
        let st = &self.layout.stencil;
        st.iter().filter(|s| s.is_some()).count() as f64 / st.len().max(1) as f64
    }

    /// Advances `steps` steps of `dt` (s); errors before any step when `dt` is beyond
    /// [`Self::stability_limit`].
    pub fn run(&mut self, steps: usize, dt: f64) -> Result<(), RdError> {
        if !(dt.is_finite() && dt > 0.0 && dt <= self.limit) {
            return Err(RdError::UnstableStep {
                dt,
                limit: self.limit,
            });
        }
        let p = EulerStep::new(&self.params, dt, 1.0);
        let (uv, uv2, ring) = (&mut self.uv, &mut self.uv2, &mut self.ring);
        self.layout.run(&p, steps, uv, uv2, ring, Kernels::Widest);
        Ok(())
    }

    /// [`Self::run`] with the SSE2 kernel on any CPU (tests compare it with the AVX one).
    #[cfg(test)]
    pub(crate) fn run_sse2(&mut self, steps: usize, dt: f64) {
        let p = EulerStep::new(&self.params, dt, 1.0);
        let (uv, uv2, ring) = (&mut self.uv, &mut self.uv2, &mut self.ring);
        self.layout.run(&p, steps, uv, uv2, ring, Kernels::Sse2);
    }

    /// The same system as node-local programs, one per s-element, at the current state.
    #[must_use]
    pub fn nodes(&self) -> Vec<RdNode> {
        (0..self.n)
            .map(|i| {
                let (c, l) = (i / LANES, i % LANES);
                let lay = &self.layout;
                let (a, b) = (lay.chunk_start[c] as usize, lay.chunk_start[c + 1] as usize);
                let neighbours: Vec<(usize, f32)> = (a + l..b)
                    .step_by(LANES)
                    .map(|s| (lay.index[s] as usize, lay.weight[s]))
                    .filter(|&(j, _)| j != i)
                    .collect();
                let [u, v] = self.uv[i];
                RdNode {
                    u,
                    v,
                    received: vec![None; neighbours.len()],
                    neighbours,
                    forcing: (0.0, 0.0),
                }
            })
            .collect()
    }
}

/// One s-element running eq. (3.25) locally: it broadcasts its `(u, v)` each period, keeps the
/// last values heard from each neighbour, and integrates one Euler step per tick. A neighbour
/// not heard from (a lost message) counts as having this s-element's own value: zero flux on
/// that edge for that step.
#[derive(Clone, Debug, PartialEq)]
pub struct RdNode {
    /// Activator concentration.
    pub u: f64,
    /// Inhibitor concentration.
    pub v: f64,
    neighbours: Vec<(usize, f32)>,
    received: Vec<Option<(f64, f64)>>,
    /// A constant source term `(f_u, f_v)` (per unit time) added to eq. (3.25) at this
    /// s-element: a spatial forcing, zero by default ([`RdNode::set_forcing`]).
    forcing: (f64, f64),
}

impl RdNode {
    /// The message this s-element broadcasts: its current `(u, v)`.
    #[must_use]
    pub fn broadcast(&self) -> (f64, f64) {
        (self.u, self.v)
    }

    /// Neighbour indices (into the driver's node list), in Laplacian order.
    pub fn neighbours(&self) -> impl Iterator<Item = usize> + '_ {
        self.neighbours.iter().map(|&(j, _)| j)
    }

    /// Records the values broadcast by neighbour `from` (ignored if `from` is no neighbour).
    pub fn on_message(&mut self, from: usize, uv: (f64, f64)) {
        if let Some(k) = self.neighbours.iter().position(|&(j, _)| j == from) {
            self.received[k] = Some(uv);
        }
    }

    /// Adds the constant source term `(f_u, f_v)` (concentration per unit time) to this
    /// s-element's equations: `u_t = γ f(u, v) + ∇²u + f_u`, likewise for `v`. A forcing that
    /// varies in space as `cos(k·x)` with `|k|` near the fastest-growing Turing wavenumber
    /// locks the Turing stripes to its wavelength and orientation (spatially periodic forcing
    /// of Turing structures: Dolnik, Berenstein, Zhabotinsky and Epstein, Phys. Rev. Lett. 87,
    /// 238301, 2001).
    pub fn set_forcing(&mut self, f_u: f64, f_v: f64) {
        self.forcing = (f_u, f_v);
    }

    /// Integrates one step with the values heard since the last tick, then forgets them.
    pub fn on_tick(&mut self, params: &Thomas, dt: f64) {
        let (mut su, mut sv, mut sw) = (0.0, 0.0, 0.0);
        for (&(_, w), r) in self.neighbours.iter().zip(self.received.iter_mut()) {
            let w = f64::from(w);
            let (uj, vj) = r.take().unwrap_or((self.u, self.v));
            su += w * uj;
            sv += w * vj;
            sw += w;
        }
        // Σw in edge order, as the graph solver precomputes it.
        let p = EulerStep::new(params, dt, 1.0);
        (self.u, self.v) = p.apply(self.u, self.v, su - sw * self.u, sv - sw * self.v);
        if self.forcing != (0.0, 0.0) {
            self.u += dt * self.forcing.0;
            self.v += dt * self.forcing.1;
        }
    }
}

/// Synchronous-rounds driver with perfect delivery: each round every s-element broadcasts to
/// its neighbours, then every s-element ticks once. Returns the number of messages delivered.
/// Errors before any round when `dt` exceeds some s-element's local stability bound
/// `1/(max(1, d)·Σⱼ wᵢⱼ)` (whose minimum is the global bound of [`GraphSolver`]).
pub fn run_rounds(
    nodes: &mut [RdNode],
    params: &Thomas,
    dt: f64,
    rounds: usize,
) -> Result<usize, RdError> {
    let max_row = nodes
        .iter()
        .map(|n| n.neighbours.iter().map(|&(_, w)| f64::from(w)).sum::<f64>())
        .fold(0.0, f64::max);
    let limit = if max_row > 0.0 {
        1.0 / (params.d().max(1.0) * max_row)
    } else {
        f64::INFINITY
    };
    if !(dt.is_finite() && dt > 0.0 && dt <= limit) {
        return Err(RdError::UnstableStep { dt, limit });
    }
    let mut delivered = 0;
    let mut outbox = Vec::with_capacity(nodes.len());
    for _ in 0..rounds {
        outbox.clear();
        outbox.extend(nodes.iter().map(RdNode::broadcast));
        for node in nodes.iter_mut() {
            for k in 0..node.neighbours.len() {
                let j = node.neighbours[k].0;
                node.received[k] = Some(outbox[j]);
                delivered += 1;
            }
        }
        for node in nodes.iter_mut() {
            node.on_tick(params, dt);
        }
    }
    Ok(delivered)
}
