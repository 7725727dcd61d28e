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
//! next period), a message that decodes but differs from what was sent is an undetected one.
//! Energy is counted as [`ENERGY_PER_BIT`] joules per bit sent.

use crate::rng::{Purpose, stream};
use crate::scenario::RadioSpec;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use snet_core::ids::AgentId;
use snet_core::math::Point;
use snet_core::protocol::{Message, decode, encode};
use std::collections::{BTreeMap, VecDeque};

/// Messages an agent keeps waiting when its bandwidth is used up.
pub const QUEUE_LIMIT: usize = 4;

/// Radio energy per bit sent, J (a nominal value: the thesis gives no device figures).
pub const ENERGY_PER_BIT: f64 = 1e-7;

/// Counters of one agent or of the whole run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RadioCounters {
    /// Messages put on the air.
    pub sent: u64,
    /// Receptions that decoded to the message sent.
    pub delivered: u64,
    /// Receptions lost.
    pub lost: u64,
    /// Receptions whose CRC failed (discarded; the sender resends).
    pub corrupted_detected: u64,
    /// Receptions that decoded to a different message.
    pub corrupted_undetected: u64,
    /// Messages dropped from a full queue.
    pub dropped: u64,
    /// Bits put on the air.
    pub bits: u64,
    /// Energy spent sending, J.
    pub energy: f64,
}

impl RadioCounters {
    fn add(&mut self, o: &RadioCounters) {
        self.sent += o.sent;
        self.delivered += o.delivered;
        self.lost += o.lost;
        self.corrupted_detected += o.corrupted_detected;
        self.corrupted_undetected += o.corrupted_undetected;
        self.dropped += o.dropped;
        self.bits += o.bits;
        self.energy += o.energy;
    }
}

/// One received message.
#[derive(Clone, Debug, PartialEq)]
pub struct Reception {
    /// Receiver.
    pub to: AgentId,
    /// The message as decoded (its sender is in it).
    pub message: Message,
}

/// The radio of one run.
pub struct Radio {
    spec: RadioSpec,
    seed: u64,
    queues: BTreeMap<AgentId, VecDeque<(Vec<u8>, Message)>>,
    rngs: BTreeMap<AgentId, ChaCha8Rng>,
    counters: BTreeMap<AgentId, RadioCounters>,
    /// Unused sending budget carried over while a message waits (bits).
    credit: BTreeMap<AgentId, u64>,
}

impl Radio {
    /// A radio with the scenario's parameters; random draws come from per-sender streams of
    /// `seed`.
    #[must_use]
    pub fn new(spec: RadioSpec, seed: u64) -> Self {
        Self {
            spec,
            seed,
            queues: BTreeMap::new(),
            rngs: BTreeMap::new(),
            counters: BTreeMap::new(),
            credit: BTreeMap::new(),
        }
    }

    /// Counters of one agent.
    #[must_use]
    pub fn counters(&self, agent: AgentId) -> RadioCounters {
        self.counters.get(&agent).copied().unwrap_or_default()
    }

    /// Counters summed over all agents.
    #[must_use]
    pub fn totals(&self) -> RadioCounters {
        let mut t = RadioCounters::default();
        for c in self.counters.values() {
            t.add(c);
        }
        t
    }

    /// One period: queue each agent's new message, send within bandwidth, deliver to agents in
    /// range at `positions` (world frame), apply loss and bit errors, decode. Receptions come
    /// back in (sender, receiver) order.
    pub fn period(
        &mut self,
        positions: &[(AgentId, Point)],
        outbox: Vec<Message>,
    ) -> Vec<Reception> {
        for m in outbox {
            let from = m.sender();
            let Ok(bytes) = encode(&m) else { continue };
            let q = self.queues.entry(from).or_default();
            q.push_back((bytes, m));
            while q.len() > QUEUE_LIMIT {
                q.pop_front();
                self.counters.entry(from).or_default().dropped += 1;
            }
        }
        let grid = Grid::new(positions, self.spec.range);
        let budget = (self.spec.bandwidth * self.spec.period).floor() as u64;
        let mut out = Vec::new();
        let senders: Vec<AgentId> = self.queues.keys().copied().collect();
        for from in senders {
            let Some(&(_, p)) = positions.iter().find(|(a, _)| *a == from) else {
                continue;
            };
            // Budget this period plus what was saved while a long message waited: a message
            // longer than one period's budget goes out once enough has accumulated.
            let mut avail = budget + self.credit.get(&from).copied().unwrap_or(0);
            let mut resend = Vec::new();
            while let Some(q) = self.queues.get_mut(&from) {
                let Some((bytes, _)) = q.front() else { break };
                let bits = 8 * bytes.len() as u64;
                if bits > avail {
                    break;
                }
                let Some((bytes, sent)) = q.pop_front() else {
                    break;
                };
                avail -= bits;
                let seed = self.seed;
                let rng = self
                    .rngs
                    .entry(from)
                    .or_insert_with(|| stream(seed, Some(from), Purpose::Radio));
                let c = self.counters.entry(from).or_default();
                c.sent += 1;
                c.bits += bits;
                c.energy += bits as f64 * ENERGY_PER_BIT;
                let mut detected = false;
                for to in grid.within(positions, &p, self.spec.range) {
                    if to == from {
                        continue;
                    }
                    if rng.random::<f64>() < self.spec.loss {
                        c.lost += 1;
                        continue;
                    }
                    let mut rx = bytes.clone();
                    if self.spec.bit_error_rate > 0.0 {
                        for b in rx.iter_mut() {
                            for k in 0..8 {
                                if rng.random::<f64>() < self.spec.bit_error_rate {
                                    *b ^= 1 << k;
                                }
                            }
                        }
                    }
                    match decode(&rx) {
                        Ok(m) if m == sent => {
                            c.delivered += 1;
                            out.push(Reception { to, message: m });
                        }
                        Ok(m) => {
                            c.corrupted_undetected += 1;
                            out.push(Reception { to, message: m });
                        }
                        Err(_) => {
                            c.corrupted_detected += 1;
                            detected = true;
                        }
                    }
                }
                if detected {
                    resend.push((bytes, sent));
                }
            }
            // Credit carries over only while something waits, and never beyond one budget plus
            // the longest waiting message (so an idle agent cannot save up a burst).
            let waiting = self
                .queues
                .get(&from)
                .and_then(|q| q.front())
                .map(|(b, _)| 8 * b.len() as u64);
            match waiting {
                Some(bits) => {
                    self.credit.insert(from, avail.min(bits.max(budget)));
                }
                None => {
                    self.credit.remove(&from);
                }
            }
            // Detected corruptions are resent next period, ahead of newer messages.
            if let Some(q) = self.queues.get_mut(&from) {
                for r in resend.into_iter().rev() {
                    q.push_front(r);
                }
                while q.len() > QUEUE_LIMIT {
                    q.pop_back();
                    self.counters.entry(from).or_default().dropped += 1;
                }
            }
        }
        out
    }
}

/// Agents bucketed into square cells of side `range`.
struct Grid {
    cells: BTreeMap<(i64, i64), Vec<usize>>,
}

impl Grid {
    fn key(p: &Point, range: f64) -> (i64, i64) {
        ((p.x / range).floor() as i64, (p.y / range).floor() as i64)
    }

    fn new(positions: &[(AgentId, Point)], range: f64) -> Self {
        let mut cells: BTreeMap<(i64, i64), Vec<usize>> = BTreeMap::new();
        for (i, (_, p)) in positions.iter().enumerate() {
            cells.entry(Self::key(p, range)).or_default().push(i);
        }
        Self { cells }
    }

    /// Agents strictly within `range` of `p`, in position order.
    fn within(&self, positions: &[(AgentId, Point)], p: &Point, range: f64) -> Vec<AgentId> {
        let (cx, cy) = Self::key(p, range);
        let mut idx = Vec::new();
        for dy in -1..=1 {
            for dx in -1..=1 {
                if let Some(v) = self.cells.get(&(cx + dx, cy + dy)) {
                    idx.extend(
                        v.iter()
                            .copied()
                            .filter(|&i| (positions[i].1 - p).norm() < range),
                    );
                }
            }
        }
        idx.sort_unstable();
        idx.into_iter().map(|i| positions[i].0).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use snet_core::ids::SElementId;
    use snet_core::protocol::SElementCommand;

    fn spec(loss: f64, ber: f64, bandwidth: f64) -> RadioSpec {
        RadioSpec {
            range: 2.0,
            bandwidth,
            loss,
            bit_error_rate: ber,
            period: 0.01,
        }
    }

    fn layout(n: u16, seed: u64) -> Vec<(AgentId, Point)> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|i| {
                (
                    AgentId::SElement(SElementId(i)),
                    Point::new(10.0 * rng.random::<f64>(), 10.0 * rng.random::<f64>()),
                )
            })
            .collect()
    }

    fn request(i: u16) -> Message {
        Message::SElement {
            new: true,
            sender: SElementId(i),
            command: SElementCommand::RangeRequest,
        }
    }

    fn everyone(n: u16) -> Vec<Message> {
        (0..n).map(request).collect()
    }

    #[test]
    fn perfect_radio_reaches_exactly_the_agents_in_range() {
        let pos = layout(60, 1);
        let mut radio = Radio::new(spec(0.0, 0.0, 1e6), 9);
        let rx = radio.period(&pos, everyone(60));
        let mut expected = 0;
        for (a, pa) in &pos {
            for (b, pb) in &pos {
                if a != b && (pa - pb).norm() < 2.0 {
                    expected += 1;
                    assert!(
                        rx.iter().any(|r| r.to == *b && r.message.sender() == *a),
                        "{a} → {b}"
                    );
                }
            }
        }
        assert_eq!(rx.len(), expected);
        let t = radio.totals();
        assert_eq!(
            (t.sent, t.delivered, t.lost, t.dropped),
            (60, expected as u64, 0, 0)
        );
        assert_eq!(t.bits, 60 * 40);
    }

    #[test]
    fn loss_probability_is_honoured() {
        let pos = layout(40, 2);
        let mut radio = Radio::new(spec(0.3, 0.0, 1e6), 3);
        for _ in 0..200 {
            radio.period(&pos, everyone(40));
        }
        let t = radio.totals();
        let share = t.lost as f64 / (t.lost + t.delivered) as f64;
        assert!(
            (share - 0.3).abs() < 0.02,
            "lost share {share} of {}",
            t.lost + t.delivered
        );
    }

    #[test]
    fn bit_errors_hit_the_real_bytes_and_the_crc_catches_them() {
        let pos = layout(40, 4);
        let ber = 0.005;
        let mut radio = Radio::new(spec(0.0, ber, 1e6), 5);
        for _ in 0..200 {
            radio.period(&pos, everyone(40));
        }
        let t = radio.totals();
        let receptions = (t.delivered + t.corrupted_detected + t.corrupted_undetected) as f64;
        let corrupted = (t.corrupted_detected + t.corrupted_undetected) as f64 / receptions;
        // A 40-bit message survives with probability (1 − BER)⁴⁰.
        let expect = 1.0 - (1.0 - ber).powi(40);
        assert!(
            (corrupted - expect).abs() < 0.02,
            "corrupted {corrupted}, expected {expect}"
        );
        // Single flips are always detected; undetected ones need ≥ 2 flips and a CRC collision.
        assert!(t.corrupted_undetected * 100 < t.corrupted_detected, "{t:?}");
    }

    #[test]
    fn bandwidth_queues_then_drops() {
        let pos = layout(2, 6);
        // 100 bits per 0.01 s period: two 40-bit messages.
        let mut radio = Radio::new(spec(0.0, 0.0, 10_000.0), 7);
        let burst: Vec<Message> = (0..7).map(|_| request(0)).collect();
        radio.period(&pos, burst);
        let c = radio.counters(AgentId::SElement(SElementId(0)));
        assert_eq!(
            (c.sent, c.dropped),
            (2, 3),
            "the queue keeps 4, the budget sends 2"
        );
        radio.period(&pos, vec![]);
        let c = radio.counters(AgentId::SElement(SElementId(0)));
        assert_eq!((c.sent, c.dropped), (4, 3), "the other 2 go next period");
        radio.period(&pos, vec![]);
        assert_eq!(radio.counters(AgentId::SElement(SElementId(0))).sent, 4);
    }

    #[test]
    fn a_message_longer_than_one_budget_goes_out_later() {
        use snet_core::ids::RobotId;
        use snet_core::protocol::{Coord, RobotCommand};
        let pos = vec![
            (AgentId::Robot(RobotId(0)), Point::new(0.0, 0.0)),
            (AgentId::SElement(SElementId(1)), Point::new(1.0, 0.0)),
        ];
        // 9600 bit/s and 0.01 s periods: 96 bits per period; talk-to-origin is 17 bytes.
        let mut radio = Radio::new(spec(0.0, 0.0, 9600.0), 1);
        let m = Message::Robot {
            new: true,
            sender: RobotId(0),
            command: RobotCommand::TalkToOrigin {
                first: (SElementId(1), Coord(1), Coord(2)),
                second: (SElementId(2), Coord(3), Coord(4)),
            },
        };
        assert!(
            radio.period(&pos, vec![m.clone()]).is_empty(),
            "136 bits do not fit 96"
        );
        let rx = radio.period(&pos, vec![]);
        assert_eq!(rx.len(), 1, "sent with two periods' budget");
        assert_eq!(rx[0].message, m);
        assert_eq!(radio.totals().sent, 1);
    }

    #[test]
    fn same_seed_same_receptions() {
        let pos = layout(30, 8);
        let run = || {
            let mut radio = Radio::new(spec(0.2, 0.01, 1e6), 11);
            (0..20)
                .flat_map(|_| radio.period(&pos, everyone(30)))
                .collect::<Vec<_>>()
        };
        assert_eq!(run(), run());
    }
}
