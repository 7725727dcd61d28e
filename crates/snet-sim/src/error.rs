//! The error of a simulation that cannot be built ([`SimError`]), below every module that
//! builds a part of one (the S-Net layers, the world, the loop), so that none of them imports
//! the loop for it.

use crate::world::WorldError;
use thiserror::Error;

/// A simulation that cannot be built.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum SimError {
    /// The world could not be built.
    #[error(transparent)]
    World(#[from] WorldError),
    /// The scenario does not validate against the registry (e.g. an unknown behaviour, a bad
    /// parameter, an unmet requirement): every problem as `field: reason`.
    #[error("{0}")]
    Invalid(String),
    /// The s-elements could not be laid out (no free room).
    #[error("selements: cannot lay out the s-elements (no free room)")]
    NoLayout,
    /// A source of the scenario is invalid.
    #[error("sources: {0}")]
    Source(#[from] snet_core::field::FieldError),
    /// The distributed Eikonal of `[path]` cannot be set up (e.g. no s-element at all).
    #[error("path: {0}")]
    Eikonal(#[from] snet_core::eikonal::EikonalError),
    /// The reaction–diffusion stripes of `[stripes] method = "rd"` cannot be grown.
    #[error("stripes.method: {0}")]
    Stripes(#[from] snet_core::rd::RdError),
}
