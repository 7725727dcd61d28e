//! The sliced-ELLPACK (SELL-C, C = [`LANES`]) layout of the graph Laplacian of
//! [`super::GraphSolver`] and its explicit-Euler sweeps of eq. (3.25).
//!
//! S-elements are taken in chunks of `C` consecutive ones; a chunk stores its neighbour lists
//! column by column (`C` first neighbours, then `C` second ones, …), padded to its longest
//! list with zero-weight self-edges. A chunk whose columns are all shifts with one weight (the
//! interior of a grid graph numbered row by row) is kept as a [`Stencil`]: one offset per
//! column instead of `C` indices and `C` weights, its neighbours a contiguous run of the
//! state. Sums keep each list's edge order, so every value equals the node program's
//! ([`super::RdNode`]) to the bit.
//!
//! A step is memory-bound (a few flops per 16-byte state), so two steps run in one pass
//! ([`Layout::two_steps`]): the first step's values go to a ring buffer a little wider than
//! twice the layout's bandwidth (`maxᵢⱼ |i − j|`), which stays in cache, and the second step
//! writes its values back into the state behind the first one's reads. That reads and writes
//! the state once per two steps instead of reading it and writing a second array every step.
//!
//! Each s-element's `[u, v]` stays one SSE2 vector from its neighbour sums to its new state:
//! the Laplacian and the Euler update run in both lanes at once (the `u` lane with the `u`
//! equation's coefficients, the `v` lane with the `v` equation's) and only the shared
//! reaction term `h` of two s-elements is gathered into one vector, for one division.

use super::thomas::EulerStep;
use wide::f64x2;

#[cfg(target_arch = "x86_64")]
mod avx;

/// S-elements per chunk of the sliced layout.
pub const LANES: usize = 8;

/// The neighbour lists in SELL-C form, with the row sums.
pub(super) struct Layout {
    /// Start of each chunk's columns in `index`/`weight` (`chunks + 1` entries).
    pub(super) chunk_start: Vec<u32>,
    /// Neighbour index per slot (column-major within a chunk; padding points at the node).
    pub(super) index: Vec<u32>,
    /// Weight per slot (0 for padding).
    pub(super) weight: Vec<f32>,
    /// Per chunk, its stencil form when it has one.
    pub(super) stencil: Vec<Option<Stencil>>,
    /// The column offsets `j − i` of the stencil chunks (ranges in [`Stencil::deltas`]).
    pub(super) deltas: Vec<i32>,
    /// `Σⱼ wᵢⱼ` per node, summed in edge order in `f64` (as the node program sums it).
    pub(super) diag: Vec<f64>,
    /// `maxᵢⱼ |i − j|` over the edges.
    pub(super) bandwidth: usize,
}

/// A chunk whose every column is a shift: lane `l`'s neighbour in column `k` is s-element
/// `base + l + δₖ`, all with one weight and no padding. It reads 4 bytes per column where a
/// general chunk reads 64.
#[derive(Clone, Copy, Debug)]
pub(super) struct Stencil {
    /// This chunk's `δₖ` in [`Layout::deltas`], as `start..end`.
    deltas: (u32, u32),
    weight: f32,
    /// `Σₖ w` in `f64`, equal to every lane's `diag` (same terms, same order).
    diag: f64,
}

impl Stencil {
    /// The stencil form of chunk `c` from its slots (column-major) and lane 0's `Σ w`,
    /// appending its offsets to `deltas`; `None` when some column is no shift, holds padding,
    /// or the weights differ.
    pub(super) fn detect(
        c: usize,
        index: &[u32],
        weight: &[f32],
        diag: f64,
        deltas: &mut Vec<i32>,
    ) -> Option<Self> {
        let base = c * LANES;
        let w0 = *weight.first()?;
        let mut found = Vec::new();
        for (col, w) in index.chunks_exact(LANES).zip(weight.chunks_exact(LANES)) {
            let d = i64::from(col[0]) - base as i64;
            let shift = col
                .iter()
                .enumerate()
                .all(|(l, &j)| i64::from(j) - (base + l) as i64 == d);
            let same = w.iter().all(|x| x.to_bits() == w0.to_bits());
            if !(shift && same && w0 > 0.0 && d != 0) {
                return None;
            }
            found.push(i32::try_from(d).ok()?);
        }
        let start = u32::try_from(deltas.len()).ok()?;
        deltas.extend(found);
        Some(Self {
            deltas: (start, u32::try_from(deltas.len()).ok()?),
            weight: w0,
            diag,
        })
    }
}

/// Where a sweep reads the state of the step it takes.
trait Source {
    fn at(&self, i: usize) -> [f64; 2];
    /// The `LANES` values from `i` on.
    fn run(&self, i: usize) -> [[f64; 2]; LANES];
}

/// The state itself.
struct Direct<'a>(&'a [[f64; 2]]);

impl Source for Direct<'_> {
    #[inline(always)]
    fn at(&self, i: usize) -> [f64; 2] {
        self.0[i]
    }

    #[inline(always)]
    fn run(&self, i: usize) -> [[f64; 2]; LANES] {
        let mut out = [[0.0; 2]; LANES];
        out.copy_from_slice(&self.0[i..i + LANES]);
        out
    }
}

/// A ring buffer of `mask + 1` (a power of two) values, s-element `i` at `i & mask`, followed
/// by a copy of its first [`LANES`] values so that every run of [`LANES`] is contiguous.
struct Ring<'a> {
    buf: &'a [[f64; 2]],
    mask: usize,
}

impl Source for Ring<'_> {
    #[inline(always)]
    fn at(&self, i: usize) -> [f64; 2] {
        self.buf[i & self.mask]
    }

    #[inline(always)]
    fn run(&self, i: usize) -> [[f64; 2]; LANES] {
        let start = i & self.mask;
        let mut out = [[0.0; 2]; LANES];
        out.copy_from_slice(&self.buf[start..start + LANES]);
        out
    }
}

/// [`EulerStep`]'s coefficients for one s-element's `[u, v]`: the `u` lane takes the `u`
/// equation's, the `v` lane the `v` equation's.
struct Coefficients {
    one: f64x2,
    grho: f64x2,
    k: f64x2,
    /// `[a0, b0, a0, b0]`.
    c0: f64x2,
    /// `[a1, b1, a1, b1]`.
    c1: f64x2,
    /// `[su, sv, su, sv]`.
    cs: f64x2,
}

impl Coefficients {
    fn new(p: &EulerStep) -> Self {
        Self {
            one: f64x2::splat(1.0),
            grho: f64x2::splat(p.grho),
            k: f64x2::splat(p.k),
            c0: f64x2::from([p.a0, p.b0]),
            c1: f64x2::from([p.a1, p.b1]),
            cs: f64x2::from([p.su, p.sv]),
        }
    }

    /// Eq. (3.26)'s reaction and the Euler update of two s-elements, each a vector `[u, v]`
    /// with neighbour sums `s` and row sum `w`, in exactly the operation order of
    /// [`EulerStep::apply`] in every lane: `h = ((γρ·u)·v)/(1 + u·(1 + K·u))` of both
    /// s-elements with one division, then added to both lanes of each.
    #[inline(always)]
    fn react(&self, x: [f64x2; 2], s: [f64x2; 2], w: [f64; 2]) -> [[f64; 2]; 2] {
        let lane = |v: f64x2, k: usize| v.to_array()[k];
        let gu = [self.grho * x[0], self.grho * x[1]];
        let den = [
            self.one + x[0] * (self.one + self.k * x[0]),
            self.one + x[1] * (self.one + self.k * x[1]),
        ];
        let num = f64x2::from([lane(gu[0], 0), lane(gu[1], 0)])
            * f64x2::from([lane(x[0], 1), lane(x[1], 1)]);
        let gh = (num / f64x2::from([lane(den[0], 0), lane(den[1], 0)])).to_array();
        std::array::from_fn(|i| {
            let lap = s[i] - f64x2::splat(w[i]) * x[i];
            (self.c0 + self.c1 * x[i] - f64x2::splat(gh[i]) + self.cs * lap).to_array()
        })
    }
}

/// Which kernels [`Layout::run`] may use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Kernels {
    /// The widest this CPU has.
    Widest,
    /// SSE2 on any CPU (the tests compare it with the widest).
    #[cfg_attr(not(test), allow(dead_code))]
    Sse2,
}

/// One step of one chunk: the new `[u, v]` of its `C` s-elements from `src`.
trait Kernel {
    fn chunk(&self, c: usize, src: &impl Source) -> [[f64; 2]; LANES];
}

/// The SSE2 kernel (every x86-64, and the portable `wide` fallback elsewhere).
struct Sse2<'a> {
    layout: &'a Layout,
    co: Coefficients,
}

impl Kernel for Sse2<'_> {
    /// The sums, then eq. (3.26)'s reaction and the Euler update, in exactly the operation
    /// order of [`EulerStep::apply`].
    #[inline(always)]
    fn chunk(&self, c: usize, src: &impl Source) -> [[f64; 2]; LANES] {
        let (acc, diag) = self.layout.sums(c, src);
        let own = src.run(c * LANES);
        let mut out = [[0.0; 2]; LANES];
        for h in 0..LANES / 2 {
            let (a, b) = (2 * h, 2 * h + 1);
            let x = [f64x2::from(own[a]), f64x2::from(own[b])];
            [out[a], out[b]] = self.co.react(x, [acc[a], acc[b]], [diag[a], diag[b]]);
        }
        out
    }
}

impl Layout {
    /// Number of chunks.
    pub(super) fn chunks(&self) -> usize {
        self.stencil.len()
    }

    /// The ring length two-step sweeps need, a power of two; `None` when it would not be
    /// smaller than the state (a layout without spatial order), where single steps do as well.
    fn ring_len(&self) -> Option<usize> {
        let lag = self.lag();
        let len = (lag * LANES + LANES + self.bandwidth + LANES).next_power_of_two();
        (len < self.chunks() * LANES / 2).then_some(len)
    }

    /// How many chunks the second step of a two-step sweep runs behind the first: chunk
    /// `c − lag` may be overwritten once chunk `c` is read (`lag·C ≥ bandwidth + C`).
    fn lag(&self) -> usize {
        self.bandwidth.div_ceil(LANES) + 1
    }

    /// One step of chunk `c` from `src`: the neighbour sums column by column, then eq. (3.26)'s
    /// reaction and the Euler update two s-elements at a time, in exactly the operation order
    /// of [`EulerStep::apply`].
    /// The neighbour sums of chunk `c` from `src` (column by column, each list in its edge
    /// order; `C` lanes of `[Σ w·u, Σ w·v]` as 2-vectors) and the lanes' row sums.
    #[inline(always)]
    fn sums(&self, c: usize, src: &impl Source) -> ([f64x2; LANES], [f64; LANES]) {
        let mut acc = [f64x2::ZERO; LANES];
        let base = c * LANES;
        let diag = match &self.stencil[c] {
            Some(st) => {
                let deltas = &self.deltas[st.deltas.0 as usize..st.deltas.1 as usize];
                let w = f64x2::splat(f64::from(st.weight));
                for &d in deltas {
                    let run = src.run(base.wrapping_add_signed(d as isize));
                    for (acc, x) in acc.iter_mut().zip(run) {
                        // Implicit unit weights: `1·x` is `x` to the bit, the product is skipped.
                        *acc += if st.weight == 1.0 {
                            f64x2::from(x)
                        } else {
                            w * f64x2::from(x)
                        };
                    }
                }
                [st.diag; LANES]
            }
            None => {
                let (a, b) = (
                    self.chunk_start[c] as usize,
                    self.chunk_start[c + 1] as usize,
                );
                for (col, w) in self.index[a..b]
                    .chunks_exact(LANES)
                    .zip(self.weight[a..b].chunks_exact(LANES))
                {
                    for l in 0..LANES {
                        acc[l] +=
                            f64x2::splat(f64::from(w[l])) * f64x2::from(src.at(col[l] as usize));
                    }
                }
                let mut d = [0.0; LANES];
                d.copy_from_slice(&self.diag[base..base + LANES]);
                d
            }
        };
        (acc, diag)
    }

    /// `steps` steps of `p` on `uv` (with `uv2` and `ring` as scratch; the result in `uv`).
    /// [`Kernels::Widest`] takes the widest kernel this CPU runs: AVX on x86-64 where present
    /// (two s-elements per 256-bit operation), else SSE2; both compute every value with the
    /// same operations in the same order.
    pub(super) fn run(
        &self,
        p: &EulerStep,
        steps: usize,
        uv: &mut Vec<[f64; 2]>,
        uv2: &mut Vec<[f64; 2]>,
        ring: &mut Vec<[f64; 2]>,
        kernels: Kernels,
    ) {
        #[cfg(target_arch = "x86_64")]
        if kernels == Kernels::Widest
            && let Some(simd) = pulp::x86::V3::try_new()
        {
            let k = avx::Avx::new(simd, self, p);
            return simd.vectorize(|| self.run_with(&k, steps, uv, uv2, ring));
        }
        #[cfg(not(target_arch = "x86_64"))]
        let _ = kernels;
        let k = Sse2 {
            layout: self,
            co: Coefficients::new(p),
        };
        self.run_with(&k, steps, uv, uv2, ring);
    }

    #[inline(always)]
    fn run_with(
        &self,
        k: &impl Kernel,
        steps: usize,
        uv: &mut Vec<[f64; 2]>,
        uv2: &mut Vec<[f64; 2]>,
        ring: &mut Vec<[f64; 2]>,
    ) {
        let mut left = steps;
        while left >= 2 && self.two_steps(k, uv, ring) {
            left -= 2;
        }
        for _ in 0..left {
            self.step(k, uv, uv2);
            std::mem::swap(uv, uv2);
        }
    }

    /// One step from `uv` into `next` (both padded to whole chunks).
    #[inline(always)]
    fn step(&self, k: &impl Kernel, uv: &[[f64; 2]], next: &mut [[f64; 2]]) {
        let src = Direct(uv);
        for (c, out) in next.chunks_exact_mut(LANES).enumerate() {
            out.copy_from_slice(&k.chunk(c, &src));
        }
    }

    /// Two steps in place on `uv`, with `ring` as scratch; `false` (and nothing done) when the
    /// layout has no short enough ring ([`Self::ring_len`]).
    #[inline(always)]
    fn two_steps(&self, k: &impl Kernel, uv: &mut [[f64; 2]], ring: &mut Vec<[f64; 2]>) -> bool {
        let Some(len) = self.ring_len() else {
            return false;
        };
        ring.resize(len + LANES, [0.0; 2]);
        let (chunks, lag) = (self.chunks(), self.lag());
        let mask = len - 1;
        for c in 0..chunks + lag {
            if c < chunks {
                let first = k.chunk(c, &Direct(uv));
                let at = (c * LANES) & mask;
                ring[at..at + LANES].copy_from_slice(&first);
                if at == 0 {
                    ring[len..len + LANES].copy_from_slice(&first);
                }
            }
            if let Some(b) = c.checked_sub(lag) {
                let second = k.chunk(b, &Ring { buf: ring, mask });
                uv[b * LANES..(b + 1) * LANES].copy_from_slice(&second);
            }
        }
        true
    }
}
