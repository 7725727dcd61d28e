//! The robot-to-robot channel (§2.2, the last robot table: "robot communicates with robots";
//! §4.2 and §5.2: robots "communicate with each other to get the distances").
//!
//! A [`Radio`] with the scenario's range, bandwidth, loss and bit errors (its own loss and
//! bit-error streams, [`Purpose::CrewRadio`]) whose agents are the robots. A behaviour sets
//! its robot's *beacon*, a cooperation message (`0000111`: the IDs of two cooperating robots
//! and the sender's distances to them); the channel sends it at once when its content changed
//! and every [`BEACON_PERIODS`] periods otherwise (the robot's radio keeps beaconing after its
//! task is done, so teammates can still range to it). A receiver measures its range to the
//! sender at reception (true distance plus the scenario's ranging noise) and keeps the latest
//! message of each sender ([`Heard`]).
//!
//! Decision: a slot of the cooperation message that names no robot yet (a robot that has heard
//! fewer than two teammates) carries the sender's own ID and distance 0.
//!
//! *snet's extension*: a robot may instead announce its *place*, its position in an s-clique's
//! local frame, as the `0000100` "local position" message (origin, x, y; the message a robot
//! sends s-elements to ask the gradient, here heard by teammates): robots localised in the
//! same s-clique then know each other's positions in one frame ([`Place`], §5.2 with the
//! S-Net). A place, once set, goes out instead of the beacon, on the same schedule.

use crate::radio::Radio;
use crate::rng::{AgentRng, Purpose, stream};
use crate::scenario::RadioSpec;
use snet_core::ids::{AgentId, RobotId, SElementId};
use snet_core::math::Point;
use snet_core::protocol::{Coord, Distance, Message, RobotCommand};
use std::collections::BTreeMap;

/// A beacon whose content did not change is sent again every this many periods.
pub const BEACON_PERIODS: u64 = 5;

/// A message older than this many periods is stale for [`CrewLink::recent`].
pub const FRESH_PERIODS: u64 = 4 * BEACON_PERIODS;

/// The latest cooperation message of one teammate, with the range measured at its reception.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Heard {
    /// The first robot it names (the sender itself: none yet).
    pub first: RobotId,
    /// The second robot it names.
    pub second: RobotId,
    /// The sender's distance to the first, m.
    pub distance_first: f64,
    /// The sender's distance to the second, m.
    pub distance_second: f64,
    /// The receiver's measured range to the sender, m.
    pub range: f64,
    /// The channel period it arrived in.
    pub period: u64,
}

impl Heard {
    /// The pairs `(other, distance)` this message reports (placeholders left out).
    pub fn reports(&self, sender: RobotId) -> impl Iterator<Item = (RobotId, f64)> {
        [
            (self.first, self.distance_first),
            (self.second, self.distance_second),
        ]
        .into_iter()
        .filter(move |(r, _)| *r != sender)
    }
}

/// What a robot's beacon says.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Beacon {
    /// First cooperating robot and the distance to it, m.
    pub first: (RobotId, f64),
    /// Second cooperating robot and the distance to it, m.
    pub second: (RobotId, f64),
}

/// A teammate's place: its position in the local frame of the s-clique whose origin is
/// `origin`, as it announced it (1 mm resolution), and the channel period it arrived in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Place {
    /// The s-clique's origin.
    pub origin: SElementId,
    /// The position in that clique's frame, m.
    pub at: Point,
    /// The receiver's measured range to the sender at its arrival, m.
    pub range: f64,
    /// The channel period it arrived in.
    pub period: u64,
}

/// One robot's side of the channel.
pub struct CrewLink {
    id: RobotId,
    periods: u64,
    beacon: Option<Beacon>,
    changed: bool,
    heard: BTreeMap<RobotId, Heard>,
    place: Option<(SElementId, Coord, Coord)>,
    places: BTreeMap<RobotId, Place>,
    ranging_sigma: f64,
    rng: Option<Box<AgentRng>>,
}

impl CrewLink {
    /// This robot's ID.
    #[must_use]
    pub fn id(&self) -> RobotId {
        self.id
    }

    /// Completed channel periods.
    #[must_use]
    pub fn periods(&self) -> u64 {
        self.periods
    }

    /// Sets the beacon: sent at once when it names other robots than the last one did;
    /// new distances to the same robots go out with the next regular beacon.
    pub fn set_beacon(&mut self, b: Beacon) {
        let names = |x: &Beacon| (x.first.0, x.second.0);
        if self.beacon.map(|o| names(&o)) != Some(names(&b)) {
            self.changed = true;
        }
        self.beacon = Some(b);
    }

    /// The beacon now set.
    #[must_use]
    pub fn beacon(&self) -> Option<Beacon> {
        self.beacon
    }

    /// Announces this robot's place, `at` in the frame of the s-clique whose origin is
    /// `origin`, instead of the beacon (sent at once when it changed, then on the beacon's
    /// schedule). Returns the place as teammates hear it (rounded to the wire's 1 mm), or
    /// `None` when `at` does not fit the wire format (±32.767 m): nothing is announced then.
    pub fn set_place(&mut self, origin: SElementId, at: Point) -> Option<Point> {
        let (Ok(x), Ok(y)) = (Coord::from_metres(at.x), Coord::from_metres(at.y)) else {
            return None;
        };
        if self.place != Some((origin, x, y)) {
            self.changed = true;
        }
        self.place = Some((origin, x, y));
        Some(Point::new(x.metres(), y.metres()))
    }

    /// Announces this robot's place as [`Self::set_place`] does, for a robot that moves on:
    /// sent at once only when the frame (`origin`) changed, else with the next regular
    /// message (as new distances in a beacon), so a moving robot does not send every period.
    pub fn track_place(&mut self, origin: SElementId, at: Point) -> Option<Point> {
        let (Ok(x), Ok(y)) = (Coord::from_metres(at.x), Coord::from_metres(at.y)) else {
            return None;
        };
        if self.place.map(|p| p.0) != Some(origin) {
            self.changed = true;
        }
        self.place = Some((origin, x, y));
        Some(Point::new(x.metres(), y.metres()))
    }

    /// The latest place each teammate announced.
    #[must_use]
    pub fn places(&self) -> &BTreeMap<RobotId, Place> {
        &self.places
    }

    /// The latest message of each teammate heard.
    #[must_use]
    pub fn heard(&self) -> &BTreeMap<RobotId, Heard> {
        &self.heard
    }

    /// Stops beaconing (the robot docked: teammates stop hearing it once its last message is
    /// stale).
    pub fn silence(&mut self) {
        self.beacon = None;
        self.place = None;
        self.changed = false;
    }

    /// The teammates heard within the last [`FRESH_PERIODS`] periods (a teammate that moved
    /// out of range, or whose beacons are lost, drops out).
    pub fn recent(&self) -> impl Iterator<Item = (RobotId, &Heard)> {
        let now = self.periods;
        self.heard
            .iter()
            .filter(move |(_, h)| h.period + FRESH_PERIODS >= now)
            .map(|(r, h)| (*r, h))
    }

    fn outbox(&mut self) -> Option<Message> {
        if self.beacon.is_none() && self.place.is_none() {
            return None;
        }
        let due = (self.periods + u64::from(self.id.0)).is_multiple_of(BEACON_PERIODS);
        if !(self.changed || due) {
            return None;
        }
        let new = self.changed;
        self.changed = false;
        if let Some((origin, x, y)) = self.place {
            return Some(Message::Robot {
                new,
                sender: self.id,
                command: RobotCommand::LocalPosition { origin, x, y },
            });
        }
        let b = self.beacon?;
        let d = |m: f64| Distance::from_metres(m.clamp(0.0, 65.0)).unwrap_or(Distance(0));
        Some(Message::Robot {
            new,
            sender: self.id,
            command: RobotCommand::Cooperation {
                first: b.first.0,
                second: b.second.0,
                distance_first: d(b.first.1),
                distance_second: d(b.second.1),
            },
        })
    }

    /// The range measured to a sender `true_distance` away (the scenario's ranging noise).
    fn ranged(&mut self, true_distance: f64) -> f64 {
        match self.rng.as_deref_mut() {
            Some(rng) => crate::rng::ranged(true_distance, self.ranging_sigma, rng),
            None => true_distance,
        }
    }

    fn on_receive(&mut self, m: &Message, true_distance: f64) {
        let Message::Robot {
            sender, command, ..
        } = m
        else {
            return;
        };
        let (first, second, distance_first, distance_second) = match command {
            RobotCommand::Cooperation {
                first,
                second,
                distance_first,
                distance_second,
            } => (first, second, distance_first, distance_second),
            RobotCommand::LocalPosition { origin, x, y } => {
                let range = self.ranged(true_distance);
                self.places.insert(
                    *sender,
                    Place {
                        origin: *origin,
                        at: Point::new(x.metres(), y.metres()),
                        range,
                        period: self.periods,
                    },
                );
                return;
            }
            _ => return,
        };
        let range = self.ranged(true_distance);
        self.heard.insert(
            *sender,
            Heard {
                first: *first,
                second: *second,
                distance_first: distance_first.metres(),
                distance_second: distance_second.metres(),
                range,
                period: self.periods,
            },
        );
    }
}

/// The channel: every robot's link on one radio.
pub struct CrewNet {
    radio: Radio,
    links: Vec<CrewLink>,
    agents: Vec<(AgentId, Point)>,
}

impl CrewNet {
    /// `robots` robots (IDs 0…) on a radio with `spec`; ranging noise `ranging_sigma` (m);
    /// streams of `seed`.
    #[must_use]
    pub fn new(robots: usize, spec: RadioSpec, ranging_sigma: f64, seed: u64) -> Self {
        let ids: Vec<RobotId> = (0..robots)
            .map(|i| RobotId(u32::try_from(i).unwrap_or(u32::MAX)))
            .collect();
        Self {
            radio: Radio::new(spec, seed).with_streams(Purpose::CrewRadio),
            links: ids
                .iter()
                .map(|&id| CrewLink {
                    id,
                    periods: 0,
                    beacon: None,
                    changed: false,
                    heard: BTreeMap::new(),
                    place: None,
                    places: BTreeMap::new(),
                    ranging_sigma,
                    rng: (ranging_sigma > 0.0).then(|| {
                        Box::new(stream(seed, Some(AgentId::Robot(id)), Purpose::CrewRanging))
                    }),
                })
                .collect(),
            agents: ids
                .iter()
                .map(|&id| (AgentId::Robot(id), Point::origin()))
                .collect(),
        }
    }

    /// The same channel counting `joules` per bit sent.
    #[must_use]
    pub fn with_energy_per_bit(mut self, joules: f64) -> Self {
        self.radio = self.radio.with_energy_per_bit(joules);
        self
    }

    /// Robot `i`'s link.
    pub fn link(&mut self, i: usize) -> Option<&mut CrewLink> {
        self.links.get_mut(i)
    }

    /// Robot `i`'s link, to read.
    #[must_use]
    pub fn link_ref(&self, i: usize) -> Option<&CrewLink> {
        self.links.get(i)
    }

    /// The channel's radio (its counters per agent and in total, the last period's
    /// receptions).
    #[must_use]
    pub fn radio(&self) -> &Radio {
        &self.radio
    }

    /// One period with the robots at `robots` (true positions, robot order).
    pub fn run_period(&mut self, robots: &[Point]) {
        for (slot, p) in self.agents.iter_mut().zip(robots) {
            slot.1 = *p;
        }
        let outbox: Vec<Message> = self.links.iter_mut().filter_map(CrewLink::outbox).collect();
        for r in self.radio.period(&self.agents, outbox) {
            let (Some(&(_, pf)), Some(&(_, pt))) =
                (self.agents.get(r.from_index), self.agents.get(r.to_index))
            else {
                continue;
            };
            if let Some(link) = self.links.get_mut(r.to_index) {
                link.on_receive(&r.message, (pt - pf).norm());
            }
        }
        for l in &mut self.links {
            l.periods += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three robots in a 3-4-5 triangle: each hears the others' beacons with the exact
    /// ranges and their reported distances (1 mm resolution).
    #[test]
    fn beacons_carry_distances_and_ranges() {
        let at = [
            Point::new(0.0, 0.0),
            Point::new(0.3, 0.0),
            Point::new(0.0, 0.4),
        ];
        let mut net = CrewNet::new(3, RadioSpec::default(), 0.0, 1);
        let b = |a: u32, da: f64, c: u32, dc: f64| Beacon {
            first: (RobotId(a), da),
            second: (RobotId(c), dc),
        };
        if let Some(l) = net.link(0) {
            l.set_beacon(b(1, 0.3, 2, 0.4));
        }
        if let Some(l) = net.link(1) {
            l.set_beacon(b(0, 0.3, 2, 0.5));
        }
        for _ in 0..3 {
            net.run_period(&at);
        }
        let heard = net
            .link_ref(2)
            .map(CrewLink::heard)
            .cloned()
            .unwrap_or_default();
        assert_eq!(heard.len(), 2);
        let h1 = heard[&RobotId(1)];
        assert!((h1.range - 0.5).abs() < 1e-12);
        assert!((h1.distance_second - 0.5).abs() < 1e-9);
        assert_eq!(
            h1.reports(RobotId(1)).map(|x| x.0).collect::<Vec<_>>(),
            vec![RobotId(0), RobotId(2)]
        );
        let t = net.radio().totals();
        assert!(t.sent >= 2 && t.delivered >= 4, "{t:?}");
    }

    /// A place replaces the beacon: teammates hear it rounded to 1 mm, and it does not count
    /// as a cooperation message; a place off the wire's range is refused.
    #[test]
    fn places_reach_teammates_rounded_to_the_wire() {
        let at = [Point::new(0.0, 0.0), Point::new(0.5, 0.0)];
        let mut net = CrewNet::new(2, RadioSpec::default(), 0.0, 1);
        let sent = net
            .link(0)
            .and_then(|l| l.set_place(SElementId(7), Point::new(1.23456, -0.5)));
        assert_eq!(sent, Some(Point::new(1.235, -0.5)));
        assert_eq!(
            net.link(1)
                .and_then(|l| l.set_place(SElementId(7), Point::new(40.0, 0.0))),
            None
        );
        for _ in 0..2 {
            net.run_period(&at);
        }
        let l1 = net.link_ref(1).expect("robot 1");
        let p = l1.places()[&RobotId(0)];
        assert_eq!((p.origin, p.at), (SElementId(7), Point::new(1.235, -0.5)));
        assert!(l1.heard().is_empty());
        assert!(net.link_ref(0).is_some_and(|l| l.places().is_empty()));
    }
}
