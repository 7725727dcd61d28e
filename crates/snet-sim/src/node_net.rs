//! The one driver of node programs over the simulator's radio: [`NodeNet`] runs a
//! [`NodeProgram`] on every s-element over its own [`Radio`] channel, one radio period at a
//! time, with the channel's counters and the network's quiescence.
//!
//! Every S-Net layer that is "a program on every s-element" is an instance: the s-clique
//! formation ([`crate::programs::FormationNet`], snet-core's
//! [`snet_core::clique::program::CliqueProgram`]), the distributed Eikonal
//! ([`crate::eikonal_net::EikonalNet`]) and the Home flood ([`crate::home_net::HomeNet`]).
//! A program decides what it sends each period and what it does with what it hears; the
//! driver owns the positions, the radio, the ranging noise and the period count.
//!
//! A period (§2.2): every node may hand the radio one message; the radio sends within
//! bandwidth and delivers with loss and bit errors; each reception is handed to its receiver
//! at once, with the distance to the sender (measured with the ranging noise of the net, when
//! it has one). Receptions never change what is sent in the same period: every node has
//! already spoken. The net is **quiescent** once the radio is idle and every node is quiet;
//! from then on a period costs nothing.
//!
//! On the shared medium (`[radio] medium = "shared"`) the programs that ask for it
//! ([`NodeProgram::DILATE_ON_SHARED`]: formation, reaction–diffusion) run **dilated**
//! ([`Dilation`]): a program period lasts `k` radio periods and each node speaks in its own
//! slot of the `k` (drawn anew every program period, so that two hidden terminals that share
//! a slot once do not collide at their common neighbours every time), so the offered load of an interference neighbourhood drops
//! by `k`; `k` is sized so that every node speaking once a program period offers
//! [`load::TARGET_LOAD`] (0.25 frames per frame time, as the robot service's reply windows). The
//! programs' schedules (in their periods) are unchanged; they take `k` times as long in
//! radio periods.

use crate::radio::{Radio, load};
use crate::rng::{AgentRng, Purpose, stream};
use crate::scenario::RadioSpec;
use crate::threads::Threads;
use rand::RngExt;
use snet_core::ids::{AgentId, SElementId};
use snet_core::math::Point;
use snet_core::protocol::Message;
use std::sync::Arc;

/// Mixed into the seed of the dilation slots' streams.
const DILATION_SALT: u64 = 0xD11A_7E5E_ED00_0001;

/// One reception as a node program sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Heard {
    /// The sender's index in the net's node order.
    pub from: usize,
    /// The distance to the sender, m: exact, or measured with the net's ranging noise.
    pub distance: f64,
    /// The period in which it was heard.
    pub now: u64,
}

/// A program that runs on every s-element of a [`NodeNet`]. `Send`: a net with
/// [`Threads`] runs its nodes' periods and receptions on several threads.
pub trait NodeProgram: Send {
    /// Whether a period in which some node sent keeps the net awake one period more (the
    /// s-clique formation's rule: quiescence follows a silent period).
    const WAKE_ON_SEND: bool = false;

    /// Whether the program runs dilated on the shared medium ([`Dilation`]): for programs in
    /// which every node speaks every period (formation's ranging and election,
    /// reaction–diffusion's exchanges), which saturate a shared channel. Renewal floods that
    /// tolerate lost messages (the Eikonal, the Home flood) run undilated: a dilated flood
    /// keeps its counts but takes `k` times as long.
    const DILATE_ON_SHARED: bool = false;

    /// The message s-element `me` broadcasts in period `now`, if any.
    fn on_period(&mut self, me: SElementId, now: u64) -> Option<Message>;

    /// Handles a message heard in period `heard.now`.
    fn on_receive(&mut self, message: &Message, heard: Heard);

    /// The node has nothing left to send from period `now` on, unless it hears something.
    fn is_quiet(&self, now: u64) -> bool;
}

/// A node program on every s-element of a run, over its own radio channel.
pub struct NodeNet<P> {
    /// One program per node, in the net's node order (also the radio's agent order).
    nodes: Vec<P>,
    /// `(agent, position)` of every node, in node order: the radio's fixed agent list
    /// ([`Radio::fix_agents`]: s-elements do not move, so a period does not check them).
    agents: Arc<[(AgentId, Point)]>,
    radio: Radio,
    /// Per node: its ranging stream, when the net measures distances with noise.
    ranging: Option<(f64, Vec<AgentRng>)>,
    period: u64,
    quiescent: bool,
    /// The last period's messages, kept for their memory.
    outbox: Vec<(usize, Message)>,
    /// The shared medium's dilation of the program periods; `None`: one radio period each.
    dilation: Option<Dilation>,
    /// Some node sent in this program period so far (dilated nets).
    block_sent: bool,
    /// A dilated net's receptions of this program period, handed over at its end.
    deferred: deferred::Deferred,
    /// The threads its periods run on (sequential unless [`NodeNet::set_threads`]).
    threads: Threads,
    /// The last period's receptions by receiver (threaded periods), kept for their memory.
    #[cfg_attr(target_arch = "wasm32", allow(dead_code))]
    grouped: crate::radio::Grouped,
}

/// Program periods stretched over radio periods (the module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct Dilation {
    /// Radio periods per program period.
    pub k: u64,
    /// Each node's slot in `0 .. k` in the current program period, in node order.
    pub slots: Vec<u64>,
    /// Each node's key for its slots (drawn once from its stream): the slot of program
    /// period `t` is a hash of the key and `t` ([`Dilation::slot`]).
    keys: Vec<u64>,
    /// The program period `slots` is for.
    drawn_for: u64,
    /// The nodes of each slot of the current program period, ascending (`by_slot[starts[s]
    /// .. starts[s + 1]]`).
    by_slot: Vec<u32>,
    starts: Vec<u32>,
}

/// Bytes of the frame a dilation is sized for (a short S-Net message with its header and CRC).
pub const DILATION_BYTES: usize = 12;

impl Dilation {
    /// The dilation for nodes at `positions` on `spec`'s shared medium (`None` on the ideal
    /// radio, or when one period already carries the load): every node within interference
    /// range sending one [`DILATION_BYTES`] frame (with the mean first backoff, CCA and
    /// turnaround of IEEE 802.15.4) a program period offers [`load::TARGET_LOAD`]. Slots from
    /// each node's `purpose` stream of `seed`.
    #[must_use]
    pub fn for_radio(
        spec: &RadioSpec,
        agents: &[(AgentId, Point)],
        seed: u64,
        purpose: Purpose,
    ) -> Option<Self> {
        if spec.medium != crate::scenario::MediumKind::Shared || agents.is_empty() {
            return None;
        }
        let points: Vec<Point> = agents.iter().map(|a| a.1).collect();
        let ir = spec.interference_range.unwrap_or(2.0 * spec.range);
        let neighbourhood = load::within(&points, spec.range * spec.range, ir);
        let k = load::spread(spec, neighbourhood.min(agents.len() as f64), DILATION_BYTES);
        if k <= 1 {
            return None;
        }
        let keys = agents
            .iter()
            .map(|&(a, _)| stream(seed, Some(a), purpose).random::<u64>())
            .collect();
        let mut d = Self {
            k,
            slots: Vec::new(),
            keys,
            drawn_for: u64::MAX,
            by_slot: Vec::new(),
            starts: Vec::new(),
        };
        d.draw(0);
        Some(d)
    }

    /// Node `key`'s slot in program period `t`: SplitMix64 of the key and `t`, reduced to
    /// `0 .. k` (stateless: the same on any thread, in any order).
    fn slot(key: u64, t: u64, k: u64) -> u64 {
        let mut x = key ^ t.wrapping_mul(0x9E37_79B9_7F4A_7C15);
        x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        x ^= x >> 31;
        ((u128::from(x) * u128::from(k)) >> 64) as u64
    }

    /// The slots of program period `t` (kept until `t` changes).
    fn draw(&mut self, t: u64) {
        if self.drawn_for == t {
            return;
        }
        self.drawn_for = t;
        let k = self.k;
        self.slots.clear();
        self.slots
            .extend(self.keys.iter().map(|&key| Self::slot(key, t, k)));
        // Counting sort by slot: ascending node index within each slot.
        let slots = usize::try_from(k).unwrap_or(usize::MAX);
        self.starts.clear();
        self.starts.resize(slots + 1, 0);
        for &s in &self.slots {
            self.starts[s as usize + 1] += 1;
        }
        for i in 0..slots {
            self.starts[i + 1] += self.starts[i];
        }
        let mut next = self.starts.clone();
        self.by_slot.clear();
        self.by_slot.resize(self.slots.len(), 0);
        for (i, &s) in self.slots.iter().enumerate() {
            let at = &mut next[s as usize];
            self.by_slot[*at as usize] = u32::try_from(i).unwrap_or(u32::MAX);
            *at += 1;
        }
    }

    /// The nodes whose slot is `phase` in the current program period, ascending.
    fn speakers(&self, phase: u64) -> &[u32] {
        let p = phase as usize;
        match (self.starts.get(p), self.starts.get(p + 1)) {
            (Some(&a), Some(&b)) => &self.by_slot[a as usize..b as usize],
            _ => &[],
        }
    }
}

impl<P: NodeProgram> NodeNet<P> {
    /// `nodes` (s-element, world position, program) in the order the net keeps them, on a
    /// radio with `spec` drawing from `purpose` streams of `seed`.
    #[must_use]
    pub fn from_nodes(
        nodes: Vec<(SElementId, Point, P)>,
        spec: RadioSpec,
        seed: u64,
        purpose: Purpose,
    ) -> Self {
        let mut agents = Vec::with_capacity(nodes.len());
        let mut programs = Vec::with_capacity(nodes.len());
        for (id, p, program) in nodes {
            agents.push((AgentId::SElement(id), p));
            programs.push(program);
        }
        let agents: Arc<[(AgentId, Point)]> = agents.into();
        let mut radio = Radio::new(spec, seed).with_streams(purpose);
        radio.fix_agents(Arc::clone(&agents));
        Self {
            nodes: programs,
            agents,
            radio,
            ranging: None,
            period: 0,
            quiescent: false,
            outbox: Vec::new(),
            dilation: None,
            block_sent: false,
            deferred: deferred::Deferred::default(),
            threads: Threads::sequential(),
            grouped: crate::radio::Grouped::default(),
        }
        .dilated(spec, seed, purpose)
    }

    /// On the shared medium, the [`Dilation`] for these nodes (slots from `purpose`'s
    /// dilation streams: the seed mixed so they differ from the loss draws).
    fn dilated(mut self, spec: RadioSpec, seed: u64, purpose: Purpose) -> Self {
        if P::DILATE_ON_SHARED {
            self.dilation = Dilation::for_radio(&spec, &self.agents, seed ^ DILATION_SALT, purpose);
        }
        self
    }

    /// The program periods' dilation, on the shared medium.
    #[must_use]
    pub fn dilation(&self) -> Option<&Dilation> {
        self.dilation.as_ref()
    }

    /// The same net with `dilation` instead of its own (`None`: one radio period a program
    /// period, as on the ideal radio; for ablations).
    #[must_use]
    pub fn with_dilation(mut self, dilation: Option<Dilation>) -> Self {
        self.dilation = dilation;
        self
    }

    /// The same net measuring each reception's distance with Gaussian noise of standard
    /// deviation `sigma` (m), from per-receiver ranging streams of `seed`.
    #[must_use]
    pub fn with_ranging(mut self, sigma: f64, seed: u64) -> Self {
        let rngs = self
            .agents
            .iter()
            .map(|&(a, _)| stream(seed, Some(a), Purpose::Ranging))
            .collect();
        self.ranging = Some((sigma, rngs));
        self
    }

    /// Runs its periods on `threads` from now on: the same periods, messages and receptions
    /// in the same order for any count (the module doc of [`crate::threads`]).
    pub fn set_threads(&mut self, threads: &Threads) {
        self.threads = threads.clone();
    }

    /// The same net with its radio counting `joules` per bit sent.
    #[must_use]
    pub fn with_energy_per_bit(mut self, joules: f64) -> Self {
        self.radio = self.radio.with_energy_per_bit(joules);
        self
    }

    /// Runs one radio period (a no-op but for the count once quiescent).
    pub fn run_period(&mut self) {
        let real = self.period;
        self.period += 1;
        if self.quiescent {
            return;
        }
        // The program period, and who speaks in this radio period.
        let (now, phase, k) = match &mut self.dilation {
            Some(d) => {
                d.draw(real / d.k);
                (real / d.k, real % d.k, d.k)
            }
            None => (real, 0, 1),
        };
        let mut outbox = std::mem::take(&mut self.outbox);
        // Below two chunks a pool only adds its hand-offs (the results are the same).
        #[cfg(not(target_arch = "wasm32"))]
        if self.threads.pool().is_some() && self.nodes.len() >= 2 * crate::threads::MIN_CHUNK {
            let sent = self.threaded_period(&mut outbox, now, phase);
            return self.end_period(outbox, sent, now, phase, k);
        }
        let (nodes, agents) = (&mut self.nodes, &self.agents);
        let mut speak = |i: usize| match (agents.get(i).map(|a| a.0), nodes.get_mut(i)) {
            (Some(AgentId::SElement(id)), Some(p)) => Some((i, p.on_period(id, now)?)),
            _ => None,
        };
        match &self.dilation {
            // Dilated: only this slot's speakers (not a pass over every node).
            Some(d) => outbox.extend(d.speakers(phase).iter().filter_map(|&i| speak(i as usize))),
            None => outbox.extend((0..agents.len()).filter_map(speak)),
        }
        let sent = !outbox.is_empty();
        if self.dilation.is_some() {
            let deferred = &mut self.deferred;
            self.radio
                .period_indexed_with(&self.agents, &mut outbox, |r| {
                    deferred.record(r.to_index, r.from_index, r.message);
                });
            return self.end_period(outbox, sent, now, phase, k);
        }
        let (agents, nodes, ranging) = (&self.agents, &mut self.nodes, &mut self.ranging);
        self.radio.period_indexed_with(agents, &mut outbox, |r| {
            let (Some(&(_, pf)), Some(&(_, pt))) =
                (agents.get(r.from_index), agents.get(r.to_index))
            else {
                return;
            };
            let k = r.to_index;
            let noise = match ranging {
                Some((sigma, rngs)) if *sigma > 0.0 => rngs.get_mut(k).map(|g| (*sigma, g)),
                _ => None,
            };
            if let Some(p) = nodes.get_mut(k) {
                hand_over(p, r.message, r.from_index, (pt, pf), noise, now);
            }
        });
        self.end_period(outbox, sent, now, phase, k);
    }

    /// The end of a radio period: the outbox kept, and whether the net is now quiescent.
    fn end_period(
        &mut self,
        outbox: Vec<(usize, Message)>,
        sent: bool,
        now: u64,
        phase: u64,
        k: u64,
    ) {
        self.outbox = outbox;
        if self.dilation.is_some() && phase + 1 == k {
            self.deferred.hand_over(
                &mut self.nodes,
                &self.agents,
                &mut self.ranging,
                now,
                &self.threads,
            );
        }
        // Dilated, the net can only rest at the end of a program period (every node has
        // had its slot).
        let sent = sent || self.block_sent;
        self.block_sent = sent && phase + 1 < k;
        self.quiescent = phase + 1 == k
            && !(P::WAKE_ON_SEND && sent)
            && self.radio.is_idle()
            && self.all_quiet(now + 1);
    }

    /// Every node is quiet from period `now` on (on the net's pool when it has one).
    fn all_quiet(&mut self, now: u64) -> bool {
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(pool) = self.threads.pool()
            && self.nodes.len() >= 2 * crate::threads::MIN_CHUNK
        {
            use rayon::prelude::*;
            let size = self.threads.chunk_len(self.nodes.len());
            return pool.install(|| {
                self.nodes
                    .par_chunks_mut(size)
                    .all(|c| c.iter().all(|p| p.is_quiet(now)))
            });
        }
        self.nodes.iter().all(|p| p.is_quiet(now))
    }

    /// One period on the net's pool ([`NodeNet::run_period`] with threads): every node's
    /// message in node order, the radio's receptions grouped by receiver
    /// ([`crate::radio::Radio::period_grouped`]), each receiver handling its own in the
    /// order the sequential period hands them over, with its own ranging stream. Returns
    /// whether a node sent.
    #[cfg(not(target_arch = "wasm32"))]
    fn threaded_period(
        &mut self,
        outbox: &mut Vec<(usize, Message)>,
        now: u64,
        phase: u64,
    ) -> bool {
        use rayon::prelude::*;
        let Some(pool) = self.threads.pool() else {
            return false;
        };
        let size = self.threads.chunk_len(self.nodes.len());
        let slots = self.dilation.as_ref().map(|d| &d.slots);
        let agents = &self.agents;
        let said: Vec<Vec<(usize, Message)>> = pool.install(|| {
            self.nodes
                .par_chunks_mut(size)
                .enumerate()
                .map(|(c, chunk)| {
                    let base = c * size;
                    chunk
                        .iter_mut()
                        .enumerate()
                        .map(|(j, p)| (base + j, p))
                        .filter(|(i, _)| slots.is_none_or(|s| s.get(*i) == Some(&phase)))
                        .filter_map(|(i, p)| match agents.get(i)?.0 {
                            AgentId::SElement(id) => Some((i, p.on_period(id, now)?)),
                            AgentId::Robot(_) => None,
                        })
                        .collect()
                })
                .collect()
        });
        outbox.extend(said.into_iter().flatten());
        let sent = !outbox.is_empty();
        if self.dilation.is_some() {
            let deferred = &mut self.deferred;
            self.radio.period_indexed_with(agents, outbox, |r| {
                deferred.record(r.to_index, r.from_index, r.message);
            });
            return sent;
        }
        self.radio
            .period_grouped(agents, outbox, &self.threads, &mut self.grouped);
        let grouped = &self.grouped;
        if grouped.is_empty() {
            return sent;
        }
        // Receivers in the radio's buckets: bucket b is node chunk b.
        let size = grouped.bucket_len();
        let (sigma, rngs) = handing::ranging_chunks(&mut self.ranging, size, self.nodes.len());
        pool.install(|| {
            self.nodes
                .par_chunks_mut(size)
                .zip(rngs.into_par_iter())
                .enumerate()
                .for_each(|(b, (chunk, mut rngs))| {
                    let lo = b * size;
                    grouped.each_in_bucket(b, |k, from, message| {
                        let (Some(&(_, pt)), Some(&(_, pf)), Some(p)) = (
                            agents.get(k),
                            agents.get(from),
                            chunk.get_mut(k.wrapping_sub(lo)),
                        ) else {
                            return;
                        };
                        let noise = rngs
                            .as_deref_mut()
                            .and_then(|r| r.get_mut(k.wrapping_sub(lo)))
                            .map(|g| (sigma, g));
                        hand_over(p, message, from, (pt, pf), noise, now);
                    });
                });
        });
        sent
    }

    /// Runs periods until quiescent or `max_periods` have run.
    pub fn run_to_quiescence(&mut self, max_periods: u64) {
        while !self.quiescent && self.period < max_periods {
            self.run_period();
        }
    }

    /// Every node is quiet and nothing is on the air: later periods cost nothing.
    #[must_use]
    pub fn quiescent(&self) -> bool {
        self.quiescent
    }

    /// Periods run so far.
    #[must_use]
    pub fn periods(&self) -> u64 {
        self.period
    }

    /// Program periods begun so far: [`NodeNet::periods`], or on a dilated net the radio
    /// periods over `k`, rounded up.
    #[must_use]
    pub fn program_periods(&self) -> u64 {
        match &self.dilation {
            Some(d) => self.period.div_ceil(d.k),
            None => self.period,
        }
    }

    /// The programs, in node order.
    #[must_use]
    pub fn nodes(&self) -> &[P] {
        &self.nodes
    }

    /// Each node's s-element and program, in node order.
    pub fn programs_by_id(&self) -> impl Iterator<Item = (SElementId, &P)> + '_ {
        self.agents
            .iter()
            .zip(&self.nodes)
            .filter_map(|((a, _), n)| match a {
                AgentId::SElement(id) => Some((*id, n)),
                AgentId::Robot(_) => None,
            })
    }

    /// The position of every node (world frame), in node order.
    pub fn positions(&self) -> impl Iterator<Item = Point> + '_ {
        self.agents.iter().map(|a| a.1)
    }

    /// The channel's radio (its counters per s-element and in total).
    #[must_use]
    pub fn radio(&self) -> &Radio {
        &self.radio
    }

    /// The net's programs, in node order (the net taken apart).
    #[must_use]
    pub fn into_nodes(self) -> Vec<(SElementId, P)> {
        self.agents
            .iter()
            .zip(self.nodes)
            .filter_map(|(&(a, _), n)| match a {
                AgentId::SElement(id) => Some((id, n)),
                AgentId::Robot(_) => None,
            })
            .collect()
    }
}

mod deferred;
mod handing;
use handing::hand_over;
#[cfg(test)]
mod tests;
