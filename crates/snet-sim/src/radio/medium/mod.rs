//! A shared radio medium (issue 23; not yet wired into [`super::Radio`]): frames that occupy
//! the air for their airtime, carrier sense and medium access, collisions at the receivers,
//! half-duplex radios, and acknowledged unicast with retries, over any span of time.
//!
//! Not yet wired, and why: at §2.2's radio (9 600 bit/s, a 10 ms period) a 72-bit message is
//! on the air 7.5 ms and IEEE 802.15.4's timing, derived from the bandwidth, is longer still
//! (a unit backoff period 8.3 ms, the assessment 3.3 ms, the turnaround 5 ms), so a frame's
//! access routinely outlasts its period: the simulator's radio must carry frames and their
//! backoffs across periods (one continuous schedule), not resolve each period alone.
//!
//! [`schedule`] runs the medium access of every frame of a span as a discrete-event
//! simulation in time order (ties by frame index, so the result depends only on the input and
//! the random stream): when each frame goes on the air, or that its sender gave up. The access
//! rules ([`Access`]): pure ALOHA (send at once), slotted ALOHA (at the next slot boundary),
//! non-persistent CSMA (send if the channel is sensed idle, else try again after a random
//! delay; Kleinrock and Tobagi, IEEE Trans. Commun. 23(12), 1975) and the unslotted CSMA/CA of
//! IEEE 802.15.4-2006 §7.5.1.4 ([`CsmaCa`]: random backoff of `0 … 2^BE − 1` unit backoff
//! periods, a clear channel assessment, `BE` raised after a busy one, failure after
//! `macMaxCSMABackoffs` busy ones). A frame sent to one receiver ([`Frame::to`]) may ask for an
//! acknowledgement ([`Acks`]): the receiver answers a clean frame after the turnaround time;
//! without an answer within the wait the sender tries again, through the access rule, up to
//! `macMaxFrameRetries` times.
//!
//! A receiver loses a frame (collision) when it is sending itself at any time during it
//! (half-duplex), or when any other transmission that reaches it ([`Graph::interferes`])
//! overlaps it in time: no capture. Carrier sense hears the same transmissions, after
//! `sense_delay` (the propagation delay, Kleinrock–Tobagi's `a` times the frame time).

mod air;

use air::{OnAir, busy, clean};
use rand::{Rng, RngExt};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// IEEE 802.15.4 unslotted CSMA/CA (§7.5.1.4) with its PHY timing in symbols.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CsmaCa {
    /// `macMinBE` (default 3).
    pub min_be: u8,
    /// `macMaxBE` (default 5).
    pub max_be: u8,
    /// `macMaxCSMABackoffs` (default 4).
    pub max_backoffs: u8,
    /// `aUnitBackoffPeriod`: 20 symbols, s.
    pub backoff_period: f64,
    /// The clear channel assessment: 8 symbols, s.
    pub cca: f64,
    /// `aTurnaroundTime`, receive to transmit: 12 symbols, s.
    pub turnaround: f64,
}

impl CsmaCa {
    /// The standard's defaults for a radio of `bandwidth` bit/s, with the symbol time
    /// `4 / bandwidth` (the 2.4 GHz O-QPSK PHY's 4 bits a symbol: 16 µs at 250 kbit/s; at
    /// §5's 9 600 bit/s a symbol lasts 417 µs, so a unit backoff period is 8.3 ms).
    #[must_use]
    pub fn ieee802154(bandwidth: f64) -> Self {
        let symbol = 4.0 / bandwidth;
        Self {
            min_be: 3,
            max_be: 5,
            max_backoffs: 4,
            backoff_period: 20.0 * symbol,
            cca: 8.0 * symbol,
            turnaround: 12.0 * symbol,
        }
    }
}

/// How a sender gets on the air.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Access {
    /// Pure ALOHA: send when ready.
    Aloha,
    /// Slotted ALOHA: send at the first slot boundary (multiples of `slot` s) at or after
    /// ready.
    Slotted {
        /// Slot length, s.
        slot: f64,
    },
    /// Non-persistent CSMA: sense when ready; idle: send; busy: sense again after an
    /// exponential delay of mean `retry_mean` s.
    NonPersistent {
        /// Mean of the delay after a busy channel, s.
        retry_mean: f64,
    },
    /// IEEE 802.15.4 unslotted CSMA/CA.
    CsmaCa(CsmaCa),
}

/// Acknowledged unicast (IEEE 802.15.4 §7.5.6.4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Acks {
    /// Airtime of an acknowledgement, s (11 bytes with the PHY header: 88 bits / bandwidth).
    pub airtime: f64,
    /// From the frame's end to the acknowledgement's start (`aTurnaroundTime`), s.
    pub turnaround: f64,
    /// How long the sender waits for it from the frame's end (`macAckWaitDuration`, 54
    /// symbols), s.
    pub wait: f64,
    /// `macMaxFrameRetries` (default 3).
    pub max_retries: u8,
}

impl Acks {
    /// The standard's values for a radio of `bandwidth` bit/s (symbol `4 / bandwidth`).
    #[must_use]
    pub fn ieee802154(bandwidth: f64) -> Self {
        let symbol = 4.0 / bandwidth;
        Self {
            airtime: 88.0 / bandwidth,
            turnaround: 12.0 * symbol,
            wait: 54.0 * symbol,
            max_retries: 3,
        }
    }
}

/// Who hears whom: `interferes[r]` lists the agents whose transmissions reach `r` (it
/// collides with them as a receiver and senses them as a sender); with `everyone`, every
/// transmission reaches every agent (one collision domain) and the lists are not read.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Graph {
    /// Per agent, the agents whose transmissions reach it.
    pub interferes: Vec<Vec<usize>>,
    /// One collision domain: every agent hears every other.
    pub everyone: bool,
}

impl Graph {
    /// One collision domain.
    #[must_use]
    pub fn everyone() -> Self {
        Self {
            interferes: Vec::new(),
            everyone: true,
        }
    }
}

/// One frame to send in the period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// Sender index.
    pub sender: usize,
    /// When it is ready, s from the period's start.
    pub ready: f64,
    /// Its airtime, s (bits / bandwidth).
    pub airtime: f64,
    /// Its one receiver, for acknowledged unicast; `None`: broadcast (never acknowledged).
    pub to: Option<usize>,
}

/// A transmission on the air.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transmission {
    /// The frame it carries (index into [`schedule`]'s `frames`).
    pub frame: usize,
    /// Sender index.
    pub sender: usize,
    /// Start, s.
    pub start: f64,
    /// End, s.
    pub end: f64,
    /// An acknowledgement (of `frame`, sent by its receiver), not the frame itself.
    pub ack: bool,
}

/// What became of a frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fate {
    /// On the air (its last attempt); acknowledged when it asked for it.
    Sent,
    /// The access rule gave up: the channel was busy at every assessment.
    AccessFailed,
    /// Every try went unacknowledged (`1 + max_retries` of them).
    NoAck,
}

/// The medium's counts of one period.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MacCounters {
    /// Random backoffs drawn (CSMA/CA) or delays after a busy channel (non-persistent CSMA).
    pub backoffs: u64,
    /// Channel assessments that found the channel busy.
    pub cca_busy: u64,
    /// Tries after a missing acknowledgement.
    pub retries: u64,
    /// Frames given up after their retries.
    pub no_ack: u64,
    /// Frames given up by the access rule.
    pub access_failed: u64,
    /// Sensing attempts, busy or idle (non-persistent CSMA's scheduling points; CSMA/CA's
    /// assessments).
    pub attempts: u64,
}

/// The medium access of one period: every transmission in start order, each frame's fate,
/// the counts.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Schedule {
    /// Transmissions (frames and acknowledgements) by start time.
    pub transmissions: Vec<Transmission>,
    /// Per frame.
    pub fates: Vec<Fate>,
    /// Counts.
    pub counters: MacCounters,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Step {
    /// The frame is ready for its (next) try: draw its backoff or sense.
    Ready,
    /// A clear channel assessment (its window ends now).
    Assess,
    /// It goes on the air now.
    Send,
    /// A transmission (index in `events` payload) ends.
    End,
}

#[derive(Clone, Copy, Debug)]
struct Try {
    nb: u8,
    be: u8,
    retries: u8,
}

/// Time in an order `BinaryHeap` accepts (`f64::total_cmp`).
#[derive(Clone, Copy, Debug)]
struct At(f64);
impl PartialEq for At {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o).is_eq()
    }
}
impl Eq for At {}
impl PartialOrd for At {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for At {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0)
    }
}

/// The event list: a min-heap by time, then step, then index, then insertion.
#[derive(Default)]
struct Events {
    heap: BinaryHeap<Reverse<(At, Step, usize, u64)>>,
    seq: u64,
}

impl Events {
    fn push(&mut self, t: f64, step: Step, i: usize) {
        self.seq += 1;
        self.heap.push(Reverse((At(t.max(0.0)), step, i, self.seq)));
    }

    fn pop(&mut self) -> Option<(f64, Step, usize)> {
        self.heap.pop().map(|Reverse((At(t), s, i, _))| (t, s, i))
    }
}

/// One period's medium access in progress.
struct Run<'a> {
    frames: &'a [Frame],
    graph: &'a Graph,
    access: Access,
    sense_delay: f64,
    acks: Option<Acks>,
    out: Schedule,
    air: OnAir,
    /// Each sender's frames still to go, in order.
    queue: Vec<std::collections::VecDeque<usize>>,
    tries: Vec<Try>,
    events: Events,
}

impl Run<'_> {
    /// Frame `i` is over with `fate` at `now`: its sender's next frame becomes ready.
    fn finish(&mut self, i: usize, fate: Fate, now: f64) {
        self.out.fates[i] = fate;
        let s = self.frames[i].sender;
        self.queue[s].pop_front();
        if let Some(&n) = self.queue[s].front() {
            self.events
                .push(self.frames[n].ready.max(now), Step::Ready, n);
        }
    }

    /// Frame `i`'s try went unacknowledged (seen at `now`, the frame's end or its
    /// acknowledgement's): try again after the wait, or give up.
    fn unacknowledged(&mut self, i: usize, now: f64, a: Acks) {
        if self.tries[i].retries >= a.max_retries {
            self.out.counters.no_ack += 1;
            self.finish(i, Fate::NoAck, now);
        } else {
            self.out.counters.retries += 1;
            self.tries[i] = Try {
                nb: 0,
                be: 0,
                retries: self.tries[i].retries + 1,
            };
            let end = self
                .out
                .transmissions
                .iter()
                .rev()
                .find(|t| t.frame == i && !t.ack);
            let again = end.map_or(now, |t| t.end + a.wait).max(now);
            self.events.push(again, Step::Ready, i);
        }
    }

    fn ready(&mut self, i: usize, now: f64, rng: &mut impl Rng) {
        match self.access {
            Access::Aloha => self.events.push(now, Step::Send, i),
            Access::Slotted { slot } => {
                let at = (now / slot).ceil() * slot;
                self.events.push(at, Step::Send, i);
            }
            Access::NonPersistent { retry_mean } => {
                self.out.counters.attempts += 1;
                let s = self.frames[i].sender;
                let txs = &self.out.transmissions;
                if busy(txs, &self.air, self.graph, s, (now, now), self.sense_delay) {
                    self.out.counters.cca_busy += 1;
                    self.out.counters.backoffs += 1;
                    let u: f64 = rng.random();
                    self.events
                        .push(now - retry_mean * (1.0 - u).ln(), Step::Ready, i);
                } else {
                    self.events.push(now, Step::Send, i);
                }
            }
            Access::CsmaCa(c) => {
                if self.tries[i].be == 0 {
                    self.tries[i].be = c.min_be;
                }
                self.out.counters.backoffs += 1;
                let slots = (1u32 << self.tries[i].be) - 1;
                let k = rng.random_range(0..=slots);
                let cca_end = now + f64::from(k) * c.backoff_period + c.cca;
                self.events.push(cca_end, Step::Assess, i);
            }
        }
    }

    fn assess(&mut self, i: usize, now: f64) {
        let Access::CsmaCa(c) = self.access else {
            return;
        };
        self.out.counters.attempts += 1;
        let s = self.frames[i].sender;
        let window = (now - c.cca, now);
        let txs = &self.out.transmissions;
        if busy(txs, &self.air, self.graph, s, window, self.sense_delay) {
            self.out.counters.cca_busy += 1;
            self.tries[i].nb += 1;
            self.tries[i].be = (self.tries[i].be + 1).min(c.max_be);
            if self.tries[i].nb > c.max_backoffs {
                self.out.counters.access_failed += 1;
                self.finish(i, Fate::AccessFailed, now);
            } else {
                self.events.push(now, Step::Ready, i);
            }
        } else {
            self.events.push(now + c.turnaround, Step::Send, i);
        }
    }

    fn send(&mut self, frame: usize, sender: usize, start: f64, airtime: f64, ack: bool) {
        let k = self.out.transmissions.len();
        self.out.transmissions.push(Transmission {
            frame,
            sender,
            start,
            end: start + airtime,
            ack,
        });
        self.air.add(&self.out.transmissions, k);
        self.events.push(start + airtime, Step::End, k);
    }

    fn end(&mut self, k: usize, now: f64) {
        let t = self.out.transmissions[k];
        let f = self.frames[t.frame];
        let txs = &self.out.transmissions;
        match (t.ack, f.to, self.acks) {
            // An acknowledgement ends: the try succeeded if the frame's sender got it.
            (true, _, Some(a)) => {
                if clean(txs, &self.air, self.graph, f.sender, k) {
                    self.finish(t.frame, Fate::Sent, now);
                } else {
                    self.unacknowledged(t.frame, now, a);
                }
            }
            (false, Some(r), Some(a)) => {
                if clean(txs, &self.air, self.graph, r, k) {
                    // The receiver answers after the turnaround, without carrier sense.
                    let start = (now + a.turnaround).max(self.air.busy_until(txs, r));
                    self.send(t.frame, r, start, a.airtime, true);
                } else {
                    self.unacknowledged(t.frame, now, a);
                }
            }
            // A broadcast, or no acknowledgements: sent once it is on the air.
            _ => self.finish(t.frame, Fate::Sent, now),
        }
    }
}

/// Runs the medium access of `frames` on `graph` with `access`, `sense_delay` (s) and `acks`
/// (for frames with a receiver), drawing from `rng`. A sender's frames go out one at a time
/// in the order given (a frame is not ready before its sender's previous one is over).
pub fn schedule(
    frames: &[Frame],
    graph: &Graph,
    access: Access,
    sense_delay: f64,
    acks: Option<Acks>,
    rng: &mut impl Rng,
) -> Schedule {
    let agents = frames
        .iter()
        .map(|f| f.sender.max(f.to.unwrap_or(0)) + 1)
        .chain(std::iter::once(graph.interferes.len()))
        .max()
        .unwrap_or(0);
    let mut run = Run {
        frames,
        graph,
        access,
        sense_delay,
        acks,
        out: Schedule {
            transmissions: Vec::new(),
            fates: vec![Fate::AccessFailed; frames.len()],
            counters: MacCounters::default(),
        },
        air: OnAir::new(agents),
        queue: vec![std::collections::VecDeque::new(); agents],
        tries: vec![
            Try {
                nb: 0,
                be: 0,
                retries: 0,
            };
            frames.len()
        ],
        events: Events::default(),
    };
    for (i, f) in frames.iter().enumerate() {
        run.queue[f.sender].push_back(i);
    }
    for q in &run.queue {
        if let Some(&i) = q.front() {
            run.events.push(frames[i].ready, Step::Ready, i);
        }
    }
    while let Some((now, step, i)) = run.events.pop() {
        match step {
            Step::Ready => run.ready(i, now, rng),
            Step::Assess => run.assess(i, now),
            Step::Send => {
                let f = frames[i];
                run.send(i, f.sender, now, f.airtime, false);
            }
            Step::End => run.end(i, now),
        }
    }
    let mut out = run.out;
    // Start order; equal starts in the order they were made (a stable sort).
    out.transmissions
        .sort_by(|a, b| a.start.total_cmp(&b.start));
    out
}

/// Per transmission of `s` ([`Schedule::transmissions`] order), whether receiver `r` got it
/// cleanly on `graph`: the half-duplex and collision rules of the module doc. Whether `r` is
/// in range of each sender at all is the caller's to say.
#[must_use]
pub fn received_by(s: &Schedule, graph: &Graph, r: usize) -> Vec<bool> {
    let agents = s
        .transmissions
        .iter()
        .map(|t| t.sender + 1)
        .chain([graph.interferes.len(), r + 1])
        .max()
        .unwrap_or(0);
    let mut air = OnAir::new(agents);
    for k in 0..s.transmissions.len() {
        air.add(&s.transmissions, k);
    }
    (0..s.transmissions.len())
        .map(|k| clean(&s.transmissions, &air, graph, r, k))
        .collect()
}

#[cfg(test)]
mod tests;
