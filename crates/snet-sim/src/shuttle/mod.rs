//! Back and forth (§4.2, §5.3): robots shuttle between Home and the source for a requested
//! number of round trips; each arrival at the source is a *visit* that lowers it by its
//! `decay_per_visit` (the simulator applies it, [`crate::behaviour::Behaviour::visits`]).
//!
//! - `back-and-forth-snet` ([`snet::BackAndForthSNet`]): with the S-Net, on its stripes.
//! - `back-and-forth-onboard` ([`onboard::BackAndForthOnboard`]): no S-Net. Out by on-board
//!   gradient ascent, back by the four on-board Home sensors; on a predicted collision with a
//!   teammate the robot turns right, drives on a little and rejoins its track (§5.3: "they make
//!   a right turn and then try get back on track again").
//!
//! Arrival at the source, without knowing its intensity (which visits lower): for eq. (2.1)
//! `T = C/√(r² + 1)` the ratio `|∇T|/T = r/(r² + 1)` does not depend on `C`; it rises to ½ at
//! `r = 1` on the way in and falls to 0 at the source, so a robot that has seen the ratio
//! above [`PEAKED`] and then sees it below [`ARRIVED`] is within `r ≈ 0.33` m of the source.
//!
//! Collision prediction ([`Watch`]): every robot beacons on the robot-to-robot channel
//! ([`crate::crew`]); a receiver measures its range at each reception. When two receptions
//! from the same teammate show it closing in and the range extrapolated over [`HORIZON`] falls
//! below the clearance (two radii and a margin), a collision is predicted.

pub mod follow;
pub mod onboard;
pub mod snet;
pub mod watch;

pub use watch::{HORIZON, PlaceWatch, Watch};

use crate::registry::{ParamDecl, ParamDefault};

/// `|∇T|/T` above which the robot is near the source's peak region (`r` within 0.63–1.6 m).
pub const PEAKED: f64 = 0.45;
/// `|∇T|/T` below which, after [`PEAKED`], the robot has arrived (`r < 0.33` m).
pub const ARRIVED: f64 = 0.3;

/// The `trips` parameter both modes declare.
pub const TRIPS: ParamDecl = ParamDecl::whole(
    "trips",
    "1",
    "round trips (Home → source → Home) to complete",
    ParamDefault::Value(1.0),
    1.0,
    1000.0,
);
