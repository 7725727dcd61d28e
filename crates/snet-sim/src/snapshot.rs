//! [`Snapshot`]: one plain-data view of a simulation step, taken on demand
//! ([`crate::sim::Simulation::snapshot`]). Everything a trace writer or a viewer draws is here,
//! in world coordinates (m, rad), with no simulator types: the CLI's trace writer and the
//! viewer read only this.

use crate::radio::RadioCounters;
use snet_core::ids::SElementId;

/// A pose: position (m) and heading (rad).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PoseSnap {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// Heading, rad, in (−π, π].
    pub heading: f64,
}

/// One robot.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RobotSnap {
    /// Robot ID.
    pub id: u16,
    /// Its behaviour's name.
    pub behaviour: String,
    /// Disc radius, m.
    pub radius: f64,
    /// The true pose.
    pub pose: PoseSnap,
    /// The pose estimate the behaviour sees (odometry, or the true pose without noise).
    pub estimate: PoseSnap,
    /// The trail point of this step (the true position), m.
    pub trail_point: [f64; 2],
    /// The behaviour's task state in words (e.g. its phase).
    pub task: String,
    /// The task is over.
    pub done: bool,
    /// The behaviour's planned path ahead (world frame estimate), possibly empty.
    pub planned: Vec<[f64; 2]>,
}

/// One s-element and its layers.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SElementSnap {
    /// S-element ID.
    pub id: u32,
    /// Position, m.
    pub position: [f64; 2],
    /// Its temperature reading (eq. 2.2), when the run has sensed one.
    pub reading: Option<f64>,
    /// Its pattern bit (`true` white), when the run has a pattern (`[stripes]`).
    pub pattern: Option<bool>,
    /// Its arrival time T of the distributed Eikonal, when the run computes one.
    pub arrival: Option<f64>,
    /// The origin of the s-clique it belongs to (the first, by clique order), if any.
    pub clique: Option<u32>,
    /// It is an s-clique origin.
    pub origin: bool,
}

/// One s-clique: its origin and range.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CliqueSnap {
    /// Origin ID.
    pub origin: u32,
    /// Origin position, m.
    pub position: [f64; 2],
    /// Radio range of the origin (the clique's extent), m.
    pub range: f64,
    /// Members.
    pub members: usize,
}

/// A square obstacle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ObstacleSnap {
    /// Centre, m.
    pub center: [f64; 2],
    /// Edge, m.
    pub edge: f64,
}

/// A source.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SourceSnap {
    /// Position, m.
    pub position: [f64; 2],
    /// Current intensity C.
    pub intensity: f64,
}

/// Radio counters per channel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RadioSnap {
    /// In-loop s-clique formation.
    pub formation: RadioCounters,
    /// Robot ↔ s-element service channel.
    pub service: RadioCounters,
    /// Robot ↔ robot channel.
    pub crew: RadioCounters,
    /// The distributed Eikonal's channel.
    pub eikonal: RadioCounters,
}

/// Which radio channel a message in flight is on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Channel {
    /// In-loop s-clique formation.
    #[default]
    Formation,
    /// Robot ↔ s-element service.
    Service,
    /// Robot ↔ robot.
    Crew,
    /// The distributed Eikonal.
    Eikonal,
}

/// A message received in the last radio period: from the sender's to the receiver's position.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MessageSnap {
    /// Its channel.
    pub channel: Channel,
    /// Sender position, m.
    pub from: [f64; 2],
    /// Receiver position, m.
    pub to: [f64; 2],
}

/// One step of a run as plain data.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Snapshot {
    /// Simulated time, s.
    pub time: f64,
    /// Steps taken.
    pub step: u64,
    /// World corners, m.
    pub world: ([f64; 2], [f64; 2]),
    /// Robots, by ID.
    pub robots: Vec<RobotSnap>,
    /// S-elements, by ID.
    pub selements: Vec<SElementSnap>,
    /// S-clique origins and ranges.
    pub cliques: Vec<CliqueSnap>,
    /// Obstacles (explicit and random).
    pub obstacles: Vec<ObstacleSnap>,
    /// Sources with their current intensity.
    pub sources: Vec<SourceSnap>,
    /// Radio counters.
    pub radio: RadioSnap,
    /// Messages received in each channel's last radio period (at most
    /// [`crate::radio::AIR_LIMIT`] a channel).
    pub messages: Vec<MessageSnap>,
}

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

/// The s-elements and s-clique origins of an assembled S-Net, without arrival times: what
/// does not change during a run, made once per view.
#[derive(Clone, Debug, Default)]
pub(crate) struct SElementBase {
    selements: Vec<SElementSnap>,
    cliques: Vec<CliqueSnap>,
}

/// Linear in the s-elements and the clique memberships: the maps are walked in key order
/// together, and membership is an array indexed by rank (by id where the ids are `0..n`, as a
/// generated layout's are).
fn base_of(view: &crate::assembly::SNetView) -> SElementBase {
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
    view: &crate::assembly::SNetView,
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
pub(crate) fn take(sim: &crate::sim::Simulation, with_selements: bool) -> Snapshot {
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
            .map(|n| n.running_totals())
            .unwrap_or_default(),
        crew: sim
            .crew
            .as_ref()
            .map(|n| n.running_totals())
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
        air(Channel::Service, n.air());
    }
    if let Some(n) = sim.crew.as_ref() {
        air(Channel::Crew, n.air());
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
        view: &crate::assembly::SNetView,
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
        let sim = crate::sim::Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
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
        let mut sparse = crate::assembly::SNetView {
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
