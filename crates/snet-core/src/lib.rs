//! Pure algorithms of Smart Sensor Networks (S-Nets), after Yu Chen's thesis
//! *S-Nets: Smart Sensor Networks* (University of Utah, 2000).
//!
//! This crate implements the thesis's computations as plain functions and values, with no IO,
//! no clocks, no threads and no global or OS randomness: where an algorithm needs randomness,
//! the caller passes an `&mut impl rand::Rng`.
//!
//! | module | thesis | what |
//! |---|---|---|
//! | [`field`] | §2.1, eq. (2.1) | the temperature source field `T = C/√(r²+1)` and its exact gradient |
//! | [`gradient`] | §2.2 `X1000100`, §4.1 | the gradient an origin fits to its members' readings for a robot |
//! | [`frames`] | §3.1, eq. (3.1)–(3.23) | global and local frames by trilateration, frame transforms, least-squares multilateration |
//! | [`clique`] | §2.2, §3.1, §4.1 | s-clique formation from measured ranges, the clique graph and transform chaining |
//! | [`protocol`] | §2.2 | the message layout and its byte codec with a CRC-8 parity trailer |
//! | [`stats`] | §5.1 | mean, sample variance and Student-t confidence intervals |
//! | [`cost`] | §5.3 | the system cost model `C = N_r·C_r + N_s·C_s + a_t·tᵏ + a_d·dᵏ` |
//! | [`levels`] | §3.3, figs 3.10–3.12 | contours of a sampled field by marching squares, the colour ramp of scalar layers |
//! | [`flood`] | §5.3 | Home (the coldest s-clique's origin) and the hottest s-element by flooding extremes |
//! | [`cells`] | §2.2 (broadcast range) | a grid of range-sized cells: every point within a range of a query in time proportional to the answer |
//!
//! Points are [`math::Point`] (`nalgebra::Point2<f64>`) in metres; every function says in which
//! frame its points are expressed (world, or the local frame of an s-clique).
//!
//! # Example
//!
//! Build a local frame from three measured distances (eq. 3.10–3.11) and locate a fourth
//! s-element in it from its distances to the first three (eq. 3.4–3.9):
//!
//! ```
//! use snet_core::frames::LocalFrame;
//!
//! // A 3-4-5 right triangle: p1 at the origin, p2 on the x-axis, p3 above p1.
//! let frame = LocalFrame::from_distances(4.0, 3.0, 5.0)?;
//! let [_, p2, p3] = frame.points();
//! assert!((p2.x - 4.0).abs() < 1e-12 && (p3.y - 3.0).abs() < 1e-12);
//! // The point (4, 3) of the local frame is at distances 5, 3 and 4 from p1, p2 and p3.
//! let p = frame.locate([5.0, 3.0, 4.0])?;
//! assert!((p.x - 4.0).abs() < 1e-9 && (p.y - 3.0).abs() < 1e-9);
//! # Ok::<(), snet_core::frames::GeometryError>(())
//! ```
#![warn(missing_docs)]

pub mod cells;
pub mod clique;
pub mod cost;
pub mod eikonal;
pub mod field;
pub mod flood;
pub mod frames;
pub mod gradient;
pub mod ids;
pub mod levels;
pub mod math;
pub mod protocol;
pub mod rd;
pub mod stats;
