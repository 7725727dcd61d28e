//! Binary patterns over s-elements (thesis §3.2): thresholding a stable reaction–diffusion
//! state into one bit per s-element, the analytic box and stripe patterns, and combinations
//! of Haar basis functions. Points are in the world frame (m).

use crate::math::Point;

/// One bit per value: `values[i] > level`.
#[must_use]
pub fn threshold_at(values: &[f64], level: f64) -> Vec<bool> {
    values.iter().map(|&x| x > level).collect()
}

/// One bit per value, thresholded at the mean (the thesis's "stable solution is thresholded
/// to produce a binary value at each sensor"). Empty input gives an empty pattern.
#[must_use]
pub fn threshold(values: &[f64]) -> Vec<bool> {
    let mean = values.iter().sum::<f64>() / values.len().max(1) as f64;
    threshold_at(values, mean)
}

/// Share of bits that are set (0 for an empty pattern).
#[must_use]
pub fn coverage(bits: &[bool]) -> f64 {
    bits.iter().filter(|&&b| b).count() as f64 / bits.len().max(1) as f64
}

/// A binary pattern over the plane.
pub trait Pattern {
    /// The bit at `p` (world frame, m).
    fn bit(&self, p: &Point) -> bool;

    /// The bits at many points.
    fn bits(&self, points: &[Point]) -> Vec<bool> {
        points.iter().map(|p| self.bit(p)).collect()
    }
}

/// Parallel stripes (fig. 3.7): bands of width `width` (m) across direction `direction`
/// (rad, the normal of the stripes), the band containing `s = phase` starting a set stripe.
/// Bit: `⌊(p·n − phase)/width⌋` even. Back-and-forth (§4.2) uses 5 m stripes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stripes {
    /// Normal direction of the stripes, rad.
    pub direction: f64,
    /// Width of one stripe, m.
    pub width: f64,
    /// Offset along the normal where a set stripe starts, m.
    pub phase: f64,
}

impl Pattern for Stripes {
    fn bit(&self, p: &Point) -> bool {
        let s = p.x * self.direction.cos() + p.y * self.direction.sin() - self.phase;
        (s / self.width).floor().rem_euclid(2.0) == 0.0
    }
}

/// Boxes (fig. 3.4): a checkerboard of `width × height` (m) sectors from `origin`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Boxes {
    /// Corner of a set box, m.
    pub origin: Point,
    /// Box width, m.
    pub width: f64,
    /// Box height, m.
    pub height: f64,
}

impl Pattern for Boxes {
    fn bit(&self, p: &Point) -> bool {
        let i = ((p.x - self.origin.x) / self.width).floor();
        let j = ((p.y - self.origin.y) / self.height).floor();
        (i + j).rem_euclid(2.0) == 0.0
    }
}

/// The kind of a 2D Haar function.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum HaarKind {
    /// The scaling function: 1 on its square.
    Scaling,
    /// Changes sign across x (vertical edge).
    Vertical,
    /// Changes sign across y (horizontal edge).
    Horizontal,
    /// Changes sign across both (checkerboard of four).
    Diagonal,
}

/// One term `c·ψ_{j,kx,ky}` of a Haar expansion on the square `[0, side)²`: `ψ` lives on the
/// dyadic square of side `side/2ʲ` at `(kx, ky)` and takes values ±1 there (unnormalised).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HaarTerm {
    /// Kind of function.
    pub kind: HaarKind,
    /// Level j (0 = the whole square).
    pub level: u32,
    /// Square index along x, `0 ≤ kx < 2ʲ`.
    pub kx: u32,
    /// Square index along y, `0 ≤ ky < 2ʲ`.
    pub ky: u32,
    /// Coefficient.
    pub coefficient: f64,
}

impl HaarTerm {
    /// `ψ(p)` for this term (without the coefficient) on the square of side `side`.
    #[must_use]
    pub fn basis(&self, side: f64, p: &Point) -> f64 {
        let cell = side / f64::from(1u32 << self.level.min(30));
        let (fx, fy) = (
            p.x / cell - f64::from(self.kx),
            p.y / cell - f64::from(self.ky),
        );
        if !((0.0..1.0).contains(&fx) && (0.0..1.0).contains(&fy)) {
            return 0.0;
        }
        let sx = if fx < 0.5 { 1.0 } else { -1.0 };
        let sy = if fy < 0.5 { 1.0 } else { -1.0 };
        match self.kind {
            HaarKind::Scaling => 1.0,
            HaarKind::Vertical => sx,
            HaarKind::Horizontal => sy,
            HaarKind::Diagonal => sx * sy,
        }
    }
}

/// A pattern given by the sign of a Haar expansion on `[0, side)²` (thesis §3.2: "any desired
/// pattern can be represented by a combination of some basis set of 2D patterns").
#[derive(Clone, Debug, PartialEq)]
pub struct HaarPattern {
    /// Side of the square, m.
    pub side: f64,
    /// The terms.
    pub terms: Vec<HaarTerm>,
}

impl HaarPattern {
    /// The expansion's value at `p`.
    #[must_use]
    pub fn value(&self, p: &Point) -> f64 {
        self.terms
            .iter()
            .map(|t| t.coefficient * t.basis(self.side, p))
            .sum()
    }
}

impl Pattern for HaarPattern {
    fn bit(&self, p: &Point) -> bool {
        self.value(p) > 0.0
    }
}
