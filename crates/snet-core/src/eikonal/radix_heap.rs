//! A monotone radix heap of `(key, cell, row)` entries, keys being the bit patterns of non-negative
//! `f64` travel times (which order like the times themselves), with 16-way buckets.
//!
//! A key is filed by the highest 4-bit digit (nibble) in which it differs from the last key
//! popped, `last`, and by its own value of that digit: bucket `(level, digit)`. Keys equal to
//! `last` wait in a bucket of their own. Popping from an empty equal-bucket empties the lowest
//! non-empty bucket, sets `last` to its smallest key and refiles its keys, all at lower levels.
//! Every key is refiled at most once per level, 16 levels in all, where a binary radix heap
//! refiles at most once per bit (at 2048² cells with obstacles the binary one moved 47
//! million entries for 8.4 million pushes).

/// Levels: 64-bit keys in 4-bit digits.
const LEVELS: usize = 16;

/// Radix heap with 16-way buckets.
pub(crate) struct RadixHeap {
    last: u64,
    len: usize,
    /// Keys equal to `last`.
    equal: Vec<(u64, u32, u32)>,
    /// `buckets[16·level + digit]`.
    buckets: Vec<Vec<(u64, u32, u32)>>,
    /// Bit `level` set when some bucket of that level is non-empty…
    levels: u16,
    /// …and, per level, bit `digit` when bucket `(level, digit)` is.
    digits: [u16; LEVELS],
}

impl RadixHeap {
    pub(crate) fn new() -> Self {
        Self {
            last: 0,
            len: 0,
            equal: Vec::new(),
            buckets: (0..16 * LEVELS).map(|_| Vec::new()).collect(),
            levels: 0,
            digits: [0; LEVELS],
        }
    }

    pub(crate) fn clear(&mut self) {
        self.last = 0;
        self.len = 0;
        self.equal.clear();
        for b in &mut self.buckets {
            b.clear();
        }
        self.levels = 0;
        self.digits = [0; LEVELS];
    }

    /// Files `(key, cell)`, `key ≥ last`.
    #[inline]
    fn file(&mut self, key: u64, cell: u32, row: u32) {
        let x = key ^ self.last;
        if x == 0 {
            self.equal.push((key, cell, row));
            return;
        }
        let level = (63 - x.leading_zeros() as usize) / 4;
        let digit = ((key >> (4 * level)) & 15) as usize;
        self.buckets[16 * level + digit].push((key, cell, row));
        self.levels |= 1 << level;
        self.digits[level] |= 1 << digit;
    }

    /// Pushes `key` for `cell` in `row` (the row rides along in what would be padding, so
    /// that the popper needs no division to find the cell's coordinates); a key below the
    /// last popped one (possible only through rounding in the second-order update) is queued
    /// as equal to it.
    #[inline]
    pub(crate) fn push(&mut self, key: u64, cell: u32, row: u32) {
        self.file(key.max(self.last), cell, row);
        self.len += 1;
    }

    /// Pops a pair with the smallest key.
    pub(crate) fn pop(&mut self) -> Option<(u64, u32, u32)> {
        if self.len == 0 {
            return None;
        }
        if self.equal.is_empty() {
            let level = self.levels.trailing_zeros() as usize;
            let digit = self.digits.get(level)?.trailing_zeros() as usize;
            let mut moved = std::mem::take(self.buckets.get_mut(16 * level + digit)?);
            self.digits[level] &= !(1 << digit);
            if self.digits[level] == 0 {
                self.levels &= !(1 << level);
            }
            self.last = moved.iter().map(|&(k, _, _)| k).min()?;
            for &(k, c, r) in &moved {
                self.file(k, c, r);
            }
            // Give the emptied bucket its allocation back.
            moved.clear();
            self.buckets[16 * level + digit] = moved;
        }
        self.len -= 1;
        self.equal.pop()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn pops_in_order_under_monotone_use() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let mut h = RadixHeap::new();
        let mut last = 0.0f64;
        for i in 0..200u32 {
            h.push((rng.random::<f64>() * 10.0).to_bits(), i, 0);
        }
        let mut popped = 0;
        while let Some((k, _, _)) = h.pop() {
            let t = f64::from_bits(k);
            assert!(t >= last, "{t} after {last}");
            last = t;
            popped += 1;
            if popped < 500 {
                // New keys never below the last popped one: the fast-marching pattern.
                h.push((last + rng.random::<f64>()).to_bits(), 0, 0);
            }
        }
        assert_eq!(popped, 200 + 499);
    }

    #[test]
    fn equals_a_sort_with_ties_and_wide_ranges() {
        // Keys over many binades and with repeats: the popped sequence is the sorted one.
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut keys: Vec<u64> = (0..5000)
            .map(|_| {
                let e = rng.random_range(-30i32..30);
                let t = (rng.random_range(1u32..8) as f64) * 2f64.powi(e);
                t.to_bits()
            })
            .collect();
        let mut h = RadixHeap::new();
        for (i, &k) in keys.iter().enumerate() {
            h.push(k, i as u32, 0);
        }
        let mut out = Vec::new();
        while let Some((k, c, _)) = h.pop() {
            assert_eq!(keys[c as usize], k);
            out.push(k);
        }
        keys.sort_unstable();
        assert_eq!(out, keys);
        h.clear();
        assert!(h.pop().is_none());
    }
}
