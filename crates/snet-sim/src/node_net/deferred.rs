//! A dilated program period's receptions, held until the period ends and then handed to
//! their receivers in node order ([`Deferred`]).
//!
//! On the dilated shared medium ([`super::Dilation`]) a program period lasts `k` radio
//! periods and only a few nodes, spread over the whole layout, speak in each: handing each
//! reception over at once touches a program far from the last one's every time (at 100 000
//! s-elements, programs that no cache holds). The programs' own rule is the ideal radio's —
//! what a node hears in a period changes what it says from the next period on, never in the
//! same one — so the receptions of a program period wait for its end and are handed over
//! receiver by receiver (each receiver's in the order they arrived, with its own ranging
//! stream), sweeping the programs once in memory order. A frame that ends in a later
//! program period than the one it was sent in (backoffs, retries) is handed over at the end
//! of the period it ended in.

use super::NodeProgram;
use crate::rng::AgentRng;
use crate::threads::Threads;
use snet_core::ids::AgentId;
use snet_core::math::Point;
use snet_core::protocol::Message;
use std::sync::Arc;

/// One reception: `(receiver, sender, message index)`.
type Entry = (u32, u32, u32);

/// The receptions of the current program period (the module doc), their memory kept from
/// period to period.
#[derive(Default)]
pub(super) struct Deferred {
    /// Each transmission's message, once (consecutive receptions of one share it).
    messages: Vec<Arc<Message>>,
    /// Receptions in arrival order.
    arrived: Vec<Entry>,
    /// The same, stably sorted by receiver…
    sorted: Vec<Entry>,
    /// …receiver `r`'s being `sorted[bounds[r] .. bounds[r + 1]]`.
    bounds: Vec<usize>,
}

impl Deferred {
    /// Holds a reception of `message` by node `to` from node `from`.
    pub(super) fn record(&mut self, to: usize, from: usize, message: &Arc<Message>) {
        if !self
            .messages
            .last()
            .is_some_and(|l| Arc::ptr_eq(l, message))
        {
            self.messages.push(Arc::clone(message));
        }
        let at = u32::try_from(self.messages.len() - 1).unwrap_or(u32::MAX);
        let (to, from) = (
            u32::try_from(to).unwrap_or(u32::MAX),
            u32::try_from(from).unwrap_or(u32::MAX),
        );
        self.arrived.push((to, from, at));
    }

    /// `sorted` and `bounds` for `nodes` receivers: a counting sort on the receiver, stable.
    fn sort(&mut self, nodes: usize) {
        self.bounds.clear();
        self.bounds.resize(nodes + 1, 0);
        self.arrived.retain(|e| (e.0 as usize) < nodes);
        for e in &self.arrived {
            self.bounds[e.0 as usize + 1] += 1;
        }
        for r in 0..nodes {
            self.bounds[r + 1] += self.bounds[r];
        }
        let mut cursor = self.bounds[..nodes].to_vec();
        self.sorted.clear();
        self.sorted.resize(self.arrived.len(), (0, 0, 0));
        for &e in &self.arrived {
            let at = &mut cursor[e.0 as usize];
            self.sorted[*at] = e;
            *at += 1;
        }
    }

    /// Hands every held reception to its receiver among `nodes` (heard in program period
    /// `now`, the distance measured with `ranging`'s noise when it has some), receiver by
    /// receiver, on `threads` (chunks of receivers; the same receptions in the same order
    /// for any count), and empties itself.
    pub(super) fn hand_over<P: NodeProgram>(
        &mut self,
        nodes: &mut [P],
        agents: &[(AgentId, Point)],
        ranging: &mut Option<(f64, Vec<AgentRng>)>,
        now: u64,
        threads: &Threads,
    ) {
        if self.arrived.is_empty() {
            self.messages.clear();
            return;
        }
        self.sort(nodes.len());
        let this = &*self;
        let chunk = |lo: usize, nodes: &mut [P], sigma: f64, mut rngs: Option<&mut [AgentRng]>| {
            let hi = lo + nodes.len();
            let (Some(&a), Some(&b)) = (this.bounds.get(lo), this.bounds.get(hi)) else {
                return;
            };
            for &(to, from, m) in &this.sorted[a..b] {
                let (to, from) = (to as usize, from as usize);
                let (Some(&(_, pt)), Some(&(_, pf)), Some(p), Some(message)) = (
                    agents.get(to),
                    agents.get(from),
                    nodes.get_mut(to - lo),
                    this.messages.get(m as usize),
                ) else {
                    continue;
                };
                let noise = rngs
                    .as_deref_mut()
                    .and_then(|r| r.get_mut(to - lo))
                    .map(|g| (sigma, g));
                super::handing::hand_over(p, message, from, (pt, pf), noise, now);
            }
        };
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(pool) = threads.pool()
            && nodes.len() >= 2 * crate::threads::MIN_CHUNK
        {
            use rayon::prelude::*;
            let size = threads.chunk_len(nodes.len());
            let (sigma, rngs) = super::handing::ranging_chunks(ranging, size, nodes.len());
            pool.install(|| {
                nodes
                    .par_chunks_mut(size)
                    .zip(rngs.into_par_iter())
                    .enumerate()
                    .for_each(|(c, (nodes, rngs))| chunk(c * size, nodes, sigma, rngs));
            });
            self.clear();
            return;
        }
        #[cfg(target_arch = "wasm32")]
        let _ = threads;
        let sigma = ranging.as_ref().map_or(0.0, |r| r.0);
        let rngs = match ranging {
            Some((_, rngs)) if sigma > 0.0 => Some(rngs.as_mut_slice()),
            _ => None,
        };
        chunk(0, nodes, sigma, rngs);
        self.clear();
    }

    fn clear(&mut self) {
        self.messages.clear();
        self.arrived.clear();
        self.sorted.clear();
    }
}
