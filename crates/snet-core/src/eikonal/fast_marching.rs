//! Fast marching on a regular grid (Sethian 1999, ch. 8).

use super::error::EikonalError;
use super::grid::Grid;
use super::march::{BLOCKED, Cell, FAR, KNOWN, March};
use super::radix_heap::RadixHeap;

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
pub(super) struct Factor {
    /// x of the seed, m.
    pub(super) x: f64,
    /// y of the seed, m.
    pub(super) y: f64,
    /// `1/F` at the seed, s/m.
    pub(super) slowness: f64,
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
        // A branch-free pass over all cells (it vectorises); the search for the first bad
        // cell only when there is one.
        let good = |f: f64| f > 0.0 && f < f64::INFINITY;
        let all_good = match mask {
            None => speed.iter().fold(true, |ok, &f| ok & good(f)),
            Some(m) => speed
                .iter()
                .zip(m)
                .fold(true, |ok, (&f, &b)| ok & (b | good(f))),
        };
        if !all_good {
            let bad = |&(i, &f): &(usize, &f64)| !(mask.is_some_and(|m| m[i]) || good(f));
            if let Some((index, &value)) = speed.iter().enumerate().find(bad) {
                return Err(EikonalError::BadSpeed { index, value });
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
        let mut cells = std::mem::take(&mut self.cells);
        let mut m = March::new(
            &mut cells,
            &mut self.heap,
            g,
            order,
            &self.factors,
            &self.t,
            &self.state,
            speed,
        );
        m.run();
        m.store(&mut self.t, &mut self.state);
        self.cells = cells;
    }
}
