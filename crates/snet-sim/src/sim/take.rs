//! Taking a [`Snapshot`] of a [`Simulation`] ([`Simulation::snapshot`]): the robots, the
//! S-Net's s-elements and cliques (made once per view, then only the arrival times filled in),
//! the world, the radio counters and the last period's messages, all as the plain data of
//! [`crate::snapshot`].

use super::Simulation;
use crate::snapshot::{
    Channel, CliqueSnap, MessageSnap, ObstacleSnap, PoseSnap, RadioSnap, RobotSnap, SElementBase,
    SElementSnap, Snapshot, SourceSnap,
};
use snet_core::ids::SElementId;

fn pose_of(p: &crate::world::Place) -> PoseSnap {
    PoseSnap {
        x: p.x,
        y: p.y,
        heading: p.heading(),
    }
}

/// The values of a sorted map read in key order: `seek(id)` is the value at `id`, for ids
/// asked in increasing order (one pass over the map for all the s-elements, not a lookup each).
struct Cursor<I: Iterator> {
    items: std::iter::Peekable<I>,
}

impl<'a, V: Copy + 'a, I: Iterator<Item = (&'a SElementId, &'a V)>> Cursor<I> {
    fn new(items: I) -> Self {
        Self {
            items: items.peekable(),
        }
    }

    fn seek(&mut self, id: SElementId) -> Option<V> {
        while self.items.next_if(|(k, _)| **k < id).is_some() {}
        self.items.next_if(|(k, _)| **k == id).map(|(_, v)| *v)
    }
}

/// Linear in the s-elements and the clique memberships: the maps are walked in key order
/// together, and membership is an array indexed by rank (by id where the ids are `0..n`, as a
/// generated layout's are).
fn base_of(view: &crate::view::SNetView) -> SElementBase {
    let (ids, points): (Vec<SElementId>, Vec<_>) =
        view.positions.iter().map(|(id, p)| (*id, *p)).unzip();
    let dense = ids.last().is_none_or(|l| l.0 as usize + 1 == ids.len());
    let rank = |id: SElementId| {
        if dense {
            Some(id.0 as usize).filter(|&i| i < ids.len())
        } else {
            ids.binary_search(&id).ok()
        }
    };
    // The first clique (in the set's order) an s-element belongs to; u32::MAX: none.
    let mut clique_of = vec![u32::MAX; ids.len()];
    let mut origin = vec![false; ids.len()];
    let mut cliques = Vec::with_capacity(view.cliques.cliques().len());
    for c in view.cliques.cliques() {
        for m in &c.members {
            if let Some(slot) = rank(*m).map(|i| &mut clique_of[i])
                && *slot == u32::MAX
            {
                *slot = c.origin.0;
            }
        }
        if let Some(i) = rank(c.origin) {
            origin[i] = true;
            cliques.push(CliqueSnap {
                origin: c.origin.0,
                position: [points[i].x, points[i].y],
                range: view.range,
                members: c.members.len(),
            });
        }
    }
    let mut readings = Cursor::new(view.readings.iter());
    let mut bits = Cursor::new(view.stripes.iter().flat_map(|st| st.bits.iter()));
    let selements = ids
        .iter()
        .zip(&points)
        .enumerate()
        .map(|(i, (id, p))| SElementSnap {
            id: id.0,
            position: [p.x, p.y],
            reading: readings.seek(*id),
            pattern: bits.seek(*id),
            arrival: None,
            clique: Some(clique_of[i]).filter(|&c| c != u32::MAX),
            origin: origin[i],
        })
        .collect();
    SElementBase { selements, cliques }
}

/// The s-elements and s-clique origins of an assembled S-Net (`arrival`: the finite arrival
/// times, any order): the view's [`SElementBase`] (made at the first call) with the arrival
/// times filled in, so a viewer can take one every frame at 10⁵ s-elements.
fn selements_of(
    view: &crate::view::SNetView,
    mut arrival: Vec<(SElementId, f64)>,
) -> (Vec<SElementSnap>, Vec<CliqueSnap>) {
    let base = view.snapshot_base.get_or_init(|| base_of(view));
    let mut selements = base.selements.clone();
    if !arrival.is_empty() {
        if !arrival.is_sorted_by_key(|(id, _)| *id) {
            arrival.sort_by_key(|(id, _)| *id);
        }
        let mut times = Cursor::new(arrival.iter().map(|(id, t)| (id, t)));
        for e in &mut selements {
            e.arrival = times.seek(SElementId(e.id));
        }
    }
    (selements, base.cliques.clone())
}

/// The snapshot of `sim` now; without the s-elements and s-cliques unless `selements`.
pub(crate) fn take(sim: &Simulation, with_selements: bool) -> Snapshot {
    let robots = sim
        .robots
        .iter()
        .enumerate()
        .map(|(i, r)| RobotSnap {
            id: u16::try_from(i).unwrap_or(u16::MAX),
            behaviour: r.name.to_string(),
            radius: r.radius,
            pose: pose_of(&r.pose),
            estimate: pose_of(&r.estimate),
            trail_point: [r.pose.x, r.pose.y],
            task: r.behaviour.task(),
            done: r.metrics.finished,
            planned: r.behaviour.planned().iter().map(|p| [p.x, p.y]).collect(),
        })
        .collect();
    let mut selements = Vec::new();
    let mut cliques = Vec::new();
    let view = sim.snet.view().filter(|_| with_selements);
    let formation = sim.snet.formation().filter(|_| with_selements);
    if let Some(view) = view {
        let arrival: Vec<(SElementId, f64)> = sim
            .snet
            .eikonal()
            .map(|e| e.values().filter(|(_, t)| t.is_finite()).collect())
            .unwrap_or_default();
        (selements, cliques) = selements_of(view, arrival);
    } else if let Some(f) = formation {
        selements = f
            .programs()
            .iter()
            .zip(f.positions())
            .map(|(prog, p)| SElementSnap {
                id: prog.id().0,
                position: [p.x, p.y],
                origin: prog.is_origin(),
                ..SElementSnap::default()
            })
            .collect();
        selements.sort_by_key(|e| e.id);
    }
    let radio = RadioSnap {
        formation: sim
            .snet
            .formation()
            .map(|f| f.radio().running_totals())
            .unwrap_or_default(),
        service: sim
            .snet
            .service()
            .map(|n| n.radio().running_totals())
            .unwrap_or_default(),
        crew: sim
            .crew
            .as_ref()
            .map(|n| n.radio().running_totals())
            .unwrap_or_default(),
        eikonal: sim
            .snet
            .eikonal()
            .map(|e| e.radio().running_totals())
            .unwrap_or_default(),
    };
    let mut messages = Vec::new();
    let mut air = |channel: Channel, pairs: &[[snet_core::math::Point; 2]]| {
        messages.extend(pairs.iter().map(|[a, b]| MessageSnap {
            channel,
            from: [a.x, a.y],
            to: [b.x, b.y],
        }));
    };
    if let Some(f) = sim.snet.formation() {
        air(Channel::Formation, f.radio().air());
    }
    if let Some(n) = sim.snet.service() {
        air(Channel::Service, n.radio().air());
    }
    if let Some(n) = sim.crew.as_ref() {
        air(Channel::Crew, n.radio().air());
    }
    if let Some(e) = sim.snet.eikonal() {
        air(Channel::Eikonal, e.radio().air());
    }
    Snapshot {
        time: sim.time(),
        step: sim.step,
        world: sim.world_box,
        robots,
        selements,
        cliques,
        obstacles: sim
            .obstacles
            .iter()
            .map(|o| ObstacleSnap {
                center: o.center,
                edge: o.edge,
            })
            .collect(),
        sources: sim
            .field
            .sources()
            .iter()
            .map(|s| SourceSnap {
                position: [s.position().x, s.position().y],
                intensity: s.intensity(),
            })
            .collect(),
        radio,
        messages,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{RobotSpec, Scenario, SelementSpec, SourceSpec};
    use std::collections::{BTreeMap, BTreeSet};

    /// The s-elements by lookups in the view's maps, one at a time (what `take` did before).
    fn by_lookups(
        view: &crate::view::SNetView,
        arrival: &BTreeMap<SElementId, f64>,
    ) -> Vec<SElementSnap> {
        let mut clique_of = BTreeMap::new();
        let mut origins = BTreeSet::new();
        for c in view.cliques.cliques() {
            for m in &c.members {
                clique_of.entry(*m).or_insert(c.origin.0);
            }
            if view.positions.contains_key(&c.origin) {
                origins.insert(c.origin.0);
            }
        }
        view.positions
            .iter()
            .map(|(id, p)| SElementSnap {
                id: id.0,
                position: [p.x, p.y],
                reading: view.readings.get(id).copied(),
                pattern: view.stripes.as_ref().and_then(|s| s.bits.get(id).copied()),
                arrival: arrival.get(id).copied(),
                clique: clique_of.get(id).copied(),
                origin: origins.contains(&id.0),
            })
            .collect()
    }

    #[test]
    fn one_pass_snapshot_equals_lookups_dense_and_sparse_ids() {
        let mut s = Scenario::new("snapshot", [0.0, 0.0], [14.0, 14.0], 10.0);
        s.seed = 3;
        s.sources.push(SourceSpec::new([7.0, 7.0], 100.0));
        s.selements = Some(SelementSpec::random(500, 1.0));
        s.radio.range = 1.0;
        s.robots.push(RobotSpec::new([1.0, 1.0], "to-source-snet"));
        let sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
        let Some(view) = sim.snet.view() else {
            panic!("no S-Net view")
        };
        assert!(view.cliques.cliques().len() > 20);
        // Arrival times for every third s-element, given out of order.
        let arrival: BTreeMap<SElementId, f64> = view
            .positions
            .keys()
            .filter(|id| id.0 % 3 == 0)
            .map(|id| (*id, f64::from(id.0) * 0.5))
            .collect();
        let shuffled: Vec<_> = arrival.iter().rev().map(|(k, v)| (*k, *v)).collect();
        let (fast, cliques) = selements_of(view, shuffled);
        assert_eq!(fast, by_lookups(view, &arrival));
        assert_eq!(cliques.len(), fast.iter().filter(|e| e.origin).count());
        assert!(fast.iter().all(|e| e.clique.is_some() || !e.origin));
        // Ids not 0..n: every fifth s-element gone, and one far id.
        let mut sparse = crate::view::SNetView {
            cliques: view.cliques.clone(),
            positions: view.positions.clone(),
            readings: view.readings.clone(),
            range: view.range,
            ranges: view.ranges.clone(),
            stripes: None,
            snapshot_base: std::cell::OnceCell::new(),
        };
        sparse.positions.retain(|id, _| id.0 % 5 != 0);
        sparse
            .positions
            .insert(SElementId(1_000_000), snet_core::math::Point::new(1.0, 2.0));
        let (fast, _) = selements_of(&sparse, arrival.iter().map(|(k, v)| (*k, *v)).collect());
        assert_eq!(fast, by_lookups(&sparse, &arrival));
    }
}
