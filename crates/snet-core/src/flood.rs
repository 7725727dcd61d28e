//! Finding Home and the hottest s-element by flooding extremes (§5.3: "*Home* is chosen as
//! the origin of the s-clique that sensed the lowest temperature"; the stripes run from it to
//! "the maximum temperature s-element").
//!
//! [`ExtremesNode`] is one s-element's program: it holds the coldest origin and the hottest
//! s-element it knows, each as `(reading, ID)`; an origin starts knowing itself as coldest,
//! every s-element knows itself as hottest. On hearing a neighbour's pair it keeps the smaller
//! coldest and the larger hottest (ties: the smaller ID) and reports whether anything changed,
//! so the caller sends its pair again. On a connected graph every node ends with the global
//! extremes after at most diameter rounds; [`run_rounds`] is the synchronous reference driver.
//! Readings are compared as the wire's fixed point ([`Reading`]), so the nodes and the
//! messages agree exactly.

use crate::ids::SElementId;
use crate::protocol::Reading;

/// A `(reading, ID)` extreme.
pub type Extreme = (Reading, SElementId);

/// One s-element's flood state.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ExtremesNode {
    /// The coldest origin heard of (`None` until one is).
    pub coldest: Option<Extreme>,
    /// The hottest s-element heard of (itself at first).
    pub hottest: Extreme,
}

/// `a` colder than `b`: the smaller reading, ties to the smaller ID.
fn colder(a: Extreme, b: Extreme) -> bool {
    (a.0, a.1) < (b.0, b.1)
}

/// `a` hotter than `b`: the larger reading, ties to the smaller ID.
fn hotter(a: Extreme, b: Extreme) -> bool {
    a.0 > b.0 || (a.0 == b.0 && a.1 < b.1)
}

impl ExtremesNode {
    /// The program of s-element `id` reading `reading`, an origin or not.
    #[must_use]
    pub fn new(id: SElementId, reading: Reading, origin: bool) -> Self {
        Self {
            coldest: origin.then_some((reading, id)),
            hottest: (reading, id),
        }
    }

    /// Merges a neighbour's pair; `true` when this node's pair changed.
    pub fn on_message(&mut self, coldest: Option<Extreme>, hottest: Extreme) -> bool {
        let mut changed = false;
        if let Some(c) = coldest
            && self.coldest.is_none_or(|mine| colder(c, mine))
        {
            self.coldest = Some(c);
            changed = true;
        }
        if hotter(hottest, self.hottest) {
            self.hottest = hottest;
            changed = true;
        }
        changed
    }
}

/// The synchronous reference: every node that changed in the last round (all in the first)
/// sends its pair to its `neighbours` (indices), until a round changes nothing or `max_rounds`
/// pass. Returns the rounds run.
pub fn run_rounds(
    nodes: &mut [ExtremesNode],
    neighbours: &[Vec<usize>],
    max_rounds: usize,
) -> usize {
    let mut changed = vec![true; nodes.len()];
    for round in 0..max_rounds {
        if !changed.iter().any(|&c| c) {
            return round;
        }
        let sent: Vec<Option<ExtremesNode>> = nodes
            .iter()
            .zip(&changed)
            .map(|(n, &c)| c.then_some(*n))
            .collect();
        changed.iter_mut().for_each(|c| *c = false);
        for (i, list) in neighbours.iter().enumerate() {
            for &j in list {
                if let (Some(Some(m)), Some(node)) = (sent.get(j), nodes.get_mut(i))
                    && node.on_message(m.coldest, m.hottest)
                {
                    changed[i] = true;
                }
            }
        }
    }
    max_rounds
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a path of 40 s-elements (every 3rd an origin), every node ends with the global
    /// coldest origin and hottest s-element, after at most the diameter (39) + 1 rounds; on
    /// two disconnected halves each half finds its own.
    #[test]
    fn every_node_learns_the_global_extremes() {
        let n = 40;
        let reading = |i: usize| Reading(((i * 37) % 101) as i16 - 50);
        let make = || -> Vec<ExtremesNode> {
            (0..n)
                .map(|i| ExtremesNode::new(SElementId(i as u32), reading(i), i % 3 == 0))
                .collect()
        };
        let path: Vec<Vec<usize>> = (0..n)
            .map(|i| {
                let mut v = Vec::new();
                if i > 0 {
                    v.push(i - 1);
                }
                if i + 1 < n {
                    v.push(i + 1);
                }
                v
            })
            .collect();
        let mut nodes = make();
        let rounds = run_rounds(&mut nodes, &path, 1000);
        assert!(rounds <= n + 1, "{rounds}");
        let coldest = (0..n)
            .filter(|i| i % 3 == 0)
            .map(|i| (reading(i), SElementId(i as u32)))
            .min()
            .expect("origins");
        let hottest = (0..n)
            .map(|i| (reading(i), SElementId(i as u32)))
            .fold(None, |best: Option<Extreme>, e| match best {
                Some(b) if !hotter(e, b) => Some(b),
                _ => Some(e),
            })
            .expect("nodes");
        for node in &nodes {
            assert_eq!((node.coldest, node.hottest), (Some(coldest), hottest));
        }
        // Cut the path in the middle: each half keeps its own extremes.
        let mut cut = path.clone();
        cut[19].retain(|&j| j != 20);
        cut[20].retain(|&j| j != 19);
        let mut halves = make();
        run_rounds(&mut halves, &cut, 1000);
        let low_half_max = (0..20).map(reading).max().expect("nodes");
        assert!(halves[..20].iter().all(|m| m.hottest.0 == low_half_max));
        let high_half_max = (20..n).map(reading).max().expect("nodes");
        assert!(halves[20..].iter().all(|m| m.hottest.0 == high_half_max));
    }

    #[test]
    fn ties_go_to_the_smaller_id() {
        let mut a = ExtremesNode::new(SElementId(5), Reading(3), true);
        assert!(!a.on_message(
            Some((Reading(3), SElementId(9))),
            (Reading(3), SElementId(9))
        ));
        assert!(a.on_message(
            Some((Reading(3), SElementId(2))),
            (Reading(3), SElementId(2))
        ));
        assert_eq!(a.coldest, Some((Reading(3), SElementId(2))));
        assert_eq!(a.hottest, (Reading(3), SElementId(2)));
    }
}
