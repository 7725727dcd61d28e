//! Reaction–diffusion workloads of `shared/peers/bench_rd.py`: Murray's Thomas parameters,
//! dx = 1, dt = 0.005, the homogeneous steady state with 1 % noise; the CSR peer's graph is
//! the zero-flux 4-neighbour grid graph.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use snet_core::rd::{GraphSolver, GridSolver, RdError, Thomas};

/// The peer's time step.
pub const DT: f64 = 0.005;

/// An `n × n` grid solver at the perturbed steady state.
pub fn grid(n: usize) -> Result<GridSolver, RdError> {
    let mut g = GridSolver::new(Thomas::MURRAY, n, n, 1.0)?;
    g.perturb(0.01, &mut ChaCha8Rng::seed_from_u64(1));
    Ok(g)
}

/// The `n × n` zero-flux grid graph (4 neighbours, distance 1) as a graph solver.
pub fn grid_graph(n: usize) -> Result<GraphSolver, RdError> {
    let mut nbrs = vec![Vec::with_capacity(4); n * n];
    for j in 0..n {
        for i in 0..n {
            let k = j * n + i;
            if j > 0 {
                nbrs[k].push((k - n, 1.0));
            }
            if i > 0 {
                nbrs[k].push((k - 1, 1.0));
            }
            if i + 1 < n {
                nbrs[k].push((k + 1, 1.0));
            }
            if j + 1 < n {
                nbrs[k].push((k + n, 1.0));
            }
        }
    }
    let mut g = GraphSolver::new(Thomas::MURRAY, &nbrs)?;
    g.perturb(0.01, &mut ChaCha8Rng::seed_from_u64(1));
    Ok(g)
}
