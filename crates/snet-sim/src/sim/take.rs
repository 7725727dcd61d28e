//! Taking a [`Snapshot`] of a [`Simulation`] ([`Simulation::snapshot`]): the robots, the
//! S-Net's s-elements and cliques (made once per view, then only the arrival times filled in),
//! the world, the radio counters and the last period's messages, all as the plain data of
//! [`crate::snapshot`].

use super::Simulation;
use crate::snapshot::{
    Channel, CliqueSnap, CollisionSnap, MessageSnap, ObstacleSnap, PoseSnap, RadioSnap, RobotSnap,
    SElementBase, SElementSnap, Snapshot, SourceSnap,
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
    let selements = ids
        .iter()
        .zip(&points)
        .enumerate()
        .map(|(i, (id, p))| SElementSnap {
            id: id.0,
            position: [p.x, p.y],
            reading: readings.seek(*id),
            pattern: None,
            arrival: None,
            clique: Some(clique_of[i]).filter(|&c| c != u32::MAX),
            origin: origin[i],
            air: None,
        })
        .collect();
    SElementBase { selements, cliques }
}

/// The s-elements and s-clique origins of an assembled S-Net: the view's [`SElementBase`]
/// (made at the first call, so a viewer can take one every frame at 10⁵ s-elements), to which
/// each layer then adds its part ([`crate::net_layer::NetLayer::annotate`]).
fn selements_of(view: &crate::view::SNetView) -> (Vec<SElementSnap>, Vec<CliqueSnap>) {
    let base = view.snapshot_base.get_or_init(|| base_of(view));
    (base.selements.clone(), base.cliques.clone())
}

/// The snapshot of `sim` now; without the s-elements and s-cliques unless `selements`.
pub(crate) fn take(sim: &Simulation, with_selements: bool) -> Snapshot {
    let robots = sim
        .robots
        .iter()
        .enumerate()
        .map(|(i, r)| RobotSnap {
            id: u32::try_from(i).unwrap_or(u32::MAX),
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
    let (mut selements, cliques) = match (sim.snet.view(), sim.snet.formation()) {
        _ if !with_selements => (Vec::new(), Vec::new()),
        (Some(view), _) => selements_of(view),
        (None, Some(f)) => (f.selements(), Vec::new()),
        (None, None) => (Vec::new(), Vec::new()),
    };
    if sim.snet.view().is_some() && with_selements {
        for l in sim.snet.layers() {
            l.annotate(&mut selements);
        }
    }
    // Every radio channel, the crew's before the Eikonal's (the snapshot's message order).
    let mut channels = sim.snet.channels();
    if let Some(c) = sim.crew.as_ref() {
        let at = channels
            .iter()
            .position(|(ch, _)| *ch == Channel::Eikonal)
            .unwrap_or(channels.len());
        channels.insert(at, (Channel::Crew, c.radio()));
    }
    let mut radio = RadioSnap::default();
    let mut messages = Vec::new();
    let mut collisions = Vec::new();
    for (channel, r) in &channels {
        let slot = match channel {
            Channel::Formation => &mut radio.formation,
            Channel::Service => &mut radio.service,
            Channel::Crew => &mut radio.crew,
            Channel::Eikonal => &mut radio.eikonal,
        };
        *slot = r.running_totals();
        messages.extend(r.air().iter().map(|[a, b]| MessageSnap {
            channel: *channel,
            from: [a.x, a.y],
            to: [b.x, b.y],
        }));
        collisions.extend(r.collisions().iter().map(|p| CollisionSnap {
            channel: *channel,
            at: [p.x, p.y],
        }));
    }
    air_shares(&channels, sim.time(), &mut selements);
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
        collisions,
    }
}

/// Each s-element's [`SElementSnap::air`]: its clique's members' airtime on the `channels`
/// over `time` (only channels on the shared medium count airtime).
fn air_shares(
    channels: &[(Channel, &crate::radio::Radio)],
    time: f64,
    selements: &mut [SElementSnap],
) {
    if selements.is_empty() {
        return;
    }
    let mut airtime: std::collections::BTreeMap<u32, f64> = std::collections::BTreeMap::new();
    for (_, r) in channels {
        for (agent, t) in r.airtimes() {
            if let snet_core::ids::AgentId::SElement(id) = agent {
                *airtime.entry(id.0).or_default() += t;
            }
        }
    }
    if airtime.is_empty() || time <= 0.0 {
        return;
    }
    let mut by_clique: std::collections::BTreeMap<u32, f64> = std::collections::BTreeMap::new();
    for e in selements.iter() {
        if let (Some(c), Some(t)) = (e.clique, airtime.get(&e.id)) {
            *by_clique.entry(c).or_default() += t;
        }
    }
    for e in selements.iter_mut() {
        e.air = e
            .clique
            .map(|c| by_clique.get(&c).copied().unwrap_or(0.0) / time);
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
                pattern: None,
                arrival: arrival.get(id).copied(),
                clique: clique_of.get(id).copied(),
                origin: origins.contains(&id.0),
                air: None,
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
        // Arrival times for every third s-element, as a layer adds them.
        let arrival: BTreeMap<SElementId, f64> = view
            .positions
            .keys()
            .filter(|id| id.0 % 3 == 0)
            .map(|id| (*id, f64::from(id.0) * 0.5))
            .collect();
        let with_arrival = |view: &crate::view::SNetView| {
            let (mut fast, cliques) = selements_of(view);
            let times = arrival.iter().map(|(k, v)| (*k, *v));
            crate::net_layer::for_each_matching(&mut fast, times, |e, t| e.arrival = Some(t));
            (fast, cliques)
        };
        let (fast, cliques) = with_arrival(view);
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
            snapshot_base: std::cell::OnceCell::new(),
        };
        sparse.positions.retain(|id, _| id.0 % 5 != 0);
        sparse
            .positions
            .insert(SElementId(1_000_000), snet_core::math::Point::new(1.0, 2.0));
        let (fast, _) = with_arrival(&sparse);
        assert_eq!(fast, by_lookups(&sparse, &arrival));
    }
}
