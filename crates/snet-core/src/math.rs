//! Type aliases for the planar geometry used throughout snet-core (all `f64`, metres, radians).

/// A point in some planar frame (world, robot or s-clique local frame), in metres.
pub type Point = nalgebra::Point2<f64>;

/// A displacement or gradient in some planar frame.
pub type Vector = nalgebra::Vector2<f64>;

/// A proper rigid motion of the plane (rotation then translation), thesis eq. (3.12).
pub type Pose = nalgebra::Isometry2<f64>;

/// Twice the signed area of the triangle `(a, b, c)`: positive when the points turn
/// counter-clockwise. This is the negated denominator of thesis eq. (3.8)–(3.9).
#[must_use]
pub fn orientation(a: &Point, b: &Point, c: &Point) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}
