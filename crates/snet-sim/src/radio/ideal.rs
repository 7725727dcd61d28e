//! The ideal radio's sender (§2.2): each sender's queue goes out within its bandwidth budget
//! for the period to every agent within range, through loss and bit errors. The sequential
//! period and the parallel one ([`super::Radio::period_grouped`]) both send through it.

use super::neighbours::Lookup;
use super::reception::{Heard, hear};
use super::{AgentRadio, MAX_RESENDS, QUEUE_LIMIT, Queued, Radio};
use crate::rng::{Purpose, stream};
use crate::scenario::RadioSpec;
use snet_core::ids::AgentId;
use snet_core::math::Point;
use snet_core::protocol::Message;
use std::sync::Arc;

/// What every sender of one ideal-radio period shares: the spec, the seed and purpose of the
/// streams, the energy per bit and the period's bit budget.
#[derive(Clone, Copy)]
pub(super) struct SendContext {
    spec: RadioSpec,
    seed: u64,
    energy_per_bit: f64,
    purpose: Purpose,
    budget: u64,
}

impl SendContext {
    pub(super) fn of(radio: &Radio) -> Self {
        Self {
            spec: radio.spec,
            seed: radio.seed,
            energy_per_bit: radio.energy_per_bit,
            purpose: radio.purpose,
            budget: (radio.spec.bandwidth * radio.spec.period).floor() as u64,
        }
    }

    /// Sender `i` (agent state `a`) sends what its budget allows this period to every agent
    /// within range, through loss and bit errors; `emit(receiver index, message)` for each
    /// reception, in receiver order, message by message. Counts into `a`; returns whether a
    /// message still waits. The one place the ideal radio sends: the sequential period and
    /// the parallel one ([`Radio::period_grouped`]) both call it.
    pub(super) fn send_queue(
        &self,
        a: &mut AgentRadio,
        i: usize,
        positions: &[(AgentId, Point)],
        lookup: &Lookup<'_>,
        near: &mut Vec<u32>,
        mut emit: impl FnMut(usize, &Arc<Message>),
    ) -> bool {
        let (from, p) = positions[i];
        let spec = &self.spec;
        // Budget this period plus what was saved while a long message waited: a message
        // longer than one period's budget goes out once enough has accumulated.
        let mut avail = self.budget + a.credit;
        let mut resend = Vec::new();
        while let Some(q) = a.queue.front() {
            let bits = 8 * q.bytes.len() as u64;
            if bits > avail {
                break;
            }
            let Some(q) = a.queue.pop_front() else {
                break;
            };
            let Queued {
                bytes,
                message: sent,
                tries,
                to,
            } = q;
            avail -= bits;
            let rng = a
                .rng
                .get_or_insert_with(|| stream(self.seed, Some(from), self.purpose));
            let c = &mut a.counters;
            c.sent += 1;
            c.bits += bits;
            c.energy += bits as f64 * self.energy_per_bit;
            let mut detected = false;
            for &k in lookup.within(positions, i, &p, spec.range, near) {
                let k = k as usize;
                if positions[k].0 == from {
                    continue;
                }
                c.receptions += 1;
                match hear(spec, &bytes, &sent, rng, c) {
                    Heard::Lost => {}
                    Heard::Detected => detected = true,
                    Heard::Clean => emit(k, &sent),
                    Heard::Decoded(m) => emit(k, &Arc::new(m)),
                }
            }
            if detected && tries < MAX_RESENDS {
                resend.push(Queued {
                    bytes,
                    message: sent,
                    tries: tries + 1,
                    to,
                });
            }
        }
        // Detected corruptions are resent next period, ahead of newer messages.
        for r in resend.into_iter().rev() {
            a.queue.push_front(r);
        }
        while a.queue.len() > QUEUE_LIMIT {
            a.queue.pop_back();
            a.counters.dropped += 1;
        }
        // Credit carries over only while something waits, and never beyond one budget plus
        // the longest waiting message (so an idle agent cannot save up a burst).
        match a.queue.front().map(|q| 8 * q.bytes.len() as u64) {
            Some(bits) => {
                a.credit = avail.min(bits.max(self.budget));
                true
            }
            None => {
                a.credit = 0;
                false
            }
        }
    }
}
