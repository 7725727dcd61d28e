//! The s-clique formation node program (§2.2, §3.1): one s-element's state and its
//! `on_period` / `on_receive` rules, with no radio, clock or randomness of its own (the
//! caller passes the period and the measured ranges). `snet_sim::programs` drives it over
//! the simulator's radio; the sequence of messages:
//!
//! 1. **Ranging** (periods `0 … RANGING_PERIODS − 1`): every s-element broadcasts a range request
//!    (X1000001) in period 0; each s-element that hears one answers with a range response
//!    (X1000010) carrying the distance it measured, one response per period. Every response
//!    is overheard by the responder's neighbours, so each s-element learns the distances to its
//!    neighbours and between pairs of them.
//! 2. **Election** (from period `RANGING_PERIODS`): the lowest-ID rule of
//!    [`crate::clique`]: a candidate whose smaller-ID neighbours have all decided, none as
//!    origin, asserts it is an origin (X1000011); a candidate that hears a neighbour's
//!    assertion joins it and says so with the snet extension "clique member" (X1000101).
//! 3. **Frames** (from period `RANGING_PERIODS + ELECTION_PERIODS`): each origin builds its
//!    local frame from the distances it heard, with [`clique_frame`], and
//!    lists the s-elements it locates (extension "located", X1000110).
//! 4. **Rule 2**: a member that no list names but that could build a frame announces it is
//!    eligible (extension X1000111); once every smaller-ID eligible neighbour has decided, it
//!    becomes an origin itself and publishes its own list; an eligible s-element that a list
//!    names joins that clique instead.
//!
//! Decided s-elements repeat their assertion, list or membership every period, so losses
//! delay the election but do not stall it. The phases follow a fixed schedule of periods.
//!
//! *Ranging renewals* ([`CliqueProgram::with_ranging_renewals`], snet's choice for a medium
//! that loses messages, e.g. to collisions on a shared channel): the range request is sent
//! again at [`RENEWED_REQUEST_AT`] (answered only by those that had not heard it), and an
//! s-element whose responses are all out sends them again, round robin, for the rest of the
//! ranging periods, so that a request or response lost at one listener is heard the next
//! time. Without them (the default, the thesis's schedule) one loss in ranging leaves a
//! distance out of a table for good.

use super::few_set::FewSet;
use super::heard::HeardDistances;
use super::{CliqueFrame, RangeTable, clique_frame};
use crate::ids::SElementId;
use crate::protocol::{Distance, Message, SElementCommand};
use std::collections::{BTreeMap, VecDeque};

/// Periods reserved for ranging before the election starts.
pub const RANGING_PERIODS: u64 = 64;

/// Periods of the rule-1 election; origins then publish their frames.
pub const ELECTION_PERIODS: u64 = 128;

/// Periods for the frames' "located" lists to arrive before rule-2 candidates announce
/// themselves, and again before they decide.
pub const RULE2_SETTLE: u64 = 16;

/// The ranging period in which an s-element with ranging renewals sends its range request
/// again (half-way through ranging: the responses to the first have mostly gone out).
pub const RENEWED_REQUEST_AT: u64 = RANGING_PERIODS / 2;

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
    /// The s-elements heard (its radio neighbours).
    neighbours: FewSet,
    /// The neighbours that announced a decision (as origin or member).
    decided: FewSet,
    /// Every distance heard, per pair; pairs heard more than once are averaged in arrival
    /// order when a table is made ([`Self::local_table`]).
    heard: HeardDistances,
    pending: VecDeque<(SElementId, f64)>,
    /// The origin whose "located" list named this s-element, if any.
    located_by: Option<SElementId>,
    /// Neighbours that announced rule-2 eligibility, and whether they have decided since.
    eligible: BTreeMap<SElementId, bool>,
    /// Boxed, as the renewals: an origin's alone (a quarter of the s-elements), 136 bytes
    /// that every program would carry inline.
    frame: Option<Box<CliqueFrame>>,
    /// The latest period seen, and the period of the last status change.
    now: u64,
    changed_at: u64,
    /// With ranging renewals, their state; `None`: the thesis's schedule (each response
    /// once).
    renewals: Option<Box<Renewals>>,
}

/// An s-element's ranging renewals ([`CliqueProgram::with_ranging_renewals`]).
#[derive(Clone, Debug, PartialEq)]
struct Renewals {
    /// The responses sent, `(asked, metres)`, in order.
    sent: Vec<(SElementId, f64)>,
    /// The next of them to send again.
    next: usize,
    /// The requesters answered or to answer (a renewed request is looked up on every
    /// reception).
    answered: FewSet,
}

impl CliqueProgram {
    /// A fresh program for s-element `id`.
    #[must_use]
    pub fn new(id: SElementId) -> Self {
        Self {
            id,
            status: Status::Candidate,
            neighbours: FewSet::default(),
            decided: FewSet::default(),
            heard: HeardDistances::default(),
            pending: VecDeque::new(),
            located_by: None,
            eligible: BTreeMap::new(),
            frame: None,
            now: 0,
            changed_at: 0,
            renewals: None,
        }
    }

    /// The same program with ranging renewals (the module doc).
    #[must_use]
    pub fn with_ranging_renewals(mut self) -> Self {
        self.renewals = Some(Box::new(Renewals {
            sent: Vec::new(),
            next: 0,
            answered: FewSet::default(),
        }));
        self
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
        self.neighbours.ids().iter().copied()
    }

    fn record(&mut self, a: SElementId, b: SElementId, d: f64) {
        self.heard.record(a, b, d);
    }

    fn become_origin(&mut self, rule2: bool) {
        self.set_status(Status::Origin { rule2 });
    }

    fn located_list(&mut self) -> Vec<SElementId> {
        if self.frame.is_none() {
            self.frame = self
                .local_table()
                .and_then(|t| clique_frame(&t, self.id))
                .map(Box::new);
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
        if period == 0 || (period == RENEWED_REQUEST_AT && self.renewals.is_some()) {
            return Some(msg(SElementCommand::RangeRequest));
        }
        if period < RANGING_PERIODS {
            let (asked, d) = match (self.pending.pop_front(), self.renewals.as_deref_mut()) {
                (Some(r), None) => r,
                (Some(r), Some(rn)) => {
                    rn.sent.push(r);
                    r
                }
                (None, Some(rn)) if !rn.sent.is_empty() => {
                    let r = rn.sent[rn.next % rn.sent.len()];
                    rn.next += 1;
                    r
                }
                (None, _) => return None,
            };
            let distance = Distance::from_metres(d).ok()?;
            return Some(msg(SElementCommand::RangeResponse { asked, distance }));
        }
        // Ranging is over: no response is sent any more, so the requests' list goes (its
        // room was 17 MB of 260 at 100 000 s-elements, heaptrack), and the distances' log
        // is merged.
        if self.pending.capacity() > 0 {
            self.pending = VecDeque::new();
        }
        self.heard.settle();
        // Rule 1: no smaller-ID neighbour undecided, none of them an origin.
        if self.status == Status::Candidate {
            let smaller_undecided = self
                .neighbours
                .below(self.id)
                .iter()
                .any(|&n| !self.decided.contains(n));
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
                if let Some(Renewals { answered, .. }) = self.renewals.as_deref_mut() {
                    if answered.contains(from) {
                        // A renewed request already answered (or whose answer waits):
                        // the round robin sends the answer again.
                        return;
                    }
                    answered.insert(from);
                }
                self.neighbours.insert(from);
                self.record(self.id, from, d.metres());
                if self.now < RANGING_PERIODS {
                    self.pending.push_back((from, d.metres()));
                }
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
            SElementCommand::Member { .. } => {
                self.decided.insert(from);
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
            | SElementCommand::Arrival { .. }
            | SElementCommand::Stripe { .. }
            | SElementCommand::Extremes { .. }
            | SElementCommand::Morphogens { .. }
            | SElementCommand::Frame { .. } => {}
        }
    }

    fn heard_origin(&mut self, from: SElementId) {
        self.decided.insert(from);
        if self.status == Status::Candidate {
            self.set_status(Status::Member(from));
        }
    }

    /// The distances this s-element has heard among itself and its neighbours, as a table.
    #[must_use]
    pub fn local_table(&self) -> Option<RangeTable> {
        let ids: Vec<SElementId> = std::iter::once(self.id)
            .chain(self.neighbours.ids().iter().copied())
            .collect();
        let mut t = RangeTable::new(ids).ok()?;
        let known = |x: SElementId| x == self.id || self.neighbours.contains(x);
        for ((a, b), sum, count) in self.heard.sums() {
            if known(a) && known(b) {
                t.insert(a, b, sum / f64::from(count)).ok()?;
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
            .as_deref()
            .cloned()
            .or_else(|| clique_frame(&self.local_table()?, self.id))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn request(from: u32) -> Message {
        Message::SElement {
            new: true,
            sender: SElementId(from),
            command: SElementCommand::RangeRequest,
        }
    }

    fn response_to(m: Option<Message>) -> Option<SElementId> {
        match m? {
            Message::SElement {
                command: SElementCommand::RangeResponse { asked, .. },
                ..
            } => Some(asked),
            _ => None,
        }
    }

    /// The thesis's schedule: one request, one response per request heard. With renewals:
    /// the request again at `RENEWED_REQUEST_AT`, a renewed request already answered not
    /// answered twice, and the responses sent again round robin once all are out.
    #[test]
    fn ranging_renewals_repeat_the_request_and_the_responses() {
        let mut plain = CliqueProgram::new(SElementId(5));
        let mut renew = CliqueProgram::new(SElementId(5)).with_ranging_renewals();
        for p in [&mut plain, &mut renew] {
            assert!(matches!(
                p.on_period(0),
                Some(Message::SElement {
                    command: SElementCommand::RangeRequest,
                    ..
                })
            ));
            p.on_receive(&request(1), 1.0);
            p.on_receive(&request(2), 1.5);
            p.on_receive(&request(1), 1.0);
        }
        // Plain: three requests heard, three responses (the repeat answered again), then
        // nothing.
        let got: Vec<_> = (1..6).map(|t| response_to(plain.on_period(t))).collect();
        let (one, two) = (Some(SElementId(1)), Some(SElementId(2)));
        assert_eq!(got, [one, two, one, None, None]);
        // Renewals: the repeat is not queued; after both responses, both again in turn.
        let got: Vec<_> = (1..7).map(|t| response_to(renew.on_period(t))).collect();
        assert_eq!(got, [one, two, one, two, one, two]);
        assert!(matches!(
            renew.on_period(RENEWED_REQUEST_AT),
            Some(Message::SElement {
                command: SElementCommand::RangeRequest,
                ..
            })
        ));
        assert!(response_to(plain.on_period(RENEWED_REQUEST_AT)).is_none());
        // Past ranging nothing of it goes out.
        assert!(response_to(renew.on_period(RANGING_PERIODS)).is_none());
    }
}
