//! A shared radio medium (issue 23): frames that occupy the air for their airtime, carrier
//! sense and medium access, collisions at the receivers, half-duplex radios, and
//! acknowledged unicast with retries, over any span of time. The radio uses it on
//! `[radio] medium = "shared"` through [`Medium`], one continuous schedule: at §2.2's radio
//! (9 600 bit/s, a 10 ms period) a 72-bit message is on the air 7.5 ms and IEEE 802.15.4's
//! timing, derived from the bandwidth, is longer still (a unit backoff period 8.3 ms, the
//! assessment 3.3 ms, the turnaround 5 ms), so a frame's access routinely outlasts its
//! period and is carried into the next.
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
//! (half-duplex), or when any other transmission that reaches it ([`Graph::reaching`])
//! overlaps it in time: no capture. Carrier sense hears the same transmissions, after
//! `sense_delay` (the propagation delay, Kleinrock–Tobagi's `a` times the frame time).

mod air;
mod engine;
mod graph;

use air::{OnAir, clean};
pub use engine::{Ended, Medium, Span};
pub use graph::{Disc, Graph};
use rand::Rng;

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

/// Runs the medium access of `frames` on `graph` with `access`, `sense_delay` (s) and `acks`
/// (for frames with a receiver), drawing from `rng`, to the end: [`Medium::advance`] over all
/// time, with an acknowledged frame's receiver (and an acknowledgement's) judged by the
/// collision rules alone. A sender's frames go out one at a time in the order given (a frame
/// is not ready before its sender's previous one is over).
pub fn schedule(
    frames: &[Frame],
    graph: &Graph<'_>,
    access: Access,
    sense_delay: f64,
    acks: Option<Acks>,
    rng: &mut impl Rng,
) -> Schedule {
    let mut medium = Medium::new();
    let span = medium.advance(
        frames,
        f64::INFINITY,
        graph,
        access,
        sense_delay,
        acks,
        rng,
        |e| e.addressee.is_none_or(|r| e.clean_at(r)),
    );
    let mut fates = vec![Fate::AccessFailed; frames.len()];
    for &(i, f) in &span.finished {
        fates[i] = f;
    }
    let mut transmissions = span.transmissions.clone();
    // Start order; equal starts in the order they were made (a stable sort).
    transmissions.sort_by(|a, b| a.start.total_cmp(&b.start));
    Schedule {
        transmissions,
        fates,
        counters: span.counters,
    }
}

/// Per transmission of `s` ([`Schedule::transmissions`] order), whether receiver `r` got it
/// cleanly on `graph`: the half-duplex and collision rules of the module doc. Whether `r` is
/// in range of each sender at all is the caller's to say.
#[must_use]
pub fn received_by(s: &Schedule, graph: &Graph<'_>, r: usize) -> Vec<bool> {
    let agents = s
        .transmissions
        .iter()
        .map(|t| t.sender + 1)
        .chain([graph.agents(), r + 1])
        .max()
        .unwrap_or(0);
    let mut air = OnAir::default();
    air.reset(agents, graph);
    for k in 0..s.transmissions.len() {
        air.add(&s.transmissions, k, graph);
    }
    (0..s.transmissions.len())
        .map(|k| clean(&s.transmissions, &air, graph, r, k, None))
        .collect()
}

#[cfg(test)]
mod tests;
