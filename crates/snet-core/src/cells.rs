//! A grid of square cells over a set of points, for finding every point within a range of
//! a query point in time proportional to the answer: the radio's receivers
//! (`snet_sim::radio`) and the s-elements' measured pairs ([`crate::clique::RangeTable::measure`]).
//!
//! Cells are no smaller than the range, so a query's neighbours lie in its own cell and the
//! eight around it, and larger where the points are sparse (at most about 4 cells per
//! point). Built by one counting sort; each cell is a contiguous, ascending slice of point
//! indices.

use crate::math::Point;

/// Points bucketed into a dense grid of square cells.
#[derive(Clone, Debug)]
pub struct CellGrid {
    origin: (f64, f64),
    cell: f64,
    nx: usize,
    ny: usize,
    /// `start[c] .. start[c + 1]` are cell `c`'s entries in `items`.
    start: Vec<usize>,
    items: Vec<usize>,
}

impl CellGrid {
    /// The grid of the `n` points `at(0) … at(n − 1)` for queries of `range` (> 0), or
    /// `None` when no point is finite or the range is not. The box is the finite points';
    /// a point with a non-finite coordinate goes to a border cell, where no distance test
    /// can accept it (NaN and ∞ are never below a range).
    #[must_use]
    pub fn new(n: usize, at: impl Fn(usize) -> Point, range: f64) -> Option<Self> {
        let (mut x0, mut y0, mut x1, mut y1) = (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        );
        for i in 0..n {
            let p = at(i);
            if p.x.is_finite() && p.y.is_finite() {
                (x0, y0, x1, y1) = (x0.min(p.x), y0.min(p.y), x1.max(p.x), y1.max(p.y));
            }
        }
        if !(x0.is_finite() && range.is_finite() && range > 0.0) {
            return None;
        }
        let area = ((x1 - x0) * (y1 - y0)).max(range * range);
        let cell = range.max((area / (4.0 * n as f64)).sqrt());
        let nx = ((x1 - x0) / cell).floor() as usize + 1;
        let ny = ((y1 - y0) / cell).floor() as usize + 1;
        let mut g = Self {
            origin: (x0, y0),
            cell,
            nx,
            ny,
            start: vec![0; nx * ny + 1],
            items: vec![0; n],
        };
        let cells: Vec<usize> = (0..n).map(|i| g.cell_of(&at(i))).collect();
        for &c in &cells {
            g.start[c + 1] += 1;
        }
        for c in 0..nx * ny {
            g.start[c + 1] += g.start[c];
        }
        let mut fill = g.start.clone();
        for (i, &c) in cells.iter().enumerate() {
            g.items[fill[c]] = i;
            fill[c] += 1;
        }
        Some(g)
    }

    fn coords(&self, p: &Point) -> (i64, i64) {
        (
            ((p.x - self.origin.0) / self.cell).floor() as i64,
            ((p.y - self.origin.1) / self.cell).floor() as i64,
        )
    }

    /// The cell `p` falls in (`0 .. cells()`; a point outside the box, or not finite, in a
    /// border cell).
    #[must_use]
    pub fn cell_of(&self, p: &Point) -> usize {
        let (cx, cy) = self.coords(p);
        let cx = cx.clamp(0, self.nx as i64 - 1) as usize;
        let cy = cy.clamp(0, self.ny as i64 - 1) as usize;
        cy * self.nx + cx
    }

    /// Cells in the grid.
    #[must_use]
    pub fn cells(&self) -> usize {
        self.nx * self.ny
    }

    /// Cell `c`'s column and row.
    #[must_use]
    pub fn column_row(&self, c: usize) -> (usize, usize) {
        (c % self.nx, c / self.nx)
    }

    /// The cell at column `x`, row `y` (the inverse of [`CellGrid::column_row`]).
    #[must_use]
    pub fn cell_at(&self, (x, y): (usize, usize)) -> usize {
        y * self.nx + x
    }

    /// The cells within `radius` columns and rows of the cell at column `cx`, row `cy`
    /// (those in the grid), row by row: for `radius` 1 the same as [`CellGrid::around`] a
    /// point of that cell. By column and row, so a caller that keeps them divides nothing.
    pub fn block(
        &self,
        (cx, cy): (usize, usize),
        radius: usize,
    ) -> impl Iterator<Item = usize> + use<'_> {
        let (nx, ny) = (self.nx, self.ny);
        (cy.saturating_sub(radius)..=(cy + radius).min(ny - 1)).flat_map(move |y| {
            (cx.saturating_sub(radius)..=(cx + radius).min(nx - 1)).map(move |x| y * nx + x)
        })
    }

    /// `p`'s cell and the eight around it (those in the grid), row by row: every point
    /// within the range of `p`, this grid's or any other bucketed by [`CellGrid::cell_of`],
    /// lies in one of them.
    pub fn around<'g>(&'g self, p: &Point) -> impl Iterator<Item = usize> + use<'g> {
        let (cx, cy) = self.coords(p);
        let (nx, ny) = (self.nx as i64, self.ny as i64);
        ((cy - 1).max(0)..=(cy + 1).min(ny - 1)).flat_map(move |y| {
            ((cx - 1).max(0)..=(cx + 1).min(nx - 1)).map(move |x| y as usize * self.nx + x as usize)
        })
    }

    /// The points that may lie within the range of `p`: those of `p`'s cell and the eight
    /// around it (cell by cell, each ascending). Every point within the range is among them.
    pub fn candidates(&self, p: &Point) -> impl Iterator<Item = usize> + '_ {
        self.around(p)
            .flat_map(|c| self.items[self.start[c]..self.start[c + 1]].iter().copied())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        /// Every point within the range is a candidate, for queries inside and outside the
        /// points' box, dense and sparse layouts.
        #[test]
        fn every_point_in_range_is_a_candidate(
            points in proptest::collection::vec((-50.0f64..50.0, -5.0f64..5.0), 1..200),
            q in (-60.0f64..60.0, -10.0f64..10.0),
            range in 0.1f64..8.0,
        ) {
            let at = |i: usize| Point::new(points[i].0, points[i].1);
            let grid = CellGrid::new(points.len(), at, range);
            prop_assert!(grid.is_some());
            let Some(grid) = grid else { return Ok(()) };
            let p = Point::new(q.0, q.1);
            let mut got: Vec<usize> = grid.candidates(&p).collect();
            got.sort_unstable();
            got.dedup();
            for i in 0..points.len() {
                if (at(i) - p).norm() < range {
                    prop_assert!(got.binary_search(&i).is_ok(), "point {} missed", i);
                }
            }
        }
    }

    #[test]
    fn no_grid_without_finite_points_and_non_finite_ones_in_a_border_cell() {
        assert!(CellGrid::new(0, |_| Point::origin(), 1.0).is_none());
        assert!(CellGrid::new(1, |_| Point::new(f64::NAN, 0.0), 1.0).is_none());
        assert!(CellGrid::new(1, |_| Point::origin(), 0.0).is_none());
        let pts = [
            Point::new(0.0, 0.0),
            Point::new(f64::NAN, 1.0),
            Point::new(f64::INFINITY, 0.0),
            Point::new(0.5, 0.0),
        ];
        let grid = CellGrid::new(4, |i| pts[i], 1.0);
        assert!(grid.is_some());
        if let Some(g) = grid {
            let near: Vec<usize> = g
                .candidates(&Point::origin())
                .filter(|&i| (pts[i] - Point::origin()).norm() < 1.0)
                .collect();
            assert_eq!(near, vec![0, 3]);
        }
    }

    /// `cell_at` undoes `column_row` for every cell, and a point's cell is among its
    /// `around` cells, the centre of its block of radius 1.
    #[test]
    fn cells_round_trip_through_columns_and_rows() {
        let pts: Vec<Point> = (0..60)
            .map(|i| Point::new(f64::from(i % 10) * 0.7, f64::from(i / 10) * 1.3))
            .collect();
        let Some(g) = CellGrid::new(pts.len(), |i| pts[i], 1.0) else {
            panic!("finite points make a grid");
        };
        for c in 0..g.cells() {
            assert_eq!(g.cell_at(g.column_row(c)), c);
        }
        for p in &pts {
            let c = g.cell_of(p);
            let around: Vec<usize> = g.around(p).collect();
            let block: Vec<usize> = g.block(g.column_row(c), 1).collect();
            assert_eq!(around, block);
        }
    }
}
