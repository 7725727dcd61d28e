//! The Eikonal equation `|∇T| = 1/F` of thesis §3.3: fast marching on grids, path extraction,
//! and the distributed Eikonal over s-elements.
//!
//! - [`FastMarcher`] solves on an `nx × ny` grid of spacing `h` (cell `(i, j)` has its centre
//!   at `((i + ½)h, (j + ½)h)`), first or second order upwind (Sethian, *Level Set Methods and
//!   Fast Marching Methods*, 2nd ed., 1999, ch. 8, eq. 8.5 and §8.3), from source cells,
//!   sub-cell points or the zero level set of a function. Obstacles are a small speed
//!   (`F = ε`, the thesis's choice) or a mask (never entered, `T = ∞`).
//! - [`extract_path`] descends `T` from a target back to the source (thesis §3.3.1: "back
//!   propagation from B to A along the gradient").
//! - [`distributed`] is the same equation over an irregular neighbour graph of
//!   s-elements, as a node-local program and a synchronous-rounds driver.
//!
//! The priority queue is a radix heap on the bit patterns of the non-negative travel times
//! (the values popped by fast marching never decrease, which a radix heap needs): pushes are
//! O(1) and pops amortised O(log C), with no per-cell allocation; a time that drops within
//! its bucket keeps its entry (decrease-key in place). The march runs on a copy of the grid
//! padded by two blocked cells per side, so the second-order stencil needs no edge tests.

pub mod distributed;
mod error;
mod fast_marching;
mod grid;
mod march;
mod path;
mod radix_heap;

pub use error::EikonalError;
pub use fast_marching::{FastMarcher, Order, Seed};
pub use grid::Grid;
pub use path::{extract_path, gradient_at, value_at};

#[cfg(test)]
mod tests;
