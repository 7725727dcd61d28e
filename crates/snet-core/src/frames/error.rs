//! The error type of degenerate geometry.

use thiserror::Error;

/// Degenerate or invalid geometric input (§3.1).
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum GeometryError {
    /// A coordinate or distance is NaN or infinite.
    #[error("{what} is not finite")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// A distance is negative (or zero where two distinct points are required).
    #[error("distance {what} = {value} must be {}", if *.allow_zero { "≥ 0" } else { "> 0" })]
    BadDistance {
        /// Which distance.
        what: &'static str,
        /// Its value, m.
        value: f64,
        /// Whether zero would have been accepted.
        allow_zero: bool,
    },
    /// The anchors lie on a straight line: the denominator of eq. (3.8)–(3.9) vanishes.
    #[error("anchors are collinear (twice the triangle area {area2:.3e} ≤ {bound:.3e})")]
    CollinearAnchors {
        /// Twice the signed area of the anchor triangle, m².
        area2: f64,
        /// The bound below which the anchors count as collinear, m².
        bound: f64,
    },
    /// Two points that must be distinct coincide (eq. 3.21 needs two distinct points).
    #[error("points coincide (separation {separation:.3e} m)")]
    CoincidentPoints {
        /// Their separation, m.
        separation: f64,
    },
    /// The three pairwise distances violate `d_ij < d_ik + d_jk` (§3.1.2 step 1).
    #[error("distances {d12}, {d13}, {d23} violate the strict triangle inequality")]
    TriangleInequality {
        /// d₁₂, m.
        d12: f64,
        /// d₁₃, m.
        d13: f64,
        /// d₂₃, m.
        d23: f64,
    },
    /// `d₁₃² − x₃² < 0` under eq. (3.11): no real third point exists.
    #[error("negative discriminant {0:.3e} in eq. (3.11)")]
    NegativeDiscriminant(f64),
    /// Fewer anchors than the method needs.
    #[error("{got} anchors given, at least {need} needed")]
    TooFewAnchors {
        /// Anchors given.
        got: usize,
        /// Anchors needed.
        need: usize,
    },
    /// Slices that must have the same length do not.
    #[error("{what}: lengths {a} and {b} differ")]
    LengthMismatch {
        /// Which inputs.
        what: &'static str,
        /// First length.
        a: usize,
        /// Second length.
        b: usize,
    },
}

pub(crate) fn check_finite(v: f64, what: &'static str) -> Result<(), GeometryError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(GeometryError::NonFinite { what })
    }
}

pub(crate) fn check_distance(
    v: f64,
    what: &'static str,
    allow_zero: bool,
) -> Result<(), GeometryError> {
    check_finite(v, what)?;
    if v > 0.0 || (allow_zero && v == 0.0) {
        Ok(())
    } else {
        Err(GeometryError::BadDistance {
            what,
            value: v,
            allow_zero,
        })
    }
}
