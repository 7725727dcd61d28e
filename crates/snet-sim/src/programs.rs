//! The drivers of the s-clique formation program ([`snet_core::clique::program`]) over the
//! simulator's [`crate::radio`]: [`FormationNet`], the network advanced one radio period at a
//! time (alone, or by the simulation loop), and [`form_cliques_over_radio`]. The programs are
//! pure node programs in snet-core; this module owns the radio, positions and ranging noise.

use crate::radio::{Radio, RadioCounters};
use crate::rng::AgentRng;
use crate::rng::{Purpose, stream};
use crate::scenario::RadioSpec;
use rand::RngExt;
use snet_core::ids::{AgentId, SElementId};
use snet_core::math::Point;
use snet_core::protocol::Message;
use std::collections::BTreeMap;

use snet_core::clique::program::{CliqueProgram, SCHEDULE_END, Status};

/// Clique formation over the radio for s-elements at fixed positions: the programs, the
/// radio and the ranging noise, advanced one radio period at a time (by
/// [`form_cliques_over_radio`] alone, or by the simulation loop).
pub struct FormationNet {
    /// Programs, positions and ranging streams, all in one spatial order (rows of
    /// range-sized cells, then ID), which is also the radio's agent order: a reception's
    /// receiver index is the program's, and neighbours sit near each other in memory (random
    /// layouts give IDs no spatial order; in ID order every reception touched a far-away
    /// program, and the cost per s-element grew with the network).
    programs: Vec<CliqueProgram>,
    radio: Radio,
    /// `(agent, position)` sorted by agent, as the radio wants them.
    agents: Vec<(AgentId, Point)>,
    rngs: Vec<AgentRng>,
    ranging_sigma: f64,
    period: u64,
    quiescent: bool,
    /// The last period's messages, kept for their memory.
    outbox: Vec<(usize, Message)>,
}

impl FormationNet {
    /// The s-elements at `positions` (world frame) on a radio with `spec`; ranging noise of
    /// standard deviation `ranging_sigma` (m); random draws from streams of `seed`.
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
        Self {
            programs: sorted
                .iter()
                .map(|&(id, _)| CliqueProgram::new(id))
                .collect(),
            radio: Radio::new(spec, seed),
            agents: sorted
                .iter()
                .map(|&(id, p)| (AgentId::SElement(id), p))
                .collect(),
            rngs: sorted
                .iter()
                .map(|&(id, _)| stream(seed, Some(AgentId::SElement(id)), Purpose::Ranging))
                .collect(),
            ranging_sigma,
            period: 0,
            quiescent: false,
            outbox: Vec::new(),
        }
    }

    /// Runs one radio period: every program may send, the radio delivers, receivers measure
    /// the distance to the sender (with noise) and handle the message. Once every program is
    /// quiet and the radio idle the network is quiescent and a period costs nothing.
    pub fn run_period(&mut self) {
        let period = self.period;
        self.period += 1;
        if self.quiescent {
            return;
        }
        let mut outbox = std::mem::take(&mut self.outbox);
        outbox.extend(
            self.programs
                .iter_mut()
                .enumerate()
                .filter_map(|(i, p)| Some((i, p.on_period(period)?))),
        );
        let sent = !outbox.is_empty();
        let (agents, programs, rngs) = (&self.agents, &mut self.programs, &mut self.rngs);
        let sigma = self.ranging_sigma;
        // Each reception is handled as the radio makes it (receptions never change what is
        // sent in the same period: every program has already spoken).
        self.radio.period_indexed_with(agents, &mut outbox, |r| {
            let (Some(&(_, pf)), Some(&(_, pt))) =
                (agents.get(r.from_index), agents.get(r.to_index))
            else {
                return;
            };
            let k = r.to_index;
            let mut d = (pt - pf).norm();
            if sigma > 0.0
                && let Some(rng) = rngs.get_mut(k)
            {
                let z: f64 = rng.sample(rand_distr::StandardNormal);
                d = (d + sigma * z).max(1e-3);
            }
            if let Some(p) = programs.get_mut(k) {
                p.on_receive(r.message, d);
            }
        });
        self.outbox = outbox;
        self.quiescent =
            !sent && self.radio.is_idle() && self.programs.iter().all(|p| p.is_quiet(period + 1));
    }

    /// The same network with its radio counting `joules` per bit sent.
    #[must_use]
    pub fn with_energy_per_bit(mut self, joules: f64) -> Self {
        self.radio = self.radio.with_energy_per_bit(joules);
        self
    }

    /// Periods run so far.
    #[must_use]
    pub fn periods(&self) -> u64 {
        self.period
    }

    /// Every s-element has decided (none is a candidate or rule-2 eligible).
    #[must_use]
    pub fn settled(&self) -> bool {
        self.programs
            .iter()
            .all(|p| !matches!(p.status(), Status::Candidate | Status::Eligible))
    }

    /// Every program is quiet and nothing is on the air: later periods cost nothing.
    #[must_use]
    pub fn quiescent(&self) -> bool {
        self.quiescent
    }

    /// The programs, in the net's spatial order (rows of range-sized cells, then ID); sort
    /// by [`CliqueProgram::id`] for ID order.
    #[must_use]
    pub fn programs(&self) -> &[CliqueProgram] {
        &self.programs
    }

    /// The position of every program, in the programs' order.
    pub fn positions(&self) -> impl Iterator<Item = Point> + '_ {
        self.agents.iter().map(|a| a.1)
    }

    /// The radio (its counters per s-element and in total).
    #[must_use]
    pub fn radio(&self) -> &Radio {
        &self.radio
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

/// Runs clique formation for s-elements at `positions` (world frame) over a radio with
/// `spec`, with Gaussian ranging noise of standard deviation `ranging_sigma` (m), until no
/// candidate is left after the schedule (or `max_periods`).
pub fn form_cliques_over_radio(
    positions: &[(SElementId, Point)],
    spec: RadioSpec,
    ranging_sigma: f64,
    seed: u64,
    max_periods: u64,
) -> FormationRun {
    let mut net = FormationNet::new(positions, spec, ranging_sigma, seed);
    while net.periods() < max_periods {
        net.run_period();
        if net.periods() > SCHEDULE_END && net.settled() {
            break;
        }
    }
    FormationRun {
        periods: net.periods(),
        radio: net.radio.totals(),
        programs: net.programs.into_iter().map(|p| (p.id(), p)).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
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

    #[test]
    fn a_lossy_radio_still_elects_and_counts_its_losses() {
        let pos = layout(120, 10.0, 3);
        let spec = RadioSpec {
            range: 2.0,
            bandwidth: 1e6,
            loss: 0.2,
            bit_error_rate: 0.001,
            period: 0.01,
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
