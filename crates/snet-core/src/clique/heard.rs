//! [`HeardDistances`]: the distances an s-element has heard during ranging (§2.2, §3.1),
//! per pair of s-elements, as the sums and counts a local table averages.
//!
//! Formation averages every distance heard for a pair, added up in the order heard. The
//! pairs are kept sorted, each with the running sum of its distances (from `+0`, each one
//! added in the order heard: the same floating-point sum as adding up a log of every
//! distance, bit for bit) and their number, so the memory is that of the pairs: about 52
//! pairs an s-element at the thesis's density, 20 bytes each, however often responses are
//! repeated (ranging renewals on a lossy medium). A distance is first appended to a short
//! log ([`LOG`] entries), merged into the pairs when full, when ranging is over
//! ([`HeardDistances::settle`], which also gives the log's room back) and when the sums
//! are read: appending touches one cache line of an s-element no cache holds, where an
//! insertion into the sorted pairs touched several (at 100 000 s-elements that cost 10 % of
//! formation's time). Before, one log merged itself when twice as long as its pairs, and
//! its doubling held up to 128 entries of 16 bytes: 1.66 KB an s-element at 100 000
//! s-elements (heaptrack), against about 1.1 KB now.

use crate::ids::SElementId;

/// The pair of a distance, smaller ID first.
pub(crate) type Pair = (SElementId, SElementId);

/// Distances appended before they are merged into the pairs.
const LOG: usize = 16;

/// The room for pairs made at the first merge: most s-elements hear 40–60 pairs at the
/// thesis's density.
const FIRST_ROOM: usize = 32;

/// More room is made at least this many pairs at a time (not by doubling): the lists stay
/// within this of their pairs, and an s-element's lists grow two or three times.
const GROW_BY: usize = 16;

/// Distances heard, per pair (the module doc). The three lists are aligned: pair `i`, the
/// sum of its distances in the order heard, their number; `log` holds the distances heard
/// since the last merge, in the order heard.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct HeardDistances {
    /// Ascending.
    pairs: Vec<Pair>,
    sums: Vec<f64>,
    counts: Vec<u32>,
    log: Vec<(Pair, f64)>,
}

impl HeardDistances {
    /// Records distance `d` (m) between `a` and `b`.
    pub(crate) fn record(&mut self, a: SElementId, b: SElementId, d: f64) {
        if self.log.len() >= LOG {
            self.merge();
        }
        if self.log.capacity() == 0 {
            self.log.reserve_exact(LOG);
        }
        self.log.push(((a.min(b), a.max(b)), d));
    }

    /// Merges the log and gives its room back (ranging is over: few distances, if any,
    /// follow).
    pub(crate) fn settle(&mut self) {
        if self.log.capacity() == 0 {
            return;
        }
        self.merge();
        self.log = Vec::new();
    }

    /// Every pair heard, in pair order, with the sum of its distances in the order heard
    /// and their number.
    pub(crate) fn sums(&self) -> Vec<(Pair, f64, u32)> {
        let merged;
        let h = if self.log.is_empty() {
            self
        } else {
            let mut m = self.clone();
            m.merge();
            merged = m;
            &merged
        };
        h.pairs
            .iter()
            .zip(&h.sums)
            .zip(&h.counts)
            .map(|((&p, &s), &c)| (p, s, c))
            .collect()
    }

    /// Adds the log to the pairs: each pair's distances in the order heard, after those
    /// merged before.
    fn merge(&mut self) {
        if self.log.is_empty() {
            return;
        }
        // Each distance of a known pair added in the order heard; the others set aside.
        let none = (SElementId(0), SElementId(0));
        let mut new = [(none, 0.0); LOG];
        let mut m = 0;
        for &(pair, d) in &self.log {
            match self.pairs.binary_search(&pair) {
                Ok(i) => {
                    self.sums[i] += d;
                    self.counts[i] = self.counts[i].saturating_add(1);
                }
                Err(_) => {
                    if let Some(e) = new.get_mut(m) {
                        *e = (pair, d);
                        m += 1;
                    }
                }
            }
        }
        // The pairs not yet known (the log holds at most `LOG`: it merges when full), in
        // pair order (a stable sort: each pair's distances stay in the order heard), with
        // their sums from `+0` (−0 becomes +0, as the first step of any sum from zero)
        // and counts.
        let new = &mut new[..m];
        new.sort_by_key(|e| e.0);
        let mut fresh = [(none, 0.0, 0u32); LOG];
        let mut k = 0;
        for run in new.chunk_by(|x, y| x.0 == y.0) {
            if let Some(f) = fresh.get_mut(k) {
                *f = (
                    run[0].0,
                    run.iter().fold(0.0, |s, &(_, d)| s + d),
                    run.len() as u32,
                );
                k += 1;
            }
        }
        self.log.clear();
        if k == 0 {
            return;
        }
        let n = self.pairs.len();
        if n + k > self.pairs.capacity() {
            let more = if n == 0 { FIRST_ROOM } else { GROW_BY }.max(k);
            self.pairs.reserve_exact(more);
            self.sums.reserve_exact(more);
            self.counts.reserve_exact(more);
        }
        // Merged from the back into the room at the end: both runs ascending.
        self.pairs.resize(n + k, fresh[0].0);
        self.sums.resize(n + k, 0.0);
        self.counts.resize(n + k, 0);
        let (mut i, mut j) = (n, k);
        while j > 0 {
            let w = i + j - 1;
            if i > 0 && self.pairs[i - 1] > fresh[j - 1].0 {
                self.pairs[w] = self.pairs[i - 1];
                self.sums[w] = self.sums[i - 1];
                self.counts[w] = self.counts[i - 1];
                i -= 1;
            } else {
                let (p, s, c) = fresh[j - 1];
                self.pairs[w] = p;
                self.sums[w] = s;
                self.counts[w] = c;
                j -= 1;
            }
        }
    }

    /// Room held, in pairs (at least the pairs merged).
    #[cfg(test)]
    fn capacity(&self) -> usize {
        self.pairs.capacity()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The plain log's answer: every distance of each pair added up in arrival order from 0.
    fn by_log(log: &[(Pair, f64)]) -> Vec<(Pair, f64, u32)> {
        let mut v: Vec<_> = log.to_vec();
        v.sort_by_key(|e| e.0);
        v.chunk_by(|x, y| x.0 == y.0)
            .map(|g| (g[0].0, g.iter().fold(0.0, |s, e| s + e.1), g.len() as u32))
            .collect()
    }

    proptest! {
        /// After any sequence of distances, across any number of merges and settles, the
        /// sums are the plain log's bit for bit (distances of many magnitudes, so that the
        /// order of addition shows in the last bits).
        #[test]
        fn sums_equal_the_plain_logs(
            heard in proptest::collection::vec((0u32..9, 0u32..9, 0.0f64..1e3, -6i32..6), 0..400)
        ) {
            let mut h = HeardDistances::default();
            let mut log = Vec::new();
            for (a, b, d, e) in heard {
                let d = d * 10f64.powi(e);
                h.record(SElementId(a), SElementId(b), d);
                if e == 5 {
                    // Ranging over, now and then (more distances may follow).
                    h.settle();
                }
                log.push(((SElementId(a.min(b)), SElementId(a.max(b))), d));
                let got = h.sums();
                let want = by_log(&log);
                prop_assert_eq!(got.len(), want.len());
                for (g, w) in got.iter().zip(&want) {
                    prop_assert_eq!(g.0, w.0);
                    prop_assert_eq!(g.1.to_bits(), w.1.to_bits());
                    prop_assert_eq!(g.2, w.2);
                }
            }
        }
    }

    /// Repeats of few pairs keep the memory to the pairs: 21 pairs heard 10 000 times take
    /// the first room alone.
    #[test]
    fn repeats_keep_the_memory_to_the_pairs() {
        let mut h = HeardDistances::default();
        for i in 0..10_000u32 {
            h.record(SElementId(i % 7), SElementId(7 + i % 3), f64::from(i));
        }
        let pairs = h.sums().len();
        assert_eq!(pairs, 21);
        h.settle();
        assert_eq!(h.capacity(), FIRST_ROOM);
        assert_eq!(h.log.capacity(), 0);
        let total: u32 = h.sums().iter().map(|e| e.2).sum();
        assert_eq!(total, 10_000);
    }
}
