//! One radio period on several threads, its receptions grouped by receiver
//! ([`Radio::period_grouped`], issue 25).
//!
//! On the ideal radio a sender's period touches only its own state (queue, credit, counters,
//! loss and bit-error stream), so the senders run in parallel chunks, each through the one
//! sending routine the sequential period uses. Everything shared is merged afterwards in the
//! sequential order: the running totals sender by sender, the air reception by reception,
//! and the receptions by a stable partition into receiver buckets, so that each receiver sees
//! exactly the receptions, in exactly the order, that the sequential period hands it. The
//! shared medium's schedule is one sequence of events; on it (and without a pool) the
//! sequential period runs and its receptions are grouped the same way.

use super::{Delivery, Outgoing, Radio, RadioCounters};
// The parallel period (not on wasm32, which has no threads).
#[cfg(not(target_arch = "wasm32"))]
use super::{AIR_LIMIT, AgentRadio, Queued, SendContext};
use crate::threads::Threads;
use snet_core::ids::AgentId;
use snet_core::math::Point;
use snet_core::protocol::Message;
use std::sync::Arc;

/// The receptions of one period by receiver bucket (receivers `b · len .. (b + 1) · len`,
/// [`Grouped::bucket_len`]): [`Grouped::each_in_bucket`] hands a bucket's receivers theirs.
///
/// Kept as the senders' chunks produced them, each partitioned stably by bucket: a bucket's
/// receptions are its part of every chunk, chunk by chunk. A receiver's receptions thus come
/// in the sequential delivery order (senders ascending), and receivers are independent of
/// each other, so nothing is merged per receiver.
#[derive(Default)]
pub struct Grouped {
    /// The chunks of the last period (`..used`; the rest keep their memory).
    chunks: Vec<ChunkOut>,
    used: usize,
    /// Receivers per bucket (≥ 1).
    bucket: usize,
    /// Buckets (receivers over `bucket`, rounded up).
    buckets: usize,
}

/// One reception in a chunk: `(receiver, sender, message index into the chunk's messages)`.
type Entry = (u32, u32, u32);

/// What one chunk of senders produced.
#[derive(Default)]
struct ChunkOut {
    /// Per sender: its counters before the period, and whether a message still waits.
    senders: Vec<(RadioCounters, bool)>,
    /// Its receptions ([`Entry`]), in delivery order.
    receptions: Vec<Entry>,
    /// The same, stably partitioned by receiver bucket…
    sorted: Vec<Entry>,
    /// …bucket `b`'s being `sorted[bounds[b] .. bounds[b + 1]]`.
    bounds: Vec<usize>,
    messages: Vec<Arc<Message>>,
}

/// Records one reception of `message` by `to` from `from`: the message is kept once per
/// transmission (consecutive receptions of one transmission share it).
fn record(
    messages: &mut Vec<Arc<Message>>,
    receptions: &mut Vec<Entry>,
    to: usize,
    from: usize,
    message: &Arc<Message>,
) {
    if !messages.last().is_some_and(|l| Arc::ptr_eq(l, message)) {
        messages.push(Arc::clone(message));
    }
    let at = (messages.len() - 1) as u32;
    receptions.push((to as u32, from as u32, at));
}

impl ChunkOut {
    fn clear(&mut self) {
        self.senders.clear();
        self.receptions.clear();
        self.sorted.clear();
        self.bounds.clear();
        self.messages.clear();
    }

    /// `sorted` and `bounds`: `receptions` stably partitioned into `buckets` buckets of
    /// `bucket` receivers (a counting sort on the bucket).
    fn partition(&mut self, bucket: usize, buckets: usize) {
        self.bounds.clear();
        self.bounds.resize(buckets + 1, 0);
        let of = |r: &Entry| (r.0 as usize / bucket).min(buckets.saturating_sub(1));
        for r in &self.receptions {
            self.bounds[of(r) + 1] += 1;
        }
        for b in 0..buckets {
            self.bounds[b + 1] += self.bounds[b];
        }
        let mut cursor = self.bounds[..buckets].to_vec();
        self.sorted.resize(self.receptions.len(), (0, 0, 0));
        for &r in &self.receptions {
            let at = &mut cursor[of(&r)];
            self.sorted[*at] = r;
            *at += 1;
        }
    }
}

impl Grouped {
    /// No reception this period.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.chunks[..self.used]
            .iter()
            .all(|c| c.receptions.is_empty())
    }

    /// Receptions this period.
    #[must_use]
    pub fn len(&self) -> usize {
        self.chunks[..self.used]
            .iter()
            .map(|c| c.receptions.len())
            .sum()
    }

    /// Receivers per bucket: bucket `b` holds receivers `b · len .. (b + 1) · len`.
    #[must_use]
    pub fn bucket_len(&self) -> usize {
        self.bucket.max(1)
    }

    /// `f(receiver, sender index, message)` for every reception of bucket `b`'s receivers:
    /// each receiver's in delivery order (receivers interleaved).
    pub fn each_in_bucket(&self, b: usize, mut f: impl FnMut(usize, usize, &Message)) {
        for c in &self.chunks[..self.used] {
            let (Some(&lo), Some(&hi)) = (c.bounds.get(b), c.bounds.get(b + 1)) else {
                continue;
            };
            for &(to, from, m) in &c.sorted[lo..hi] {
                if let Some(message) = c.messages.get(m as usize) {
                    f(to as usize, from as usize, message);
                }
            }
        }
    }

    /// `n` empty chunks for a period of `receivers` agents in buckets of `bucket`, their
    /// memory kept.
    fn begin(&mut self, n: usize, receivers: usize, bucket: usize) {
        if self.chunks.len() < n {
            self.chunks.resize_with(n, ChunkOut::default);
        }
        for c in &mut self.chunks[..n] {
            c.clear();
        }
        self.used = n;
        self.bucket = bucket.max(1);
        self.buckets = receivers.div_ceil(self.bucket).max(1);
    }
}

impl Radio {
    /// As [`Radio::period_indexed_with`], the receptions written into `out` grouped by
    /// receiver instead of handed over one by one, the senders run on `threads` (module
    /// doc). Counters, queues, the air and every reception equal the sequential period's.
    pub fn period_grouped<O: Outgoing + Send>(
        &mut self,
        positions: &[(AgentId, Point)],
        outbox: &mut Vec<O>,
        threads: &Threads,
        out: &mut Grouped,
    ) {
        #[cfg(not(target_arch = "wasm32"))]
        if let (None, Some(pool)) = (&self.shared, threads.pool()) {
            self.parallel_period(positions, outbox, threads, pool, out);
            return;
        }
        out.begin(1, positions.len(), threads.chunk_len(positions.len()));
        let c = &mut out.chunks[0];
        let (messages, receptions) = (&mut c.messages, &mut c.receptions);
        self.period_indexed_with(positions, outbox, |d: Delivery<'_>| {
            record(messages, receptions, d.to_index, d.from_index, d.message);
        });
        c.partition(out.bucket, out.buckets);
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn parallel_period<O: Outgoing + Send>(
        &mut self,
        positions: &[(AgentId, Point)],
        outbox: &mut Vec<O>,
        threads: &Threads,
        pool: &rayon::ThreadPool,
        out: &mut Grouped,
    ) {
        use rayon::prelude::*;
        self.clock += 1;
        self.air.clear();
        self.collided_at.clear();
        let bucket = threads.chunk_len(positions.len());
        out.begin(0, positions.len(), bucket);
        if outbox.is_empty() && self.is_idle() {
            return;
        }
        self.align(positions);
        // Encoding is per message: in parallel, queued in the outbox's order.
        let size = threads.chunk_len(outbox.len());
        let encoded: Vec<(Option<usize>, Queued)> = pool.install(|| {
            outbox
                .par_drain(..)
                .with_min_len(size)
                .filter_map(|o| {
                    let (i, m, to) = o.into_parts();
                    let ok = positions.get(i).is_some_and(|p| p.0 == m.sender());
                    Some((ok.then_some(i), Queued::encode(m, to)?))
                })
                .collect()
        });
        self.enqueue(encoded);
        if self.pending.is_empty() {
            return;
        }
        let cx = SendContext::of(self);
        let senders = std::mem::take(&mut self.pending);
        let lookup = self
            .neighbours
            .prepare(positions, self.spec.range, self.is_fixed(positions));
        // Each sender's state, borrowed apart (`senders` is ascending).
        let mut states: Vec<&mut AgentRadio> = Vec::with_capacity(senders.len());
        let mut wanted = senders.iter().peekable();
        for (i, a) in self.state.iter_mut().enumerate() {
            if wanted.peek() == Some(&&i) {
                states.push(a);
                wanted.next();
            }
        }
        let size = threads.chunk_len(senders.len());
        out.begin(senders.len().div_ceil(size), positions.len(), bucket);
        let buckets = out.buckets;
        pool.install(|| {
            states
                .par_chunks_mut(size)
                .zip(senders.par_chunks(size))
                .zip(out.chunks.par_iter_mut())
                .for_each_init(Vec::new, |near, ((states, ids), o)| {
                    for (a, &i) in states.iter_mut().zip(ids) {
                        let before = a.counters;
                        let (messages, receptions) = (&mut o.messages, &mut o.receptions);
                        let waits = cx.send_queue(a, i, positions, &lookup, near, |k, m| {
                            record(messages, receptions, k, i, m);
                        });
                        o.senders.push((before, waits));
                    }
                    o.partition(bucket, buckets);
                });
        });
        drop(states);
        // The merge of what is shared, in the sequential order.
        let mut still = Vec::with_capacity(senders.len());
        let mut ids = senders.iter();
        for c in &out.chunks[..out.used] {
            for &(before, waits) in &c.senders {
                let Some(&i) = ids.next() else { break };
                self.running.grow(&before, &self.state[i].counters);
                if waits {
                    still.push(i);
                }
            }
            for &(to, from, _) in &c.receptions {
                if self.air.len() >= AIR_LIMIT {
                    break;
                }
                self.air
                    .push([positions[from as usize].1, positions[to as usize].1]);
            }
        }
        self.pending = still;
    }
}
