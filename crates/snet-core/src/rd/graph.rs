//! Eq. (3.25) on an irregular s-element layout: a distance-weighted graph Laplacian over radio
//! neighbours, as a sliced-ELLPACK solver and as a node-local program with its driver.
//!
//! The Laplacian at s-element i is `Lᵢu = Σⱼ wᵢⱼ(uⱼ − uᵢ)` over its neighbours j at measured
//! distances `dᵢⱼ`, with `wᵢⱼ = 1/dᵢⱼ²`: on a square grid of spacing h with 4-neighbours this
//! is the 5-point Laplacian, and a missing neighbour is a zero-flux boundary. Explicit Euler is
//! stable for `dt ≤ 1/(max(1, d)·maxᵢ Σⱼ wᵢⱼ)` (Gershgorin: the spectrum of L lies in
//! `[−2·maxᵢ Σⱼ wᵢⱼ, 0]`).
//!
//! Layout (SELL-C, C = [`LANES`]): s-elements are taken in chunks of `C` consecutive ones; a
//! chunk stores its neighbour lists column by column (`C` first neighbours, then `C` second
//! ones, …), padded to its longest list with zero-weight self-edges, so one pass over a
//! column updates `C` s-elements at once and the reaction term runs two s-elements per SIMD
//! operation (`wide::f64x2`, SSE2 on x86-64). Sums keep the edge order of each list, so every
//! value equals the node program's ([`RdNode`]) to the bit. Weights are stored as `f32`
//! (7 significant digits of `1/d²`, far finer than any range measurement) and accumulated in
//! `f64`.

use super::thomas::{EulerStep, RdError, Thomas};
use rand::{Rng, RngExt};
use wide::f64x2;

/// S-elements per chunk of the sliced layout.
pub const LANES: usize = 8;

/// Sliced-ELLPACK graph Laplacian and the state of every s-element.
pub struct GraphSolver {
    params: Thomas,
    /// Number of s-elements (the state is padded to whole chunks).
    n: usize,
    /// Start of each chunk's columns in `index`/`weight` (`chunks + 1` entries).
    chunk_start: Vec<u32>,
    /// Neighbour index per slot (column-major within a chunk; padding points at the node).
    index: Vec<u32>,
    /// Weight per slot (0 for padding).
    weight: Vec<f32>,
    /// `Σⱼ wᵢⱼ` per node, summed in edge order in `f64` (as [`RdNode`] sums it).
    diag: Vec<f64>,
    uv: Vec<[f64; 2]>,
    uv2: Vec<[f64; 2]>,
    limit: f64,
    /// `maxᵢⱼ |i − j|` over the edges.
    bandwidth: usize,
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
            chunk_start,
            index,
            weight,
            diag,
            uv: vec![[u0, v0]; padded],
            uv2: vec![[u0, v0]; padded],
            limit,
            bandwidth,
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
        for _ in 0..steps {
            self.step(&p);
        }
        Ok(())
    }

    /// One step of every chunk: the neighbour sums column by column, then eq. (3.26)'s
    /// reaction and the Euler update two s-elements at a time, in exactly the operation order
    /// of [`EulerStep::apply`].
    fn step(&mut self, p: &EulerStep) {
        let uv = &self.uv[..];
        let one = f64x2::splat(1.0);
        let (grho, k) = (f64x2::splat(p.grho), f64x2::splat(p.k));
        let (a0, a1, su) = (f64x2::splat(p.a0), f64x2::splat(p.a1), f64x2::splat(p.su));
        let (b0, b1, sv) = (f64x2::splat(p.b0), f64x2::splat(p.b1), f64x2::splat(p.sv));
        for (c, out) in self.uv2.chunks_exact_mut(LANES).enumerate() {
            let (a, b) = (
                self.chunk_start[c] as usize,
                self.chunk_start[c + 1] as usize,
            );
            let mut acc = [f64x2::ZERO; LANES];
            for (col, w) in self.index[a..b]
                .chunks_exact(LANES)
                .zip(self.weight[a..b].chunks_exact(LANES))
            {
                for l in 0..LANES {
                    acc[l] += f64x2::splat(f64::from(w[l])) * f64x2::from(uv[col[l] as usize]);
                }
            }
            let own = &uv[c * LANES..(c + 1) * LANES];
            let diag = &self.diag[c * LANES..(c + 1) * LANES];
            for h in 0..LANES / 2 {
                let (l0, l1) = (2 * h, 2 * h + 1);
                let (s0, s1) = (acc[l0].to_array(), acc[l1].to_array());
                let u = f64x2::from([own[l0][0], own[l1][0]]);
                let v = f64x2::from([own[l0][1], own[l1][1]]);
                let sw = f64x2::from([diag[l0], diag[l1]]);
                let lu = f64x2::from([s0[0], s1[0]]) - sw * u;
                let lv = f64x2::from([s0[1], s1[1]]) - sw * v;
                let gh = grho * u * v / (one + u * (one + k * u));
                let nu = (a0 + a1 * u - gh + su * lu).to_array();
                let nv = (b0 + b1 * v - gh + sv * lv).to_array();
                out[l0] = [nu[0], nv[0]];
                out[l1] = [nu[1], nv[1]];
            }
        }
        std::mem::swap(&mut self.uv, &mut self.uv2);
    }

    /// The same system as node-local programs, one per s-element, at the current state.
    #[must_use]
    pub fn nodes(&self) -> Vec<RdNode> {
        (0..self.n)
            .map(|i| {
                let (c, l) = (i / LANES, i % LANES);
                let (a, b) = (
                    self.chunk_start[c] as usize,
                    self.chunk_start[c + 1] as usize,
                );
                let neighbours: Vec<(usize, f32)> = (a + l..b)
                    .step_by(LANES)
                    .map(|s| (self.index[s] as usize, self.weight[s]))
                    .filter(|&(j, _)| j != i)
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
