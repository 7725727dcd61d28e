//! Robots and s-elements talking over the radio (§2.2 robot commands, §3.1.3, `X1000100`).
//!
//! The robot service runs on its own channel, a [`Radio`] with the scenario's range,
//! bandwidth, loss and bit errors whose robots and s-elements are all agents. Each s-element
//! runs an [`SElementService`]: when the service starts it announces its reading for
//! [`service::ANNOUNCEMENTS`] periods, so that each origin learns its located members'
//! readings; afterwards it only answers robots. Each robot has a [`RobotLink`] its behaviour
//! drives:
//!
//! | robot sends | who answers | with |
//! |---|---|---|
//! | is anybody there (`0x01`) | every s-element in range | an origin: frame (`0x49`: hottest member, anchors); any other: reading (`0x48`) |
//! | talk to one (`0x03`), targets the origin and its anchors | each target in range | reading (`0x48`) |
//! | local position (`0x04`) | the named origin | gradient (`0x44`), fitted by [`snet_core::gradient`] |
//! | is Home around (`0x05`) | every s-element in range holding a stripe pattern (§5.3) | stripe (`0x4B`): its bit, whether it belongs to Home's s-clique, whether it is the hottest s-element |
//!
//! Each answer goes to the robot that asked at the MAC layer ([`crate::radio::Outgoing`];
//! to everyone when two robots asked for the same answer): on the shared medium with
//! `[radio] acks` the robot acknowledges it and the s-element retries it (IEEE 802.15.4's
//! macMaxFrameRetries), as deployed sensor networks make request/answer robust; every
//! other agent in range still overhears it. The ideal radio sends the same bytes either way.
//!
//! The robot measures its range to an s-element when it hears it (true distance plus the
//! scenario's ranging noise), so three or more answers give the §3.1.3 fix. The thesis has
//! the robot range to "the three s-elements that form the s-clique frame"; from far out in a
//! clique those can be out of the robot's radio range, so each origin names up to
//! [`service::ANCHOR_DIRECTIONS`] anchors spread around it ([`service::anchors`]) and the
//! robot uses whichever answer. A survey collects answers for one round trip (a checked survey,
//! the one that decides an arrival, asks up to [`SURVEY_SENDS`] times while an s-element
//! heard just before stays silent: lost answers); a fix uses the
//! anchors that answered within one round trip plus [`robot::SLACK`] periods (for resends of
//! corrupted answers); a gradient request without an answer by then is sent again, up to
//! [`robot::TRIES`] times in all. The S-Net hop itself repeats empty surveys and failed fixes.
//!
//! The s-cliques the services serve: with `selements.form_cliques_in_loop` those the in-loop
//! formation built (the channel opens once it is quiescent; formation keeps its own channel),
//! otherwise the core reference on measured ranges.

mod robot;
pub mod service;
pub mod timing;

pub use robot::{
    EXPECT_SECONDS, EXPECT_WITHIN, FrameInfo, Poll, RobotLink, SLACK, SURVEY_SENDS, StripeAnswer,
    TRIES,
};
pub use service::{SElementService, StripeState};
pub use timing::Timing;

use crate::radio::Radio;
use crate::rng::{Purpose, stream};
use crate::scenario::RadioSpec;
use snet_core::ids::{AgentId, RobotId};
use snet_core::math::Point;
use snet_core::protocol::{Message, OVERHEAD_BYTES};

/// Bytes of the longest answer, the frame message with all its anchors.
const FRAME_BYTES: usize = OVERHEAD_BYTES + 9 + 6 * service::ANCHOR_DIRECTIONS;
/// Bytes of the gradient answer (longer than a reading).
const GRADIENT_BYTES: usize = OVERHEAD_BYTES + 6;
/// Bytes of the longest request, talk-to-one with the origin and every anchor.
const REQUEST_BYTES: usize = OVERHEAD_BYTES + 1 + 2 * (1 + service::ANCHOR_DIRECTIONS);

/// The service channel: robots' links and s-elements' services on one radio.
pub struct ServiceNet {
    radio: Radio,
    /// Robots first (their `AgentId`s sort first), then s-elements, as the radio wants them.
    agents: Vec<(AgentId, Point)>,
    links: Vec<RobotLink>,
    services: Vec<SElementService>,
    /// Indices of the services that may have something to send (all of them while they
    /// announce; afterwards those that owe answers), ascending.
    busy: Vec<usize>,
    /// When the s-elements speak and how long robots listen.
    timing: Timing,
    /// Periods run.
    periods: u64,
    /// The pool the receivers' handling runs on ([`ServiceNet::set_threads`]).
    threads: crate::threads::Threads,
    /// The last period's receptions by receiver (memory kept between periods).
    grouped: crate::radio::Grouped,
}

impl ServiceNet {
    /// Robots (IDs 0…) at `robots` and the `services` at their positions (ascending ID) on a
    /// radio with `spec`; ranging noise `ranging_sigma` (m); streams of `seed`. The channel
    /// is not yet started: [`ServiceNet::start`] runs the announcements.
    #[must_use]
    pub fn new(
        robots: &[Point],
        services: Vec<(SElementService, Point)>,
        spec: RadioSpec,
        ranging_sigma: f64,
        seed: u64,
    ) -> Self {
        let budget = (spec.bandwidth * spec.period).max(1.0);
        let periods = |bytes: usize| ((8 * bytes) as f64 / budget).ceil() as u64;
        let at: Vec<Point> = services.iter().map(|(_, p)| *p).collect();
        let origins = services.iter().filter(|(s, _)| s.is_origin()).count();
        let timing = Timing::for_radio(&spec, &at, origins);
        let round_trip = periods(REQUEST_BYTES) + periods(FRAME_BYTES) + timing.listen_extra;
        let short_trip = periods(REQUEST_BYTES) + periods(GRADIENT_BYTES) + timing.listen_extra;
        let links = (0..robots.len())
            .map(|i| {
                let id = RobotId(u32::try_from(i).unwrap_or(u32::MAX));
                let mut l = RobotLink::new(id, round_trip, short_trip);
                l.ranging_sigma = ranging_sigma;
                l.expect_range = EXPECT_WITHIN * spec.range;
                l.expect_periods = (EXPECT_SECONDS / spec.period).ceil() as u64;
                l.answer_spread = timing.reply_window;
                if ranging_sigma > 0.0 {
                    let agent = Some(AgentId::Robot(id));
                    l.rng = Some(Box::new(stream(seed, agent, Purpose::Ranging)));
                }
                l
            })
            .collect();
        let mut agents: Vec<(AgentId, Point)> = robots
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let id = RobotId(u32::try_from(i).unwrap_or(u32::MAX));
                (AgentId::Robot(id), *p)
            })
            .collect();
        let mut list = Vec::with_capacity(services.len());
        for (mut s, p) in services {
            if timing != Timing::IDEAL {
                let agent = Some(AgentId::SElement(s.id()));
                s.set_timing(timing, stream(seed, agent, Purpose::ServiceJitter));
            }
            agents.push((AgentId::SElement(s.id()), p));
            list.push(s);
        }
        Self {
            radio: Radio::new(spec, seed).with_streams(Purpose::ServiceRadio),
            agents,
            links,
            busy: (0..list.len()).collect(),
            services: list,
            timing,
            periods: 0,
            threads: crate::threads::Threads::default(),
            grouped: crate::radio::Grouped::default(),
        }
    }

    /// Runs later periods' radio and receivers on `threads` (same receptions and state as
    /// the sequential period: [`crate::radio::Radio::period_grouped`]).
    pub fn set_threads(&mut self, threads: &crate::threads::Threads) {
        self.threads = threads.clone();
    }

    /// The same channel counting `joules` per bit sent.
    #[must_use]
    pub fn with_energy_per_bit(mut self, joules: f64) -> Self {
        self.radio = self.radio.with_energy_per_bit(joules);
        self
    }

    /// Starts the service before the run: the s-elements announce their readings for
    /// [`service::ANNOUNCEMENTS`] periods, or over the shared medium's announcement window
    /// ([`Timing`]) (the S-Net is in place before the robots' task begins, as in §5), with
    /// the robots at their start positions.
    pub fn start(&mut self, robots: &[Point]) {
        for _ in 0..self.timing.announce_window {
            self.run_period(robots);
        }
    }

    /// Robot `i`'s link.
    pub fn link(&mut self, i: usize) -> Option<&mut RobotLink> {
        self.links.get_mut(i)
    }

    /// The s-elements' services, ascending ID.
    #[must_use]
    pub fn services(&self) -> &[SElementService] {
        &self.services
    }

    /// The channel's radio (its counters per agent and in total, the last period's
    /// receptions).
    #[must_use]
    pub fn radio(&self) -> &Radio {
        &self.radio
    }

    /// One period with the robots at `robots` (true positions, robot order): services and
    /// links hand over their messages (links, then the busy services ascending), the radio
    /// delivers them grouped by receiver ([`crate::radio::Radio::period_grouped`]), each
    /// receiver bucket's links and services handle theirs (in parallel on the channel's
    /// threads, [`ServiceNet::set_threads`]; each receiver in the radio's delivery order,
    /// robots measuring ranges with their own streams), and the services that woke join
    /// `busy`.
    pub fn run_period(&mut self, robots: &[Point]) {
        let n = self.links.len();
        for (slot, p) in self.agents.iter_mut().zip(robots) {
            slot.1 = *p;
        }
        let mut outbox: Vec<(usize, Message, Option<AgentId>)> = self
            .links
            .iter_mut()
            .enumerate()
            .filter_map(|(i, l)| Some((i, l.take_outbox()?, None)))
            .collect();
        let now = self.periods;
        for &k in &self.busy {
            if let Some((m, to)) = self.services.get_mut(k).and_then(|s| {
                s.set_now(now);
                s.on_period()
            }) {
                outbox.push((n + k, m, to.map(AgentId::Robot)));
            }
        }
        let services = &self.services;
        self.busy
            .retain(|&k| services.get(k).is_some_and(|s| !s.is_quiet()));
        // Threads only for a channel of two chunks or more (as `NodeNet`'s nets).
        let threads = if self.agents.len() >= 2 * crate::threads::MIN_CHUNK {
            self.threads.clone()
        } else {
            crate::threads::Threads::default()
        };
        self.radio
            .period_grouped(&self.agents, &mut outbox, &threads, &mut self.grouped);
        if !self.grouped.is_empty() {
            let woke = self.deliver(&threads, now);
            let before = self.busy.len();
            self.busy.extend(woke);
            if self.busy.len() > before {
                self.busy.sort_unstable();
                self.busy.dedup();
            }
        }
        for l in &mut self.links {
            l.end_period();
        }
        self.periods += 1;
    }

    /// The period's receptions (grouped by the radio) to their receivers, bucket by
    /// bucket (bucket `b` covers agents `b·len .. (b + 1)·len`: its links, then its
    /// services), on `threads`' pool when it has one. Returns the services that woke.
    fn deliver(&mut self, threads: &crate::threads::Threads, now: u64) -> Vec<usize> {
        let n = self.links.len();
        let grouped = &self.grouped;
        let size = grouped.bucket_len();
        let total = self.agents.len();
        let mut parts = Vec::with_capacity(total.div_ceil(size));
        let (mut links, mut services) = (&mut self.links[..], &mut self.services[..]);
        let mut lo = 0;
        while lo < total {
            let hi = (lo + size).min(total);
            let (l, rest) = std::mem::take(&mut links).split_at_mut(hi.min(n) - lo.min(n));
            links = rest;
            let (sv, rest) =
                std::mem::take(&mut services).split_at_mut(hi.saturating_sub(lo.max(n)));
            services = rest;
            parts.push((lo, l, sv));
            lo = hi;
        }
        let agents = &self.agents;
        let handle = |(b, (lo, links, services)): (
            usize,
            (usize, &mut [RobotLink], &mut [SElementService]),
        )| {
            let mut woke = Vec::new();
            grouped.each_in_bucket(b, |k, from, message| {
                let (Some(&(_, pt)), Some(&(_, pf))) = (agents.get(k), agents.get(from)) else {
                    return;
                };
                if k < n {
                    if let Some(link) = links.get_mut(k - lo) {
                        let mut d = (pt - pf).norm();
                        if let Some(rng) = link.rng.as_deref_mut() {
                            d = crate::rng::ranged(d, link.ranging_sigma, rng);
                        }
                        link.on_receive(message, d);
                    }
                } else if let Some(s) = services.get_mut(k - lo.max(n)) {
                    let quiet = s.is_quiet();
                    s.set_now(now);
                    s.on_receive(message);
                    if quiet && !s.is_quiet() {
                        woke.push(k - n);
                    }
                }
            });
            woke
        };
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(pool) = threads.pool() {
            use rayon::prelude::*;
            let woke: Vec<Vec<usize>> =
                pool.install(|| parts.into_par_iter().enumerate().map(handle).collect());
            return woke.concat();
        }
        let _ = threads;
        parts.into_iter().enumerate().flat_map(handle).collect()
    }

    /// When its s-elements speak and how long its robots listen.
    #[must_use]
    pub fn timing(&self) -> Timing {
        self.timing
    }
}
