//! S-cliques: groups of s-elements that share a local frame (thesis §2.2, §3.1, §4.1).
//!
//! This is the pure reference rule; the simulator runs the same rule as §2.2 messages (range
//! request, range response, origin assertion) over its radio.
//!
//! # Input
//!
//! A [`RangeTable`]: the s-element IDs and the measured distance of every pair within
//! broadcast range (what the range request/response exchange yields). A pair measured more
//! than once keeps the mean of its measurements.
//!
//! # The election rule
//!
//! The thesis says origins "assert" themselves but leaves ties and overlaps open. snet uses:
//!
//! 1. **Lowest ID first.** In ascending ID order, an s-element becomes an origin when no
//!    s-element in its range with a smaller ID is already an origin. The origins form the
//!    lexicographically first maximal independent set of the range graph, which each
//!    s-element can decide from its neighbours' assertions alone.
//! 2. **Uncovered s-elements assert too.** An s-element that ends up with coordinates in no
//!    clique frame, but has two neighbours in range of each other (a range triangle), becomes
//!    an origin as well (again in ascending ID order).
//!
//! A clique's **members** are its origin and every s-element in the origin's range; they may
//! belong to several cliques (overlaps are kept, they are what links cliques).
//!
//! # The clique frame
//!
//! The origin is p₁. Among the pairs of members (j, k) in range of each other, the axis
//! s-element p₂ = j and third s-element p₃ = k are the triangle (o, j, k) of best shape
//! (largest `2·area/longest²`, ties to the smaller IDs); eq. (3.10)–(3.11) give their
//! coordinates. Every other member with measured distances to at least three located members
//! (not collinear) is then located by least-squares multilateration, repeatedly, until no
//! member can be added. Members that cannot be located stay members without coordinates.
//!
//! # Guarantees (tested)
//!
//! - Every s-element belongs to at least one clique (rule 1 makes the origins a maximal
//!   independent set, so each s-element is an origin or in range of one); in a connected range
//!   graph with two or more s-elements every clique has at least two members.
//! - Every s-element that is a vertex of a non-degenerate range triangle has coordinates in at
//!   least one clique frame (rule 2).
//! - With exact distances, located coordinates reproduce every true pairwise distance.
//!
//! # The clique graph
//!
//! Two cliques are linked when they share at least two located s-elements; the link carries
//! the transform of eq. (3.12)–(3.23), computed from the two shared s-elements farthest apart.
//! Each clique picks `y₃ > 0`, so neighbouring frames may be mirror images: the relative
//! handedness of two linked cliques is decided from their other shared s-elements and from
//! measured distances between their members, and frames are flipped ([`Handedness`]) so that
//! all cliques of a connected component share one handedness. A link whose handedness cannot
//! be decided (exactly two shared s-elements and no measured distance across) is dropped.
//!
//! [`Handedness`]: crate::frames::Handedness

mod few_set;
mod formation;
mod graph;
mod heard;
pub mod program;
mod range_table;

pub use formation::{CliqueFrame, CliqueSet, Election, SClique, clique_frame, form_cliques};
pub use graph::{CliqueGraph, CliqueLink};
pub use range_table::{CliqueError, RangeTable};

#[cfg(test)]
mod tests;
