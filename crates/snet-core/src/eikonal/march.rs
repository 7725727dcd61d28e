//! The marching kernel of [`super::FastMarcher`]: accepted cells in time order, each relaxing
//! its four neighbours by the upwind update (Sethian 1999, eq. 8.5 and §8.3).
//!
//! The march works on a copy of the grid padded with two blocked cells on every side, so that
//! every cell it updates has its whole second-order stencil (`±1`, `±2` along both axes) at a
//! fixed offset, with no edge tests, and a cell number alone names a cell.

use super::fast_marching::{Factor, Order};
use super::grid::Grid;
use super::radix_heap::RadixHeap;

/// Not reached yet.
pub(super) const FAR: u8 = 0;
/// Queued with a tentative time.
pub(super) const TRIAL: u8 = 1;
/// Time final.
pub(super) const KNOWN: u8 = 2;
/// Never entered (a masked cell or the padding).
pub(super) const BLOCKED: u8 = 3;

/// Blocked cells around the grid on each side: the reach of the second-order stencil.
const PAD: usize = 2;

/// Working state of one cell during a march (16 bytes): time, `1/F²` and state share a cache
/// line with three other cells, which is what the front's scattered accesses need. `1/F²` is
/// kept to `f32` precision (7 significant digits of the speed), which changes arrival times
/// by less than 1e-7 relative.
#[derive(Clone, Copy)]
pub(super) struct Cell {
    t: f64,
    rhs: f32,
    state: u8,
}

const PADDING: Cell = Cell {
    t: f64::INFINITY,
    rhs: 0.0,
    state: BLOCKED,
};

/// A cell's queue key: the bit pattern of its time (negative times of a level set's inner
/// side order as 0).
#[inline(always)]
fn key(t: f64) -> u64 {
    t.max(0.0).to_bits()
}

pub(super) struct March<'a> {
    cells: &'a mut Vec<Cell>,
    /// The known cells to start from (padded numbers).
    seeds: Vec<usize>,
    heap: &'a mut RadixHeap,
    /// Padded row length.
    w: usize,
    grid: Grid,
    inv_h2: f64,
    order: Order,
    factors: &'a [Factor],
}

impl<'a> March<'a> {
    /// A march over `grid` from its times, states and speeds (row-major, unpadded): `cells`
    /// and `heap` are the caller's buffers, reused between solves.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn new(
        cells: &'a mut Vec<Cell>,
        heap: &'a mut RadixHeap,
        grid: Grid,
        order: Order,
        factors: &'a [Factor],
        t: &[f64],
        state: &[u8],
        speed: &[f64],
    ) -> Self {
        let (nx, ny) = (grid.nx(), grid.ny());
        let w = nx + 2 * PAD;
        let len = w * (ny + 2 * PAD);
        cells.clear();
        // One allocation at the first solve (growing row by row would copy it log₂ times).
        cells.reserve_exact(len);
        cells.resize(w * PAD, PADDING);
        for iy in 0..ny {
            let row = iy * nx..(iy + 1) * nx;
            cells.extend([PADDING; PAD]);
            cells.extend(
                t[row.clone()]
                    .iter()
                    .zip(&state[row.clone()])
                    .zip(&speed[row])
                    .map(|((&t, &state), &f)| Cell {
                        t,
                        rhs: (1.0 / (f * f)) as f32,
                        state,
                    }),
            );
            cells.extend([PADDING; PAD]);
        }
        cells.resize(len, PADDING);
        // The known cells, found in the one-byte states rather than the 16-byte cells, as
        // padded numbers.
        let seeds = (state.iter().enumerate())
            .filter_map(|(i, &s)| (s == KNOWN).then_some((i / nx + PAD) * w + i % nx + PAD))
            .collect();
        Self {
            cells,
            seeds,
            heap,
            w,
            grid,
            inv_h2: 1.0 / (grid.h() * grid.h()),
            order,
            factors,
        }
    }

    /// Marches from the known cells until no cell is queued.
    pub(super) fn run(&mut self) {
        for c in std::mem::take(&mut self.seeds) {
            self.relax_neighbours(c);
        }
        loop {
            let cells = &*self.cells;
            let next = self.heap.pop(|c| {
                let cell = cells[c as usize];
                (cell.state != KNOWN).then_some(key(cell.t))
            });
            let Some(c) = next else { break };
            let c = c as usize;
            debug_assert_ne!(self.cells[c].state, KNOWN, "a cell popped twice");
            self.cells[c].state = KNOWN;
            self.relax_neighbours(c);
        }
    }

    /// Copies the times and states back to the caller's unpadded arrays.
    pub(super) fn store(&self, t: &mut [f64], state: &mut [u8]) {
        let nx = self.grid.nx();
        for (iy, (t, s)) in t.chunks_mut(nx).zip(state.chunks_mut(nx)).enumerate() {
            let start = (iy + PAD) * self.w + PAD;
            for ((t, s), c) in t.iter_mut().zip(s).zip(&self.cells[start..start + nx]) {
                *t = c.t;
                *s = c.state;
            }
        }
    }

    /// Updates the neighbours of cell `c`, just accepted: a neighbour whose time drops is
    /// queued, or moved in the queue when its new time files into another bucket.
    #[inline]
    fn relax_neighbours(&mut self, c: usize) {
        let w = self.w;
        for n in [c - 1, c + 1, c - w, c + w] {
            let state = self.cells[n].state;
            if state >= KNOWN {
                continue;
            }
            let t = self.update(n);
            let cell = &mut self.cells[n];
            if t < cell.t {
                let old = cell.t;
                cell.t = t;
                cell.state = TRIAL;
                if state == FAR || self.heap.files_apart(key(old), key(t)) {
                    self.heap.push(key(t), n as u32);
                }
            }
        }
    }

    /// The time of cell `i` when it is known, else `∞` (the compiler makes this a branch; a
    /// forced select measured slower, BENCHMARKS.md).
    #[inline(always)]
    fn known_t(&self, i: usize) -> f64 {
        let c = self.cells[i];
        if c.state == KNOWN { c.t } else { f64::INFINITY }
    }

    /// The upwind term `(a, b)` along one axis of stride `s` at cell `c`, `a(T − b)²` being
    /// the squared difference; `b = ∞` when neither neighbour is known. The lower side wins a
    /// tie; second order where the cell beyond the chosen neighbour is known and not later.
    #[inline(always)]
    fn axis_term(&self, c: usize, s: usize) -> (f64, f64) {
        let tl = self.known_t(c - s);
        let th = self.known_t(c + s);
        let use_lo = tl <= th;
        let t1 = if use_lo { tl } else { th };
        if self.order == Order::Second && t1 < f64::INFINITY {
            let t2 = self.known_t(if use_lo { c - 2 * s } else { c + 2 * s });
            let second = t2 <= t1;
            let a = if second {
                2.25 * self.inv_h2
            } else {
                self.inv_h2
            };
            let b = if second { (4.0 * t1 - t2) / 3.0 } else { t1 };
            return (a, b);
        }
        (self.inv_h2, t1)
    }

    /// The arrival time at cell `c` from its known neighbours: the larger root of
    /// `Σ aₖ(T − bₖ)² = 1/F²` over the upwind axes (Sethian eq. 8.5), or the one-axis solution
    /// when it does not reach the other axis's `b` (an axis with no known neighbour has
    /// `b = ∞` and never does).
    #[inline]
    fn update(&self, c: usize) -> f64 {
        if self.order == Order::FirstFactored {
            return self.factored_update(c);
        }
        let (ax, bx) = self.axis_term(c, 1);
        let (ay, by) = self.axis_term(c, self.w);
        let rhs = f64::from(self.cells[c].rhs);
        let x_first = bx <= by;
        let (a1, b1) = if x_first { (ax, bx) } else { (ay, by) };
        let (a2, b2) = if x_first { (ay, by) } else { (ax, bx) };
        let single = b1 + (rhs / a1).sqrt();
        // a₁(T − b₁)² + a₂(T − b₂)² = 1/F².
        let sa = a1 + a2;
        let sb = a1 * b1 + a2 * b2;
        let sc = a1 * b1 * b1 + a2 * b2 * b2 - rhs;
        let disc = sb * sb - sa * sc;
        if single <= b2 || disc < 0.0 {
            single
        } else {
            (sb + disc.sqrt()) / sa
        }
    }

    /// `T₀` and `∇T₀` at padded cell `c`: the nearest point seed by `slowness·distance`.
    fn factor_at(&self, c: usize) -> (f64, f64, f64) {
        let h = self.grid.h();
        let (ix, iy) = ((c % self.w - PAD) as f64, (c / self.w - PAD) as f64);
        let (x, y) = ((ix + 0.5) * h, (iy + 0.5) * h);
        let mut best = (f64::INFINITY, 0.0, 0.0);
        for f in self.factors {
            let (dx, dy) = (x - f.x, y - f.y);
            let r = dx.hypot(dy);
            let t0 = f.slowness * r;
            if t0 < best.0 {
                best = if r > 0.0 {
                    (t0, f.slowness * dx / r, f.slowness * dy / r)
                } else {
                    (0.0, 0.0, 0.0)
                };
            }
        }
        best
    }

    /// One axis of the factored first-order update: of the neighbours `c − s` (side +1) and
    /// `c + s` (side −1), the known one with the smaller time, `n`, gives `α·τ − β` for
    /// `∂(T₀τ)` with `α = ∂T₀ + side·T₀/h` and `β = side·T₀·τₙ/h`; returns `(α, β, Tₙ)`.
    fn factored_axis(&self, t0: f64, g0: f64, c: usize, s: usize) -> Option<(f64, f64, f64)> {
        let mut best: Option<(usize, f64)> = None;
        for (n, side) in [(c - s, 1.0), (c + s, -1.0)] {
            let cell = self.cells[n];
            if cell.state == KNOWN && best.is_none_or(|b| cell.t < self.cells[b.0].t) {
                best = Some((n, side));
            }
        }
        let (n, side) = best?;
        let tn = self.cells[n].t;
        let (t0n, _, _) = self.factor_at(n);
        let tau_n = if t0n > 0.0 { tn / t0n } else { 1.0 };
        let h = self.grid.h();
        Some((g0 + side * t0 / h, side * t0 * tau_n / h, tn))
    }

    fn factored_update(&self, c: usize) -> f64 {
        let (t0, gx, gy) = self.factor_at(c);
        let rhs = f64::from(self.cells[c].rhs);
        let x = self.factored_axis(t0, gx, c, 1);
        let y = self.factored_axis(t0, gy, c, self.w);
        // (ατ − β)² = 1/F²: the larger root, τ = β/α + √(1/F²)/|α|.
        let single = |(a, b, tn): (f64, f64, f64)| {
            let t = t0 * (b / a + rhs.sqrt() / a.abs());
            (a != 0.0 && t >= tn).then_some(t)
        };
        let mut best = f64::INFINITY;
        if let (Some((a1, b1, t1)), Some((a2, b2, t2))) = (x, y) {
            let (qa, qb) = (a1 * a1 + a2 * a2, a1 * b1 + a2 * b2);
            let qc = b1 * b1 + b2 * b2 - rhs;
            let disc = qb * qb - qa * qc;
            if disc >= 0.0 && qa > 0.0 {
                let t = t0 * (qb + disc.sqrt()) / qa;
                if t >= t1.min(t2) {
                    best = t;
                }
            }
        }
        if best.is_infinite() {
            for term in [x, y].into_iter().flatten() {
                if let Some(t) = single(term) {
                    best = best.min(t);
                }
            }
        }
        // A cell on the seed itself (T₀ = 0) keeps its exact start value.
        if t0 == 0.0 { f64::INFINITY } else { best }
    }
}
