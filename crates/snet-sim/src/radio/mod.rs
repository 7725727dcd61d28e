//! The radio medium of §2.2: range, bandwidth, loss and bit errors on the real encoded bytes.
//!
//! Every period each agent may hand the radio one new message (§2.2: messages are renewed
//! every period). The radio encodes it with `snet_core::protocol` and queues it; each agent
//! sends queued messages while its bandwidth budget for the period (`bandwidth · period` bits)
//! lasts — unused budget carries over while a message waits, so a message longer than one
//! period's budget goes out after a few periods — keeps at most [`QUEUE_LIMIT`] waiting and
//! drops (and counts) the oldest beyond that.
//! A sent message reaches every agent within `range` (found through a grid of `range`-sized
//! cells, not by comparing all pairs); each reception is lost with probability `loss`, and
//! otherwise each bit flips with probability `bit_error_rate`. The receiver decodes the bytes:
//! a failed CRC is a detected corruption (the message is discarded and the sender resends it
//! next period, at most [`MAX_RESENDS`] times: with many receivers some reception of a long
//! message is nearly always corrupted, and renewals carry the content again anyway), a message that decodes but differs from what was sent is an undetected one.
//! Energy is counted per bit sent ([`ENERGY_PER_BIT`] J unless the scenario's
//! `energy.radio_per_bit` says otherwise).

use crate::rng::AgentRng;
use crate::rng::Purpose;
use crate::scenario::{MediumKind, RadioSpec};
use snet_core::ids::AgentId;
use snet_core::math::Point;
use snet_core::protocol::Message;
use std::collections::{BTreeMap, VecDeque};
use std::sync::Arc;

/// Messages an agent keeps waiting when its bandwidth is used up.
pub const QUEUE_LIMIT: usize = 4;

/// Times a message is resent after detected corruptions before the sender gives up on it.
pub const MAX_RESENDS: u8 = 3;

/// Radio energy per bit sent, J (a nominal value: the thesis gives no device figures).
pub const ENERGY_PER_BIT: f64 = 1e-7;

/// One received message.
#[derive(Clone, Debug, PartialEq)]
pub struct Reception {
    /// Receiver.
    pub to: AgentId,
    /// The receiver's index in the `positions` given to [`Radio::period`].
    pub to_index: usize,
    /// The sender's index there.
    pub from_index: usize,
    /// The message as decoded (its sender is in it); shared between the receivers of one
    /// clean transmission.
    pub message: Arc<Message>,
}

/// One reception as it happens ([`Radio::period_indexed_with`]): a [`Reception`] whose
/// message is borrowed.
#[derive(Clone, Copy, Debug)]
pub struct Delivery<'m> {
    /// Receiver.
    pub to: AgentId,
    /// The receiver's index in the `positions` given to the radio.
    pub to_index: usize,
    /// The sender's index there.
    pub from_index: usize,
    /// The message as decoded.
    pub message: &'m Arc<Message>,
}

impl Delivery<'_> {
    /// The owned reception (the message shared, not copied).
    #[must_use]
    pub fn to_reception(&self) -> Reception {
        Reception {
            to: self.to,
            to_index: self.to_index,
            from_index: self.from_index,
            message: Arc::clone(self.message),
        }
    }
}

/// The radio of one run.
///
/// Per-agent state lives in a vector aligned with the `positions` of the last period: while
/// the agent list stays the same (robots move, s-elements do not come and go) a sender's state
/// is found by its index, not by a search. A changed list re-keys the state once; agents that
/// left keep their counters and waiting messages.
pub struct Radio {
    spec: RadioSpec,
    seed: u64,
    /// The agents of the last period, in its `positions` order…
    ids: Vec<AgentId>,
    /// …and their radio state.
    state: Vec<AgentRadio>,
    /// Agents not in the last period's list (their counters and queues are kept).
    absent: BTreeMap<AgentId, AgentRadio>,
    /// Indices (into `ids`) of the agents with messages waiting, ascending.
    pending: Vec<usize>,
    energy_per_bit: f64,
    /// The purpose of the per-sender loss and bit-error streams (one per channel).
    purpose: Purpose,
    /// Sender and receiver positions of the last period's receptions (at most [`AIR_LIMIT`]).
    air: Vec<[Point; 2]>,
    /// Receiver positions of the last period's collided receptions (shared medium; at most
    /// [`AIR_LIMIT`]).
    collided_at: Vec<Point>,
    /// The sum of every agent's counters, kept as they grow ([`Radio::running_totals`]).
    running: RadioCounters,
    /// Receivers in range, kept while the agents stay put.
    neighbours: neighbours::Neighbours,
    /// The shared medium (`[radio] medium = "shared"`); `None`: the ideal radio.
    shared: Option<Box<shared::Shared>>,
    /// Periods run (the shared medium's clock).
    clock: u64,
    /// The agent list every period is handed, when the caller fixed it ([`Radio::fix_agents`]).
    fixed: Option<Arc<[(AgentId, Point)]>>,
    /// The state is aligned with [`Radio::fixed`]'s list.
    aligned_to_fixed: bool,
}

/// The most receptions of one period [`Radio::air`] keeps (a viewer draws them; a formation
/// period at 100 000 s-elements has far more).
pub const AIR_LIMIT: usize = 4096;

/// One agent's side of the radio.
#[derive(Default)]
struct AgentRadio {
    /// Messages waiting, oldest first.
    queue: VecDeque<Queued>,
    /// Loss and bit-error draws, created on first send.
    rng: Option<AgentRng>,
    counters: RadioCounters,
    /// Unused sending budget carried over while a message waits (bits).
    credit: u64,
    /// Shared medium: when in each period its frames become ready, as a share of the period
    /// (drawn once from its stream).
    phase: Option<f64>,
}

impl Radio {
    /// A radio with the scenario's parameters; random draws come from per-sender streams of
    /// `seed`.
    #[must_use]
    pub fn new(spec: RadioSpec, seed: u64) -> Self {
        Self {
            spec,
            seed,
            ids: Vec::new(),
            state: Vec::new(),
            absent: BTreeMap::new(),
            pending: Vec::new(),
            energy_per_bit: ENERGY_PER_BIT,
            purpose: Purpose::Radio,
            air: Vec::new(),
            collided_at: Vec::new(),
            running: RadioCounters::default(),
            neighbours: neighbours::Neighbours::default(),
            shared: (spec.medium == MediumKind::Shared)
                .then(|| Box::new(shared::Shared::new(&spec, seed, Purpose::Radio))),
            clock: 0,
            fixed: None,
            aligned_to_fixed: false,
        }
    }

    /// The same radio drawing its losses and bit errors from `purpose` streams: a second
    /// channel of the same run (the robot service) is independent of the first.
    #[must_use]
    pub fn with_streams(mut self, purpose: Purpose) -> Self {
        self.purpose = purpose;
        if self.shared.is_some() {
            self.shared = Some(Box::new(shared::Shared::new(
                &self.spec, self.seed, purpose,
            )));
        }
        self
    }

    /// The same radio counting `joules` per bit sent (default [`ENERGY_PER_BIT`]).
    #[must_use]
    pub fn with_energy_per_bit(mut self, joules: f64) -> Self {
        self.energy_per_bit = joules;
        self
    }

    /// Sender and receiver positions (world frame) of the last period's receptions, the first
    /// [`AIR_LIMIT`] of them; empty after a period in which nothing was received.
    #[must_use]
    pub fn air(&self) -> &[[Point; 2]] {
        &self.air
    }

    /// Each agent's time on the air so far (s), agents with none left out; empty on the
    /// ideal radio (which counts no airtime).
    #[must_use]
    pub fn airtimes(&self) -> Vec<(AgentId, f64)> {
        if self.shared.is_none() {
            return Vec::new();
        }
        self.ids
            .iter()
            .zip(&self.state)
            .map(|(id, a)| (*id, a.counters.airtime))
            .chain(self.absent.iter().map(|(id, a)| (*id, a.counters.airtime)))
            .filter(|(_, t)| *t > 0.0)
            .collect()
    }

    /// Receiver positions (world frame) of the last period's receptions lost to a collision,
    /// the first [`AIR_LIMIT`] of them: empty on the ideal radio, which has none.
    #[must_use]
    pub fn collisions(&self) -> &[Point] {
        &self.collided_at
    }

    /// Counters of one agent.
    #[must_use]
    pub fn counters(&self, agent: AgentId) -> RadioCounters {
        self.ids
            .iter()
            .position(|a| *a == agent)
            .map(|i| self.state[i].counters)
            .or_else(|| self.absent.get(&agent).map(|a| a.counters))
            .unwrap_or_default()
    }

    /// Nothing waits to be sent.
    #[must_use]
    pub fn is_idle(&self) -> bool {
        self.pending.is_empty()
            && self.absent.values().all(|a| a.queue.is_empty())
            && self.shared.as_ref().is_none_or(|s| s.in_progress() == 0)
    }

    /// Counters summed over all agents.
    #[must_use]
    pub fn totals(&self) -> RadioCounters {
        let mut t = RadioCounters::default();
        for a in self.state.iter().chain(self.absent.values()) {
            t.add(&a.counters);
        }
        if let Some(sh) = &self.shared {
            t.add(&sh.channel);
        }
        t
    }

    /// [`Radio::totals`] in O(1), kept as the counters grow: the counts are equal to it, the
    /// energy equal up to the order of the floating-point sum (what a viewer shows every frame;
    /// metrics use [`Radio::totals`]).
    #[must_use]
    pub fn running_totals(&self) -> RadioCounters {
        self.running
    }

    /// Fixes the agent list: a period handed `agents` itself (the same allocation) skips the
    /// checks that the agents and their positions are those of the last period, which are a
    /// pass over every agent (a shared-medium formation period at 100 000 s-elements has a
    /// few hundred receptions, and three such passes were most of its cost). Sound: the radio
    /// holds the list, so nothing can change it, and only a slice of that very list passes.
    /// Periods handed another list work as before.
    pub fn fix_agents(&mut self, agents: Arc<[(AgentId, Point)]>) {
        self.fixed = Some(agents);
        self.aligned_to_fixed = false;
    }

    /// `positions` is the fixed list ([`Radio::fix_agents`]).
    fn is_fixed(&self, positions: &[(AgentId, Point)]) -> bool {
        self.fixed.as_ref().is_some_and(|f| {
            std::ptr::eq(f.as_ptr(), positions.as_ptr()) && f.len() == positions.len()
        })
    }

    /// Aligns the state with this period's agent list (a no-op while it is unchanged).
    fn align(&mut self, positions: &[(AgentId, Point)]) {
        let fixed = self.is_fixed(positions);
        if fixed && self.aligned_to_fixed {
            return;
        }
        self.aligned_to_fixed = fixed;
        let same = self.ids.len() == positions.len()
            && self.ids.iter().zip(positions).all(|(a, (b, _))| a == b);
        if same {
            return;
        }
        if let Some(sh) = self.shared.as_deref_mut() {
            let new: BTreeMap<AgentId, usize> = positions
                .iter()
                .enumerate()
                .map(|(i, (a, _))| (*a, i))
                .collect();
            let old = &self.ids;
            sh.renumber(|i| old.get(i).and_then(|a| new.get(a).copied()));
        }
        let mut all = std::mem::take(&mut self.absent);
        for (id, st) in self.ids.drain(..).zip(self.state.drain(..)) {
            all.insert(id, st);
        }
        self.ids = positions.iter().map(|(a, _)| *a).collect();
        self.state = self
            .ids
            .iter()
            .map(|a| all.remove(a).unwrap_or_default())
            .collect();
        self.absent = all;
        self.pending = (0..self.state.len())
            .filter(|&i| !self.state[i].queue.is_empty())
            .collect();
    }

    /// One period: queue each agent's new message, send within bandwidth, deliver to agents in
    /// range at `positions` (world frame), apply loss and bit errors, decode. Receptions come
    /// back in (sender, receiver) order, senders in the order of `positions` (sort it by agent
    /// for agent order; the simulation does). A period with nothing to send costs nothing.
    pub fn period(
        &mut self,
        positions: &[(AgentId, Point)],
        outbox: Vec<Message>,
    ) -> Vec<Reception> {
        self.clock += 1;
        self.air.clear();
        self.collided_at.clear();
        if outbox.is_empty() && self.is_idle() {
            return Vec::new();
        }
        self.align(positions);
        // Senders to indices: one merge pass when both are in agent order, else a map.
        let sorted = positions.windows(2).all(|w| w[0].0 < w[1].0);
        let index: BTreeMap<AgentId, usize> = if sorted {
            BTreeMap::new()
        } else {
            positions
                .iter()
                .enumerate()
                .map(|(i, (a, _))| (*a, i))
                .collect()
        };
        let mut cursor = 0usize;
        let mut find = |a: AgentId| -> Option<usize> {
            if !sorted {
                return index.get(&a).copied();
            }
            if cursor >= positions.len() || positions[cursor].0 > a {
                cursor = positions.partition_point(|(b, _)| *b < a);
            } else {
                while cursor < positions.len() && positions[cursor].0 < a {
                    cursor += 1;
                }
            }
            (positions.get(cursor).map(|(b, _)| *b) == Some(a)).then_some(cursor)
        };
        let indexed: Vec<(Option<usize>, Message, Option<AgentId>)> = outbox
            .into_iter()
            .map(|m| (find(m.sender()), m, None))
            .collect();
        let mut out = Vec::new();
        self.transmit(positions, indexed, &mut |d| out.push(d.to_reception()));
        out
    }

    /// As [`Radio::period`], with each message's sender given by its index in `positions`,
    /// which then need not be in agent order (a caller that keeps its agents in spatial order
    /// for memory locality, like [`crate::programs::FormationNet`]). A message whose index
    /// does not name its sender waits with the sender's state, as for an absent agent.
    pub fn period_indexed(
        &mut self,
        positions: &[(AgentId, Point)],
        mut outbox: Vec<(usize, Message)>,
    ) -> Vec<Reception> {
        let mut out = Vec::new();
        self.period_indexed_into(positions, &mut outbox, &mut out);
        out
    }

    /// As [`Radio::period_indexed`], taking the messages out of `outbox` (left empty) and
    /// writing the receptions into `out` (cleared first): a caller that keeps both between
    /// periods reuses their memory (a formation period at 100 000 s-elements sends about
    /// 60 000 messages and has about half a million receptions).
    pub fn period_indexed_into(
        &mut self,
        positions: &[(AgentId, Point)],
        outbox: &mut Vec<(usize, Message)>,
        out: &mut Vec<Reception>,
    ) {
        out.clear();
        self.period_indexed_with(positions, outbox, |d| out.push(d.to_reception()));
    }

    /// As [`Radio::period_indexed_into`], handing each reception to `deliver` as it happens
    /// (in the same order), without collecting them: a caller that handles receptions at
    /// once saves writing and re-reading them (half a million per formation period at
    /// 100 000 s-elements) and a reference count per reception.
    pub fn period_indexed_with<O: Outgoing>(
        &mut self,
        positions: &[(AgentId, Point)],
        outbox: &mut Vec<O>,
        mut deliver: impl FnMut(Delivery<'_>),
    ) {
        self.clock += 1;
        self.air.clear();
        self.collided_at.clear();
        if outbox.is_empty() && self.is_idle() {
            return;
        }
        self.align(positions);
        let indexed = outbox.drain(..).map(|o| {
            let (i, m, to) = o.into_parts();
            let ok = positions.get(i).is_some_and(|p| p.0 == m.sender());
            (ok.then_some(i), m, to)
        });
        self.transmit(positions, indexed, &mut deliver);
    }

    /// Queues each encoded message with its sender's state (by index, or with the absent
    /// agents when the index is `None`), dropping the oldest beyond [`QUEUE_LIMIT`].
    fn enqueue(&mut self, items: impl IntoIterator<Item = (Option<usize>, Queued)>) {
        let mut added = false;
        for (index, q) in items {
            let from = q.message.sender();
            let a = match index {
                Some(i) => {
                    if self.state[i].queue.is_empty() {
                        self.pending.push(i);
                        added = true;
                    }
                    &mut self.state[i]
                }
                // Not on the air this period: it waits with the agent's state.
                None => self.absent.entry(from).or_default(),
            };
            a.queue.push_back(q);
            while a.queue.len() > QUEUE_LIMIT {
                a.queue.pop_front();
                a.counters.dropped += 1;
                self.running.dropped += 1;
            }
        }
        if added {
            self.pending.sort_unstable();
            self.pending.dedup();
        }
    }

    /// Queues `outbox` (sender indices resolved), then sends within bandwidth and delivers.
    fn transmit(
        &mut self,
        positions: &[(AgentId, Point)],
        outbox: impl IntoIterator<Item = (Option<usize>, Message, Option<AgentId>)>,
        deliver: &mut impl FnMut(Delivery<'_>),
    ) {
        self.enqueue(
            outbox
                .into_iter()
                .filter_map(|(i, m, to)| Some((i, Queued::encode(m, to)?))),
        );
        let fixed = self.is_fixed(positions);
        if let Some(sh) = self.shared.as_deref_mut() {
            let p = shared::Period {
                spec: &self.spec,
                seed: self.seed,
                purpose: self.purpose,
                energy_per_bit: self.energy_per_bit,
                state: &mut self.state,
                pending: &mut self.pending,
                neighbours: &mut self.neighbours,
                air: &mut self.air,
                collided_at: &mut self.collided_at,
                running: &mut self.running,
                clock: self.clock,
                fixed,
            };
            sh.period(p, positions, deliver);
            return;
        }
        if self.pending.is_empty() {
            return;
        }
        let cx = SendContext::of(self);
        let lookup = self.neighbours.prepare(positions, self.spec.range, fixed);
        let senders = std::mem::take(&mut self.pending);
        let mut still = Vec::with_capacity(senders.len());
        let mut near = Vec::new();
        for i in senders {
            let a = &mut self.state[i];
            let before = a.counters;
            let air = &mut self.air;
            let waits = cx.send_queue(a, i, positions, &lookup, &mut near, |k, message| {
                if air.len() < AIR_LIMIT {
                    air.push([positions[i].1, positions[k].1]);
                }
                deliver(Delivery {
                    to: positions[k].0,
                    to_index: k,
                    from_index: i,
                    message,
                });
            });
            self.running.grow(&before, &a.counters);
            if waits {
                still.push(i);
            }
        }
        self.pending = still;
    }
}

mod counters;
pub mod energy;
mod grouped;
mod ideal;
pub mod load;
pub mod medium;
mod neighbours;
mod outgoing;
mod reception;
mod shared;

pub use counters::RadioCounters;
pub use grouped::Grouped;
use ideal::SendContext;
pub use outgoing::Outgoing;
use outgoing::Queued;
use reception::{Heard, hear};

pub use shared::{ACK_BITS, unicast_to};

#[cfg(test)]
mod tests;
