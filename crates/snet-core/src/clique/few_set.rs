//! [`FewSet`]: a set of s-element IDs an s-element keeps about its radio neighbours (§2.2:
//! those heard, those that announced a decision, those whose range request it answered),
//! sorted, held inside the program in one cache line up to [`INLINE`] IDs and in a vector
//! beyond.
//!
//! At the thesis's density an s-element has about eight neighbours (2.5 per m², range 1 m),
//! and formation hears every decided neighbour again each period. A reception looks one ID
//! up: with the length and the inline IDs in one aligned 64-byte line, that lookup reads one
//! line of the program, where a `BTreeMap` first loads its root node from elsewhere (and on
//! the shared medium's dilated schedule each reception finds the program out of the caches).

use crate::ids::SElementId;

/// IDs held inline before the set moves to its vector.
const INLINE: usize = 13;

/// A sorted set of s-element IDs.
#[derive(Clone)]
#[repr(C, align(64))]
pub(crate) struct FewSet {
    /// IDs in the set; the first `len` of `inline` while `len ≤ INLINE`, else all of `spill`.
    len: u32,
    inline: [SElementId; INLINE],
    /// Boxed: eight bytes, so that the length and the inline IDs fill the set's one line.
    #[allow(clippy::box_collection)]
    spill: Option<Box<Vec<SElementId>>>,
}

impl Default for FewSet {
    fn default() -> Self {
        Self {
            len: 0,
            inline: [SElementId(0); INLINE],
            spill: None,
        }
    }
}

impl FewSet {
    /// The IDs, ascending.
    pub(crate) fn ids(&self) -> &[SElementId] {
        match &self.spill {
            Some(v) => v,
            None => &self.inline[..self.len as usize],
        }
    }

    /// Adds `k` (nothing when it is in the set).
    pub(crate) fn insert(&mut self, k: SElementId) {
        let Err(i) = self.ids().binary_search(&k) else {
            return;
        };
        let len = self.len as usize;
        match &mut self.spill {
            Some(v) => v.insert(i, k),
            None if len < INLINE => {
                self.inline.copy_within(i..len, i + 1);
                self.inline[i] = k;
            }
            None => {
                let mut v = Vec::with_capacity(2 * INLINE);
                v.extend_from_slice(&self.inline);
                v.insert(i, k);
                self.spill = Some(Box::new(v));
            }
        }
        self.len += 1;
    }

    /// Whether `k` is in the set.
    pub(crate) fn contains(&self, k: SElementId) -> bool {
        self.ids().binary_search(&k).is_ok()
    }

    /// The IDs below `k`.
    pub(crate) fn below(&self, k: SElementId) -> &[SElementId] {
        let e = self.ids();
        &e[..e.partition_point(|&x| x < k)]
    }
}

impl PartialEq for FewSet {
    fn eq(&self, other: &Self) -> bool {
        self.ids() == other.ids()
    }
}

impl std::fmt::Debug for FewSet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_set().entries(self.ids()).finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::collections::BTreeSet;

    proptest! {
        /// Any sequence of inserts, across the move from inline to the vector, leaves the
        /// same IDs in the same order as a `BTreeSet`, and the same answers.
        #[test]
        fn agrees_with_a_btree_set(ops in proptest::collection::vec(0u32..40, 0..80)) {
            let mut few = FewSet::default();
            let mut reference = BTreeSet::new();
            for k in ops {
                few.insert(SElementId(k));
                reference.insert(SElementId(k));
                let want: Vec<_> = reference.iter().copied().collect();
                prop_assert_eq!(few.ids(), &want[..]);
                prop_assert_eq!(few.len as usize, want.len());
            }
            for k in 0..41 {
                let id = SElementId(k);
                prop_assert_eq!(few.contains(id), reference.contains(&id));
                let below: Vec<_> = reference.range(..id).copied().collect();
                prop_assert_eq!(few.below(id), &below[..]);
            }
        }
    }

    /// The length and the inline IDs fill one cache line (what a lookup reads).
    #[test]
    fn a_set_is_one_cache_line() {
        assert_eq!(size_of::<FewSet>(), 64);
        assert_eq!(align_of::<FewSet>(), 64);
    }
}
