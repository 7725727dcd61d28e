//! Fast marching on a regular grid (Sethian 1999, ch. 8).

use super::error::EikonalError;
use super::grid::Grid;
use super::radix_heap::RadixHeap;

const FAR: u8 = 0;
const TRIAL: u8 = 1;
const KNOWN: u8 = 2;
const BLOCKED: u8 = 3;

/// Cells whose centres lie within this many cells of a point seed are initialised exactly.
const POINT_SEED_RADIUS_CELLS: f64 = 2.0;

/// Accuracy of the upwind difference.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Order {
    /// First order: `D⁻ˣT ≈ (T − T₁)/h` (Sethian eq. 8.5).
    First,
    /// Second order where two upwind cells are known and monotone:
    /// `D⁻ˣT ≈ (3T − 4T₁ + T₂)/(2h)` (Sethian §8.3), first order elsewhere.
    Second,
    /// First order on the factored equation `T = T₀·τ`, `T₀ = |x − p|/F(p)` the arrival time
    /// from the nearest point seed at its own speed (Fomel, Luo & Zhao, *Fast sweeping method
    /// for the factored eikonal equation*, J. Comput. Phys. 228, 2009). It removes the source
    /// singularity that limits plain first order near a point source (exact for a constant
    /// speed). Needs point seeds only.
    FirstFactored,
}

/// Where the front starts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Seed {
    /// The cell `(ix, iy)` with arrival time `time` (s, ≥ 0).
    Cell {
        /// Column.
        ix: usize,
        /// Row.
        iy: usize,
        /// Arrival time there, s.
        time: f64,
    },
    /// A point source at `(x, y)` (m, grid frame) at time 0. Cells whose centres lie within
    /// two cells of it start at `|c − p|/F(c)` (exact for a locally constant speed), which
    /// removes the half-cell offset of a cell source.
    Point {
        /// x, m.
        x: f64,
        /// y, m.
        y: f64,
    },
}

/// A reusable fast-marching solver for one grid: buffers are allocated once.
pub struct FastMarcher {
    grid: Grid,
    t: Vec<f64>,
    state: Vec<u8>,
    heap: RadixHeap,
    factors: Vec<Factor>,
    /// The march's working cells (kept between solves: no fresh pages each time).
    cells: Vec<Cell>,
}

/// A point seed as the factor `T₀ = slowness·|x − p|` of [`Order::FirstFactored`].
#[derive(Clone, Copy, Debug)]
struct Factor {
    x: f64,
    y: f64,
    slowness: f64,
}

impl FastMarcher {
    /// A solver for `grid`.
    #[must_use]
    pub fn new(grid: Grid) -> Self {
        Self {
            grid,
            t: vec![f64::INFINITY; grid.len()],
            state: vec![FAR; grid.len()],
            heap: RadixHeap::new(),
            factors: Vec::new(),
            cells: Vec::new(),
        }
    }

    /// The grid.
    #[must_use]
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The arrival times of the last solve (s; `∞` for masked or unreachable cells).
    #[must_use]
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    fn reset(&mut self, speed: &[f64], mask: Option<&[bool]>) -> Result<(), EikonalError> {
        let n = self.grid.len();
        if speed.len() != n {
            return Err(EikonalError::LengthMismatch {
                what: "speed",
                got: speed.len(),
                expected: n,
            });
        }
        if let Some(m) = mask
            && m.len() != n
        {
            return Err(EikonalError::LengthMismatch {
                what: "mask",
                got: m.len(),
                expected: n,
            });
        }
        for (i, &f) in speed.iter().enumerate() {
            let masked = mask.is_some_and(|m| m[i]);
            if !(masked || f.is_finite() && f > 0.0) {
                return Err(EikonalError::BadSpeed { index: i, value: f });
            }
        }
        self.t.fill(f64::INFINITY);
        match mask {
            Some(m) => {
                for (s, &b) in self.state.iter_mut().zip(m) {
                    *s = if b { BLOCKED } else { FAR };
                }
            }
            None => self.state.fill(FAR),
        }
        self.heap.clear();
        Ok(())
    }

    /// Solves `|∇T| = 1/F` from `seeds`. `speed` (m/s, one per cell, row-major) must be
    /// finite and > 0 except in cells where `mask` is true, which are never entered.
    pub fn solve(
        &mut self,
        speed: &[f64],
        mask: Option<&[bool]>,
        seeds: &[Seed],
        order: Order,
    ) -> Result<&[f64], EikonalError> {
        if seeds.is_empty() {
            return Err(EikonalError::NoSource);
        }
        if order == Order::FirstFactored
            && let Some(k) = seeds.iter().position(|s| matches!(s, Seed::Cell { .. }))
        {
            return Err(EikonalError::FactoredNeedsPoints(k));
        }
        self.reset(speed, mask)?;
        let g = self.grid;
        for (k, seed) in seeds.iter().enumerate() {
            match *seed {
                Seed::Cell { ix, iy, time } => {
                    if ix >= g.nx() || iy >= g.ny() {
                        return Err(EikonalError::SeedOutside(k));
                    }
                    if !(time.is_finite() && time >= 0.0) {
                        return Err(EikonalError::BadSeedTime { index: k, time });
                    }
                    let i = g.index(ix, iy);
                    if self.state[i] == BLOCKED {
                        return Err(EikonalError::SeedInObstacle(k));
                    }
                    self.t[i] = self.t[i].min(time);
                    self.state[i] = KNOWN;
                }
                Seed::Point { x, y } => {
                    if !(x.is_finite() && y.is_finite() && g.contains(x, y)) {
                        return Err(EikonalError::SeedOutside(k));
                    }
                    let (cx, cy) = g.cell_of(x, y);
                    if self.state[g.index(cx, cy)] == BLOCKED {
                        return Err(EikonalError::SeedInObstacle(k));
                    }
                    let r = POINT_SEED_RADIUS_CELLS;
                    let span = r.ceil() as usize + 1;
                    for iy in cy.saturating_sub(span)..(cy + span + 1).min(g.ny()) {
                        for ix in cx.saturating_sub(span)..(cx + span + 1).min(g.nx()) {
                            let i = g.index(ix, iy);
                            let (px, py) = g.centre(ix, iy);
                            let d = (px - x).hypot(py - y);
                            if d <= r * g.h() && self.state[i] != BLOCKED {
                                self.t[i] = self.t[i].min(d / speed[i]);
                                self.state[i] = KNOWN;
                            }
                        }
                    }
                }
            }
        }
        let factors: Vec<Factor> = seeds
            .iter()
            .filter_map(|s| match *s {
                Seed::Point { x, y } => {
                    let (cx, cy) = g.cell_of(x, y);
                    Some(Factor {
                        x,
                        y,
                        slowness: 1.0 / speed[g.index(cx, cy)],
                    })
                }
                Seed::Cell { .. } => None,
            })
            .collect();
        self.factors = if order == Order::FirstFactored {
            factors
        } else {
            Vec::new()
        };
        self.march(speed, order);
        Ok(&self.t)
    }

    /// Solves from the zero level set of `phi` (one value per cell). Cells next to a sign
    /// change start at the signed distance `φ/(|∇φ|·F)` (central differences; second-order
    /// accurate for a smooth φ). The front then marches outwards (φ > 0) and inwards (φ < 0)
    /// separately, each seeing the signed starting values on both sides of the interface so
    /// that the second-order stencil never straddles the kink of `|φ|`. The result is the
    /// unsigned arrival time.
    pub fn solve_level_set(
        &mut self,
        speed: &[f64],
        mask: Option<&[bool]>,
        phi: &[f64],
        order: Order,
    ) -> Result<&[f64], EikonalError> {
        let g = self.grid;
        if order == Order::FirstFactored {
            return Err(EikonalError::FactoredNeedsPoints(0));
        }
        self.factors.clear();
        if phi.len() != g.len() {
            return Err(EikonalError::LengthMismatch {
                what: "level set",
                got: phi.len(),
                expected: g.len(),
            });
        }
        if let Some(i) = phi.iter().position(|p| !p.is_finite()) {
            return Err(EikonalError::BadLevelSet(i));
        }
        self.reset(speed, mask)?;
        let init = self.interface_values(speed, phi);
        if init.is_empty() {
            return Err(EikonalError::NoSource);
        }
        let blocked: Vec<bool> = self.state.iter().map(|&s| s == BLOCKED).collect();
        let mut result = vec![f64::INFINITY; g.len()];
        for side in [1.0, -1.0] {
            // March the side where side·φ > 0; the other side is blocked except its
            // interface cells, which keep their (negative) signed values.
            self.t.fill(f64::INFINITY);
            self.heap.clear();
            for (i, s) in self.state.iter_mut().enumerate() {
                *s = if blocked[i] || side * phi[i] < 0.0 {
                    BLOCKED
                } else {
                    FAR
                };
            }
            for &(i, d) in &init {
                self.t[i] = side * d;
                self.state[i] = KNOWN;
            }
            self.march(speed, order);
            for (i, r) in result.iter_mut().enumerate() {
                if side * phi[i] >= 0.0 && self.state[i] != BLOCKED {
                    *r = r.min(self.t[i].abs());
                }
            }
        }
        for &(i, d) in &init {
            result[i] = d.abs();
        }
        for (i, s) in self.state.iter_mut().enumerate() {
            *s = if blocked[i] { BLOCKED } else { KNOWN };
        }
        self.t = result;
        Ok(&self.t)
    }

    /// Signed starting values `φ/(|∇φ|·F)` of the cells next to the zero level set.
    fn interface_values(&self, speed: &[f64], phi: &[f64]) -> Vec<(usize, f64)> {
        let g = self.grid;
        let (nx, ny, h) = (g.nx(), g.ny(), g.h());
        let mut init = Vec::new();
        for iy in 0..ny {
            for ix in 0..nx {
                let i = g.index(ix, iy);
                if self.state[i] == BLOCKED {
                    continue;
                }
                let p = phi[i];
                let crosses = |j: usize| (phi[j] > 0.0) != (p > 0.0) || phi[j] == 0.0;
                let near = p == 0.0
                    || (ix > 0 && crosses(i - 1))
                    || (ix + 1 < nx && crosses(i + 1))
                    || (iy > 0 && crosses(i - nx))
                    || (iy + 1 < ny && crosses(i + nx));
                if !near {
                    continue;
                }
                let diff = |lo: Option<usize>, hi: Option<usize>| match (lo, hi) {
                    (Some(a), Some(b)) => (phi[b] - phi[a]) / (2.0 * h),
                    (None, Some(b)) => (phi[b] - p) / h,
                    (Some(a), None) => (p - phi[a]) / h,
                    (None, None) => 0.0,
                };
                let gx = diff((ix > 0).then(|| i - 1), (ix + 1 < nx).then(|| i + 1));
                let gy = diff((iy > 0).then(|| i - nx), (iy + 1 < ny).then(|| i + nx));
                let norm = gx.hypot(gy);
                let d = if norm > 0.0 { p / norm } else { 0.0 };
                init.push((i, d / speed[i]));
            }
        }
        init
    }

    fn march(&mut self, speed: &[f64], order: Order) {
        let g = self.grid;
        // Interleave time, 1/F² and state: one cache line then serves all three for four
        // cells, which is what the front's scattered accesses need.
        let mut cells = std::mem::take(&mut self.cells);
        cells.clear();
        cells.extend(
            self.t
                .iter()
                .zip(&self.state)
                .zip(speed)
                .map(|((&t, &state), &f)| Cell {
                    t,
                    rhs: (1.0 / (f * f)) as f32,
                    state,
                }),
        );
        let mut m = March {
            cells: &mut cells,
            heap: &mut self.heap,
            nx: g.nx(),
            ny: g.ny(),
            inv_h2: 1.0 / (g.h() * g.h()),
            order,
            h: g.h(),
            factors: &self.factors,
        };
        for i in 0..g.len() {
            if m.cells[i].state == KNOWN {
                m.relax_neighbours(i, i % g.nx(), i / g.nx());
            }
        }
        // Lazy deletion: a cell whose time dropped was pushed again with the smaller key, which
        // pops first; its older entries find it known and are skipped.
        while let Some((_, c, iy)) = m.heap.pop() {
            let (c, iy) = (c as usize, iy as usize);
            if m.cells[c].state == KNOWN {
                continue;
            }
            m.cells[c].state = KNOWN;
            m.relax_neighbours(c, c - iy * g.nx(), iy);
        }
        for ((t, s), c) in self.t.iter_mut().zip(self.state.iter_mut()).zip(&cells) {
            *t = c.t;
            *s = c.state;
        }
        self.cells = cells;
    }
}

/// Working state of one cell during a march (16 bytes). `1/F²` is kept to `f32` precision
/// (7 significant digits of the speed), which changes arrival times by less than 1e-7
/// relative.
#[derive(Clone, Copy)]
struct Cell {
    t: f64,
    rhs: f32,
    state: u8,
}

struct March<'a> {
    cells: &'a mut [Cell],
    heap: &'a mut RadixHeap,
    nx: usize,
    ny: usize,
    inv_h2: f64,
    order: Order,
    h: f64,
    factors: &'a [Factor],
}

impl March<'_> {
    /// Updates the neighbours of cell `c = (ix, iy)`, just accepted.
    #[inline]
    fn relax_neighbours(&mut self, c: usize, ix: usize, iy: usize) {
        let (nx, ny) = (self.nx, self.ny);
        let nb = [
            (ix > 0, c.wrapping_sub(1), ix.wrapping_sub(1), iy),
            (ix + 1 < nx, c + 1, ix + 1, iy),
            (iy > 0, c.wrapping_sub(nx), ix, iy.wrapping_sub(1)),
            (iy + 1 < ny, c + nx, ix, iy + 1),
        ];
        for (ok, n, nix, niy) in nb {
            if !ok || self.cells[n].state >= KNOWN {
                continue;
            }
            let t = self.update(n, nix, niy);
            let cell = &mut self.cells[n];
            if t < cell.t {
                cell.t = t;
                cell.state = TRIAL;
                self.heap.push(t.max(0.0).to_bits(), n as u32, niy as u32);
            }
        }
    }

    /// The time of cell `i` when it is inside the grid (`ok`) and known, else `∞`: a select,
    /// not a branch, on the state (which neighbours are known follows no pattern a branch
    /// predictor can learn).
    #[inline(always)]
    fn known_t(&self, ok: bool, i: usize) -> f64 {
        if ok {
            let c = self.cells[i];
            if c.state == KNOWN { c.t } else { f64::INFINITY }
        } else {
            f64::INFINITY
        }
    }

    /// The upwind term `(a, b)` along one axis, `a(T − b)²` being the squared difference:
    /// `lo`/`hi` are the neighbour and the one beyond it on each side, each with whether it
    /// lies inside the grid; `b = ∞` when neither neighbour is known. The lower side wins a
    /// tie; second order where the cell beyond the chosen neighbour is known and not later.
    #[inline(always)]
    fn axis_term(&self, lo: [(bool, usize); 2], hi: [(bool, usize); 2]) -> (f64, f64) {
        let tl = self.known_t(lo[0].0, lo[0].1);
        let th = self.known_t(hi[0].0, hi[0].1);
        let use_lo = tl <= th;
        let t1 = if use_lo { tl } else { th };
        if self.order == Order::Second && t1 < f64::INFINITY {
            let (ok2, n2) = if use_lo { lo[1] } else { hi[1] };
            let t2 = self.known_t(ok2, n2);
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

    /// The arrival time at cell `c = (ix, iy)` from its known neighbours: the larger root of
    /// `Σ aₖ(T − bₖ)² = 1/F²` over the upwind axes (Sethian eq. 8.5), or the one-axis solution
    /// when it does not reach the other axis's `b` (an axis with no known neighbour has
    /// `b = ∞` and never does).
    #[inline]
    fn update(&self, c: usize, ix: usize, iy: usize) -> f64 {
        if self.order == Order::FirstFactored {
            return self.factored_update(c, ix, iy);
        }
        let (nx, ny) = (self.nx, self.ny);
        let (ax, bx) = self.axis_term(
            [(ix > 0, c.wrapping_sub(1)), (ix > 1, c.wrapping_sub(2))],
            [(ix + 1 < nx, c + 1), (ix + 2 < nx, c + 2)],
        );
        let (ay, by) = self.axis_term(
            [
                (iy > 0, c.wrapping_sub(nx)),
                (iy > 1, c.wrapping_sub(2 * nx)),
            ],
            [(iy + 1 < ny, c + nx), (iy + 2 < ny, c + 2 * nx)],
        );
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

    /// `T₀` and `∇T₀` at cell `(ix, iy)`: the nearest point seed by `slowness·distance`.
    fn factor_at(&self, ix: usize, iy: usize) -> (f64, f64, f64) {
        let (x, y) = ((ix as f64 + 0.5) * self.h, (iy as f64 + 0.5) * self.h);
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

    /// One axis of the factored first-order update: the known upwind neighbour `n` at
    /// `(nix, niy)` on side `s` (+1 below, −1 above) gives `α·τ − β` for `∂(T₀τ)` with
    /// `α = ∂T₀ + s·T₀/h` and `β = s·T₀·τₙ/h`; returns `(α, β, Tₙ)`.
    fn factored_axis(
        &self,
        t0: f64,
        g0: f64,
        sides: [Option<(usize, usize, usize, f64)>; 2],
    ) -> Option<(f64, f64, f64)> {
        let mut best: Option<(usize, usize, usize, f64)> = None;
        for (n, nix, niy, s) in sides.into_iter().flatten() {
            let cell = self.cells[n];
            if cell.state == KNOWN && best.is_none_or(|b| cell.t < self.cells[b.0].t) {
                best = Some((n, nix, niy, s));
            }
        }
        let (n, nix, niy, s) = best?;
        let tn = self.cells[n].t;
        let (t0n, _, _) = self.factor_at(nix, niy);
        let tau_n = if t0n > 0.0 { tn / t0n } else { 1.0 };
        Some((g0 + s * t0 / self.h, s * t0 * tau_n / self.h, tn))
    }

    fn factored_update(&self, c: usize, ix: usize, iy: usize) -> f64 {
        let (nx, ny) = (self.nx, self.ny);
        let (t0, gx, gy) = self.factor_at(ix, iy);
        let rhs = f64::from(self.cells[c].rhs);
        let x = self.factored_axis(
            t0,
            gx,
            [
                (ix > 0).then(|| (c - 1, ix - 1, iy, 1.0)),
                (ix + 1 < nx).then(|| (c + 1, ix + 1, iy, -1.0)),
            ],
        );
        let y = self.factored_axis(
            t0,
            gy,
            [
                (iy > 0).then(|| (c - nx, ix, iy - 1, 1.0)),
                (iy + 1 < ny).then(|| (c + nx, ix, iy + 1, -1.0)),
            ],
        );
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
