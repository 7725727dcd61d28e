//! The clique graph: links between cliques that share located s-elements, handedness
//! normalisation, and transform chaining (eq. 3.12–3.23 along a path of cliques).

use super::formation::SClique;
use super::range_table::RangeTable;
use crate::frames::{compose_chain, transform_from_two_points};
use crate::ids::SElementId;
use crate::math::{Point, Pose};
use std::collections::{BTreeMap, VecDeque};

/// A link between cliques `a` and `b` (indices, `a < b`).
#[derive(Clone, Debug, PartialEq)]
pub struct CliqueLink {
    /// First clique.
    pub a: usize,
    /// Second clique.
    pub b: usize,
    /// S-elements located in both frames, ascending.
    pub common: Vec<SElementId>,
    /// Maps coordinates in clique `b`'s frame to clique `a`'s frame.
    pub b_to_a: Pose,
}

/// Cliques linked by shared s-elements.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CliqueGraph {
    links: Vec<CliqueLink>,
    adjacency: Vec<Vec<(usize, usize)>>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Relative {
    Same,
    Mirrored,
    Undetermined,
}

fn mirror(p: Point, mirrored: bool) -> Point {
    if mirrored { Point::new(p.x, -p.y) } else { p }
}

/// Transform B → A under one handedness hypothesis, and its misfit score.
fn hypothesis(
    a: &SClique,
    b: &SClique,
    common: &[SElementId],
    table: &RangeTable,
    mirrored: bool,
) -> Option<(Pose, f64, usize)> {
    let fa = a.frame.as_ref()?;
    let fb = b.frame.as_ref()?;
    let pa = |id: &SElementId| fa.coordinates.get(id).copied();
    let pb = |id: &SElementId| fb.coordinates.get(id).map(|&p| mirror(p, mirrored));
    // The two shared s-elements farthest apart (in A's frame) condition eq. (3.21) best.
    let mut pair = None;
    let mut widest = -1.0;
    for (i, c1) in common.iter().enumerate() {
        for c2 in &common[i + 1..] {
            let s = (pa(c1)? - pa(c2)?).norm();
            if s > widest {
                widest = s;
                pair = Some((*c1, *c2));
            }
        }
    }
    let (c1, c2) = pair?;
    let t = transform_from_two_points([pa(&c1)?, pa(&c2)?], [pb(&c1)?, pb(&c2)?]).ok()?;
    let mut score = 0.0;
    let mut informative = common.len().saturating_sub(2);
    for c in common {
        score += (t * pb(c)? - pa(c)?).norm_squared();
    }
    for (m, &qm) in &fb.coordinates {
        if common.binary_search(m).is_ok() {
            continue;
        }
        let qm = t * mirror(qm, mirrored);
        for (n, &qn) in &fa.coordinates {
            if common.binary_search(n).is_ok() {
                continue;
            }
            if let Some(d) = table.distance(*m, *n) {
                let r = (qm - qn).norm() - d;
                score += r * r;
                informative += 1;
            }
        }
    }
    Some((t, score, informative))
}

fn relative(a: &SClique, b: &SClique, common: &[SElementId], table: &RangeTable) -> Relative {
    let (Some(same), Some(mirrored)) = (
        hypothesis(a, b, common, table, false),
        hypothesis(a, b, common, table, true),
    ) else {
        return Relative::Undetermined;
    };
    if same.2 == 0 || same.1 == mirrored.1 {
        Relative::Undetermined
    } else if same.1 < mirrored.1 {
        Relative::Same
    } else {
        Relative::Mirrored
    }
}

impl CliqueGraph {
    /// Finds the candidate links, flips frames so that each connected component shares one
    /// handedness, and keeps the links whose handedness agrees.
    pub(crate) fn build(cliques: &mut [SClique], table: &RangeTable) -> Self {
        let m = cliques.len();
        let mut locating: BTreeMap<SElementId, Vec<usize>> = BTreeMap::new();
        for (i, c) in cliques.iter().enumerate() {
            if let Some(f) = &c.frame {
                for id in f.coordinates.keys() {
                    locating.entry(*id).or_default().push(i);
                }
            }
        }
        let mut shared: BTreeMap<(usize, usize), Vec<SElementId>> = BTreeMap::new();
        for (id, list) in &locating {
            for (x, &a) in list.iter().enumerate() {
                for &b in &list[x + 1..] {
                    shared.entry((a, b)).or_default().push(*id);
                }
            }
        }
        shared.retain(|_, common| common.len() >= 2);
        let mut candidates: Vec<Vec<usize>> = vec![Vec::new(); m];
        for &(a, b) in shared.keys() {
            candidates[a].push(b);
            candidates[b].push(a);
        }
        // Handedness normalisation, breadth first from the lowest unfixed clique.
        let mut fixed = vec![false; m];
        for root in 0..m {
            if fixed[root] || cliques[root].frame.is_none() {
                continue;
            }
            fixed[root] = true;
            let mut queue = VecDeque::from([root]);
            while let Some(a) = queue.pop_front() {
                for &b in &candidates[a] {
                    if fixed[b] {
                        continue;
                    }
                    let key = (a.min(b), a.max(b));
                    let Some(common) = shared.get(&key) else {
                        continue;
                    };
                    match relative(&cliques[a], &cliques[b], common, table) {
                        Relative::Undetermined => continue,
                        Relative::Same => {}
                        Relative::Mirrored => {
                            if let Some(f) = cliques[b].frame.as_mut() {
                                f.flip();
                            }
                        }
                    }
                    fixed[b] = true;
                    queue.push_back(b);
                }
            }
        }
        let mut graph = Self {
            links: Vec::new(),
            adjacency: vec![Vec::new(); m],
        };
        for ((a, b), common) in shared {
            if relative(&cliques[a], &cliques[b], &common, table) != Relative::Same {
                continue;
            }
            if let Some((t, _, _)) = hypothesis(&cliques[a], &cliques[b], &common, table, false) {
                let k = graph.links.len();
                graph.adjacency[a].push((b, k));
                graph.adjacency[b].push((a, k));
                graph.links.push(CliqueLink {
                    a,
                    b,
                    common,
                    b_to_a: t,
                });
            }
        }
        for adj in &mut graph.adjacency {
            adj.sort_unstable();
        }
        graph
    }

    /// The links, ordered by `(a, b)`.
    #[must_use]
    pub fn links(&self) -> &[CliqueLink] {
        &self.links
    }

    /// Cliques linked to clique `i`, ascending.
    pub fn neighbours(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        self.adjacency.get(i).into_iter().flatten().map(|&(j, _)| j)
    }

    /// A shortest path of linked cliques from `from` to `to` (both included; breadth first,
    /// neighbours in ascending order, so the path is deterministic).
    #[must_use]
    pub fn path(&self, from: usize, to: usize) -> Option<Vec<usize>> {
        let m = self.adjacency.len();
        if from >= m || to >= m {
            return None;
        }
        let mut parent = vec![usize::MAX; m];
        parent[from] = from;
        let mut queue = VecDeque::from([from]);
        while let Some(a) = queue.pop_front() {
            if a == to {
                break;
            }
            for &(b, _) in &self.adjacency[a] {
                if parent[b] == usize::MAX {
                    parent[b] = a;
                    queue.push_back(b);
                }
            }
        }
        if parent[to] == usize::MAX {
            return None;
        }
        let mut path = vec![to];
        let mut c = to;
        while c != from {
            c = parent[c];
            path.push(c);
        }
        path.reverse();
        Some(path)
    }

    /// The transform from clique `from`'s frame into clique `into`'s frame, chained along
    /// [`Self::path`] (`None` when they are not connected).
    #[must_use]
    pub fn transform(&self, from: usize, into: usize) -> Option<Pose> {
        let path = self.path(into, from)?;
        let mut steps = Vec::with_capacity(path.len().saturating_sub(1));
        for w in path.windows(2) {
            let (x, y) = (w[0], w[1]);
            let &(_, k) = self.adjacency[x].iter().find(|&&(j, _)| j == y)?;
            let link = &self.links[k];
            // Step maps y's frame into x's frame.
            steps.push(if link.a == x {
                link.b_to_a
            } else {
                link.b_to_a.inverse()
            });
        }
        Some(compose_chain(&steps))
    }
}
