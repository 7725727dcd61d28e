//! Errors of the Eikonal solvers.

use thiserror::Error;

/// Invalid input to an Eikonal solver.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum EikonalError {
    /// Grid dimensions or spacing are invalid.
    #[error(
        "grid {nx}×{ny} with spacing {h}: need nx, ny ≥ 1, (nx + 4)·(ny + 4) < 2³², h finite and > 0"
    )]
    BadGrid {
        /// Cells along x.
        nx: usize,
        /// Cells along y.
        ny: usize,
        /// Spacing, m.
        h: f64,
    },
    /// An input array has the wrong length.
    #[error("{what} has {got} values, the grid has {expected} cells")]
    LengthMismatch {
        /// Which input.
        what: &'static str,
        /// Values given.
        got: usize,
        /// Cells of the grid.
        expected: usize,
    },
    /// A speed is zero, negative or not finite (use the mask to exclude cells).
    #[error(
        "speed F = {value} at cell {index} must be finite and > 0 (mask the cell to exclude it)"
    )]
    BadSpeed {
        /// Cell index (row-major, `iy·nx + ix`).
        index: usize,
        /// The value.
        value: f64,
    },
    /// No source cell, point or zero crossing was given.
    #[error("no source: give at least one seed or a level set with a zero crossing")]
    NoSource,
    /// A seed lies outside the grid.
    #[error("seed {0} lies outside the grid")]
    SeedOutside(usize),
    /// A seed lies in a masked cell.
    #[error("seed {0} lies inside an obstacle (masked cell)")]
    SeedInObstacle(usize),
    /// A seed time is negative or not finite.
    #[error("seed {index} has time {time}; it must be finite and ≥ 0")]
    BadSeedTime {
        /// Seed index.
        index: usize,
        /// Its time.
        time: f64,
    },
    /// The factored scheme needs point seeds only (seed index given; 0 for a level set).
    #[error("Order::FirstFactored needs point seeds; seed {0} is not a point")]
    FactoredNeedsPoints(usize),
    /// A level-set value is not finite.
    #[error("level-set value at cell {0} is not finite")]
    BadLevelSet(usize),
    /// The target of a path lies outside the grid.
    #[error("target ({x}, {y}) lies outside the grid")]
    TargetOutside {
        /// x, m.
        x: f64,
        /// y, m.
        y: f64,
    },
    /// The target cannot be reached from any source (`T = ∞` there).
    #[error("target ({x}, {y}) is unreachable from the sources")]
    Unreachable {
        /// x, m.
        x: f64,
        /// y, m.
        y: f64,
    },
    /// A neighbour entry names a missing node, the node itself, or a distance that is not
    /// finite and > 0.
    #[error("node {node}: neighbour {neighbour} at distance {distance} is invalid")]
    BadNeighbour {
        /// The node.
        node: usize,
        /// The neighbour index given.
        neighbour: usize,
        /// The distance given, m.
        distance: f64,
    },
    /// A path step length is not finite and > 0.
    #[error("path step {0} must be finite and > 0")]
    BadStep(f64),
}
