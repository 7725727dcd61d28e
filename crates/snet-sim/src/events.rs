//! The event list of the §2.4 discrete-event loop with a fixed time step.
//!
//! Each event has an agent ID, an event type and a time code: every step, or a scheduled step
//! (times in seconds are turned into step indices by the caller, so they compare exactly). At
//! the start of a step [`EventList::due`] copies the events to run into a temporary list, in a
//! deterministic order: every-step events first (the thesis puts them "at the head of the
//! event queue"), then the scheduled ones of this step and any late ones; within each group by
//! (type, agent, insertion sequence).

use crate::world::TurnDirection;
use snet_core::ids::AgentId;
use std::collections::BTreeMap;

/// The event types of §2.4, in the order they run within a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum EventKind {
    /// Run the s-elements' programs (communication, frames, local computation).
    RunSElements,
    /// Run the robots' behaviours (they may add primitive events).
    RunRobots,
    /// Turn at the maximum rotational speed.
    Turn(TurnDirection),
    /// Go forward at the maximum linear speed.
    GoForward,
    /// Go backward at the maximum linear speed.
    GoBackward,
    /// Stop rotating.
    StopTurn,
    /// Stop moving.
    StopGo,
    /// Produce communication events.
    Broadcast,
}

/// When an event runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum TimeCode {
    /// Every time step (continuous behaviour such as moving and turning).
    EveryStep,
    /// Once, at this step index.
    AtStep(u64),
}

/// One entry of the event list.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Event {
    /// The agent it belongs to.
    pub agent: AgentId,
    /// What happens.
    pub kind: EventKind,
    /// When.
    pub time: TimeCode,
}

/// The event list.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EventList {
    every: BTreeMap<(EventKind, AgentId, u64), ()>,
    scheduled: BTreeMap<(u64, EventKind, AgentId, u64), ()>,
    seq: u64,
}

impl EventList {
    /// An empty list.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds an event.
    pub fn add(&mut self, e: Event) {
        self.seq += 1;
        match e.time {
            TimeCode::EveryStep => {
                self.every.insert((e.kind, e.agent, self.seq), ());
            }
            TimeCode::AtStep(s) => {
                self.scheduled.insert((s, e.kind, e.agent, self.seq), ());
            }
        }
    }

    /// Removes every every-step event of `agent` with type `kind`; returns how many.
    pub fn cancel_every_step(&mut self, agent: AgentId, kind: EventKind) -> usize {
        let before = self.every.len();
        self.every
            .retain(|&(k, a, _), _| !(k == kind && a == agent));
        before - self.every.len()
    }

    /// Number of events held.
    #[must_use]
    pub fn len(&self) -> usize {
        self.every.len() + self.scheduled.len()
    }

    /// Whether the list is empty.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The events to run at `step`, in execution order; scheduled events at or before `step`
    /// are taken off the list (a late event still runs, once).
    pub fn due(&mut self, step: u64) -> Vec<Event> {
        let mut out: Vec<Event> = self
            .every
            .keys()
            .map(|&(kind, agent, _)| Event {
                agent,
                kind,
                time: TimeCode::EveryStep,
            })
            .collect();
        let later = self
            .scheduled
            .split_off(&(step + 1, EventKind::RunSElements, min_agent(), 0));
        let now = std::mem::replace(&mut self.scheduled, later);
        let mut fired: Vec<_> = now.into_keys().collect();
        // Late events first by their step, then this step's; within a step by (type, agent, seq).
        fired.sort();
        out.extend(fired.into_iter().map(|(s, kind, agent, _)| Event {
            agent,
            kind,
            time: TimeCode::AtStep(s),
        }));
        out
    }
}

fn min_agent() -> AgentId {
    AgentId::Robot(snet_core::ids::RobotId(0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use snet_core::ids::{RobotId, SElementId};

    fn r(i: u16) -> AgentId {
        AgentId::Robot(RobotId(i))
    }

    #[test]
    fn order_is_independent_of_insertion_order() {
        let events = [
            Event {
                agent: r(2),
                kind: EventKind::GoForward,
                time: TimeCode::EveryStep,
            },
            Event {
                agent: r(1),
                kind: EventKind::RunRobots,
                time: TimeCode::EveryStep,
            },
            Event {
                agent: AgentId::SElement(SElementId(5)),
                kind: EventKind::RunSElements,
                time: TimeCode::EveryStep,
            },
            Event {
                agent: r(1),
                kind: EventKind::StopGo,
                time: TimeCode::AtStep(3),
            },
            Event {
                agent: r(0),
                kind: EventKind::StopTurn,
                time: TimeCode::AtStep(3),
            },
        ];
        let mut a = EventList::new();
        let mut b = EventList::new();
        for e in events {
            a.add(e);
        }
        for e in events.iter().rev() {
            b.add(*e);
        }
        for step in 0..5 {
            assert_eq!(a.due(step), b.due(step), "step {step}");
        }
    }

    #[test]
    fn every_step_events_come_first_and_stay() {
        let mut l = EventList::new();
        l.add(Event {
            agent: r(0),
            kind: EventKind::StopGo,
            time: TimeCode::AtStep(2),
        });
        l.add(Event {
            agent: r(0),
            kind: EventKind::GoForward,
            time: TimeCode::EveryStep,
        });
        assert_eq!(l.due(0).len(), 1);
        let at2 = l.due(2);
        assert_eq!(
            at2.iter().map(|e| e.kind).collect::<Vec<_>>(),
            vec![EventKind::GoForward, EventKind::StopGo]
        );
        assert_eq!(l.due(3).len(), 1, "the scheduled event ran once");
        assert_eq!(l.cancel_every_step(r(0), EventKind::GoForward), 1);
        assert!(l.is_empty());
    }

    #[test]
    fn late_events_still_run_once() {
        let mut l = EventList::new();
        l.add(Event {
            agent: r(0),
            kind: EventKind::StopTurn,
            time: TimeCode::AtStep(1),
        });
        l.add(Event {
            agent: r(0),
            kind: EventKind::StopGo,
            time: TimeCode::AtStep(4),
        });
        let d = l.due(5);
        assert_eq!(
            d.iter().map(|e| e.time).collect::<Vec<_>>(),
            vec![TimeCode::AtStep(1), TimeCode::AtStep(4)]
        );
        assert!(l.due(6).is_empty());
    }
}
