//! The s-clique formation program ([`snet_core::clique::program`]) as a layer of the one
//! node-program driver ([`crate::node_net::NodeNet`]): [`FormationNet`], the network
//! advanced one radio period at a time (alone, or by the simulation loop), and
//! [`form_cliques_over_radio`]. The programs are pure node programs in snet-core; the
//! driver owns the radio, positions and ranging noise.

use crate::net_layer::{NetLayer, ServiceInputs};
use crate::node_net::{Heard, NodeNet, NodeProgram};
use crate::radio::RadioCounters;
use crate::rng::Purpose;
use crate::scenario::RadioSpec;
use crate::snapshot::{Channel, SElementSnap};
use snet_core::ids::SElementId;
use snet_core::math::Point;
use snet_core::protocol::Message;
use std::collections::BTreeMap;

use snet_core::clique::program::{CliqueProgram, SCHEDULE_END, Status};

impl NodeProgram for CliqueProgram {
    const WAKE_ON_SEND: bool = true;
    const DILATE_ON_SHARED: bool = true;

    fn on_period(&mut self, _me: SElementId, now: u64) -> Option<Message> {
        CliqueProgram::on_period(self, now)
    }

    fn on_receive(&mut self, message: &Message, heard: Heard) {
        CliqueProgram::on_receive(self, message, heard.distance);
    }

    fn is_quiet(&self, now: u64) -> bool {
        CliqueProgram::is_quiet(self, now)
    }
}

/// Clique formation over the radio for s-elements at fixed positions, advanced one radio
/// period at a time (by [`form_cliques_over_radio`] alone, or by the simulation loop).
pub type FormationNet = NodeNet<CliqueProgram>;

impl FormationNet {
    /// The s-elements at `positions` (world frame) on a radio with `spec`; ranging noise of
    /// standard deviation `ranging_sigma` (m); random draws from streams of `seed`.
    ///
    /// Programs, positions and ranging streams are kept in one spatial order (rows of
    /// range-sized cells, then ID), which is also the radio's agent order: neighbours sit
    /// near each other in memory (random layouts give IDs no spatial order; in ID order
    /// every reception touched a far-away program, and the cost per s-element grew with the
    /// network).
    #[must_use]
    pub fn new(
        positions: &[(SElementId, Point)],
        spec: RadioSpec,
        ranging_sigma: f64,
        seed: u64,
    ) -> Self {
        let mut sorted = positions.to_vec();
        sorted.sort_by_key(|a| a.0);
        sorted.dedup_by_key(|a| a.0);
        let cell = if spec.range > 0.0 { spec.range } else { 1.0 };
        let key = |p: &Point| ((p.y / cell).floor() as i64, (p.x / cell).floor() as i64);
        sorted.sort_by(|a, b| key(&a.1).cmp(&key(&b.1)).then(a.0.cmp(&b.0)));
        // On the shared medium collisions lose ranging messages: renew them (the ideal
        // radio keeps the thesis's schedule and its bytes).
        let renew = spec.medium == crate::scenario::MediumKind::Shared;
        let program = |id| {
            let p = CliqueProgram::new(id);
            if renew { p.with_ranging_renewals() } else { p }
        };
        let nodes = sorted
            .into_iter()
            .map(|(id, p)| (id, p, program(id)))
            .collect();
        NodeNet::from_nodes(nodes, spec, seed, Purpose::Radio).with_ranging(ranging_sigma, seed)
    }

    /// Every s-element has decided (none is a candidate or rule-2 eligible).
    #[must_use]
    pub fn settled(&self) -> bool {
        self.nodes()
            .iter()
            .all(|p| !matches!(p.status(), Status::Candidate | Status::Eligible))
    }

    /// The programs, in the net's spatial order (rows of range-sized cells, then ID); sort
    /// by [`CliqueProgram::id`] for ID order.
    #[must_use]
    pub fn programs(&self) -> &[CliqueProgram] {
        self.nodes()
    }

    /// The s-elements as a snapshot shows them on a run without the reference S-Net: ID,
    /// position and whether each is an s-clique origin, by ID.
    #[must_use]
    pub fn selements(&self) -> Vec<SElementSnap> {
        let mut out: Vec<SElementSnap> = self
            .programs()
            .iter()
            .zip(self.positions())
            .map(|(prog, p)| SElementSnap {
                id: prog.id().0,
                position: [p.x, p.y],
                origin: prog.is_origin(),
                ..SElementSnap::default()
            })
            .collect();
        out.sort_by_key(|e| e.id);
        out
    }
}

/// The in-loop formation as a layer: it runs every period of the run; the service opens on
/// its frames once it is quiescent.
impl NetLayer for FormationNet {
    fn channel(&self) -> Option<Channel> {
        Some(Channel::Formation)
    }

    fn radio(&self) -> Option<&crate::radio::Radio> {
        Some(NodeNet::radio(self))
    }

    fn set_threads(&mut self, threads: &crate::threads::Threads) {
        NodeNet::set_threads(self, threads);
    }

    fn run_until(&mut self, end: f64, period: f64) {
        while (NodeNet::periods(self) as f64) * period < end - 1e-12 {
            self.run_period();
        }
    }

    fn periods(&self) -> u64 {
        NodeNet::periods(self)
    }

    fn settled(&self) -> bool {
        self.quiescent()
    }

    fn serve(&self, inputs: &mut ServiceInputs) {
        inputs.frames = self
            .programs()
            .iter()
            .filter_map(|p| Some((p.id(), p.frame()?)))
            .collect();
    }
}

/// Result of running clique formation over the radio.
pub struct FormationRun {
    /// Every program, by s-element ID.
    pub programs: BTreeMap<SElementId, CliqueProgram>,
    /// Periods run.
    pub periods: u64,
    /// Radio counters summed over all s-elements.
    pub radio: RadioCounters,
}

impl FormationRun {
    /// The partition it formed: each origin with the s-elements it heard and itself,
    /// ascending (what two runs on the same layout are compared by).
    #[must_use]
    pub fn partition(&self) -> BTreeMap<SElementId, Vec<SElementId>> {
        self.programs
            .values()
            .filter(|p| p.is_origin())
            .map(|p| {
                let mut m: Vec<SElementId> = p.neighbours().chain([p.id()]).collect();
                m.sort();
                (p.id(), m)
            })
            .collect()
    }
}

/// Runs clique formation for s-elements at `positions` (world frame) over a radio with
/// `spec`, with Gaussian ranging noise of standard deviation `ranging_sigma` (m), until no
/// candidate is left after the schedule (or `max_periods`; both in program periods, which on
/// the shared medium are dilated, [`crate::node_net::Dilation`]).
pub fn form_cliques_over_radio(
    positions: &[(SElementId, Point)],
    spec: RadioSpec,
    ranging_sigma: f64,
    seed: u64,
    max_periods: u64,
) -> FormationRun {
    let mut net = FormationNet::new(positions, spec, ranging_sigma, seed);
    while net.program_periods() < max_periods {
        net.run_period();
        if net.program_periods() > SCHEDULE_END && net.settled() {
            break;
        }
    }
    FormationRun {
        periods: net.periods(),
        radio: net.radio().totals(),
        programs: net.into_nodes().into_iter().collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::AgentRng;
    use rand::{RngExt, SeedableRng};
    use snet_core::clique::program::RANGING_PERIODS;
    use snet_core::clique::{Election, form_cliques};
    use snet_core::clique::{RangeTable, clique_frame};
    use snet_core::protocol::Distance;

    fn layout(n: u16, side: f64, seed: u64) -> Vec<(SElementId, Point)> {
        let mut rng = AgentRng::seed_from_u64(seed);
        (0..n)
            .map(|i| {
                (
                    SElementId(u32::from(i)),
                    Point::new(side * rng.random::<f64>(), side * rng.random::<f64>()),
                )
            })
            .collect()
    }

    fn perfect(range: f64) -> RadioSpec {
        RadioSpec {
            range,
            bandwidth: 1e6,
            loss: 0.0,
            bit_error_rate: 0.0,
            period: 0.01,
            ..RadioSpec::default()
        }
    }

    /// With a perfect radio and exact ranging the message-passing cliques equal the core
    /// reference's (rule 1) on the same measurements (distances at the wire's 1 mm
    /// resolution), members and frame coordinates included; the last two layouts use IDs
    /// beyond 16 bits (every message then carries four-byte s-element IDs).
    #[test]
    fn perfect_radio_matches_the_core_reference() {
        let mut compared = 0;
        let mut rule2 = 0;
        for seed in 0..6u64 {
            let offset = if seed >= 4 { 100_000 } else { 0 };
            let pos: Vec<(SElementId, Point)> = layout(150, 10.0, seed)
                .into_iter()
                .map(|(id, p)| (SElementId(id.0 + offset), p))
                .collect();
            let range = 2.0;
            let mut rng = AgentRng::seed_from_u64(0);
            let exact = RangeTable::measure(&pos, range, 0.0, &mut rng).expect("valid");
            let mut table = RangeTable::new(pos.iter().map(|p| p.0)).expect("valid");
            for (a, _) in &pos {
                for (b, d) in exact.neighbours(*a) {
                    if *a < b {
                        let q = Distance::from_metres(d).expect("in range").metres();
                        table.insert(*a, b, q).expect("valid");
                    }
                }
            }
            let reference = form_cliques(&table);
            rule2 += reference
                .cliques()
                .iter()
                .filter(|c| c.election == Election::Uncovered)
                .count();
            let run = form_cliques_over_radio(&pos, perfect(range), 0.0, seed, 1000);
            let origins: Vec<SElementId> = run
                .programs
                .values()
                .filter(|p| p.is_origin())
                .map(|p| p.id())
                .collect();
            let ref_origins: Vec<SElementId> =
                reference.cliques().iter().map(|c| c.origin).collect();
            assert_eq!(origins, ref_origins, "seed {seed}");
            for c in reference.cliques() {
                let p = &run.programs[&c.origin];
                let mut members: Vec<SElementId> = p.neighbours().chain([c.origin]).collect();
                members.sort();
                assert_eq!(members, c.members, "seed {seed}, clique {}", c.origin);
                let (got, want) = (p.frame(), clique_frame(&table, c.origin));
                assert_eq!(got.is_some(), want.is_some());
                if let (Some(g), Some(w)) = (got, want) {
                    assert_eq!((g.axis, g.third), (w.axis, w.third));
                    for (id, q) in &w.coordinates {
                        let r = g.coordinates[id];
                        assert_eq!(r, *q, "seed {seed}, {id}");
                    }
                }
                compared += 1;
            }
            assert!(
                run.periods > RANGING_PERIODS && run.periods < 1000,
                "{}",
                run.periods
            );
            assert_eq!(run.radio.lost + run.radio.corrupted_detected, 0);
        }
        eprintln!("compared {compared} cliques, {rule2} of them elected by rule 2");
        assert!(compared > 20, "only {compared} cliques compared");
        assert!(rule2 > 0, "no layout exercised rule 2");
        assert!(rule2 > 0, "no layout exercised rule 2");
    }

    /// On the shared medium (IEEE 802.15.4 CSMA/CA at 250 kbit/s, collisions within twice
    /// the range, the dilated schedule) formation gives the ideal radio's partition: the
    /// same origins with the same members. Before the ranging renewals and the slots drawn
    /// anew every program period 0 of 5 layouts of 1 000 s-elements and 4 of 5 of 150 were
    /// equal (`examples/shared_medium.rs formation`); a hidden terminal in a node's slot
    /// collided with its range request and its list at the same neighbours every time.
    #[test]
    fn the_shared_medium_forms_the_ideal_radios_cliques() {
        let partition = |pos: &[(SElementId, Point)], spec: RadioSpec, seed: u64| {
            let run = form_cliques_over_radio(pos, spec, 0.0, seed, 1000);
            (run.partition(), run.radio)
        };
        let ideal = RadioSpec {
            range: 2.0,
            bandwidth: 250_000.0,
            ..RadioSpec::default()
        };
        let shared = RadioSpec {
            medium: crate::scenario::MediumKind::Shared,
            ..ideal
        };
        for seed in 0..4u64 {
            let pos = layout(150, 10.0, seed);
            let (want, _) = partition(&pos, ideal, seed);
            let (got, t) = partition(&pos, shared, seed);
            assert!(t.collided > 0, "{t:?}");
            assert_eq!(got, want, "layout {seed}: {t:?}");
        }
    }

    #[test]
    fn a_lossy_radio_still_elects_and_counts_its_losses() {
        let pos = layout(120, 10.0, 3);
        let spec = RadioSpec {
            range: 2.0,
            bandwidth: 1e6,
            loss: 0.2,
            bit_error_rate: 0.001,
            period: 0.01,
            ..RadioSpec::default()
        };
        let run = form_cliques_over_radio(&pos, spec, 0.01, 9, 1000);
        let t = run.radio;
        assert!(t.lost > 0 && t.corrupted_detected > 0, "{t:?}");
        let origins = run.programs.values().filter(|p| p.is_origin()).count();
        assert!(origins > 0);
        // Every s-element decided (or the run hit its limit, which it must not here).
        assert!(
            run.programs
                .values()
                .all(|p| !matches!(p.status(), Status::Candidate | Status::Eligible)),
            "periods {}",
            run.periods
        );
    }
}
