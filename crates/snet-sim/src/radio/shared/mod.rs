//! The radio on a shared medium (`[radio] medium = "shared"`, issue 23): each period, every
//! agent with a message waiting and no frame on the medium hands its oldest one to
//! [`Medium`]; frames get on the air by IEEE 802.15.4 unslotted CSMA/CA, collide at
//! receivers within the interference range, and frames addressed to one agent (a MAC
//! address handed over with the message, [`super::Outgoing`], or a message that names its
//! addressee, [`unicast_to`]) are acknowledged and retried (not resent again when a
//! bystander's CRC fails: the addressee has it). Frames, backoffs and acknowledgements
//! carry over from period to period (one continuous schedule).
//!
//! Timing: the radio's clock is its count of periods (`period` s each); agent `i`'s frames
//! become ready at its own phase in the period (drawn once, uniform: unsynchronised clocks).
//! What reaches a receiver cleanly then meets the loss and bit errors of the ideal radio
//! (the same draws, from the sender's stream); a broadcast a receiver's CRC rejected is
//! resent as on the ideal radio (at most [`super::MAX_RESENDS`] times), a unicast one is
//! simply not acknowledged. Capture is not modelled: any overlap loses both.

use super::medium::{Access, Acks, CsmaCa, Ended, Fate, Frame, Graph, Medium};
use super::neighbours::{Interference, Neighbours};
use super::{
    AIR_LIMIT, AgentRadio, Delivery, Heard, MAX_RESENDS, QUEUE_LIMIT, Queued, RadioCounters, hear,
};
use crate::rng::{AgentRng, Purpose, stream};
use crate::scenario::RadioSpec;
use rand::RngExt;
use snet_core::ids::AgentId;
use snet_core::math::Point;
use snet_core::protocol::{Message, RobotCommand, SElementCommand};
use std::collections::BTreeMap;
use std::sync::Arc;

/// Bits of an IEEE 802.15.4 acknowledgement with its PHY header (11 bytes).
pub const ACK_BITS: u64 = 88;

/// The one agent a message is addressed to, when it is addressed to one: a robot's position
/// for an s-clique origin's gradient (X0000100) and its call to a black stripe's origin
/// (X0000110), and the gradient's answer to its robot (X1000100). Everything else is a
/// broadcast.
#[must_use]
pub fn unicast_to(m: &Message) -> Option<AgentId> {
    match m {
        Message::Robot {
            command: RobotCommand::LocalPosition { origin, .. },
            ..
        } => Some(AgentId::SElement(*origin)),
        Message::Robot {
            command: RobotCommand::TalkToBlackOrigin { target },
            ..
        } => Some(AgentId::SElement(*target)),
        Message::SElement {
            command: SElementCommand::Gradient { robot, .. },
            ..
        } => Some(AgentId::Robot(*robot)),
        _ => None,
    }
}

/// A frame on the medium: the bytes, the message, its resends, and (for acknowledged
/// unicast) the receivers that already have it.
struct Payload {
    queued: Queued,
    got: Vec<u32>,
    detected: bool,
}

/// The shared medium's side of a [`super::Radio`].
pub(super) struct Shared {
    medium: Medium,
    /// Aligned with the medium's frames in progress (a finished frame's taken out, then
    /// the list closed up as the medium numbers its carried frames).
    payloads: Vec<Option<Payload>>,
    /// Per agent: it has a frame on the medium (hands over no other meanwhile).
    on_medium: Vec<bool>,
    interference: Interference,
    interference_range: f64,
    access: Access,
    acks: Option<Acks>,
    /// Backoff draws, in the medium's event order.
    rng: AgentRng,
    /// Counts that belong to the channel, not to one agent (backoffs, busy assessments,
    /// retries).
    pub(super) channel: RadioCounters,
}

impl Shared {
    pub(super) fn new(spec: &RadioSpec, seed: u64, purpose: Purpose) -> Self {
        let m = spec.mac;
        let csma = CsmaCa {
            min_be: m.min_be,
            max_be: m.max_be,
            max_backoffs: m.max_csma_backoffs,
            ..CsmaCa::ieee802154(spec.bandwidth)
        };
        let acks = spec.acks.then(|| Acks {
            max_retries: m.max_frame_retries,
            ..Acks::ieee802154(spec.bandwidth)
        });
        Self {
            medium: Medium::new(),
            payloads: Vec::new(),
            on_medium: Vec::new(),
            interference: Interference::default(),
            interference_range: spec.interference_range.unwrap_or(2.0 * spec.range),
            access: Access::CsmaCa(csma),
            acks,
            rng: stream(seed, None, purpose),
            channel: RadioCounters::default(),
        }
    }

    /// Frames on the medium.
    pub(super) fn in_progress(&self) -> usize {
        self.medium.in_progress()
    }

    /// The agent list changed: `map(old index) → new index`.
    pub(super) fn renumber(&mut self, map: impl Fn(usize) -> Option<usize>) {
        let kept = self.medium.renumber(map);
        let mut old = std::mem::take(&mut self.payloads);
        self.payloads = kept.iter().map(|&i| old[i].take()).collect();
        self.on_medium.clear();
        for f in self.medium.frames() {
            if self.on_medium.len() <= f.sender {
                self.on_medium.resize(f.sender + 1, false);
            }
            self.on_medium[f.sender] = true;
        }
    }
}

/// What one shared period works on: the radio's parts, borrowed apart.
pub(super) struct Period<'a> {
    pub(super) spec: &'a RadioSpec,
    pub(super) seed: u64,
    pub(super) purpose: Purpose,
    pub(super) energy_per_bit: f64,
    pub(super) state: &'a mut [AgentRadio],
    pub(super) pending: &'a mut Vec<usize>,
    pub(super) neighbours: &'a mut Neighbours,
    pub(super) air: &'a mut Vec<[Point; 2]>,
    pub(super) collided_at: &'a mut Vec<Point>,
    pub(super) running: &'a mut RadioCounters,
    /// The period is `[clock − 1, clock) · period`.
    pub(super) clock: u64,
    /// `positions` is the radio's fixed agent list ([`super::Radio::fix_agents`]).
    pub(super) fixed: bool,
}

impl Shared {
    /// One period on the shared medium for the agents at `positions`.
    pub(super) fn period(
        &mut self,
        p: Period<'_>,
        positions: &[(AgentId, Point)],
        deliver: &mut impl FnMut(Delivery<'_>),
    ) {
        let period = p.spec.period;
        let start = (p.clock.saturating_sub(1)) as f64 * period;
        let until = p.clock as f64 * period;
        // Each waiting sender without a frame on the medium hands over its oldest message.
        if self.on_medium.len() < positions.len() {
            self.on_medium.resize(positions.len(), false);
        }
        let mut index: Option<BTreeMap<AgentId, usize>> = None;
        let mut new = Vec::new();
        let senders = std::mem::take(p.pending);
        for &i in &senders {
            let from = positions[i].0;
            let a = &mut p.state[i];
            if !self.on_medium.get(i).copied().unwrap_or(true)
                && let Some(queued) = a.queue.pop_front()
            {
                let rng = a
                    .rng
                    .get_or_insert_with(|| stream(p.seed, Some(from), p.purpose));
                let phase = *a.phase.get_or_insert_with(|| rng.random::<f64>());
                let address = queued.to.or_else(|| unicast_to(&queued.message));
                let to = match (self.acks, address) {
                    (Some(_), Some(id)) => index
                        .get_or_insert_with(|| {
                            positions
                                .iter()
                                .enumerate()
                                .map(|(k, (a, _))| (*a, k))
                                .collect()
                        })
                        .get(&id)
                        .copied(),
                    _ => None,
                };
                new.push(Frame {
                    sender: i,
                    ready: start + phase * period,
                    airtime: 8.0 * queued.bytes.len() as f64 / p.spec.bandwidth,
                    to,
                });
                self.on_medium[i] = true;
                self.payloads.push(Some(Payload {
                    queued,
                    got: Vec::new(),
                    detected: false,
                }));
            }
        }
        let disc = self
            .interference
            .disc(positions, self.interference_range, p.fixed);
        let graph = Graph::disc(disc);
        let lookup = p.neighbours.prepare(positions, p.spec.range, p.fixed);
        let spec = *p.spec;
        let mut near = Vec::new();
        let payloads = &mut self.payloads;
        let (state, air, running, collided_at) = (p.state, p.air, p.running, p.collided_at);
        let energy_per_bit = p.energy_per_bit;
        let on_end = |e: &Ended<'_>| -> bool {
            let sender = e.tx.sender;
            let Some(a) = state.get_mut(sender) else {
                return false;
            };
            let rng = a
                .rng
                .get_or_insert_with(|| stream(p.seed, Some(positions[sender].0), p.purpose));
            // This transmission's counts, added to the sender's and the running totals at
            // the end (copying the sender's counters first, to add the difference, was 9 %
            // of a shared formation: its radio state is rarely in cache).
            let mut d = RadioCounters::default();
            let c = &mut d;
            c.airtime += e.tx.end - e.tx.start;
            if e.tx.ack {
                c.acks += 1;
                c.bits += ACK_BITS;
                c.energy += ACK_BITS as f64 * energy_per_bit;
                // The acknowledgement reaches the frame's sender through collisions, loss
                // and bit errors (a flipped bit fails its CRC).
                let ok = e.clean_at(e.frame.sender)
                    && !(spec.loss > 0.0 && rng.random::<f64>() < spec.loss)
                    && !(spec.bit_error_rate > 0.0
                        && rng.random::<f64>()
                            >= (1.0 - spec.bit_error_rate).powi(ACK_BITS as i32));
                a.counters.add(&d);
                running.add(&d);
                return ok;
            }
            let Some(Some(pl)) = payloads.get_mut(e.tx.frame) else {
                a.counters.add(&d);
                running.add(&d);
                return false;
            };
            let bits = 8 * pl.queued.bytes.len() as u64;
            c.sent += 1;
            c.bits += bits;
            c.energy += bits as f64 * energy_per_bit;
            let from_p = positions[sender].1;
            let mut addressee_got = false;
            for &k in lookup.within(positions, sender, &from_p, spec.range, &mut near) {
                if k as usize == sender {
                    continue;
                }
                c.receptions += 1;
                if !e.clean_at(k as usize) {
                    c.collided += 1;
                    if collided_at.len() < AIR_LIMIT {
                        collided_at.push(positions[k as usize].1);
                    }
                    continue;
                }
                if pl.got.contains(&k) {
                    c.duplicates += 1;
                    if e.frame.to == Some(k as usize) {
                        addressee_got = true;
                    }
                    continue;
                }
                let corrupted;
                let message = match hear(&spec, &pl.queued.bytes, &pl.queued.message, rng, c) {
                    Heard::Lost => continue,
                    Heard::Detected => {
                        pl.detected = true;
                        continue;
                    }
                    Heard::Clean => &pl.queued.message,
                    Heard::Decoded(m) => {
                        corrupted = Arc::new(m);
                        &corrupted
                    }
                };
                if e.frame.to.is_some() {
                    pl.got.push(k);
                }
                if e.frame.to == Some(k as usize) {
                    addressee_got = true;
                }
                if air.len() < AIR_LIMIT {
                    air.push([from_p, positions[k as usize].1]);
                }
                deliver(Delivery {
                    to: positions[k as usize].0,
                    to_index: k as usize,
                    from_index: sender,
                    message,
                });
            }
            a.counters.add(&d);
            running.add(&d);
            addressee_got
        };
        let span = self.medium.advance(
            &new,
            until,
            &graph,
            self.access,
            0.0,
            self.acks,
            &mut self.rng,
            on_end,
        );
        let m = span.counters;
        let channel = RadioCounters {
            backoffs: m.backoffs,
            cca_busy: m.cca_busy,
            retries: m.retries,
            ..RadioCounters::default()
        };
        self.channel.add(&channel);
        running.add(&channel);
        // Finished frames: their fates counted by sender, a broadcast that a CRC rejected
        // resent as on the ideal radio.
        let mut resent = Vec::new();
        for &(i, fate) in &span.finished {
            let sender = span.frames[i].sender;
            if let Some(b) = self.on_medium.get_mut(sender) {
                *b = false;
            }
            let Some(pl) = self.payloads.get_mut(i).and_then(Option::take) else {
                continue;
            };
            let Some(a) = state.get_mut(sender) else {
                continue;
            };
            let mut d = RadioCounters::default();
            match fate {
                Fate::AccessFailed => d.access_failed += 1,
                Fate::NoAck => d.no_ack += 1,
                Fate::Sent => {}
            }
            // (An acknowledged frame is not: its addressee has it; a bystander's failed CRC
            // is the bystander's loss.)
            let acknowledged = span.frames[i].to.is_some();
            if pl.detected && pl.queued.tries < MAX_RESENDS && fate == Fate::Sent && !acknowledged {
                resent.push(sender);
                let mut q = pl.queued;
                q.tries += 1;
                a.queue.push_front(q);
                while a.queue.len() > QUEUE_LIMIT {
                    a.queue.pop_back();
                    d.dropped += 1;
                }
            }
            a.counters.add(&d);
            running.add(&d);
        }
        // The carried frames are the unfinished ones, in order: the payloads left.
        self.payloads.retain(Option::is_some);
        // Agents with a message waiting, ascending: the senders whose queue still holds one,
        // and those a resend made wait again (no other agent has a message queued).
        let pending = p.pending;
        pending.extend(
            senders
                .iter()
                .copied()
                .chain(resent)
                .filter(|&i| state.get(i).is_some_and(|a| !a.queue.is_empty())),
        );
        pending.sort_unstable();
        pending.dedup();
    }
}

#[cfg(test)]
mod tests;
