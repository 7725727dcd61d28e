//! The event list of the §2.4 discrete-event loop with a fixed time step.
//!
//! Each event has an agent ID and an event type; all of them run every step, at "the head of
//! the event queue" (§2.4), in a deterministic order: by type (s-elements' programs, then the
//! robots' behaviours, then the robot-to-robot broadcasts), then by agent, then by insertion.
//!
//! Decision: the §2.4 primitive events (turn, go, stop) are not queued: the robot that decides
//! them applies them to the world at once, in the order it gives them, because queuing a few
//! events per robot per step would cost the large crowds of `peers world` a share of the
//! physics step for no change in behaviour. Scheduled (one-off) events arrive with the first
//! behaviour that needs them.

use snet_core::ids::AgentId;
use std::collections::BTreeSet;

/// The event types of §2.4 that the loop runs, in the order they run within a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum EventKind {
    /// Run the s-elements' programs (communication, frames, local computation).
    RunSElements,
    /// Run one robot's behaviour (it applies its primitives).
    RunRobots,
    /// Produce communication events: the robot-to-robot channel's period.
    Broadcast,
}

/// One entry of the event list.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Event {
    /// The agent it belongs to.
    pub agent: AgentId,
    /// What happens.
    pub kind: EventKind,
}

/// The event list.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EventList {
    every: BTreeSet<(EventKind, AgentId, u64)>,
    seq: u64,
}

impl EventList {
    /// An empty list.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds an event that runs every step.
    pub fn add(&mut self, e: Event) {
        self.seq += 1;
        self.every.insert((e.kind, e.agent, self.seq));
    }

    /// Number of events held.
    #[must_use]
    pub fn len(&self) -> usize {
        self.every.len()
    }

    /// Whether the list is empty.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.every.is_empty()
    }

    /// The events of one step, in execution order.
    pub fn due(&self) -> impl Iterator<Item = Event> + '_ {
        self.every
            .iter()
            .map(|&(kind, agent, _)| Event { agent, kind })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use snet_core::ids::{RobotId, SElementId};

    fn r(i: u32) -> AgentId {
        AgentId::Robot(RobotId(i))
    }

    #[test]
    fn order_is_by_type_then_agent_whatever_the_insertion_order() {
        let events = [
            Event {
                agent: r(2),
                kind: EventKind::RunRobots,
            },
            Event {
                agent: r(0),
                kind: EventKind::Broadcast,
            },
            Event {
                agent: r(1),
                kind: EventKind::RunRobots,
            },
            Event {
                agent: AgentId::SElement(SElementId(5)),
                kind: EventKind::RunSElements,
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
        let order: Vec<Event> = a.due().collect();
        assert_eq!(order, b.due().collect::<Vec<_>>());
        assert_eq!(
            order.iter().map(|e| (e.kind, e.agent)).collect::<Vec<_>>(),
            vec![
                (EventKind::RunSElements, AgentId::SElement(SElementId(5))),
                (EventKind::RunRobots, r(1)),
                (EventKind::RunRobots, r(2)),
                (EventKind::Broadcast, r(0)),
            ]
        );
        assert_eq!(a.len(), 4);
    }
}
