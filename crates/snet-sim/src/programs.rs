//! S-element programs that run over the [`crate::radio`] (§2.2): s-clique formation as the
//! thesis's message sequence.
//!
//! 1. **Ranging** (periods `0 … RANGING_PERIODS − 1`): every s-element broadcasts a range request
//!    (X1000001) in period 0; each s-element that hears one answers with a range response
//!    (X1000010) carrying the distance it measured, one response per period. Every response
//!    is overheard by the responder's neighbours, so each s-element learns the distances to its
//!    neighbours and between pairs of them.
//! 2. **Election** (from period `RANGING_PERIODS`): the lowest-ID rule of
//!    `snet_core::clique`: a candidate whose smaller-ID neighbours have all decided, none as
//!    origin, asserts it is an origin (X1000011); a candidate that hears a neighbour's
//!    assertion joins it and says so with the snet extension "clique member" (X1000101).
//! 3. **Frames** (from period `RANGING_PERIODS + ELECTION_PERIODS`): each origin builds its
//!    local frame from the distances it heard, with `snet_core::clique::clique_frame`, and
//!    lists the s-elements it locates (extension "located", X1000110).
//! 4. **Rule 2**: a member that no list names but that could build a frame announces it is
//!    eligible (extension X1000111); once every smaller-ID eligible neighbour has decided, it
//!    becomes an origin itself and publishes its own list; an eligible s-element that a list
//!    names joins that clique instead.
//!
//! Decided s-elements repeat their assertion, list or membership every period, so losses
//! delay the election but do not stall it. The phases follow a fixed schedule of periods.

use crate::radio::{Radio, RadioCounters};
use crate::rng::AgentRng;
use crate::rng::{Purpose, stream};
use crate::scenario::RadioSpec;
use rand::RngExt;
use snet_core::clique::{CliqueFrame, RangeTable, clique_frame};
use snet_core::ids::{AgentId, SElementId};
use snet_core::math::Point;
use snet_core::protocol::{Distance, Message, SElementCommand};
use std::collections::{BTreeMap, BTreeSet, VecDeque};

/// Periods reserved for ranging before the election starts.
pub const RANGING_PERIODS: u64 = 64;

/// Periods of the rule-1 election; origins then publish their frames.
pub const ELECTION_PERIODS: u64 = 128;

/// Periods for the frames' "located" lists to arrive before rule-2 candidates announce
/// themselves, and again before they decide.
pub const RULE2_SETTLE: u64 = 16;

/// Periods a decided s-element keeps renewing its announcement after its status last changed,
/// once the schedule is over; then it falls silent (the network is formed, and a silent radio
/// saves the s-element's energy, §2.3).
pub const RENEWALS: u64 = 32;

/// The end of the formation schedule (ranging, election, rule-2 settling), in periods.
pub const SCHEDULE_END: u64 = RANGING_PERIODS + ELECTION_PERIODS + 2 * RULE2_SETTLE;

/// Where an s-element stands in the election.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Status {
    /// Not decided yet.
    Candidate,
    /// Asserted itself origin (by rule 1, or by rule 2 when `rule2`).
    Origin {
        /// Elected by rule 2.
        rule2: bool,
    },
    /// Joined the clique of this origin.
    Member(SElementId),
    /// Located in no frame but able to build one: a rule-2 candidate.
    Eligible,
}

/// One s-element's clique-formation program.
#[derive(Clone, Debug, PartialEq)]
pub struct CliqueProgram {
    id: SElementId,
    status: Status,
    neighbours: BTreeSet<SElementId>,
    decided: BTreeMap<SElementId, Status>,
    heard: BTreeMap<(SElementId, SElementId), (f64, u32)>,
    pending: VecDeque<(SElementId, f64)>,
    /// The origin whose "located" list named this s-element, if any.
    located_by: Option<SElementId>,
    /// Neighbours that announced rule-2 eligibility, and whether they have decided since.
    eligible: BTreeMap<SElementId, bool>,
    frame: Option<CliqueFrame>,
    /// The latest period seen, and the period of the last status change.
    now: u64,
    changed_at: u64,
}

impl CliqueProgram {
    /// A fresh program for s-element `id`.
    #[must_use]
    pub fn new(id: SElementId) -> Self {
        Self {
            id,
            status: Status::Candidate,
            neighbours: BTreeSet::new(),
            decided: BTreeMap::new(),
            heard: BTreeMap::new(),
            pending: VecDeque::new(),
            located_by: None,
            eligible: BTreeMap::new(),
            frame: None,
            now: 0,
            changed_at: 0,
        }
    }

    /// Decided, past the schedule and [`RENEWALS`] periods after its last change: it sends
    /// nothing more unless something changes.
    #[must_use]
    pub fn is_quiet(&self, period: u64) -> bool {
        matches!(self.status, Status::Origin { .. } | Status::Member(_))
            && period >= SCHEDULE_END
            && period > self.changed_at + RENEWALS
    }

    fn set_status(&mut self, status: Status) {
        if status != self.status {
            self.status = status;
            self.changed_at = self.now;
        }
    }

    /// The election status.
    #[must_use]
    pub fn status(&self) -> Status {
        self.status
    }

    /// The s-element this program runs on.
    #[must_use]
    pub fn id(&self) -> SElementId {
        self.id
    }

    /// Whether this s-element is an origin (by either rule).
    #[must_use]
    pub fn is_origin(&self) -> bool {
        matches!(self.status, Status::Origin { .. })
    }

    /// The s-elements heard so far (its radio neighbours).
    pub fn neighbours(&self) -> impl Iterator<Item = SElementId> + '_ {
        self.neighbours.iter().copied()
    }

    fn record(&mut self, a: SElementId, b: SElementId, d: f64) {
        let key = (a.min(b), a.max(b));
        let e = self.heard.entry(key).or_insert((0.0, 0));
        e.0 += d;
        e.1 += 1;
    }

    fn become_origin(&mut self, rule2: bool) {
        self.set_status(Status::Origin { rule2 });
    }

    fn located_list(&mut self) -> Vec<SElementId> {
        if self.frame.is_none() {
            self.frame = self.local_table().and_then(|t| clique_frame(&t, self.id));
        }
        self.frame
            .as_ref()
            .map(|f| f.coordinates.keys().copied().collect())
            .unwrap_or_default()
    }

    /// The message for `period`, if any (at most one new message per period, §2.2).
    pub fn on_period(&mut self, period: u64) -> Option<Message> {
        self.now = period;
        let frames_at = RANGING_PERIODS + ELECTION_PERIODS;
        let id = self.id;
        let msg = |command| Message::SElement {
            new: true,
            sender: id,
            command,
        };
        if period == 0 {
            return Some(msg(SElementCommand::RangeRequest));
        }
        if period < RANGING_PERIODS {
            let (asked, d) = self.pending.pop_front()?;
            let distance = Distance::from_metres(d).ok()?;
            return Some(msg(SElementCommand::RangeResponse { asked, distance }));
        }
        // Rule 1: no smaller-ID neighbour undecided, none of them an origin.
        if self.status == Status::Candidate {
            let smaller_undecided = self
                .neighbours
                .range(..self.id)
                .any(|n| !self.decided.contains_key(n));
            if !smaller_undecided {
                self.become_origin(false);
            }
        }
        if period >= frames_at + RULE2_SETTLE {
            if let (Status::Member(_), None) = (self.status, self.located_by) {
                let capable = self
                    .local_table()
                    .and_then(|t| clique_frame(&t, self.id))
                    .is_some();
                if capable {
                    self.set_status(Status::Eligible);
                }
            }
            if self.status == Status::Eligible {
                if let Some(k) = self.located_by {
                    self.set_status(Status::Member(k));
                } else if period >= frames_at + 2 * RULE2_SETTLE
                    && self.eligible.range(..self.id).all(|(_, &done)| done)
                {
                    self.become_origin(true);
                }
            }
        }
        // Decided s-elements renew their announcement every period (§2.2), so a lost one is
        // heard the next time, until the network is formed.
        if self.is_quiet(period) {
            return None;
        }
        let command = match self.status {
            Status::Candidate => return None,
            Status::Eligible => SElementCommand::Eligible,
            Status::Origin { .. } if period >= frames_at => {
                let members = self.located_list();
                SElementCommand::Located { members }
            }
            Status::Origin { .. } => SElementCommand::OriginAssertion,
            Status::Member(origin) => SElementCommand::Member {
                origin: self.located_by.unwrap_or(origin),
            },
        };
        Some(msg(command))
    }

    /// Handles a received message; `measured` is the distance (m) this s-element measured to
    /// the sender when it heard it (the ranging chirp).
    pub fn on_receive(&mut self, m: &Message, measured: f64) {
        let Message::SElement {
            sender, command, ..
        } = m
        else {
            return;
        };
        let from = *sender;
        match command {
            SElementCommand::RangeRequest => {
                // What it reports is what it knows: the measurement at the wire's 1 mm
                // resolution, so every s-element's table holds the same values.
                let Ok(d) = Distance::from_metres(measured) else {
                    return;
                };
                self.neighbours.insert(from);
                self.record(self.id, from, d.metres());
                self.pending.push_back((from, d.metres()));
            }
            SElementCommand::RangeResponse { asked, distance } => {
                self.neighbours.insert(from);
                self.record(from, *asked, distance.metres());
            }
            SElementCommand::OriginAssertion => self.heard_origin(from),
            SElementCommand::Located { members } => {
                self.heard_origin(from);
                if let Some(done) = self.eligible.get_mut(&from) {
                    *done = true;
                }
                if members.contains(&self.id) && self.located_by.is_none() {
                    self.located_by = Some(from);
                }
            }
            SElementCommand::Member { origin } => {
                self.decided.insert(from, Status::Member(*origin));
                if let Some(done) = self.eligible.get_mut(&from) {
                    *done = true;
                }
            }
            SElementCommand::Eligible => {
                self.eligible.entry(from).or_insert(false);
            }
            // The robot service's messages (crate::link) do not concern formation.
            SElementCommand::Reset
            | SElementCommand::Gradient { .. }
            | SElementCommand::Reading { .. }
            | SElementCommand::Frame { .. } => {}
        }
    }

    fn heard_origin(&mut self, from: SElementId) {
        self.decided.insert(from, Status::Origin { rule2: false });
        if self.status == Status::Candidate {
            self.set_status(Status::Member(from));
        }
    }

    /// The distances this s-element has heard among itself and its neighbours, as a table.
    #[must_use]
    pub fn local_table(&self) -> Option<RangeTable> {
        let ids: Vec<SElementId> = std::iter::once(self.id)
            .chain(self.neighbours.iter().copied())
            .collect();
        let mut t = RangeTable::new(ids).ok()?;
        for (&(a, b), &(sum, n)) in &self.heard {
            if (a == self.id || self.neighbours.contains(&a))
                && (b == self.id || self.neighbours.contains(&b))
            {
                t.insert(a, b, sum / f64::from(n)).ok()?;
            }
        }
        Some(t)
    }

    /// The local frame, when this s-element is an origin.
    #[must_use]
    pub fn frame(&self) -> Option<CliqueFrame> {
        if !self.is_origin() {
            return None;
        }
        self.frame
            .clone()
            .or_else(|| clique_frame(&self.local_table()?, self.id))
    }
}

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
        let outbox: Vec<(usize, Message)> = self
            .programs
            .iter_mut()
            .enumerate()
            .filter_map(|(i, p)| Some((i, p.on_period(period)?)))
            .collect();
        let sent = !outbox.is_empty();
        for r in self.radio.period_indexed(&self.agents, outbox) {
            let Some(&(_, pf)) = self.agents.get(r.from_index) else {
                continue;
            };
            let k = r.to_index;
            let Some(&(_, pt)) = self.agents.get(k) else {
                continue;
            };
            let mut d = (pt - pf).norm();
            if self.ranging_sigma > 0.0
                && let Some(rng) = self.rngs.get_mut(k)
            {
                let z: f64 = rng.sample(rand_distr::StandardNormal);
                d = (d + self.ranging_sigma * z).max(1e-3);
            }
            if let Some(p) = self.programs.get_mut(k) {
                p.on_receive(&r.message, d);
            }
        }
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
        programs: net.programs.into_iter().map(|p| (p.id, p)).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use snet_core::clique::{Election, form_cliques};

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
                .map(|p| p.id)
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
