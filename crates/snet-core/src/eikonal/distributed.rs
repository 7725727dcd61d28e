//! The distributed Eikonal equation of thesis §3.3.1, over an irregular s-element layout.
//!
//! The thesis's three rules: every s-element starts at `T = ∞`; when the neighbours its value
//! depends on become known it computes its value (upwind); it then passes the value on. Here
//! each s-element knows only measured distances: to its radio neighbours, and between pairs of
//! them (heard in their range responses). Its value is the smallest of
//!
//! - the edge update `T_j + d_ij/F_i` for each neighbour j, and
//! - the triangle update for each pair of neighbours j, k in range of each other: the plane
//!   wave through `(j, T_j)` and `(k, T_k)` with slowness `1/F_i`, valid when its
//!   characteristic through i crosses the segment jk (the unstructured-mesh update of Kimmel &
//!   Sethian, *Computing geodesic paths on manifolds*, PNAS 95, 1998). The triangle's shape
//!   comes from the three distances, as in eq. (3.10)–(3.11).
//!
//! [`EikonalNode`] is the node-local program; [`EikonalNetwork`] is the synchronous-rounds
//! driver with perfect delivery (the simulator runs the same program over its radio).

use super::error::EikonalError;

/// Changes smaller than this (relative) are not passed on, so rounding cannot keep the network
/// busy.
const CHANGE_TOL: f64 = 1e-12;

/// One s-element's Eikonal program.
#[derive(Clone, Debug, PartialEq)]
pub struct EikonalNode {
    value: f64,
    speed: f64,
    /// Neighbour indices and distances (m), by slot.
    neighbours: Vec<(usize, f64)>,
    /// Last value heard per slot.
    heard: Vec<f64>,
    /// For each slot j: the slots k in range of j, with `d_jk` (m).
    pairs: Vec<Vec<(usize, f64)>>,
}

impl EikonalNode {
    /// A node with speed `F > 0` (m/s), its neighbours `(index, distance)` and, per
    /// neighbour slot, the other slots in range of it with their distance.
    pub fn new(speed: f64, neighbours: Vec<(usize, f64)>, pairs: Vec<Vec<(usize, f64)>>) -> Self {
        let n = neighbours.len();
        Self {
            value: f64::INFINITY,
            speed,
            neighbours,
            heard: vec![f64::INFINITY; n],
            pairs,
        }
    }

    /// The current arrival time (s; `∞` until known).
    #[must_use]
    pub fn value(&self) -> f64 {
        self.value
    }

    /// Makes this node a source with arrival time `time`; returns whether it must broadcast.
    pub fn set_source(&mut self, time: f64) -> bool {
        self.lower(time)
    }

    /// The neighbour indices, by slot.
    pub fn neighbours(&self) -> impl Iterator<Item = usize> + '_ {
        self.neighbours.iter().map(|&(j, _)| j)
    }

    fn lower(&mut self, t: f64) -> bool {
        if t < self.value - CHANGE_TOL * (1.0 + t.abs()) {
            self.value = t;
            true
        } else {
            false
        }
    }

    /// Receives neighbour `from`'s value; returns whether this node's value dropped (then it
    /// broadcasts). Only the updates that involve `from` can have changed.
    pub fn on_message(&mut self, from: usize, value: f64) -> bool {
        let Some(slot) = self.neighbours.iter().position(|&(j, _)| j == from) else {
            return false;
        };
        if value.is_nan() || value >= self.heard[slot] {
            return false;
        }
        self.heard[slot] = value;
        let d_ij = self.neighbours[slot].1;
        let slowness = 1.0 / self.speed;
        let mut best = value + d_ij * slowness;
        for &(k, d_jk) in &self.pairs[slot] {
            let tk = self.heard[k];
            if tk.is_finite() {
                let d_ik = self.neighbours[k].1;
                if let Some(t) = triangle_update(value, tk, d_ij, d_ik, d_jk, slowness) {
                    best = best.min(t);
                }
            }
        }
        self.lower(best)
    }
}

/// The plane-wave update of node i from j (time `tj`) and k (time `tk`) with the triangle's
/// sides `d_ij`, `d_ik`, `d_jk` and slowness `s = 1/F`; `None` when the characteristic through i
/// does not cross the segment jk or the triangle is degenerate.
#[must_use]
pub fn triangle_update(tj: f64, tk: f64, d_ij: f64, d_ik: f64, d_jk: f64, s: f64) -> Option<f64> {
    // j at the origin, k at (d_jk, 0), i above the x-axis (eq. 3.10–3.11 with the roles of
    // the points exchanged).
    let x = (d_jk * d_jk + d_ij * d_ij - d_ik * d_ik) / (2.0 * d_jk);
    let y2 = d_ij * d_ij - x * x;
    if y2.is_nan() || y2 <= 0.0 {
        return None;
    }
    let y = y2.sqrt();
    let gx = (tk - tj) / d_jk;
    let gy2 = s * s - gx * gx;
    if gy2.is_nan() || gy2 <= 0.0 {
        return None;
    }
    let gy = gy2.sqrt();
    // Foot of the characteristic through i on the line jk.
    let foot = x - y * gx / gy;
    if !(0.0..=d_jk).contains(&foot) {
        return None;
    }
    Some(tj + gx * x + gy * y)
}

/// Rounds and messages of one distributed solve.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct RoundStats {
    /// Rounds in which at least one node broadcast.
    pub rounds: usize,
    /// Broadcasts (one radio message each).
    pub broadcasts: usize,
    /// Deliveries (one per neighbour that heard a broadcast).
    pub deliveries: usize,
}

/// The synchronous-rounds driver: every node that changed in a round broadcasts its value,
/// and every neighbour hears it before the next round.
#[derive(Clone, Debug, PartialEq)]
pub struct EikonalNetwork {
    nodes: Vec<EikonalNode>,
}

impl EikonalNetwork {
    /// Builds the nodes from symmetric neighbour lists `(index, distance m)` and speeds (m/s).
    /// Each node learns the distances between its neighbours from their own lists.
    pub fn new(neighbours: &[Vec<(usize, f64)>], speed: &[f64]) -> Result<Self, EikonalError> {
        let n = neighbours.len();
        if speed.len() != n {
            return Err(EikonalError::LengthMismatch {
                what: "speed",
                got: speed.len(),
                expected: n,
            });
        }
        if let Some(i) = speed.iter().position(|f| !(f.is_finite() && *f > 0.0)) {
            return Err(EikonalError::BadSpeed {
                index: i,
                value: speed[i],
            });
        }
        let mut sorted: Vec<Vec<(usize, f64)>> = neighbours.to_vec();
        for (i, list) in sorted.iter_mut().enumerate() {
            if let Some(&(j, d)) = list
                .iter()
                .find(|&&(j, d)| j >= n || j == i || !(d.is_finite() && d > 0.0))
            {
                return Err(EikonalError::BadNeighbour {
                    node: i,
                    neighbour: j,
                    distance: d,
                });
            }
            list.sort_by_key(|&(j, _)| j);
        }
        let dist = |a: usize, b: usize| -> Option<f64> {
            let l = &sorted[a];
            l.binary_search_by_key(&b, |&(j, _)| j).ok().map(|k| l[k].1)
        };
        let nodes = (0..n)
            .map(|i| {
                let nb = sorted[i].clone();
                let pairs = nb
                    .iter()
                    .map(|&(j, _)| {
                        nb.iter()
                            .enumerate()
                            .filter_map(|(slot, &(k, _))| {
                                (k != j).then(|| dist(j, k).map(|d| (slot, d))).flatten()
                            })
                            .collect()
                    })
                    .collect();
                EikonalNode::new(speed[i], nb, pairs)
            })
            .collect();
        Ok(Self { nodes })
    }

    /// The nodes.
    #[must_use]
    pub fn nodes(&self) -> &[EikonalNode] {
        &self.nodes
    }

    /// The nodes, to run them elsewhere (over a simulated radio).
    #[must_use]
    pub fn into_nodes(self) -> Vec<EikonalNode> {
        self.nodes
    }

    /// Arrival times (s), one per node.
    #[must_use]
    pub fn values(&self) -> Vec<f64> {
        self.nodes.iter().map(EikonalNode::value).collect()
    }

    /// Runs from `sources` (`(node, time)`) until no node changes, or `max_rounds`.
    pub fn run(
        &mut self,
        sources: &[(usize, f64)],
        max_rounds: usize,
    ) -> Result<RoundStats, EikonalError> {
        if sources.is_empty() {
            return Err(EikonalError::NoSource);
        }
        let mut active = Vec::new();
        for (k, &(i, t)) in sources.iter().enumerate() {
            if i >= self.nodes.len() {
                return Err(EikonalError::SeedOutside(k));
            }
            if !(t.is_finite() && t >= 0.0) {
                return Err(EikonalError::BadSeedTime { index: k, time: t });
            }
            if self.nodes[i].set_source(t) {
                active.push(i);
            }
        }
        active.sort_unstable();
        active.dedup();
        let mut stats = RoundStats::default();
        let mut next = Vec::new();
        let mut marked = vec![false; self.nodes.len()];
        while !active.is_empty() && stats.rounds < max_rounds {
            stats.rounds += 1;
            stats.broadcasts += active.len();
            let msgs: Vec<(usize, f64)> =
                active.iter().map(|&i| (i, self.nodes[i].value())).collect();
            for &(i, t) in &msgs {
                let targets: Vec<usize> = self.nodes[i].neighbours().collect();
                for j in targets {
                    stats.deliveries += 1;
                    if self.nodes[j].on_message(i, t) && !marked[j] {
                        marked[j] = true;
                        next.push(j);
                    }
                }
            }
            next.sort_unstable();
            for &j in &next {
                marked[j] = false;
            }
            std::mem::swap(&mut active, &mut next);
            next.clear();
        }
        Ok(stats)
    }
}
