//! Clique election and clique frames (rules in the module docs of [`super`]).

use super::graph::CliqueGraph;
use super::range_table::RangeTable;
use crate::frames::{LocalFrame, multilaterate};
use crate::ids::SElementId;
use crate::math::Point;
use std::collections::BTreeMap;

/// The local frame of one s-clique: p₁ is the origin, p₂ the axis s-element, p₃ the third.
#[derive(Clone, Debug, PartialEq)]
pub struct CliqueFrame {
    /// p₂: the x-axis points from the origin to it.
    pub axis: SElementId,
    /// p₃: fixes the sign of y (see [`crate::frames::Handedness`]).
    pub third: SElementId,
    /// The frame built from the three distances, eq. (3.10)–(3.11).
    pub local: LocalFrame,
    /// Coordinates of every located member in this local frame (m), origin and p₂, p₃ included.
    pub coordinates: BTreeMap<SElementId, Point>,
}

impl CliqueFrame {
    /// Mirrors the frame (`y → −y` for every coordinate, the other root of eq. 3.11).
    pub(crate) fn flip(&mut self) {
        self.local = self.local.flipped();
        for p in self.coordinates.values_mut() {
            p.y = -p.y;
        }
    }
}

/// Which rule of the election (module docs of [`super`]) made an origin.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Election {
    /// Rule 1: no smaller-ID origin in range.
    LowestId,
    /// Rule 2: located in no frame, but able to build one.
    Uncovered,
}

/// One s-clique.
#[derive(Clone, Debug, PartialEq)]
pub struct SClique {
    /// The s-element that asserted it is the origin (§2.2 command X1000011).
    pub origin: SElementId,
    /// The rule that elected it.
    pub election: Election,
    /// The origin and every s-element in its range, ascending.
    pub members: Vec<SElementId>,
    /// The clique's local frame, or `None` when no range triangle contains the origin.
    pub frame: Option<CliqueFrame>,
}

impl SClique {
    /// Coordinates of `id` in this clique's local frame, if it is located in it.
    #[must_use]
    pub fn position(&self, id: SElementId) -> Option<Point> {
        self.frame.as_ref()?.coordinates.get(&id).copied()
    }
}

/// The cliques of a range table and the graph that links them.
#[derive(Clone, Debug, PartialEq)]
pub struct CliqueSet {
    cliques: Vec<SClique>,
    graph: CliqueGraph,
}

impl CliqueSet {
    /// The cliques, by ascending origin ID.
    #[must_use]
    pub fn cliques(&self) -> &[SClique] {
        &self.cliques
    }

    /// The clique graph (indices into [`Self::cliques`]).
    #[must_use]
    pub fn graph(&self) -> &CliqueGraph {
        &self.graph
    }

    /// Indices of the cliques that `id` is a member of.
    pub fn cliques_of(&self, id: SElementId) -> impl Iterator<Item = usize> + '_ {
        self.cliques
            .iter()
            .enumerate()
            .filter(move |(_, c)| c.members.binary_search(&id).is_ok())
            .map(|(i, _)| i)
    }

    /// Indices of the cliques whose frame locates `id`.
    pub fn located_in(&self, id: SElementId) -> impl Iterator<Item = usize> + '_ {
        self.cliques
            .iter()
            .enumerate()
            .filter(move |(_, c)| c.position(id).is_some())
            .map(|(i, _)| i)
    }
}

/// Forms the s-cliques of `table` by the election rule of [`super`], builds each clique's
/// frame from measured distances only, and links the cliques.
#[must_use]
pub fn form_cliques(table: &RangeTable) -> CliqueSet {
    let n = table.len();
    let mut is_origin = vec![false; n];
    // Rule 1: lowest ID first (lexicographically first maximal independent set).
    for i in 0..n {
        if !table.neighbour_indices(i).any(|j| j < i && is_origin[j]) {
            is_origin[i] = true;
        }
    }
    let mut cliques: Vec<SClique> = (0..n)
        .filter(|&i| is_origin[i])
        .map(|i| build_clique(table, i, Election::LowestId))
        .collect();
    let mut located = vec![false; n];
    let index_of = |id: SElementId| table.ids().binary_search(&id).ok();
    for c in &cliques {
        if let Some(f) = &c.frame {
            for id in f.coordinates.keys() {
                if let Some(i) = index_of(*id) {
                    located[i] = true;
                }
            }
        }
    }
    // Rule 2: s-elements located nowhere assert themselves when they can build a frame.
    for i in 0..n {
        if located[i] || is_origin[i] {
            continue;
        }
        let c = build_clique(table, i, Election::Uncovered);
        if let Some(f) = &c.frame {
            for id in f.coordinates.keys() {
                if let Some(k) = index_of(*id) {
                    located[k] = true;
                }
            }
            cliques.push(c);
        }
    }
    cliques.sort_by_key(|c| c.origin);
    let graph = CliqueGraph::build(&mut cliques, table);
    CliqueSet { cliques, graph }
}

/// The frame `origin` builds from `table` by the rule of the module docs (best-shaped
/// triangle, then multilateration of the other members), with `y₃ > 0`: what each origin
/// computes locally from the distances it has heard. `None` when `origin` is not in the table
/// or no range triangle contains it.
#[must_use]
pub fn clique_frame(table: &RangeTable, origin: SElementId) -> Option<CliqueFrame> {
    let o = table.ids().binary_search(&origin).ok()?;
    build_frame(table, o)
}

fn build_clique(table: &RangeTable, origin: usize, election: Election) -> SClique {
    let mut members: Vec<SElementId> = table
        .neighbour_indices(origin)
        .map(|j| table.id(j))
        .collect();
    members.push(table.id(origin));
    members.sort_unstable();
    SClique {
        origin: table.id(origin),
        election,
        members,
        frame: build_frame(table, origin),
    }
}

/// Shape quality of a triangle: `2·area/longest²` (0 for flat, √3/2 for equilateral).
fn quality(f: &LocalFrame, longest: f64) -> f64 {
    let [_, p2, p3] = f.points();
    (p2.x * p3.y).abs() / (longest * longest)
}

fn build_frame(table: &RangeTable, o: usize) -> Option<CliqueFrame> {
    let nbrs: Vec<usize> = table.neighbour_indices(o).collect();
    let mut best: Option<(f64, usize, usize, LocalFrame)> = None;
    for (a, &j) in nbrs.iter().enumerate() {
        let Some(d_oj) = table.distance_idx(o, j) else {
            continue;
        };
        for &k in &nbrs[a + 1..] {
            let (Some(d_ok), Some(d_jk)) = (table.distance_idx(o, k), table.distance_idx(j, k))
            else {
                continue;
            };
            let Ok(f) = LocalFrame::from_distances(d_oj, d_ok, d_jk) else {
                continue;
            };
            let q = quality(&f, d_oj.max(d_ok).max(d_jk));
            if best.as_ref().is_none_or(|b| q > b.0) {
                best = Some((q, j, k, f));
            }
        }
    }
    let (_, j, k, local) = best?;
    let [p1, p2, p3] = local.points();
    let mut coords: BTreeMap<usize, Point> = BTreeMap::from([(o, p1), (j, p2), (k, p3)]);
    loop {
        let mut changed = false;
        for &m in &nbrs {
            if coords.contains_key(&m) {
                continue;
            }
            let (anchors, d): (Vec<Point>, Vec<f64>) = coords
                .iter()
                .filter_map(|(&l, &p)| table.distance_idx(m, l).map(|dl| (p, dl)))
                .unzip();
            if anchors.len() < 3 {
                continue;
            }
            if let Ok(fix) = multilaterate(&anchors, &d) {
                coords.insert(m, fix.position);
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    Some(CliqueFrame {
        axis: table.id(j),
        third: table.id(k),
        local,
        coordinates: coords.into_iter().map(|(i, p)| (table.id(i), p)).collect(),
    })
}
