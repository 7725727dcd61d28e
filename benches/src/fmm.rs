//! Fast-marching workloads of `shared/peers/bench_fmm.py` and `fmm_accuracy.py`: the unit
//! square with `h = 1/n`, a point source, and the wall-with-gap plus block obstacle map.

use snet_core::eikonal::{EikonalError, FastMarcher, Grid, Order, Seed};

/// Speed inside obstacles for the `obst` case (the peer's `EPS`).
pub const OBSTACLE_SPEED: f64 = 1e-3;

/// The peer's obstacle map (cell corners at `i/n`): a wall `0.45 ≤ y < 0.55, x < 0.8` and a
/// block `0.2 ≤ x < 0.4, 0.65 ≤ y < 0.85`, row-major.
pub fn obstacle_mask(n: usize) -> Vec<bool> {
    let mut m = vec![false; n * n];
    for iy in 0..n {
        let y = iy as f64 / n as f64;
        for ix in 0..n {
            let x = ix as f64 / n as f64;
            let wall = (0.45..0.55).contains(&y) && x < 0.8;
            let block = (0.2..0.4).contains(&x) && (0.65..0.85).contains(&y);
            m[iy * n + ix] = wall || block;
        }
    }
    m
}

/// One timing case: grid, speeds, optional mask, seeds, order.
pub struct FmmCase {
    /// Grid of the case.
    pub grid: Grid,
    /// Speed per cell.
    pub speed: Vec<f64>,
    /// Mask (true = never entered), for the masked variant.
    pub mask: Option<Vec<bool>>,
    /// Seeds.
    pub seeds: Vec<Seed>,
    /// Order of the scheme.
    pub order: Order,
}

impl FmmCase {
    /// `speed1`: F = 1, source cell at the centre (the peer's `phi[n/2, n/2] = −1`).
    pub fn speed1(n: usize, order: Order) -> Result<Self, EikonalError> {
        Ok(Self {
            grid: Grid::new(n, n, 1.0 / n as f64)?,
            speed: vec![1.0; n * n],
            mask: None,
            seeds: vec![Seed::Cell {
                ix: n / 2,
                iy: n / 2,
                time: 0.0,
            }],
            order,
        })
    }

    /// `obst`: obstacles at F = 1e-3, source cell `(n/10, n/10)`.
    pub fn obstacles(n: usize, order: Order) -> Result<Self, EikonalError> {
        let mask = obstacle_mask(n);
        let speed = mask
            .iter()
            .map(|&b| if b { OBSTACLE_SPEED } else { 1.0 })
            .collect();
        Ok(Self {
            grid: Grid::new(n, n, 1.0 / n as f64)?,
            speed,
            mask: None,
            seeds: vec![Seed::Cell {
                ix: n / 10,
                iy: n / 10,
                time: 0.0,
            }],
            order,
        })
    }

    /// `mask`: the same obstacles excluded by the mask.
    pub fn masked(n: usize, order: Order) -> Result<Self, EikonalError> {
        let mut c = Self::obstacles(n, order)?;
        c.speed = vec![1.0; n * n];
        c.mask = Some(obstacle_mask(n));
        Ok(c)
    }

    /// Runs the case on `marcher` (built for this grid).
    pub fn run<'m>(&self, marcher: &'m mut FastMarcher) -> Result<&'m [f64], EikonalError> {
        marcher.solve(&self.speed, self.mask.as_deref(), &self.seeds, self.order)
    }
}

/// The two accuracy sources of `fmm_accuracy.py`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AccuracySource {
    /// Zero level set of `φ = |x − c| − 0.1`, `c = (½, ½)`; exact `T = |x − c| − 0.1`.
    Circle,
    /// Point source at the centre of cell `(n/2, n/2)`; exact `T = |x − c|`.
    Point,
}

/// `(L1 mean abs error, L∞ max abs error)` against the exact distance over cells with
/// `T_exact > 2h`, F = 1 on the unit square with `h = 1/n`.
pub fn accuracy(
    source: AccuracySource,
    order: Order,
    n: usize,
) -> Result<(f64, f64), EikonalError> {
    let h = 1.0 / n as f64;
    let grid = Grid::new(n, n, h)?;
    let c = match source {
        AccuracySource::Point => (n / 2) as f64 * h + 0.5 * h,
        AccuracySource::Circle => 0.5,
    };
    let r0 = 0.1;
    let r = |ix: usize, iy: usize| {
        let (x, y) = grid.centre(ix, iy);
        (x - c).hypot(y - c)
    };
    let speed = vec![1.0; n * n];
    let mut fm = FastMarcher::new(grid);
    let exact: Vec<f64> = (0..n * n)
        .map(|i| {
            let d = r(i % n, i / n);
            if source == AccuracySource::Circle {
                d - r0
            } else {
                d
            }
        })
        .collect();
    let t = match source {
        AccuracySource::Circle => fm.solve_level_set(&speed, None, &exact, order)?,
        AccuracySource::Point => fm.solve(&speed, None, &[Seed::Point { x: c, y: c }], order)?,
    };
    let (mut sum, mut max, mut count) = (0.0, 0.0f64, 0usize);
    for (ti, ei) in t.iter().zip(&exact) {
        if *ei > 2.0 * h {
            let e = (ti - ei).abs();
            sum += e;
            max = max.max(e);
            count += 1;
        }
    }
    Ok((sum / count.max(1) as f64, max))
}
