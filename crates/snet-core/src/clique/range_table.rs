//! Measured pairwise distances between s-elements within broadcast range.

use crate::cells::CellGrid;
use crate::ids::SElementId;
use crate::math::Point;
use rand::Rng;
use std::collections::BTreeMap;
use thiserror::Error;

/// Invalid clique input.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum CliqueError {
    /// An ID occurs twice in the list of s-elements.
    #[error("s-element {0} is listed twice")]
    DuplicateId(SElementId),
    /// A distance names an s-element that is not in the table.
    #[error("s-element {0} is not in the table")]
    UnknownId(SElementId),
    /// A distance from an s-element to itself.
    #[error("range from s-element {0} to itself")]
    SelfRange(SElementId),
    /// A distance that is not finite and > 0.
    #[error("distance {a}–{b} = {value} must be finite and > 0")]
    BadDistance {
        /// One end.
        a: SElementId,
        /// The other end.
        b: SElementId,
        /// The value given, m.
        value: f64,
    },
    /// A range or noise parameter that is not finite and > 0 (≥ 0 for noise).
    #[error("{what} = {value} is invalid")]
    BadParameter {
        /// Which parameter.
        what: &'static str,
        /// Its value.
        value: f64,
    },
}

/// S-element IDs and the measured distance (m) of each pair within broadcast range.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RangeTable {
    ids: Vec<SElementId>,
    index: BTreeMap<SElementId, usize>,
    /// Per s-element (by index): neighbour index → (sum of measurements, count).
    adjacency: Vec<BTreeMap<usize, (f64, u32)>>,
}

impl RangeTable {
    /// A table of the given s-elements with no distances yet.
    pub fn new(ids: impl IntoIterator<Item = SElementId>) -> Result<Self, CliqueError> {
        let mut ids: Vec<SElementId> = ids.into_iter().collect();
        ids.sort_unstable();
        if let Some(w) = ids.windows(2).find(|w| w[0] == w[1]) {
            return Err(CliqueError::DuplicateId(w[0]));
        }
        let index = ids.iter().enumerate().map(|(i, &id)| (id, i)).collect();
        let adjacency = vec![BTreeMap::new(); ids.len()];
        Ok(Self {
            ids,
            index,
            adjacency,
        })
    }

    /// Records a measured distance (m, > 0) between `a` and `b`; repeated measurements of a
    /// pair (from either end) are averaged.
    pub fn insert(
        &mut self,
        a: SElementId,
        b: SElementId,
        distance: f64,
    ) -> Result<(), CliqueError> {
        let ia = *self.index.get(&a).ok_or(CliqueError::UnknownId(a))?;
        let ib = *self.index.get(&b).ok_or(CliqueError::UnknownId(b))?;
        if ia == ib {
            return Err(CliqueError::SelfRange(a));
        }
        if !(distance.is_finite() && distance > 0.0) {
            return Err(CliqueError::BadDistance {
                a,
                b,
                value: distance,
            });
        }
        for (x, y) in [(ia, ib), (ib, ia)] {
            let e = self.adjacency[x].entry(y).or_insert((0.0, 0));
            e.0 += distance;
            e.1 += 1;
        }
        Ok(())
    }

    /// Reference measurement model for tests and benches: every pair of `positions` (world
    /// frame, m) closer than `range` (m) is measured with additive Gaussian noise of standard
    /// deviation `sigma` (m; 0 for exact distances). Measured values are clamped to ≥ 1 mm.
    /// The pairs are visited (and the noise drawn) in the order of the all-pairs loop —
    /// `i` ascending, then `j > i` ascending — but found through a grid of range-sized cells,
    /// so a layout of `n` s-elements costs O(n) rather than O(n²) (1 000 000 s-elements:
    /// 5·10¹¹ pair tests before; a test checks the result equals the all-pairs loop's).
    pub fn measure(
        positions: &[(SElementId, Point)],
        range: f64,
        sigma: f64,
        rng: &mut impl Rng,
    ) -> Result<Self, CliqueError> {
        if !(range.is_finite() && range > 0.0) {
            return Err(CliqueError::BadParameter {
                what: "range",
                value: range,
            });
        }
        if !(sigma.is_finite() && sigma >= 0.0) {
            return Err(CliqueError::BadParameter {
                what: "sigma",
                value: sigma,
            });
        }
        let mut t = Self::new(positions.iter().map(|p| p.0))?;
        for_pairs_within(positions, range, |i, j, d| {
            let noisy = if sigma > 0.0 {
                d + sigma * standard_normal(rng)
            } else {
                d
            };
            t.insert(positions[i].0, positions[j].0, noisy.max(1e-3))
        })?;
        Ok(t)
    }

    /// The s-elements, in ascending ID order.
    #[must_use]
    pub fn ids(&self) -> &[SElementId] {
        &self.ids
    }

    /// Number of s-elements.
    #[must_use]
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// Whether the table has no s-element.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }

    /// The measured distance between `a` and `b` (m), if they are in range of each other.
    #[must_use]
    pub fn distance(&self, a: SElementId, b: SElementId) -> Option<f64> {
        let ia = *self.index.get(&a)?;
        let ib = *self.index.get(&b)?;
        self.distance_idx(ia, ib)
    }

    pub(crate) fn distance_idx(&self, ia: usize, ib: usize) -> Option<f64> {
        self.adjacency
            .get(ia)?
            .get(&ib)
            .map(|&(sum, n)| sum / f64::from(n))
    }

    /// The s-elements in range of `a`, ascending, with their distances (m).
    pub fn neighbours(&self, a: SElementId) -> impl Iterator<Item = (SElementId, f64)> + '_ {
        let list = self.index.get(&a).map(|&i| &self.adjacency[i]);
        list.into_iter()
            .flat_map(|m| m.iter())
            .map(|(&j, &(sum, n))| (self.ids[j], sum / f64::from(n)))
    }

    pub(crate) fn neighbour_indices(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        self.adjacency[i].keys().copied()
    }

    pub(crate) fn id(&self, i: usize) -> SElementId {
        self.ids[i]
    }

    /// Whether the range graph is connected (an empty table counts as connected).
    #[must_use]
    pub fn is_connected(&self) -> bool {
        if self.ids.is_empty() {
            return true;
        }
        let mut seen = vec![false; self.ids.len()];
        let mut stack = vec![0];
        seen[0] = true;
        while let Some(i) = stack.pop() {
            for j in self.neighbour_indices(i) {
                if !seen[j] {
                    seen[j] = true;
                    stack.push(j);
                }
            }
        }
        seen.iter().all(|&s| s)
    }
}

/// `f(i, j, |p_i − p_j|)` for every pair `i < j` of `positions` closer than `range`, in the
/// order of the all-pairs loop (`i` ascending, then `j` ascending), found through a
/// [`CellGrid`]. Stops at the first error of `f`.
fn for_pairs_within(
    positions: &[(SElementId, Point)],
    range: f64,
    mut f: impl FnMut(usize, usize, f64) -> Result<(), CliqueError>,
) -> Result<(), CliqueError> {
    let Some(grid) = CellGrid::new(positions.len(), |i| positions[i].1, range) else {
        // No finite point: no pair is within any range.
        return Ok(());
    };
    let mut near: Vec<(usize, f64)> = Vec::new();
    for (i, (_, pa)) in positions.iter().enumerate() {
        near.clear();
        near.extend(grid.candidates(pa).filter(|&j| j > i).filter_map(|j| {
            let d = (pa - positions[j].1).norm();
            (d < range).then_some((j, d))
        }));
        near.sort_unstable_by_key(|&(j, _)| j);
        for &(j, d) in &near {
            f(i, j, d)?;
        }
    }
    Ok(())
}

/// A standard normal draw by the Box–Muller transform (keeps core free of `rand_distr`).
pub(crate) fn standard_normal(rng: &mut impl Rng) -> f64 {
    use rand::RngExt;
    let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}
