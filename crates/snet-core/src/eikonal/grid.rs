//! Regular grids for fast marching.

use super::error::EikonalError;

/// An `nx × ny` grid of square cells of side `h` (m), row-major (`index = iy·nx + ix`); cell
/// `(ix, iy)` has its centre at `((ix + ½)h, (iy + ½)h)` in the grid's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    nx: usize,
    ny: usize,
    h: f64,
}

impl Grid {
    /// Checks `nx, ny ≥ 1`, `(nx + 4)·(ny + 4) < 2³²` (the march pads the grid with two
    /// cells on each side and numbers cells with `u32`) and `h` finite and > 0.
    pub fn new(nx: usize, ny: usize, h: f64) -> Result<Self, EikonalError> {
        let cells = nx.saturating_add(4).saturating_mul(ny.saturating_add(4));
        if nx == 0 || ny == 0 || cells >= u32::MAX as usize || !(h.is_finite() && h > 0.0) {
            return Err(EikonalError::BadGrid { nx, ny, h });
        }
        Ok(Self { nx, ny, h })
    }

    /// Cells along x.
    #[must_use]
    pub fn nx(&self) -> usize {
        self.nx
    }

    /// Cells along y.
    #[must_use]
    pub fn ny(&self) -> usize {
        self.ny
    }

    /// Cell side, m.
    #[must_use]
    pub fn h(&self) -> f64 {
        self.h
    }

    /// Number of cells.
    #[must_use]
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    /// Always false: a grid has at least one cell.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Row-major index of cell `(ix, iy)`.
    #[must_use]
    pub fn index(&self, ix: usize, iy: usize) -> usize {
        iy * self.nx + ix
    }

    /// Centre of cell `(ix, iy)`, m.
    #[must_use]
    pub fn centre(&self, ix: usize, iy: usize) -> (f64, f64) {
        ((ix as f64 + 0.5) * self.h, (iy as f64 + 0.5) * self.h)
    }

    /// Whether the point `(x, y)` (m) lies in the grid's extent `[0, nx·h] × [0, ny·h]`.
    #[must_use]
    pub fn contains(&self, x: f64, y: f64) -> bool {
        x >= 0.0 && y >= 0.0 && x <= self.nx as f64 * self.h && y <= self.ny as f64 * self.h
    }

    /// The cell containing `(x, y)`, clamped to the grid.
    #[must_use]
    pub fn cell_of(&self, x: f64, y: f64) -> (usize, usize) {
        let ix = ((x / self.h).floor().max(0.0) as usize).min(self.nx - 1);
        let iy = ((y / self.h).floor().max(0.0) as usize).min(self.ny - 1);
        (ix, iy)
    }
}
