//! [`HeardDistances`]: the distances an s-element has heard during ranging (§2.2, §3.1),
//! per pair of s-elements, as the sums and counts a local table averages.
//!
//! Formation averages every distance heard for a pair, added up in the order heard. A
//! plain log of every distance grows without bound when responses are repeated (ranging
//! renewals on a lossy medium: about 470 distances for 52 pairs per s-element at 10 000
//! s-elements on the shared medium, 7.5 KB each, touched by every reception). This log
//! merges itself when it is long ([`MERGE_AT`], or twice its merged pairs): each pair's
//! distances so far become one entry holding their sum (added in arrival order) and count,
//! and later distances are appended raw, so that a later merge adds them to that sum in the
//! order heard — the same floating-point sum as adding up the whole log, bit for bit.

use crate::ids::SElementId;

/// The pair of a distance, smaller ID first.
pub(crate) type Pair = (SElementId, SElementId);

/// The shortest log that merges (then twice the merged pairs, when that is more): on an
/// ideal radio at the thesis's density an s-element hears about 78 distances of 52 pairs,
/// so it merges once at 64 and its log ends below 64 + the 14 distances after it; with
/// renewals on the shared medium it hears about 470.
const MERGE_AT: usize = 64;

/// Distances heard, per pair (the module doc).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct HeardDistances {
    /// The first `counts.len()` entries: one per pair, in pair order, each the sum of the
    /// pair's distances before the last merge; then one entry per distance heard since, in
    /// arrival order.
    entries: Vec<(Pair, f64)>,
    /// How many distances each merged entry sums.
    counts: Vec<u32>,
}

impl HeardDistances {
    /// Records distance `d` (m) between `a` and `b`.
    pub(crate) fn record(&mut self, a: SElementId, b: SElementId, d: f64) {
        // `0.0 + d` is the first step of the sum a merge makes (−0 becomes +0 there too).
        self.entries.push(((a.min(b), a.max(b)), 0.0 + d));
        if self.entries.len() >= MERGE_AT.max(2 * self.counts.len()) {
            let merged = merged(&self.entries, &self.counts);
            self.entries.clear();
            self.counts.clear();
            for (pair, sum, count) in merged {
                self.entries.push((pair, sum));
                self.counts.push(count);
            }
        }
    }

    /// Every pair heard, in pair order, with the sum of its distances in the order heard
    /// and their number.
    pub(crate) fn sums(&self) -> Vec<(Pair, f64, u32)> {
        merged(&self.entries, &self.counts)
    }
}

/// The entries merged (the module doc): sorted stably by pair, so that a pair's merged
/// entry (heard first) leads its raw ones (in arrival order), then each pair's run added up.
fn merged(entries: &[(Pair, f64)], counts: &[u32]) -> Vec<(Pair, f64, u32)> {
    let mut all: Vec<(Pair, f64, u32)> = entries
        .iter()
        .enumerate()
        .map(|(i, &(pair, sum))| (pair, sum, counts.get(i).copied().unwrap_or(1)))
        .collect();
    all.sort_by_key(|e| e.0);
    let mut out: Vec<(Pair, f64, u32)> = Vec::with_capacity(all.len());
    for (pair, sum, count) in all {
        match out.last_mut() {
            Some(last) if last.0 == pair => {
                last.1 += sum;
                last.2 += count;
            }
            _ => out.push((pair, sum, count)),
        }
    }
    out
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
        /// After any sequence of distances, across any number of merges, the sums are the
        /// plain log's bit for bit (distances of many magnitudes, so that the order of
        /// addition shows in the last bits).
        #[test]
        fn sums_equal_the_plain_logs(
            heard in proptest::collection::vec((0u32..9, 0u32..9, 0.0f64..1e3, -6i32..6), 0..400)
        ) {
            let mut h = HeardDistances::default();
            let mut log = Vec::new();
            for (a, b, d, e) in heard {
                let d = d * 10f64.powi(e);
                h.record(SElementId(a), SElementId(b), d);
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

    /// Repeats of few pairs keep the log short: below the merge length.
    #[test]
    fn repeats_keep_the_log_short() {
        let mut h = HeardDistances::default();
        for i in 0..10_000u32 {
            h.record(SElementId(i % 7), SElementId(7 + i % 3), f64::from(i));
        }
        let pairs = h.sums().len();
        assert_eq!(pairs, 21);
        assert!(h.entries.len() < MERGE_AT, "{}", h.entries.len());
        assert_eq!(h.counts.len(), pairs);
    }
}
