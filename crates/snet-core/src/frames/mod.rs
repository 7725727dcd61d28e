//! Coordinate frames of thesis §3.1: trilateration, local frames and frame transforms.
//!
//! Naming: `trilaterate_three` is the closed form from exactly three anchors (eq. 3.4–3.9),
//! `multilaterate` the least-squares fix from n ≥ 3 anchors; [`LocalFrame`] builds the frame of
//! eq. (3.10)–(3.11) from three pairwise distances; [`transform_from_two_points`] is the rigid
//! transform of eq. (3.12)–(3.23) and [`compose_chain`] chains such transforms; [`fit_rigid`] and
//! [`fit_either`] fit one to n ≥ 2 pairs by least squares, with the handedness that fits best.
//!
//! Every function returns a [`GeometryError`] for degenerate input (collinear or coincident
//! points, negative distances, violated triangle inequality) instead of a NaN or a panic.

mod error;
mod fit;
mod global;
mod local;
mod multilateration;
mod transform;

pub use error::GeometryError;
pub use fit::{RigidFit, fit_either, fit_rigid, spread};
pub use global::{Anchors3, trilaterate_batch, trilaterate_three};
pub use local::{Handedness, LocalFrame};
pub use multilateration::{Fix, cramer_rao_rms, multilaterate, multilaterate_weighted};
pub use transform::{compose_chain, transform_from_two_points};

/// Relative tolerance of the collinearity tests: three points are collinear when twice their
/// triangle's area is at most `COLLINEAR_TOL · L²`, with `L` the longest side. At this bound
/// the 2×2 systems of eq. (3.8)–(3.9) lose about 10 of their 16 significant digits.
pub const COLLINEAR_TOL: f64 = 1e-10;
