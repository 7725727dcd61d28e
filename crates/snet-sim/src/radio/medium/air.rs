//! Who is on the air when: each agent's transmissions in start order ([`OnAir`]), and the
//! two questions the medium asks of them — did a receiver get a transmission cleanly
//! ([`clean`]), does a sender sense the channel busy ([`busy`]).

use super::{Graph, Transmission};

/// Per agent, its transmissions in start order, and the longest airtime so far (a
/// transmission that started more than that before `s` is over by `s`).
#[derive(Default)]
pub(super) struct OnAir {
    by_agent: Vec<Vec<usize>>,
    /// Every transmission in start order (for one collision domain).
    all: Vec<usize>,
    longest: f64,
    /// The agents whose lists are not empty (what [`OnAir::reset`] clears).
    touched: Vec<usize>,
}

impl OnAir {
    pub(super) fn new(agents: usize) -> Self {
        Self {
            by_agent: vec![Vec::new(); agents],
            all: Vec::new(),
            longest: 0.0,
            touched: Vec::new(),
        }
    }

    /// Empty again for `agents` agents, keeping the memory: a span at 100 000 s-elements
    /// has a few hundred transmissions, and allocating a list per agent every span was
    /// most of its cost.
    pub(super) fn reset(&mut self, agents: usize) {
        for a in self.touched.drain(..) {
            if let Some(l) = self.by_agent.get_mut(a) {
                l.clear();
            }
        }
        if self.by_agent.len() < agents {
            self.by_agent.resize_with(agents, Vec::new);
        }
        self.all.clear();
        self.longest = 0.0;
    }

    /// Records transmission `k` of `txs` (kept in start order per agent).
    pub(super) fn add(&mut self, txs: &[Transmission], k: usize) {
        let t = &txs[k];
        self.longest = self.longest.max(t.end - t.start);
        if self.by_agent[t.sender].is_empty() {
            self.touched.push(t.sender);
        }
        for list in [&mut self.by_agent[t.sender], &mut self.all] {
            let at = list.partition_point(|&j| txs[j].start <= t.start);
            list.insert(at, k);
        }
    }

    /// `list` (in start order) has a transmission other than `except` overlapping `[s, e)`.
    fn any_in(&self, list: &[usize], txs: &[Transmission], s: f64, e: f64, except: usize) -> bool {
        // The transmissions that start before `e`, latest first, back to the longest airtime
        // before `s`.
        let before = list.partition_point(|&k| txs[k].start < e);
        list[..before]
            .iter()
            .rev()
            .map(|&k| (k, &txs[k]))
            .take_while(|(_, t)| t.start + self.longest > s)
            .any(|(k, t)| k != except && t.end > s)
    }

    /// Agent `a` has a transmission (other than `except`) overlapping `[s, e)`.
    pub(super) fn overlaps(
        &self,
        txs: &[Transmission],
        a: usize,
        s: f64,
        e: f64,
        except: usize,
    ) -> bool {
        self.by_agent
            .get(a)
            .is_some_and(|list| self.any_in(list, txs, s, e, except))
    }

    /// The end of `a`'s transmissions (0 without one).
    pub(super) fn busy_until(&self, txs: &[Transmission], a: usize) -> f64 {
        self.by_agent
            .get(a)
            .map_or(0.0, |l| l.iter().map(|&k| txs[k].end).fold(0.0, f64::max))
    }
}

/// Whether `r` receives transmission `k` cleanly: `r` sends nothing during it and no other
/// transmission that reaches `r` overlaps it. Complete once every transmission starting
/// before `k`'s end is in `txs`.
pub(super) fn clean(
    txs: &[Transmission],
    air: &OnAir,
    graph: &Graph<'_>,
    r: usize,
    k: usize,
) -> bool {
    let t = &txs[k];
    if air.overlaps(txs, r, t.start, t.end, usize::MAX) {
        return false;
    }
    if graph.is_everyone() {
        return !air.any_in(&air.all, txs, t.start, t.end, k);
    }
    graph
        .reaching(r)
        .iter()
        .all(|&b| !air.overlaps(txs, b as usize, t.start, t.end, k))
}

/// Whether `a` senses the channel busy at some time in `[s, e]`: a transmission that reaches
/// it is on the air there (heard `sense_delay` after it starts), or `a` itself is sending.
pub(super) fn busy(
    txs: &[Transmission],
    air: &OnAir,
    graph: &Graph<'_>,
    a: usize,
    (s, e): (f64, f64),
    sense_delay: f64,
) -> bool {
    if graph.is_everyone() {
        return air.overlaps(txs, a, s, e, usize::MAX)
            || air.any_in(&air.all, txs, s - sense_delay, e - sense_delay, usize::MAX);
    }
    air.overlaps(txs, a, s, e, usize::MAX)
        || graph.reaching(a).iter().any(|&b| {
            air.overlaps(
                txs,
                b as usize,
                s - sense_delay,
                e - sense_delay,
                usize::MAX,
            )
        })
}
