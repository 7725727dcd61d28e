//! The AVX kernel of the sweeps: two s-elements' `[u, v, u', v']` per 256-bit operation, the
//! same operations in the same order as the SSE2 kernel (and [`EulerStep::apply`]) in every
//! lane, so both give the same bits. Reached only through `pulp`'s runtime check
//! (`V3::try_new`), which also compiles the loops around it for AVX.

use super::{Kernel, LANES, Layout, Source};
use crate::rd::thomas::EulerStep;
use core::arch::x86_64::__m256d;
use pulp::x86::V3;

/// The AVX kernel over one layout.
pub(super) struct Avx<'a> {
    simd: V3,
    layout: &'a Layout,
    one: __m256d,
    grho: __m256d,
    k: __m256d,
    /// `[a0, b0, a0, b0]`, `[a1, b1, a1, b1]`, `[su, sv, su, sv]`.
    c0: __m256d,
    c1: __m256d,
    cs: __m256d,
}

impl<'a> Avx<'a> {
    pub(super) fn new(simd: V3, layout: &'a Layout, p: &EulerStep) -> Self {
        let v = |x: [f64; 4]| -> __m256d { pulp::cast(x) };
        Self {
            simd,
            layout,
            one: v([1.0; 4]),
            grho: v([p.grho; 4]),
            k: v([p.k; 4]),
            c0: v([p.a0, p.b0, p.a0, p.b0]),
            c1: v([p.a1, p.b1, p.a1, p.b1]),
            cs: v([p.su, p.sv, p.su, p.sv]),
        }
    }
}

/// Two s-elements' states as one vector.
#[inline(always)]
fn pair(a: [f64; 2], b: [f64; 2]) -> __m256d {
    pulp::cast([a[0], a[1], b[0], b[1]])
}

impl Kernel for Avx<'_> {
    #[inline(always)]
    fn chunk(&self, c: usize, src: &impl Source) -> [[f64; 2]; LANES] {
        const PAIRS: usize = LANES / 2;
        let av = self.simd.avx;
        let lay = self.layout;
        let base = c * LANES;
        // The neighbour sums again, in 256-bit operations: taking the SSE2 kernel's
        // `Layout::sums` and pairing its 2-vectors cost 12 % (0.652 against 0.579 ms per step
        // at 512², Intel Xeon, alternating runs).
        let mut acc = [av._mm256_setzero_pd(); PAIRS];
        let diag = match &lay.stencil[c] {
            Some(st) => {
                let deltas = &lay.deltas[st.deltas.0 as usize..st.deltas.1 as usize];
                let w: __m256d = pulp::cast([f64::from(st.weight); 4]);
                for &d in deltas {
                    let run = src.run(base.wrapping_add_signed(d as isize));
                    for (h, acc) in acc.iter_mut().enumerate() {
                        let x = pair(run[2 * h], run[2 * h + 1]);
                        // Implicit unit weights: `1·x` is `x` to the bit.
                        let term = if st.weight == 1.0 {
                            x
                        } else {
                            av._mm256_mul_pd(w, x)
                        };
                        *acc = av._mm256_add_pd(*acc, term);
                    }
                }
                [st.diag; LANES]
            }
            None => {
                let (a, b) = (lay.chunk_start[c] as usize, lay.chunk_start[c + 1] as usize);
                for (col, w) in lay.index[a..b]
                    .chunks_exact(LANES)
                    .zip(lay.weight[a..b].chunks_exact(LANES))
                {
                    for (h, acc) in acc.iter_mut().enumerate() {
                        let (l0, l1) = (2 * h, 2 * h + 1);
                        let (w0, w1) = (f64::from(w[l0]), f64::from(w[l1]));
                        let x = pair(src.at(col[l0] as usize), src.at(col[l1] as usize));
                        let term = av._mm256_mul_pd(pulp::cast([w0, w0, w1, w1]), x);
                        *acc = av._mm256_add_pd(*acc, term);
                    }
                }
                let mut d = [0.0; LANES];
                d.copy_from_slice(&lay.diag[base..base + LANES]);
                d
            }
        };
        let own = src.run(base);
        let mut out = [[0.0; 2]; LANES];
        for (h, acc) in acc.into_iter().enumerate() {
            let (l0, l1) = (2 * h, 2 * h + 1);
            let x = pair(own[l0], own[l1]);
            let sw: __m256d = pulp::cast([diag[l0], diag[l0], diag[l1], diag[l1]]);
            let lap = av._mm256_sub_pd(acc, av._mm256_mul_pd(sw, x));
            // h = ((γρ·u)·v) / (1 + u·(1 + K·u)), from the u lanes, in both lanes.
            let gu = av._mm256_mul_pd(self.grho, x);
            let den = av._mm256_add_pd(
                self.one,
                av._mm256_mul_pd(x, av._mm256_add_pd(self.one, av._mm256_mul_pd(self.k, x))),
            );
            let num = av._mm256_mul_pd(av._mm256_movedup_pd(gu), av._mm256_permute_pd::<0b1111>(x));
            let gh = av._mm256_div_pd(num, av._mm256_movedup_pd(den));
            let y = av._mm256_add_pd(
                av._mm256_sub_pd(av._mm256_add_pd(self.c0, av._mm256_mul_pd(self.c1, x)), gh),
                av._mm256_mul_pd(self.cs, lap),
            );
            let y: [f64; 4] = pulp::cast(y);
            out[l0] = [y[0], y[1]];
            out[l1] = [y[2], y[3]];
        }
        out
    }
}
