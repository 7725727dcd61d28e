//! Who is on the air when: each agent's transmissions in start order ([`OnAir`]), and the
//! two questions the medium asks of them — did a receiver get a transmission cleanly
//! ([`clean`]), does a sender sense the channel busy ([`busy`]).

use super::graph::Kind;
use super::{Graph, Transmission};

/// Per agent, its transmissions in start order, and the longest airtime so far (a
/// transmission that started more than that before `s` is over by `s`); for one collision
/// domain every transmission, for a disc graph those of each cell's senders, in start order.
#[derive(Default)]
pub(super) struct OnAir {
    by_agent: Vec<Vec<usize>>,
    /// Every transmission in start order (for one collision domain).
    all: Vec<usize>,
    /// Per cell of a [`super::Disc`], its senders' transmissions in start order.
    by_cell: Vec<Vec<usize>>,
    longest: f64,
    /// The agents whose lists are not empty (what [`OnAir::reset`] clears).
    touched: Vec<usize>,
    /// The cells whose lists are not empty…
    touched_cells: Vec<usize>,
    /// …and the same as bits (cell `c` is bit `c % 64` of word `c / 64`): most of the
    /// cells a question looks at are empty, and this small set answers without touching
    /// their lists.
    occupied: Vec<u64>,
}

impl OnAir {
    /// Empty again for `agents` agents on `graph`, keeping the memory: a span at 100 000
    /// s-elements has a few hundred transmissions, and allocating a list per agent every
    /// span was most of its cost.
    pub(super) fn reset(&mut self, agents: usize, graph: &Graph<'_>) {
        for a in self.touched.drain(..) {
            if let Some(l) = self.by_agent.get_mut(a) {
                l.clear();
            }
        }
        for c in self.touched_cells.drain(..) {
            if let Some(l) = self.by_cell.get_mut(c) {
                l.clear();
            }
            if let Some(w) = self.occupied.get_mut(c / 64) {
                *w = 0;
            }
        }
        if self.by_agent.len() < agents {
            self.by_agent.resize_with(agents, Vec::new);
        }
        if let Kind::Disc(d) = graph.kind()
            && self.by_cell.len() < d.cells()
        {
            self.by_cell.resize_with(d.cells(), Vec::new);
            self.occupied.resize(d.cells().div_ceil(64), 0);
        }
        self.all.clear();
        self.longest = 0.0;
    }

    /// Records transmission `k` of `txs` (kept in start order per list).
    pub(super) fn add(&mut self, txs: &[Transmission], k: usize, graph: &Graph<'_>) {
        let t = &txs[k];
        self.longest = self.longest.max(t.end - t.start);
        if self.by_agent.len() <= t.sender {
            self.by_agent.resize_with(t.sender + 1, Vec::new);
        }
        if self.by_agent[t.sender].is_empty() {
            self.touched.push(t.sender);
        }
        insert(&mut self.by_agent[t.sender], txs, k);
        match graph.kind() {
            Kind::Everyone => insert(&mut self.all, txs, k),
            Kind::Disc(d) => {
                if let Some(list) = d.cell(t.sender).and_then(|c| {
                    let l = self.by_cell.get_mut(c)?;
                    if l.is_empty() {
                        self.touched_cells.push(c);
                        if let Some(w) = self.occupied.get_mut(c / 64) {
                            *w |= 1 << (c % 64);
                        }
                    }
                    Some(l)
                }) {
                    insert(list, txs, k);
                }
            }
            Kind::Lists { .. } => {}
        }
    }

    /// The transmissions of `list` (in start order) overlapping `[s, e)`, latest start first.
    fn overlapping<'l>(
        &'l self,
        list: &'l [usize],
        txs: &'l [Transmission],
        s: f64,
        e: f64,
    ) -> impl Iterator<Item = (usize, &'l Transmission)> + 'l {
        // The transmissions that start before `e`, latest first, back to the longest airtime
        // before `s`.
        let before = list.partition_point(|&k| txs[k].start < e);
        list[..before]
            .iter()
            .rev()
            .map(move |&k| (k, &txs[k]))
            .take_while(move |(_, t)| t.start + self.longest > s)
            .filter(move |(_, t)| t.end > s)
    }

    /// `list` (in start order) has a transmission `j` overlapping `[s, e)` for which
    /// `keep(j, its transmission)`.
    fn any_in(
        &self,
        list: &[usize],
        txs: &[Transmission],
        s: f64,
        e: f64,
        keep: impl Fn(usize, &Transmission) -> bool,
    ) -> bool {
        self.overlapping(list, txs, s, e).any(|(k, t)| keep(k, t))
    }

    /// On a disc graph, every transmission overlapping transmission `k` whose sender's cell
    /// is within two columns and rows of `k`'s sender's ([`super::Disc::block`]), `k`
    /// included, into `out` (cleared first): all that can reach a receiver in a cell next to
    /// the sender's ([`Near`]).
    pub(super) fn near(
        &self,
        txs: &[Transmission],
        graph: &Graph<'_>,
        k: usize,
        out: &mut Vec<usize>,
    ) {
        out.clear();
        let Kind::Disc(d) = graph.kind() else {
            return;
        };
        let t = &txs[k];
        for c in d.block(t.sender) {
            let list = self.in_cell(c);
            if !list.is_empty() {
                out.extend(self.overlapping(list, txs, t.start, t.end).map(|(j, _)| j));
            }
        }
    }

    /// Cell `c`'s transmissions in start order (none for a cell beyond the grid).
    fn in_cell(&self, c: usize) -> &[usize] {
        let occupied = self
            .occupied
            .get(c / 64)
            .is_some_and(|w| w & (1 << (c % 64)) != 0);
        match self.by_cell.get(c) {
            Some(l) if occupied => l,
            _ => &[],
        }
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
            .is_some_and(|list| self.any_in(list, txs, s, e, |k, _| k != except))
    }

    /// The end of `a`'s transmissions (0 without one).
    pub(super) fn busy_until(&self, txs: &[Transmission], a: usize) -> f64 {
        self.by_agent
            .get(a)
            .map_or(0.0, |l| l.iter().map(|&k| txs[k].end).fold(0.0, f64::max))
    }
}

/// Inserts `k` into `list`, kept in start order (equal starts in the order added).
fn insert(list: &mut Vec<usize>, txs: &[Transmission], k: usize) {
    let start = txs[k].start;
    let at = list.partition_point(|&j| txs[j].start <= start);
    list.insert(at, k);
}

/// The transmissions that can reach the receivers of one transmission `k` next to its
/// sender ([`OnAir::near`]): made once per transmission, so that each of its receivers looks
/// at these few instead of the nine cells around it.
pub(super) struct Near<'a> {
    pub(super) k: usize,
    pub(super) list: &'a [usize],
}

/// Whether `r` receives transmission `k` cleanly: `r` sends nothing during it and no other
/// transmission that reaches `r` overlaps it. Complete once every transmission starting
/// before `k`'s end is in `txs`. With `near` for `k` on a disc graph, a receiver in a cell
/// next to the sender's is judged from it (the same rule: `r`'s own transmissions and those
/// of the agents within range of `r`, all of them in the block).
pub(super) fn clean(
    txs: &[Transmission],
    air: &OnAir,
    graph: &Graph<'_>,
    r: usize,
    k: usize,
    near: Option<&Near<'_>>,
) -> bool {
    let t = &txs[k];
    if let (Kind::Disc(d), Some(n)) = (graph.kind(), near)
        && n.k == k
        && d.next_to(r, t.sender)
    {
        return !n.list.iter().any(|&j| {
            let sender = txs[j].sender;
            sender == r || (j != k && d.reaches(sender, r))
        });
    }
    let (s, e) = (t.start, t.end);
    if air.overlaps(txs, r, s, e, usize::MAX) {
        return false;
    }
    match graph.kind() {
        Kind::Everyone => !air.any_in(&air.all, txs, s, e, |j, _| j != k),
        Kind::Lists { .. } => graph
            .reaching(r)
            .iter()
            .all(|&b| !air.overlaps(txs, b as usize, s, e, k)),
        Kind::Disc(d) => d.around(r).all(|c| {
            !air.any_in(air.in_cell(c), txs, s, e, |j, tj| {
                j != k && d.reaches(tj.sender, r)
            })
        }),
    }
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
    if air.overlaps(txs, a, s, e, usize::MAX) {
        return true;
    }
    let (s, e) = (s - sense_delay, e - sense_delay);
    match graph.kind() {
        Kind::Everyone => air.any_in(&air.all, txs, s, e, |_, _| true),
        Kind::Lists { .. } => graph
            .reaching(a)
            .iter()
            .any(|&b| air.overlaps(txs, b as usize, s, e, usize::MAX)),
        Kind::Disc(d) => d
            .around(a)
            .any(|c| air.any_in(air.in_cell(c), txs, s, e, |_, tj| d.reaches(tj.sender, a))),
    }
}
