//! Handing one reception to its program ([`hand_over`]: the distance, with the receiver's
//! ranging noise) and the ranging streams split for parallel chunks ([`ranging_chunks`]):
//! the one way every kind of period (sequential, threaded, deferred) does it.

use super::{Heard, NodeProgram};
use crate::rng::AgentRng;
use snet_core::math::Point;
use snet_core::protocol::Message;

/// Hands `message` from node `from` to program `p` in program period `now`, the distance
/// between them (receiver at `pt`, sender at `pf`) measured with `noise` (σ and the
/// receiver's ranging stream) when there is some: the one way every period hands over a
/// reception.
pub(super) fn hand_over<P: NodeProgram>(
    p: &mut P,
    message: &Message,
    from: usize,
    (pt, pf): (Point, Point),
    noise: Option<(f64, &mut AgentRng)>,
    now: u64,
) {
    let mut distance = (pt - pf).norm();
    if let Some((sigma, rng)) = noise {
        distance = crate::rng::ranged(distance, sigma, rng);
    }
    p.on_receive(
        message,
        Heard {
            from,
            distance,
            now,
        },
    );
}

/// The ranging σ and the receivers' ranging streams in chunks of `size` nodes (one entry a
/// chunk of `nodes`; `None` without noise), for periods that hand receptions over in
/// parallel chunks.
#[cfg(not(target_arch = "wasm32"))]
pub(super) fn ranging_chunks(
    ranging: &mut Option<(f64, Vec<AgentRng>)>,
    size: usize,
    nodes: usize,
) -> (f64, Vec<Option<&mut [AgentRng]>>) {
    let sigma = ranging.as_ref().map_or(0.0, |r| r.0);
    let mut rngs: Vec<Option<&mut [AgentRng]>> = match ranging {
        Some((_, rngs)) if sigma > 0.0 => rngs.chunks_mut(size).map(Some).collect(),
        _ => Vec::new(),
    };
    rngs.resize_with(nodes.div_ceil(size), || None);
    (sigma, rngs)
}
