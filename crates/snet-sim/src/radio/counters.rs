//! The radio's counters ([`RadioCounters`]): what one agent, one channel or a whole run sent,
//! received, lost and spent.

/// Counters of one agent or of the whole run.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct RadioCounters {
    /// Messages put on the air.
    pub sent: u64,
    /// Receptions attempted: for each message sent (each try, on the shared medium), every
    /// agent in range of the sender. Each ends delivered, lost, corrupted, collided or a
    /// duplicate: `receptions = delivered + lost + corrupted_detected + corrupted_undetected
    /// + collided + duplicates`.
    pub receptions: u64,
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
    /// Shared medium: receptions lost to a collision or to the receiver's own sending.
    #[serde(skip_serializing_if = "is_zero")]
    pub collided: u64,
    /// Shared medium: receptions of a retried frame that the receiver already had
    /// (discarded, as a MAC's sequence number would).
    #[serde(skip_serializing_if = "is_zero")]
    pub duplicates: u64,
    /// Shared medium: acknowledgements sent (their bits and energy are in `bits`, `energy`).
    #[serde(skip_serializing_if = "is_zero")]
    pub acks: u64,
    /// Shared medium: random backoffs drawn (CSMA/CA; this and the next two are counted for
    /// the channel, in its totals, not per agent).
    #[serde(skip_serializing_if = "is_zero")]
    pub backoffs: u64,
    /// Shared medium: clear channel assessments that found the channel busy.
    #[serde(skip_serializing_if = "is_zero")]
    pub cca_busy: u64,
    /// Shared medium: tries after a missing acknowledgement.
    #[serde(skip_serializing_if = "is_zero")]
    pub retries: u64,
    /// Shared medium: frames dropped after their retries went unacknowledged.
    #[serde(skip_serializing_if = "is_zero")]
    pub no_ack: u64,
    /// Shared medium: frames dropped by the access rule (the channel busy at every
    /// assessment).
    #[serde(skip_serializing_if = "is_zero")]
    pub access_failed: u64,
    /// Shared medium: time on the air (frames and acknowledgements), s.
    #[serde(skip_serializing_if = "is_zero_f64")]
    pub airtime: f64,
}

#[allow(clippy::trivially_copy_pass_by_ref)]
fn is_zero(x: &u64) -> bool {
    *x == 0
}

#[allow(clippy::trivially_copy_pass_by_ref)]
fn is_zero_f64(x: &f64) -> bool {
    *x == 0.0
}

impl RadioCounters {
    /// Adds `o`'s counts to these.
    pub fn add(&mut self, o: &RadioCounters) {
        self.sent += o.sent;
        self.receptions += o.receptions;
        self.delivered += o.delivered;
        self.lost += o.lost;
        self.corrupted_detected += o.corrupted_detected;
        self.corrupted_undetected += o.corrupted_undetected;
        self.dropped += o.dropped;
        self.bits += o.bits;
        self.energy += o.energy;
        self.collided += o.collided;
        self.duplicates += o.duplicates;
        self.acks += o.acks;
        self.backoffs += o.backoffs;
        self.cca_busy += o.cca_busy;
        self.retries += o.retries;
        self.no_ack += o.no_ack;
        self.access_failed += o.access_failed;
        self.airtime += o.airtime;
    }

    /// Adds what grew from `before` to `after` (counters of one agent, which only grow).
    pub(super) fn grow(&mut self, before: &RadioCounters, after: &RadioCounters) {
        self.sent += after.sent - before.sent;
        self.receptions += after.receptions - before.receptions;
        self.delivered += after.delivered - before.delivered;
        self.lost += after.lost - before.lost;
        self.corrupted_detected += after.corrupted_detected - before.corrupted_detected;
        self.corrupted_undetected += after.corrupted_undetected - before.corrupted_undetected;
        self.dropped += after.dropped - before.dropped;
        self.bits += after.bits - before.bits;
        self.energy += after.energy - before.energy;
        self.collided += after.collided - before.collided;
        self.duplicates += after.duplicates - before.duplicates;
        self.acks += after.acks - before.acks;
        self.backoffs += after.backoffs - before.backoffs;
        self.cca_busy += after.cca_busy - before.cca_busy;
        self.retries += after.retries - before.retries;
        self.no_ack += after.no_ack - before.no_ack;
        self.access_failed += after.access_failed - before.access_failed;
        self.airtime += after.airtime - before.airtime;
    }
}
