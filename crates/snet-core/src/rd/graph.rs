//! Eq. (3.25) on an irregular s-element layout: a distance-weighted graph Laplacian over radio
//! neighbours, as a compressed-row solver and as a node-local program with its driver.
//!
//! The Laplacian at s-element i is `Lᵢu = Σⱼ wᵢⱼ(uⱼ − uᵢ)` over its neighbours j at measured
//! distances `dᵢⱼ`, with `wᵢⱼ = 1/dᵢⱼ²`: on a square grid of spacing h with 4-neighbours this
//! is the 5-point Laplacian, and a missing neighbour is a zero-flux boundary. Explicit Euler is
//! stable for `dt ≤ 1/(max(1, d)·maxᵢ Σⱼ wᵢⱼ)` (Gershgorin: the spectrum of L lies in
//! `[−2·maxᵢ Σⱼ wᵢⱼ, 0]`).
//!
//! Weights are stored as `f32` (7 significant digits of `1/d²`, far finer than any range
//! measurement) and accumulated in `f64`; this keeps the step's memory traffic low.

use super::thomas::{EulerStep, RdError, Thomas};
use rand::{Rng, RngExt};

/// Compressed-row graph Laplacian and the state of every s-element.
pub struct GraphSolver {
    params: Thomas,
    offsets: Vec<u32>,
    /// `(neighbour, weight)` per edge, row by row.
    edges: Vec<(u32, f32)>,
    /// `Σⱼ wᵢⱼ` per node, summed in edge order in `f64` (as [`RdNode`] sums it).
    diag: Vec<f64>,
    uv: Vec<[f64; 2]>,
    uv2: Vec<[f64; 2]>,
    limit: f64,
    /// `maxᵢⱼ |i − j|` over the edges.
    bandwidth: usize,
}

/// Two-step sweeps keep a ring of about `2·bandwidth + 1` intermediate states; beyond this many
/// (16 MiB) they would not stay in cache, and single steps are used.
const MAX_RING: usize = 1 << 20;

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
        if n >= u32::MAX as usize {
            return Err(too_many("nodes", n));
        }
        let mut offsets = Vec::with_capacity(n + 1);
        let mut edges: Vec<(u32, f32)> = Vec::new();
        let mut diag = Vec::with_capacity(n);
        let mut max_row = 0.0f64;
        let mut bandwidth = 0usize;
        offsets.push(0u32);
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
                let w = (1.0 / (d * d)) as f32;
                bandwidth = bandwidth.max(i.abs_diff(j));
                edges.push((j as u32, w));
                row += f64::from(w);
            }
            max_row = max_row.max(row);
            diag.push(row);
            offsets.push(u32::try_from(edges.len()).map_err(|_| too_many("edges", edges.len()))?);
        }
        let (u0, v0) = params.steady_state()?;
        let limit = if max_row > 0.0 {
            1.0 / (params.d().max(1.0) * max_row)
        } else {
            f64::INFINITY
        };
        Ok(Self {
            params,
            offsets,
            edges,
            diag,
            uv: vec![[u0, v0]; n],
            uv2: vec![[0.0; 2]; n],
            limit,
            bandwidth,
        })
    }

    /// Multiplies every value by `1 + ε`, `ε` uniform in `[−amplitude, amplitude]`.
    pub fn perturb(&mut self, amplitude: f64, rng: &mut impl Rng) {
        for s in &mut self.uv {
            for x in s.iter_mut() {
                *x *= 1.0 + amplitude * (2.0 * rng.random::<f64>() - 1.0);
            }
        }
    }

    /// Sets the state, one `[u, v]` per s-element.
    pub fn set_state(&mut self, uv: &[[f64; 2]]) -> Result<(), RdError> {
        if uv.len() != self.uv.len() {
            return Err(RdError::Shape {
                what: "state",
                expected: self.uv.len(),
                got: uv.len(),
            });
        }
        self.uv.copy_from_slice(uv);
        Ok(())
    }

    /// The state, one `[u, v]` per s-element.
    #[must_use]
    pub fn state(&self) -> &[[f64; 2]] {
        &self.uv
    }

    /// The largest stable explicit-Euler step.
    #[must_use]
    pub fn stability_limit(&self) -> f64 {
        self.limit
    }

    /// `maxᵢⱼ |i − j|` over the edges: how far apart neighbours are in the node order. Two
    /// steps share one sweep through memory when it is small (number s-elements in spatial
    /// order, e.g. row by row, to keep it so).
    #[must_use]
    pub fn bandwidth(&self) -> usize {
        self.bandwidth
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
        let ring = (2 * self.bandwidth + 1).next_power_of_two();
        let mut rest = steps;
        if ring <= MAX_RING && rest >= 2 {
            let mut buf = vec![[0.0; 2]; ring];
            while rest >= 2 {
                self.two_steps(&p, &mut buf);
                rest -= 2;
            }
        }
        for _ in 0..rest {
            self.step(&p);
        }
        Ok(())
    }

    /// The new state of node `i` (state `own`), reading neighbour states through `at`.
    #[inline(always)]
    fn node_step(
        &self,
        p: &EulerStep,
        i: usize,
        own: [f64; 2],
        at: impl Fn(usize) -> [f64; 2],
    ) -> [f64; 2] {
        let (a, b) = (self.offsets[i] as usize, self.offsets[i + 1] as usize);
        let (mut su, mut sv) = (0.0, 0.0);
        for &(j, w) in &self.edges[a..b] {
            let w = f64::from(w);
            let [uj, vj] = at(j as usize);
            su += w * uj;
            sv += w * vj;
        }
        let sw = self.diag[i];
        let [u, v] = own;
        let (nu, nv) = p.apply(u, v, su - sw * u, sv - sw * v);
        [nu, nv]
    }

    fn step(&mut self, p: &EulerStep) {
        let mut out = std::mem::take(&mut self.uv2);
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.node_step(p, i, self.uv[i], |j| self.uv[j]);
        }
        self.uv2 = out;
        std::mem::swap(&mut self.uv, &mut self.uv2);
    }

    /// Two steps in one sweep: the first step of node `k` goes into a ring buffer at
    /// `k mod ring`, and the second step of node `k − bandwidth` reads its neighbours (all
    /// within `bandwidth` of it) from the ring while they are still in cache. Bitwise equal to
    /// two single steps.
    fn two_steps(&mut self, p: &EulerStep, ring: &mut [[f64; 2]]) {
        let n = self.uv.len();
        let w = self.bandwidth;
        let mask = ring.len() - 1;
        // `j & mask` is provably inside a slice of length `mask + 1`: no bounds checks there.
        let ring = &mut ring[..=mask];
        let mut out = std::mem::take(&mut self.uv2);
        let uv = &self.uv[..];
        for pos in 0..n + w {
            if pos < n {
                ring[pos & mask] = self.node_step(p, pos, uv[pos], |j| uv[j]);
            }
            if pos >= w {
                let b = pos - w;
                let r: &[[f64; 2]] = ring;
                out[b] = self.node_step(p, b, r[b & mask], |j| r[j & mask]);
            }
        }
        self.uv2 = out;
        std::mem::swap(&mut self.uv, &mut self.uv2);
    }

    /// The same system as node-local programs, one per s-element, at the current state.
    #[must_use]
    pub fn nodes(&self) -> Vec<RdNode> {
        (0..self.uv.len())
            .map(|i| {
                let (a, b) = (self.offsets[i] as usize, self.offsets[i + 1] as usize);
                let neighbours: Vec<(usize, f32)> = self.edges[a..b]
                    .iter()
                    .map(|&(j, w)| (j as usize, w))
                    .collect();
                let [u, v] = self.uv[i];
                RdNode {
                    u,
                    v,
                    received: vec![None; neighbours.len()],
                    neighbours,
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
