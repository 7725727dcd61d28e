//! Who hears whom on the medium ([`Graph`]): for each agent, the agents whose transmissions
//! reach it (it collides with them as a receiver and senses them as a sender). Given as one
//! list per agent, as one collision domain, or as a disc ([`Disc`]): every agent strictly
//! within the interference range of the receiver, found through a grid of cells no smaller
//! than the range, where the medium keeps its transmissions by their sender's cell — a
//! receiver then looks at the few transmissions of the nine cells around it instead of
//! every agent within its interference range (about 31 at the world-step density, for a
//! handful on the air among 100 000 s-elements).

use snet_core::cells::CellGrid;
use snet_core::math::Point;
use std::borrow::Cow;

/// Who hears whom (the module doc).
#[derive(Clone, Debug)]
pub struct Graph<'a> {
    kind: Kind<'a>,
}

#[derive(Clone, Debug)]
pub(super) enum Kind<'a> {
    /// Agent `r`'s are `items[start[r] .. start[r + 1]]`.
    Lists {
        start: Cow<'a, [usize]>,
        items: Cow<'a, [u32]>,
    },
    /// Every transmission reaches every agent.
    Everyone,
    /// Every agent strictly within the disc's range.
    Disc(&'a Disc),
}

impl Default for Graph<'_> {
    fn default() -> Self {
        Self::from_lists(&[])
    }
}

impl<'a> Graph<'a> {
    /// One collision domain.
    #[must_use]
    pub fn everyone() -> Self {
        Self {
            kind: Kind::Everyone,
        }
    }

    /// From one list per agent.
    #[must_use]
    pub fn from_lists(lists: &[Vec<usize>]) -> Graph<'static> {
        let mut start = vec![0];
        let mut items = Vec::new();
        for l in lists {
            items.extend(l.iter().map(|&a| a as u32));
            start.push(items.len());
        }
        Graph {
            kind: Kind::Lists {
                start: Cow::Owned(start),
                items: Cow::Owned(items),
            },
        }
    }

    /// From compressed lists (`start.len()` = agents + 1), borrowed.
    #[must_use]
    pub fn from_compressed(start: &'a [usize], items: &'a [u32]) -> Self {
        Self {
            kind: Kind::Lists {
                start: Cow::Borrowed(start),
                items: Cow::Borrowed(items),
            },
        }
    }

    /// Every agent within `disc`'s range of the receiver.
    #[must_use]
    pub fn disc(disc: &'a Disc) -> Self {
        Self {
            kind: Kind::Disc(disc),
        }
    }

    pub(super) fn kind(&self) -> &Kind<'a> {
        &self.kind
    }

    /// Every agent hears every other.
    #[must_use]
    pub fn is_everyone(&self) -> bool {
        matches!(self.kind, Kind::Everyone)
    }

    /// The agents whose transmissions reach `r`, ascending (none beyond the lists; every
    /// agent but none listed for one collision domain).
    #[must_use]
    pub fn reaching(&self, r: usize) -> Cow<'_, [u32]> {
        match &self.kind {
            Kind::Lists { start, items } => match (start.get(r), start.get(r + 1)) {
                (Some(&a), Some(&b)) => Cow::Borrowed(&items[a..b]),
                _ => Cow::Borrowed(&[]),
            },
            Kind::Everyone => Cow::Borrowed(&[]),
            Kind::Disc(d) => Cow::Owned(d.reaching(r)),
        }
    }

    /// Agents listed.
    #[must_use]
    pub fn agents(&self) -> usize {
        match &self.kind {
            Kind::Lists { start, .. } => start.len().saturating_sub(1),
            Kind::Everyone => 0,
            Kind::Disc(d) => d.points.len(),
        }
    }
}

/// Agents at points, each reaching every agent strictly within `range` (itself included),
/// with the grid the medium buckets transmissions in.
#[derive(Clone, Debug)]
pub struct Disc {
    points: Vec<Point>,
    range: f64,
    /// `None` when no point is finite (then no agent reaches another).
    grid: Option<CellGrid>,
    /// Each agent's cell as its column and row (kept so: each reception's collision test
    /// asks whether the receiver's cell is next to the sender's, and dividing both cell
    /// indices by the columns there was 1.8 % of a shared formation's instructions at
    /// 10 000 s-elements, cachegrind; the cell index is one multiply away).
    column_row: Vec<(u32, u32)>,
}

impl Disc {
    /// Agents at `points` reaching within `range`.
    #[must_use]
    pub fn new(points: Vec<Point>, range: f64) -> Self {
        let grid = CellGrid::new(points.len(), |i| points[i], range);
        let column_row = match &grid {
            Some(g) => points
                .iter()
                .map(|p| {
                    let (x, y) = g.column_row(g.cell_of(p));
                    (x as u32, y as u32)
                })
                .collect(),
            None => Vec::new(),
        };
        Self {
            points,
            range,
            grid,
            column_row,
        }
    }

    /// Cells transmissions are bucketed in (0 without a grid).
    pub(super) fn cells(&self) -> usize {
        self.grid.as_ref().map_or(0, CellGrid::cells)
    }

    /// Agent `a`'s cell (`None` without a grid or beyond the agents).
    pub(super) fn cell(&self, a: usize) -> Option<usize> {
        let (g, &(x, y)) = (self.grid.as_ref()?, self.column_row.get(a)?);
        Some(g.cell_at((x as usize, y as usize)))
    }

    /// The cells within two columns and rows of agent `a`'s: they hold the cells around
    /// every agent whose cell is next to `a`'s ([`Disc::next_to`]).
    pub(super) fn block(&self, a: usize) -> impl Iterator<Item = usize> + '_ {
        let at = self
            .column_row
            .get(a)
            .map(|&(x, y)| (x as usize, y as usize));
        self.grid.iter().zip(at).flat_map(|(g, at)| g.block(at, 2))
    }

    /// Agent `r`'s cell is `a`'s or one of the eight around it.
    pub(super) fn next_to(&self, r: usize, a: usize) -> bool {
        match (self.column_row.get(r), self.column_row.get(a)) {
            (Some(&(xr, yr)), Some(&(xa, ya))) => xr.abs_diff(xa) <= 1 && yr.abs_diff(ya) <= 1,
            _ => false,
        }
    }

    /// The cells around agent `r`: every agent that reaches it is in one of them.
    pub(super) fn around(&self, r: usize) -> impl Iterator<Item = usize> + '_ {
        let p = self.points.get(r).copied();
        self.grid.iter().zip(p).flat_map(|(g, p)| g.around(&p))
    }

    /// Agent `b`'s transmissions reach `r`: strictly within range (the same expression as
    /// the radio's receiver lists).
    pub(super) fn reaches(&self, b: usize, r: usize) -> bool {
        match (self.points.get(b), self.points.get(r)) {
            (Some(pb), Some(pr)) => (pb - pr).norm() < self.range,
            _ => false,
        }
    }

    /// Every agent reaching `r`, ascending.
    fn reaching(&self, r: usize) -> Vec<u32> {
        let (Some(g), Some(p)) = (&self.grid, self.points.get(r)) else {
            return Vec::new();
        };
        let mut out: Vec<u32> = g
            .candidates(p)
            .filter(|&b| self.reaches(b, r))
            .map(|b| b as u32)
            .collect();
        out.sort_unstable();
        out
    }
}
