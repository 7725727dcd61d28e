//! When the nodes of a flooding network send (the distributed Eikonal, the Home flood): a
//! node whose value changed sends it in the next period, and repeats it every
//! [`Schedule::every`] periods, [`Schedule::times`] times after its last change, so that a
//! lost message delays the flood but does not cut it; then it falls silent.
//!
//! The schedules of every flooding layer are here, in one place ([`EIKONAL`], [`HOME`]);
//! the s-clique formation's own renewals are snet-core's
//! ([`snet_core::clique::program::RENEWALS`]).

use snet_core::ids::SElementId;
use snet_core::protocol::{Message, SElementCommand};

/// How often and how many times a node repeats an unchanged value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Schedule {
    /// Periods between repeats of an unchanged value.
    pub every: u64,
    /// Repeats of a value after its last change.
    pub times: u64,
}

impl Schedule {
    /// Periods after its last change in which a node may still send: its last repeat.
    #[must_use]
    pub const fn span(self) -> u64 {
        self.every * self.times
    }
}

/// The distributed Eikonal's schedule (§3.3.1): arrival times repeat every 16 periods, 4 times.
pub const EIKONAL: Schedule = Schedule {
    every: 16,
    times: 4,
};

/// The Home flood's schedule (§5.3): extremes repeat every 16 periods, twice.
pub const HOME: Schedule = Schedule {
    every: 16,
    times: 2,
};

/// One node's send state under a [`Schedule`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Renewal {
    /// The period of its last change (`None`: no value yet).
    at: Option<u64>,
    /// The change is still unsent.
    fresh: bool,
}

impl Renewal {
    /// The node's value changed in period `now`.
    pub fn mark(&mut self, now: u64) {
        *self = Self {
            at: Some(now),
            fresh: true,
        };
    }

    /// Whether the node sends in period `now` (`Some(true)`: its value is new, `Some(false)`:
    /// a renewal); a change counts as sent once due.
    pub fn due(&mut self, now: u64, s: Schedule) -> Option<bool> {
        let at = self.at?;
        let age = now.saturating_sub(at);
        let renew = age > 0 && age.is_multiple_of(s.every) && age / s.every <= s.times;
        let fresh = self.fresh;
        self.fresh = false;
        (fresh || renew).then_some(fresh)
    }

    /// What a flooding node `me` broadcasts in period `now` under `s`: `command()` (its value),
    /// marked new when it changed since it last sent; `None` when nothing is due or the node
    /// has nothing to say yet (a due change then still counts as sent).
    pub fn message(
        &mut self,
        me: SElementId,
        now: u64,
        s: Schedule,
        command: impl FnOnce() -> Option<SElementCommand>,
    ) -> Option<Message> {
        let new = self.due(now, s)?;
        Some(Message::SElement {
            new,
            sender: me,
            command: command()?,
        })
    }

    /// Nothing left to send after period `now`.
    #[must_use]
    pub fn settled(&self, now: u64, s: Schedule) -> bool {
        !self.fresh && self.at.is_none_or(|a| now.saturating_sub(a) > s.span())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A change is sent at once, renewed at ages 4 and 8 (every 4, twice), then silent.
    #[test]
    fn changes_are_sent_then_renewed_then_silent() {
        let s = Schedule { every: 4, times: 2 };
        let mut r = Renewal::default();
        assert!(
            r.settled(0, s),
            "a node without a value has nothing to send"
        );
        r.mark(3);
        let sends: Vec<(u64, bool)> = (3..16)
            .filter_map(|now| Some((now, r.due(now, s)?)))
            .collect();
        assert_eq!(sends, vec![(3, true), (7, false), (11, false)]);
        assert!(!r.settled(11, s) && r.settled(12, s));
    }

    /// A change while renewing restarts the schedule from the change.
    #[test]
    fn a_new_change_restarts_the_renewals() {
        let s = Schedule { every: 4, times: 1 };
        let mut r = Renewal::default();
        r.mark(0);
        assert_eq!(r.due(0, s), Some(true));
        r.mark(2);
        assert_eq!(r.due(2, s), Some(true));
        assert_eq!(r.due(4, s), None, "age 2 from the last change");
        assert_eq!(r.due(6, s), Some(false));
        assert!(r.settled(7, s));
    }
}
