//! Who hears whom: the agents within range of a sender, found through a grid of range-sized
//! cells, and kept as lists while the agents stay where they are (s-elements do not move: a
//! formation period then looks its senders' receivers up instead of searching for them).
//! When only the first few agents move (the robots of the service channel, listed before
//! its s-elements), the rest keep their lists among themselves and the movers are scanned.

use snet_core::ids::AgentId;
use snet_core::math::Point;

/// The receivers of each sender, by index into the period's `positions`.
#[derive(Default)]
pub(super) struct Neighbours {
    /// The positions of the last period, and the range they were listed for.
    last: Vec<(AgentId, Point)>,
    range: f64,
    /// The lists for `last` once it held for two periods in a row: agent `i`'s receivers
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
    /// Only agents `..first` moved: the stayers' kept lists and grid, the movers scanned.
    Mixed(&'a Stayers),
}

impl Neighbours {
    /// The lookup for this period's `positions` and `range`: the kept lists when nothing
    /// moved since the last period (made on the second such period), else a grid search.
    pub(super) fn prepare(&mut self, positions: &[(AgentId, Point)], range: f64) -> Lookup<'_> {
        let same = self.range.to_bits() == range.to_bits()
            && self.last.len() == positions.len()
            && self.last.iter().zip(positions).all(|(a, b)| {
                a.0 == b.0
                    && a.1.x.to_bits() == b.1.x.to_bits()
                    && a.1.y.to_bits() == b.1.y.to_bits()
            });
        if !same {
            // The first agent from which on every agent stayed (the movers come first).
            let stayed_from =
                if self.range.to_bits() == range.to_bits() && self.last.len() == positions.len() {
                    let n = positions.len();
                    let moved = |k: usize| {
                        let (a, b) = (&self.last[k], &positions[k]);
                        a.0 != b.0
                            || a.1.x.to_bits() != b.1.x.to_bits()
                            || a.1.y.to_bits() != b.1.y.to_bits()
                    };
                    (0..n).rev().find(|&k| moved(k)).map_or(0, |k| k + 1)
                } else {
                    positions.len()
                };
            self.last.clear();
            self.last.extend_from_slice(positions);
            self.range = range;
            self.lists = None;
            let n = positions.len();
            if stayed_from * MOVERS_SHARE > n || stayed_from == 0 {
                self.stayers = None;
                return Lookup::Search(Grid::new(positions, range));
            }
            if self.stayers.as_ref().is_none_or(|s| s.first != stayed_from) {
                self.stayers = Some(Stayers::new(positions, stayed_from, range));
            }
            return match &self.stayers {
                Some(s) => Lookup::Mixed(s),
                None => Lookup::Search(Grid::new(positions, range)),
            };
        }
        let (start, items) = self.lists.get_or_insert_with(|| {
            let grid = Grid::new(positions, range);
            let (mut start, mut items) = (vec![0], Vec::new());
            let mut near = Vec::new();
            for (_, p) in positions {
                grid.within(positions, p, range, &mut near);
                items.extend_from_slice(&near);
                start.push(items.len());
            }
            (start, items)
        });
        Lookup::Kept(start, items)
    }
}

impl Neighbours {
    /// Every agent's list of the agents strictly within `range` (itself included, ascending),
    /// compressed (agent `i`'s are `items[start[i] .. start[i + 1]]`): kept while the agents
    /// stay, made again when they move.
    pub(super) fn lists(
        &mut self,
        positions: &[(AgentId, Point)],
        range: f64,
    ) -> (&[usize], &[u32]) {
        if let Lookup::Search(_) = self.prepare(positions, range) {
            // First period at these positions: list them now (prepare lists them on the
            // second).
            let _ = self.prepare(positions, range);
        }
        match &self.lists {
            Some((start, items)) => (start, items),
            None => (&[], &[]),
        }
    }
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
            Lookup::Mixed(s) => {
                // Movers first (their indices are the smallest), then the stayers.
                buf.clear();
                buf.extend(
                    (0..s.first)
                        .filter(|&k| (positions[k].1 - p).norm() < range)
                        .map(|k| k as u32),
                );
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
        let (mut start, mut items) = (vec![0], Vec::new());
        let mut near = Vec::new();
        for (_, p) in rest {
            grid.within(rest, p, range, &mut near);
            items.extend(near.iter().map(|&k| k + first as u32));
            start.push(items.len());
        }
        Self {
            first,
            grid,
            start,
            items,
        }
    }
}

/// Agents bucketed into a dense grid of square cells (side at least `range`, larger when the
/// agents are sparse, so there are at most about 4 cells per agent): one counting sort to
/// build, and each of a query's 3 × 3 cells is a contiguous slice.
pub(super) struct Grid {
    origin: (f64, f64),
    cell: f64,
    nx: usize,
    ny: usize,
    /// `start[c] .. start[c + 1]` are cell `c`'s entries in `items`.
    start: Vec<usize>,
    items: Vec<usize>,
}

impl Grid {
    fn new(positions: &[(AgentId, Point)], range: f64) -> Self {
        let (mut x0, mut y0, mut x1, mut y1) = (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        );
        for (_, p) in positions {
            x0 = x0.min(p.x);
            y0 = y0.min(p.y);
            x1 = x1.max(p.x);
            y1 = y1.max(p.y);
        }
        if positions.is_empty()
            || !(x0.is_finite() && y0.is_finite() && x1.is_finite() && y1.is_finite())
        {
            return Self {
                origin: (0.0, 0.0),
                cell: range,
                nx: 1,
                ny: 1,
                start: vec![0, 0],
                items: Vec::new(),
            };
        }
        // Cells no smaller than the range, and not many more than 4 per agent.
        let area = ((x1 - x0) * (y1 - y0)).max(range * range);
        let cell = range.max((area / (4.0 * positions.len() as f64)).sqrt());
        let nx = ((x1 - x0) / cell).floor() as usize + 1;
        let ny = ((y1 - y0) / cell).floor() as usize + 1;
        let mut g = Self {
            origin: (x0, y0),
            cell,
            nx,
            ny,
            start: vec![0; nx * ny + 1],
            items: vec![0; positions.len()],
        };
        let cells: Vec<usize> = positions.iter().map(|(_, p)| g.cell_of(p)).collect();
        for &c in &cells {
            g.start[c + 1] += 1;
        }
        for c in 0..nx * ny {
            g.start[c + 1] += g.start[c];
        }
        let mut fill = g.start.clone();
        for (i, &c) in cells.iter().enumerate() {
            g.items[fill[c]] = i;
            fill[c] += 1;
        }
        g
    }

    fn coords(&self, p: &Point) -> (i64, i64) {
        (
            ((p.x - self.origin.0) / self.cell).floor() as i64,
            ((p.y - self.origin.1) / self.cell).floor() as i64,
        )
    }

    fn cell_of(&self, p: &Point) -> usize {
        let (cx, cy) = self.coords(p);
        let cx = cx.clamp(0, self.nx as i64 - 1) as usize;
        let cy = cy.clamp(0, self.ny as i64 - 1) as usize;
        cy * self.nx + cx
    }

    /// Indices of the agents strictly within `range` of `p`, ascending, into `out`.
    fn within(&self, positions: &[(AgentId, Point)], p: &Point, range: f64, out: &mut Vec<u32>) {
        let (cx, cy) = self.coords(p);
        out.clear();
        for y in (cy - 1).max(0)..=(cy + 1).min(self.ny as i64 - 1) {
            for x in (cx - 1).max(0)..=(cx + 1).min(self.nx as i64 - 1) {
                let c = y as usize * self.nx + x as usize;
                out.extend(
                    self.items[self.start[c]..self.start[c + 1]]
                        .iter()
                        .copied()
                        .filter(|&i| (positions[i].1 - p).norm() < range)
                        .map(|i| i as u32),
                );
            }
        }
        out.sort_unstable();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use snet_core::ids::SElementId;

    fn lists(l: &Lookup<'_>, pos: &[(AgentId, Point)]) -> Vec<Vec<u32>> {
        let mut buf = Vec::new();
        (0..pos.len())
            .map(|i| l.within(pos, i, &pos[i].1, 1.0, &mut buf).to_vec())
            .collect()
    }

    #[test]
    fn kept_lists_equal_the_search_and_go_when_an_agent_moves() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let mut pos: Vec<(AgentId, Point)> = (0..400u32)
            .map(|i| {
                let p = Point::new(12.0 * rng.random::<f64>(), 12.0 * rng.random::<f64>());
                (AgentId::SElement(SElementId(i)), p)
            })
            .collect();
        let mut nb = Neighbours::default();
        let first = nb.prepare(&pos, 1.0);
        assert!(matches!(first, Lookup::Search(_)));
        let searched = lists(&first, &pos);
        // 400 agents on 144 m² within 1 m: about 1 + π·400/144 ≈ 9.7 each away from the
        // border, ≈ 3 900 in all; half of that says the search found real neighbourhoods.
        assert!(searched.iter().map(Vec::len).sum::<usize>() > 2000);
        for _ in 0..2 {
            let again = nb.prepare(&pos, 1.0);
            assert!(matches!(again, Lookup::Kept(..)));
            assert_eq!(lists(&again, &pos), searched);
        }
        // Agent 7 moves next to agent 0: the search comes back and sees it there.
        pos[7].1 = pos[0].1 + snet_core::math::Vector::new(0.1, 0.0);
        let moved = nb.prepare(&pos, 1.0);
        assert!(!matches!(moved, Lookup::Kept(..)));
        let after = lists(&moved, &pos);
        assert_eq!(after, lists(&Lookup::Search(Grid::new(&pos, 1.0)), &pos));
        assert!(after[0].contains(&7) && after[7].contains(&0));
        // A new range lists again.
        assert!(matches!(nb.prepare(&pos, 1.0), Lookup::Kept(..)));
        assert!(matches!(nb.prepare(&pos, 2.0), Lookup::Search(_)));
    }

    /// Movers in front (robots before s-elements): the mixed lookup gives exactly the full
    /// grid search's lists, period after period, and a stayer that moves ends it.
    #[test]
    fn movers_in_front_are_scanned_and_the_stayers_keep_their_lists() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let mut pos: Vec<(AgentId, Point)> = (0..400u32)
            .map(|i| {
                let p = Point::new(12.0 * rng.random::<f64>(), 12.0 * rng.random::<f64>());
                (AgentId::SElement(SElementId(i)), p)
            })
            .collect();
        let mut nb = Neighbours::default();
        let _ = nb.prepare(&pos, 1.0);
        for round in 0..5 {
            for a in pos.iter_mut().take(10) {
                a.1 = Point::new(12.0 * rng.random::<f64>(), 12.0 * rng.random::<f64>());
            }
            let mixed = nb.prepare(&pos, 1.0);
            assert!(matches!(mixed, Lookup::Mixed(_)), "round {round}");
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
        assert!(matches!(nb.prepare(&pos, 1.0), Lookup::Search(_)));
    }
}
