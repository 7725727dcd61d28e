//! A monotone radix heap of cells keyed by the bit patterns of their non-negative `f64`
//! travel times (which order like the times themselves), with 16-way buckets and decrease-key
//! in place.
//!
//! A key is filed by the highest 4-bit digit (nibble) in which it differs from the bucket
//! origin `last`, and by its own value of that digit: bucket `(level, digit)`. The smallest
//! keys wait in a run sorted by key: at first the keys equal to `last`. Popping from an empty
//! run empties the lowest non-empty bucket and sets `last` to its smallest key; a bucket of at
//! most 32 live entries whose keys differ from `last` in the low 44 bits only becomes the run
//! (sorted once, which saves its last levels of refiling), any other is refiled, all at lower
//! levels. Every key is refiled at most once per level, 16 levels in all, where a binary radix
//! heap refiles at most once per bit (at 2048² cells with obstacles the binary one moved 47
//! million entries for 8.4 million pushes).
//!
//! Entries are bare cell numbers: a cell's key is read from the caller (`key_of`) when its
//! bucket is emptied, so a key that drops within its bucket needs no new entry
//! ([`RadixHeap::files_apart`]). A key that drops to a lower bucket is pushed again; the entry
//! it leaves behind is found settled (`key_of` gives `None`) when its bucket is emptied, since
//! every key below that bucket has been popped by then, and is dropped there.

/// Levels: 64-bit keys in 4-bit digits.
const LEVELS: usize = 16;

/// A bucket of at most this many live entries is sorted into the run when it is emptied,
/// instead of being refiled level by level.
const RUN_MAX: usize = 32;

/// …if its keys differ from `last` in the low `4·(RUN_LEVEL + 1)` bits only (a narrow band of
/// times, into which few new keys fall).
const RUN_LEVEL: usize = 10;

/// Radix heap with 16-way buckets over cells `u32`.
pub(crate) struct RadixHeap {
    /// The bucket origin: every key filed is `≥ last`.
    last: u64,
    /// The keys in `[last, run_end)` with their cells, sorted by decreasing key (popped from
    /// the end).
    run: Vec<(u64, u32)>,
    run_end: u64,
    /// `buckets[16·level + digit]`: keys `≥ run_end`.
    buckets: Vec<Vec<u32>>,
    /// The live entries of the bucket being emptied, with their keys (kept for its allocation).
    live: Vec<(u64, u32)>,
    /// Bit `level` set when some bucket of that level is non-empty…
    levels: u16,
    /// …and, per level, bit `digit` when bucket `(level, digit)` is.
    digits: [u16; LEVELS],
}

impl RadixHeap {
    pub(crate) fn new() -> Self {
        Self {
            last: 0,
            run: Vec::new(),
            run_end: 1,
            buckets: (0..16 * LEVELS).map(|_| Vec::new()).collect(),
            live: Vec::new(),
            levels: 0,
            digits: [0; LEVELS],
        }
    }

    pub(crate) fn clear(&mut self) {
        self.last = 0;
        self.run.clear();
        self.run_end = 1;
        for b in &mut self.buckets {
            b.clear();
        }
        self.levels = 0;
        self.digits = [0; LEVELS];
    }

    /// The bucket `16·level + digit` of `key ≥ run_end`.
    #[inline(always)]
    fn slot(&self, key: u64) -> usize {
        let x = key ^ self.last;
        let level = (63 - x.leading_zeros() as usize) / 4;
        16 * level + ((key >> (4 * level)) & 15) as usize
    }

    /// Files `cell` under `key ≥ last`.
    #[inline]
    fn file(&mut self, key: u64, cell: u32) {
        if key < self.run_end {
            // Behind the entries with larger or equal keys: equal keys pop last in, first out.
            let at = self.run.partition_point(|e| e.0 >= key);
            self.run.insert(at, (key, cell));
        } else {
            let s = self.slot(key);
            self.buckets[s].push(cell);
            self.levels |= 1 << (s / 16);
            self.digits[s / 16] |= 1 << (s % 16);
        }
    }

    /// Pushes `cell` under `key`; a key below the bucket origin (possible only through
    /// rounding in the second-order update) is queued as equal to it.
    #[inline]
    pub(crate) fn push(&mut self, key: u64, cell: u32) {
        self.file(key.max(self.last), cell);
    }

    /// Whether a queued cell whose key drops from `old` to `new` must be pushed again: when it
    /// sits in the sorted run (its place there changes) or its new key files into another
    /// bucket; otherwise its entry already stands where the new key would be filed.
    #[inline]
    pub(crate) fn files_apart(&self, old: u64, new: u64) -> bool {
        let (old, new) = (old.max(self.last), new.max(self.last));
        new < self.run_end || self.slot(old) != self.slot(new)
    }

    /// Pops a cell with the smallest key. `key_of(cell)` is the cell's current key, or `None`
    /// once it has been popped (its older entries are dropped).
    pub(crate) fn pop(&mut self, key_of: impl Fn(u32) -> Option<u64>) -> Option<u32> {
        loop {
            while let Some((_, c)) = self.run.pop() {
                if key_of(c).is_some() {
                    return Some(c);
                }
            }
            if self.levels == 0 {
                return None;
            }
            let level = self.levels.trailing_zeros() as usize;
            let digit = self.digits.get(level)?.trailing_zeros() as usize;
            let mut moved = std::mem::take(self.buckets.get_mut(16 * level + digit)?);
            self.digits[level] &= !(1 << digit);
            if self.digits[level] == 0 {
                self.levels &= !(1 << level);
            }
            let mut live = std::mem::take(&mut self.live);
            live.clear();
            live.extend(moved.iter().filter_map(|&c| Some((key_of(c)?, c))));
            if let Some(&(min, _)) = live.iter().min_by_key(|e| e.0) {
                self.last = min;
                if live.len() <= RUN_MAX && level <= RUN_LEVEL {
                    // The whole bucket becomes the run; keys above its largest go on to the
                    // buckets (filed from `min`, all above the run).
                    // Stable: equal keys pop in the reverse of their filing order, as keys
                    // filed into the run do.
                    live.sort_by_key(|e| std::cmp::Reverse(e.0));
                    self.run_end = live.first().map_or(min, |e| e.0) + 1;
                    std::mem::swap(&mut self.run, &mut live);
                } else {
                    self.run_end = min + 1;
                    for &(k, c) in &live {
                        self.file(k, c);
                    }
                }
            }
            self.live = live;
            // Give the emptied bucket its allocation back.
            moved.clear();
            self.buckets[16 * level + digit] = moved;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A model of the march: cells keyed by `f64` times, queued, lowered (never below the
    /// last popped key) and popped; the heap follows the decrease-key protocol of the march.
    struct Model {
        key: Vec<Option<f64>>,
        popped: Vec<bool>,
        heap: RadixHeap,
    }

    impl Model {
        fn set(&mut self, c: usize, t: f64) {
            match self.key[c] {
                None => self.heap.push(t.to_bits(), c as u32),
                Some(old) => {
                    if self.heap.files_apart(old.to_bits(), t.to_bits()) {
                        self.heap.push(t.to_bits(), c as u32);
                    }
                }
            }
            self.key[c] = Some(t);
        }

        fn pop(&mut self) -> Option<usize> {
            let (key, popped) = (&self.key, &self.popped);
            let c = self
                .heap
                .pop(|c| (!popped[c as usize]).then(|| key[c as usize].map(f64::to_bits))?)?
                as usize;
            self.popped[c] = true;
            Some(c)
        }

        /// The smallest key of the cells queued and not popped.
        fn min_queued(&self) -> Option<f64> {
            (0..self.key.len())
                .filter(|&c| !self.popped[c])
                .filter_map(|c| self.key[c])
                .min_by(f64::total_cmp)
        }
    }

    #[test]
    fn equal_keys_pop_last_in_first_out() {
        // Through the equal-run and through a small bucket sorted into the run.
        let mut h = RadixHeap::new();
        let live = |_| Some(0);
        for c in 0..3 {
            h.push(0, c);
        }
        assert_eq!(
            [h.pop(live), h.pop(live), h.pop(live)],
            [Some(2), Some(1), Some(0)]
        );
        let key = 5.0f64.to_bits();
        for c in 10..13 {
            h.push(key, c);
        }
        let live = |_| Some(key);
        assert_eq!(
            [h.pop(live), h.pop(live), h.pop(live)],
            [Some(12), Some(11), Some(10)]
        );
        // Keys a few units above the last one: a level-0 bucket, sorted into the run.
        for c in 20..23 {
            h.push(key + 3, c);
        }
        h.push(key + 2, 30);
        let live = |c| Some(if c == 30 { key + 2 } else { key + 3 });
        let popped = [h.pop(live), h.pop(live), h.pop(live), h.pop(live)];
        assert_eq!(popped, [Some(30), Some(22), Some(21), Some(20)]);
        assert!(h.pop(live).is_none());
    }

    #[test]
    fn pops_the_smallest_key_under_decrease_key() {
        // Pushes over many binades, with ties, and keys lowered in place or across buckets:
        // every pop is the smallest queued key, and every cell is popped exactly once.
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let n = 3000;
        let mut m = Model {
            key: vec![None; n],
            popped: vec![false; n],
            heap: RadixHeap::new(),
        };
        let mut last = 0.0f64;
        let mut next = 0;
        let mut order = Vec::new();
        while order.len() < n {
            for _ in 0..rng.random_range(0..4) {
                if next < n {
                    let e = rng.random_range(-30i32..4);
                    let dt = (rng.random_range(0u32..8) as f64) * 2f64.powi(e);
                    m.set(next, last + dt);
                    next += 1;
                }
            }
            for _ in 0..rng.random_range(0..3) {
                let c = rng.random_range(0..n);
                if let (Some(old), false) = (m.key[c], m.popped[c]) {
                    // Lower it to a point between the last popped key and its own.
                    let t = last + (old - last) * rng.random_range(0.0..1.0);
                    m.set(c, t);
                }
            }
            let want = m.min_queued();
            match m.pop() {
                Some(c) => {
                    let t = m.key[c].unwrap_or(f64::NAN);
                    assert_eq!(Some(t), want, "popped {c}");
                    assert!(t >= last);
                    last = t;
                    order.push(c);
                }
                None => assert!(want.is_none() && next < n),
            }
        }
        order.sort_unstable();
        order.dedup();
        assert_eq!(order.len(), n);
        assert!(m.pop().is_none());
        m.heap.clear();
        assert!(m.heap.pop(|_| Some(0)).is_none());
    }
}
