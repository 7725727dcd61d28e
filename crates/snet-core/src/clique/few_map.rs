//! [`FewMap`]: what an s-element keeps per radio neighbour (§2.2), sorted by ID, held inside
//! the program up to [`INLINE`] entries and in one sorted vector beyond.
//!
//! At the thesis's density an s-element has about eight neighbours (2.5 per m², range 1 m),
//! and formation hears every decided neighbour again each period: a map in the program itself
//! is read from the cache lines the program already occupies, where a `BTreeMap` first loads
//! its root node from elsewhere.

use crate::ids::SElementId;

/// Entries held inline before the map moves to its vector.
const INLINE: usize = 12;

/// A map from s-element IDs to small copyable values, in ID order.
#[derive(Clone)]
pub(crate) struct FewMap<V: Copy> {
    /// Entries; the first `len` of `inline` while `len ≤ INLINE`, else all of `spill`.
    len: usize,
    inline: [(SElementId, V); INLINE],
    spill: Vec<(SElementId, V)>,
}

impl<V: Copy> FewMap<V> {
    /// An empty map; `filler` fills the unused inline slots (never read as a value).
    pub(crate) fn new(filler: V) -> Self {
        Self {
            len: 0,
            inline: [(SElementId(0), filler); INLINE],
            spill: Vec::new(),
        }
    }

    /// The entries, in ID order.
    pub(crate) fn entries(&self) -> &[(SElementId, V)] {
        if self.len <= INLINE {
            &self.inline[..self.len]
        } else {
            &self.spill
        }
    }

    fn entries_mut(&mut self) -> &mut [(SElementId, V)] {
        if self.len <= INLINE {
            &mut self.inline[..self.len]
        } else {
            &mut self.spill
        }
    }

    fn find(&self, k: SElementId) -> Result<usize, usize> {
        self.entries().binary_search_by_key(&k, |e| e.0)
    }

    /// Sets the value of `k`.
    pub(crate) fn insert(&mut self, k: SElementId, v: V) {
        match self.find(k) {
            Ok(i) => self.entries_mut()[i].1 = v,
            Err(i) => self.insert_at(i, (k, v)),
        }
    }

    fn insert_at(&mut self, i: usize, e: (SElementId, V)) {
        if self.len < INLINE {
            self.inline.copy_within(i..self.len, i + 1);
            self.inline[i] = e;
        } else {
            if self.len == INLINE {
                self.spill = self.inline.to_vec();
            }
            self.spill.insert(i, e);
        }
        self.len += 1;
    }

    /// Whether `k` has an entry.
    pub(crate) fn contains_key(&self, k: SElementId) -> bool {
        self.find(k).is_ok()
    }

    /// The entries with IDs below `k`.
    pub(crate) fn below(&self, k: SElementId) -> &[(SElementId, V)] {
        let e = self.entries();
        &e[..e.partition_point(|x| x.0 < k)]
    }
}

impl<V: Copy + PartialEq> PartialEq for FewMap<V> {
    fn eq(&self, other: &Self) -> bool {
        self.entries() == other.entries()
    }
}

impl<V: Copy + std::fmt::Debug> std::fmt::Debug for FewMap<V> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_map()
            .entries(self.entries().iter().map(|(k, v)| (k, v)))
            .finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::collections::BTreeMap;

    proptest! {
        /// Any sequence of inserts, across the move from inline to the vector, leaves the
        /// same entries in the same order as a `BTreeMap`, and the same answers.
        #[test]
        fn agrees_with_a_btree_map(ops in proptest::collection::vec((0u32..40, any::<u8>()), 0..80)) {
            let mut few = FewMap::new(0u8);
            let mut reference = BTreeMap::new();
            for (k, v) in ops {
                few.insert(SElementId(k), v);
                reference.insert(SElementId(k), v);
                let want: Vec<_> = reference.iter().map(|(&k, &v)| (k, v)).collect();
                prop_assert_eq!(few.entries(), &want[..]);
            }
            for k in 0..41 {
                let id = SElementId(k);
                prop_assert_eq!(few.contains_key(id), reference.contains_key(&id));
                let below: Vec<_> = reference.range(..id).map(|(&k, &v)| (k, v)).collect();
                prop_assert_eq!(few.below(id), &below[..]);
            }
        }
    }
}
