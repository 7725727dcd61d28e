//! Who hears whom: the agents within range of a sender, found through a grid of range-sized
//! cells, and kept as lists while the agents stay where they are (s-elements do not move: a
//! formation period then looks its senders' receivers up instead of searching for them).
//! When only the first few agents move (the robots of the service channel, listed before
//! its s-elements), the rest keep their lists among themselves and the movers are found
//! through a grid of their own, made each period.

use super::medium::Disc;
use snet_core::cells::CellGrid;
use snet_core::ids::AgentId;
use snet_core::math::Point;

/// The agent list of the last period and the range it was used for, to tell whether this
/// period's is the same.
#[derive(Default)]
struct Seen {
    last: Vec<(AgentId, Point)>,
    range: f64,
    /// `last` is the radio's fixed agent list (`Radio::fix_agents`): a period handed that
    /// list again has the same positions without comparing them.
    last_fixed: bool,
}

impl Seen {
    /// The agents and range are those of the last period, bit for bit (`fixed`: `positions`
    /// is the radio's fixed list, which holds still).
    fn same(&mut self, positions: &[(AgentId, Point)], range: f64, fixed: bool) -> bool {
        if self.range.to_bits() != range.to_bits() {
            return false;
        }
        if fixed && self.last_fixed {
            return true;
        }
        let same = self.last.len() == positions.len()
            && self.last.iter().zip(positions).all(|(a, b)| {
                a.0 == b.0
                    && a.1.x.to_bits() == b.1.x.to_bits()
                    && a.1.y.to_bits() == b.1.y.to_bits()
            });
        // The same content as the fixed list: later periods handed it need not compare.
        self.last_fixed = same && fixed;
        same
    }

    /// This period's agents.
    fn record(&mut self, positions: &[(AgentId, Point)], range: f64, fixed: bool) {
        self.last.clear();
        self.last.extend_from_slice(positions);
        self.range = range;
        self.last_fixed = fixed;
    }
}

/// The receivers of each sender, by index into the period's `positions`.
#[derive(Default)]
pub(super) struct Neighbours {
    /// The positions of the last period, and the range they were listed for.
    seen: Seen,
    /// The lists for `seen` once it held for two periods in a row: agent `i`'s receivers
    /// are `items[start[i]..start[i + 1]]`.
    lists: Option<(Vec<usize>, Vec<u32>)>,
    /// With movers in front: the first agent that stayed, the stayers' grid and their lists
    /// among themselves (indices into the whole `positions`), kept while they stay.
    stayers: Option<Stayers>,
}

/// The agents from `first` on, which stayed where they were.
pub(super) struct Stayers {
    first: usize,
    grid: Grid,
    start: Vec<usize>,
    items: Vec<u32>,
}

/// Movers are at most this share of the agents for [`Lookup::Mixed`] (else a grid search).
const MOVERS_SHARE: usize = 8;

/// This period's way of finding receivers.
pub(super) enum Lookup<'a> {
    /// The agents stayed: the kept lists.
    Kept(&'a [usize], &'a [u32]),
    /// They moved: search the grid.
    Search(Grid),
    /// Only agents `..first` moved: the stayers' kept lists and grid, and a grid of the
    /// movers made for this period (a scan of every mover per sender made the service
    /// channel quadratic in the robots: 41.7 % of a 10 000-robot `peers world-snet` step).
    Mixed(&'a Stayers, Grid),
}

impl Neighbours {
    /// The lookup for this period's `positions` and `range`: the kept lists when nothing
    /// moved since the last period (made on the second such period), the mixed lookup while
    /// only the agents in front move (or stand between their moves), else a grid search.
    /// `fixed`: `positions` is the radio's fixed agent list.
    pub(super) fn prepare(
        &mut self,
        positions: &[(AgentId, Point)],
        range: f64,
        fixed: bool,
    ) -> Lookup<'_> {
        if !self.seen.same(positions, range, fixed) {
            // The first agent from which on every agent stayed (the movers come first).
            let last = &self.seen.last;
            let stayed_from =
                if self.seen.range.to_bits() == range.to_bits() && last.len() == positions.len() {
                    let n = positions.len();
                    let moved = |k: usize| {
                        let (a, b) = (&last[k], &positions[k]);
                        a.0 != b.0
                            || a.1.x.to_bits() != b.1.x.to_bits()
                            || a.1.y.to_bits() != b.1.y.to_bits()
                    };
                    (0..n).rev().find(|&k| moved(k)).map_or(0, |k| k + 1)
                } else {
                    positions.len()
                };
            self.seen.record(positions, range, fixed);
            self.lists = None;
            let n = positions.len();
            if stayed_from * MOVERS_SHARE > n || stayed_from == 0 {
                self.stayers = None;
                return Lookup::Search(Grid::new(positions, range));
            }
            // The kept stayers hold while every agent from their first on stayed: movers
            // that stood still this period are scanned with the others (robots that are
            // done stop one by one; rebuilding 100 000 s-elements' lists each time one did
            // took 11 % of a `peers world-snet` step).
            if self.stayers.as_ref().is_none_or(|s| stayed_from > s.first) {
                self.stayers = Some(Stayers::new(positions, stayed_from, range));
            }
            return match &self.stayers {
                Some(s) => Lookup::Mixed(s, Grid::new(&positions[..s.first], range)),
                None => Lookup::Search(Grid::new(positions, range)),
            };
        }
        // Nothing moved since the last period, but the movers in front will again (the
        // service channel's robots between two physics steps): the stayers' lists and a
        // movers' grid, not every agent's lists made for one period and dropped at the next
        // step (21 % of a 10 000-robot `peers world-snet` step).
        if let Some(s) = &self.stayers {
            return Lookup::Mixed(s, Grid::new(&positions[..s.first], range));
        }
        let (start, items) = self
            .lists
            .get_or_insert_with(|| full_lists(positions, range));
        Lookup::Kept(start, items)
    }
}

/// The shared medium's interference graph ([`Disc`]), kept while the agents stay (made again
/// when any moves). Before, it was every agent's list of the agents within interference
/// range, and each reception looked at every one of them.
#[derive(Default)]
pub(super) struct Interference {
    seen: Seen,
    disc: Option<Disc>,
}

impl Interference {
    /// The graph for this period's `positions` and interference `range` (`fixed`: the
    /// radio's fixed agent list).
    pub(super) fn disc(
        &mut self,
        positions: &[(AgentId, Point)],
        range: f64,
        fixed: bool,
    ) -> &Disc {
        if !(self.seen.same(positions, range, fixed) && self.disc.is_some()) {
            self.seen.record(positions, range, fixed);
            self.disc = None;
        }
        self.disc
            .get_or_insert_with(|| Disc::new(positions.iter().map(|a| a.1).collect(), range))
    }
}

/// Every agent's receivers at `positions`, compressed (agent `i`'s are
/// `items[start[i] .. start[i + 1]]`).
fn full_lists(positions: &[(AgentId, Point)], range: f64) -> (Vec<usize>, Vec<u32>) {
    lists_in(&Grid::new(positions, range), positions, range, 0)
}

/// Every agent's receivers through `grid` (of `positions`), indices offset by `first`.
fn lists_in(
    grid: &Grid,
    positions: &[(AgentId, Point)],
    range: f64,
    first: usize,
) -> (Vec<usize>, Vec<u32>) {
    let (mut start, mut items) = (vec![0], Vec::new());
    let mut near = Vec::new();
    for (_, p) in positions {
        grid.within(positions, p, range, &mut near);
        items.extend(near.iter().map(|&k| k + first as u32));
        start.push(items.len());
    }
    (start, items)
}

impl Lookup<'_> {
    /// The agents strictly within `range` of agent `i` at `p` (itself included), ascending.
    pub(super) fn within<'b>(
        &'b self,
        positions: &[(AgentId, Point)],
        i: usize,
        p: &Point,
        range: f64,
        buf: &'b mut Vec<u32>,
    ) -> &'b [u32] {
        match self {
            Lookup::Kept(start, items) => &items[start[i]..start[i + 1]],
            Lookup::Search(grid) => {
                grid.within(positions, p, range, buf);
                buf
            }
            Lookup::Mixed(s, movers) => {
                // Movers first (their indices are the smallest, ascending from their grid),
                // then the stayers.
                movers.within(&positions[..s.first], p, range, buf);
                if i >= s.first {
                    buf.extend_from_slice(&s.items[s.start[i - s.first]..s.start[i - s.first + 1]]);
                } else {
                    let mut near = Vec::new();
                    s.grid.within(&positions[s.first..], p, range, &mut near);
                    buf.extend(near.iter().map(|&k| k + s.first as u32));
                }
                buf
            }
        }
    }
}

impl Stayers {
    /// The stayers `positions[first..]`: their grid and their lists among themselves.
    fn new(positions: &[(AgentId, Point)], first: usize, range: f64) -> Self {
        let rest = &positions[first..];
        let grid = Grid::new(rest, range);
        let (start, items) = lists_in(&grid, rest, range, first);
        Self {
            first,
            grid,
            start,
            items,
        }
    }
}

/// The agents in a [`CellGrid`] (none when no position is finite).
pub(super) struct Grid(Option<CellGrid>);

impl Grid {
    fn new(positions: &[(AgentId, Point)], range: f64) -> Self {
        Self(CellGrid::new(positions.len(), |i| positions[i].1, range))
    }

    /// Indices of the agents strictly within `range` of `p`, ascending, into `out`.
    fn within(&self, positions: &[(AgentId, Point)], p: &Point, range: f64, out: &mut Vec<u32>) {
        out.clear();
        if let Some(g) = &self.0 {
            out.extend(
                g.candidates(p)
                    .filter(|&i| (positions[i].1 - p).norm() < range)
                    .map(|i| i as u32),
            );
            out.sort_unstable();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use snet_core::ids::SElementId;

    /// `n` s-elements uniform on a `side` × `side` square (x then y drawn per agent).
    fn agents(rng: &mut ChaCha8Rng, n: u32, side: f64) -> Vec<(AgentId, Point)> {
        (0..n)
            .map(|i| {
                let p = Point::new(side * rng.random::<f64>(), side * rng.random::<f64>());
                (AgentId::SElement(SElementId(i)), p)
            })
            .collect()
    }

    fn lists(l: &Lookup<'_>, pos: &[(AgentId, Point)]) -> Vec<Vec<u32>> {
        let mut buf = Vec::new();
        (0..pos.len())
            .map(|i| l.within(pos, i, &pos[i].1, 1.0, &mut buf).to_vec())
            .collect()
    }

    #[test]
    fn kept_lists_equal_the_search_and_go_when_an_agent_moves() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let mut pos = agents(&mut rng, 400, 12.0);
        let mut nb = Neighbours::default();
        let first = nb.prepare(&pos, 1.0, false);
        assert!(matches!(first, Lookup::Search(_)));
        let searched = lists(&first, &pos);
        // 400 agents on 144 m² within 1 m: about 1 + π·400/144 ≈ 9.7 each away from the
        // border, ≈ 3 900 in all; half of that says the search found real neighbourhoods.
        assert!(searched.iter().map(Vec::len).sum::<usize>() > 2000);
        for _ in 0..2 {
            let again = nb.prepare(&pos, 1.0, false);
            assert!(matches!(again, Lookup::Kept(..)));
            assert_eq!(lists(&again, &pos), searched);
        }
        // Agent 7 moves next to agent 0: the search comes back and sees it there.
        pos[7].1 = pos[0].1 + snet_core::math::Vector::new(0.1, 0.0);
        let moved = nb.prepare(&pos, 1.0, false);
        assert!(!matches!(moved, Lookup::Kept(..)));
        let after = lists(&moved, &pos);
        assert_eq!(after, lists(&Lookup::Search(Grid::new(&pos, 1.0)), &pos));
        assert!(after[0].contains(&7) && after[7].contains(&0));
        // Agent 7 now stands: the mixed lookup (agents 0–7 in front, which moved) until a
        // new range lists again.
        let standing = nb.prepare(&pos, 1.0, false);
        assert!(matches!(standing, Lookup::Mixed(..)));
        assert_eq!(lists(&standing, &pos), after);
        assert!(matches!(nb.prepare(&pos, 2.0, false), Lookup::Search(_)));
        assert!(matches!(nb.prepare(&pos, 2.0, false), Lookup::Kept(..)));
    }

    /// Movers in front (robots before s-elements): the mixed lookup gives exactly the full
    /// grid search's lists, period after period, and a stayer that moves ends it.
    #[test]
    fn movers_in_front_are_scanned_and_the_stayers_keep_their_lists() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let mut pos = agents(&mut rng, 400, 12.0);
        let mut nb = Neighbours::default();
        let _ = nb.prepare(&pos, 1.0, false);
        for round in 0..5 {
            // Odd rounds: only the first 4 of the 10 movers move; the stayers from 10 on hold.
            let moving = if round % 2 == 0 { 10 } else { 4 };
            for a in pos.iter_mut().take(moving) {
                a.1 = Point::new(12.0 * rng.random::<f64>(), 12.0 * rng.random::<f64>());
            }
            let mixed = nb.prepare(&pos, 1.0, false);
            assert!(
                matches!(mixed, Lookup::Mixed(s, _) if s.first == 10),
                "round {round}"
            );
            let got = lists(&mixed, &pos);
            let want = lists(&Lookup::Search(Grid::new(&pos, 1.0)), &pos);
            assert_eq!(got, want, "round {round}");
            assert!(got[0].contains(&0) && got[399].contains(&399));
        }
        // A stayer moves: the movers are no longer a few in front.
        pos[200].1 = Point::new(6.0, 6.0);
        for a in pos.iter_mut().take(10) {
            a.1 = Point::new(12.0 * rng.random::<f64>(), 12.0 * rng.random::<f64>());
        }
        assert!(matches!(nb.prepare(&pos, 1.0, false), Lookup::Search(_)));
    }

    /// The shared medium's interference graph after the agents in front moved: every
    /// agent's receivers, as a search finds them, never the empty lists of a mixed period.
    #[test]
    fn the_interference_disc_follows_movers_in_front() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut pos = agents(&mut rng, 400, 12.0);
        let mut nb = Interference::default();
        for round in 0..4 {
            if round % 2 == 1 {
                pos[0].1 = Point::new(12.0 * rng.random::<f64>(), 12.0 * rng.random::<f64>());
            }
            let want = lists(&Lookup::Search(Grid::new(&pos, 1.0)), &pos);
            let disc = nb.disc(&pos, 1.0, false);
            let graph = super::super::medium::Graph::disc(disc);
            assert_eq!(graph.agents(), 400, "round {round}");
            let got: Vec<Vec<u32>> = (0..400).map(|i| graph.reaching(i).to_vec()).collect();
            assert_eq!(got, want, "round {round}");
        }
    }

    /// Many movers spread over a large world (the 10 000-robot service channel's case):
    /// the movers' grid finds exactly the movers a scan of all of them finds.
    #[test]
    fn the_movers_grid_equals_a_scan_of_every_mover() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut pos = agents(&mut rng, 3000, 40.0);
        let mut nb = Neighbours::default();
        let _ = nb.prepare(&pos, 1.0, false);
        for round in 0..3 {
            for a in pos.iter_mut().take(300) {
                a.1 = Point::new(40.0 * rng.random::<f64>(), 40.0 * rng.random::<f64>());
            }
            let mixed = nb.prepare(&pos, 1.0, false);
            assert!(matches!(mixed, Lookup::Mixed(..)), "round {round}");
            let got = lists(&mixed, &pos);
            for (i, l) in got.iter().enumerate() {
                let scan: Vec<u32> = (0..300)
                    .filter(|&k| (pos[k].1 - pos[i].1).norm() < 1.0)
                    .map(|k| k as u32)
                    .collect();
                let movers: Vec<u32> = l.iter().copied().filter(|&k| k < 300).collect();
                assert_eq!(movers, scan, "round {round}, agent {i}");
            }
            assert_eq!(got, lists(&Lookup::Search(Grid::new(&pos, 1.0)), &pos));
        }
    }
}
