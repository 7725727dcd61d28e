//! A monotone radix heap of `(key, cell)` pairs, keys being the bit patterns of non-negative
//! `f64` travel times (which order like the times themselves).

/// Radix heap: bucket `b > 0` holds keys whose highest bit differing from `last` is `b − 1`.
pub(crate) struct RadixHeap {
    last: u64,
    len: usize,
    buckets: Vec<Vec<(u64, u32)>>,
}

impl RadixHeap {
    pub(crate) fn new() -> Self {
        Self {
            last: 0,
            len: 0,
            buckets: (0..65).map(|_| Vec::new()).collect(),
        }
    }

    pub(crate) fn clear(&mut self) {
        self.last = 0;
        self.len = 0;
        for b in &mut self.buckets {
            b.clear();
        }
    }

    #[inline]
    fn bucket(&self, key: u64) -> usize {
        (64 - (key ^ self.last).leading_zeros()) as usize
    }

    /// Pushes `key`; a key below the last popped one (possible only through rounding in the
    /// second-order update) is queued as equal to it.
    #[inline]
    pub(crate) fn push(&mut self, key: u64, cell: u32) {
        let key = key.max(self.last);
        let b = self.bucket(key);
        self.buckets[b].push((key, cell));
        self.len += 1;
    }

    /// Pops a pair with the smallest key.
    pub(crate) fn pop(&mut self) -> Option<(u64, u32)> {
        if self.len == 0 {
            return None;
        }
        if self.buckets[0].is_empty() {
            let i = self.buckets.iter().position(|b| !b.is_empty())?;
            let moved = std::mem::take(&mut self.buckets[i]);
            self.last = moved.iter().map(|&(k, _)| k).min()?;
            for &(k, c) in &moved {
                let b = self.bucket(k);
                self.buckets[b].push((k, c));
            }
            // Give the emptied bucket its allocation back.
            let mut moved = moved;
            moved.clear();
            self.buckets[i] = moved;
        }
        self.len -= 1;
        self.buckets[0].pop()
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
            h.push((rng.random::<f64>() * 10.0).to_bits(), i);
        }
        let mut popped = 0;
        while let Some((k, _)) = h.pop() {
            let t = f64::from_bits(k);
            assert!(t >= last, "{t} after {last}");
            last = t;
            popped += 1;
            if popped < 500 {
                // New keys never below the last popped one: the fast-marching pattern.
                h.push((last + rng.random::<f64>()).to_bits(), 0);
            }
        }
        assert_eq!(popped, 200 + 499);
    }
}
