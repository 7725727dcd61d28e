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
//! slot of the `k` (drawn once), so the offered load of an interference neighbourhood drops
//! by `k`; `k` is sized so that every node speaking once a program period offers
//! [`load::TARGET_LOAD`] (0.25 frames per frame time, as the robot service's reply windows). The
//! programs' schedules (in their periods) are unchanged; they take `k` times as long in
//! radio periods.

use crate::radio::{Radio, load};
use crate::rng::{AgentRng, Purpose, stream};
use crate::scenario::RadioSpec;
use rand::RngExt;
use snet_core::ids::{AgentId, SElementId};
use snet_core::math::Point;
use snet_core::protocol::Message;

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

/// A program that runs on every s-element of a [`NodeNet`].
pub trait NodeProgram {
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
    /// `(agent, position)` of every node, in node order.
    agents: Vec<(AgentId, Point)>,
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
}

/// Program periods stretched over radio periods (the module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct Dilation {
    /// Radio periods per program period.
    pub k: u64,
    /// Each node's slot in `0 .. k`, in node order.
    pub slots: Vec<u64>,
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
        let slots = agents
            .iter()
            .map(|&(a, _)| stream(seed, Some(a), purpose).random_range(0..k))
            .collect();
        Some(Self { k, slots })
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
        Self {
            nodes: programs,
            agents,
            radio: Radio::new(spec, seed).with_streams(purpose),
            ranging: None,
            period: 0,
            quiescent: false,
            outbox: Vec::new(),
            dilation: None,
            block_sent: false,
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
        let (now, phase, k) = match &self.dilation {
            Some(d) => (real / d.k, real % d.k, d.k),
            None => (real, 0, 1),
        };
        let slots = self.dilation.as_ref().map(|d| &d.slots);
        let mut outbox = std::mem::take(&mut self.outbox);
        outbox.extend(
            self.nodes
                .iter_mut()
                .zip(&self.agents)
                .enumerate()
                .filter(|(i, _)| slots.is_none_or(|s| s.get(*i) == Some(&phase)))
                .filter_map(|(i, (p, a))| match a.0 {
                    AgentId::SElement(id) => Some((i, p.on_period(id, now)?)),
                    AgentId::Robot(_) => None,
                }),
        );
        let sent = !outbox.is_empty();
        let (agents, nodes, ranging) = (&self.agents, &mut self.nodes, &mut self.ranging);
        self.radio.period_indexed_with(agents, &mut outbox, |r| {
            let (Some(&(_, pf)), Some(&(_, pt))) =
                (agents.get(r.from_index), agents.get(r.to_index))
            else {
                return;
            };
            let k = r.to_index;
            let mut distance = (pt - pf).norm();
            if let Some((sigma, rngs)) = ranging
                && *sigma > 0.0
                && let Some(rng) = rngs.get_mut(k)
            {
                let z: f64 = rng.sample(rand_distr::StandardNormal);
                distance = (distance + *sigma * z).max(1e-3);
            }
            if let Some(p) = nodes.get_mut(k) {
                let heard = Heard {
                    from: r.from_index,
                    distance,
                    now,
                };
                p.on_receive(r.message, heard);
            }
        });
        self.outbox = outbox;
        // Dilated, the net can only rest at the end of a program period (every node has
        // had its slot).
        let sent = sent || self.block_sent;
        self.block_sent = sent && phase + 1 < k;
        self.quiescent = phase + 1 == k
            && !(P::WAKE_ON_SEND && sent)
            && self.radio.is_idle()
            && self.nodes.iter().all(|p| p.is_quiet(now + 1));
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
            .into_iter()
            .zip(self.nodes)
            .filter_map(|((a, _), n)| match a {
                AgentId::SElement(id) => Some((id, n)),
                AgentId::Robot(_) => None,
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::renewals::{Renewal, Schedule};
    use snet_core::protocol::SElementCommand;

    /// A toy program: hop counts from node 0, flooded with renewals.
    struct Hops {
        hops: Option<u8>,
        renewal: Renewal,
    }

    const S: Schedule = Schedule { every: 3, times: 1 };

    impl NodeProgram for Hops {
        const DILATE_ON_SHARED: bool = true;

        fn on_period(&mut self, me: SElementId, now: u64) -> Option<Message> {
            let hops = self.hops;
            self.renewal.message(me, now, S, || {
                let time = snet_core::protocol::ArrivalTime::from_seconds(f64::from(hops?)).ok()?;
                Some(SElementCommand::Arrival { time })
            })
        }

        fn on_receive(&mut self, m: &Message, heard: Heard) {
            let Message::SElement {
                command: SElementCommand::Arrival { time },
                ..
            } = m
            else {
                return;
            };
            let h = (time.seconds().round() as u8).saturating_add(1);
            if self.hops.is_none_or(|mine| h < mine) {
                self.hops = Some(h);
                self.renewal.mark(heard.now);
            }
        }
        fn is_quiet(&self, now: u64) -> bool {
            self.renewal.settled(now, S)
        }
    }

    fn spec() -> RadioSpec {
        RadioSpec {
            range: 1.5,
            bandwidth: 1e6,
            loss: 0.0,
            bit_error_rate: 0.0,
            period: 0.01,
            ..RadioSpec::default()
        }
    }

    /// On a line of nodes 1 m apart (range 1.5 m) the flood reaches node k in period k − 1
    /// with k hops, and the net falls quiet once the last node's renewal is over.
    #[test]
    fn a_flood_over_a_line_counts_hops_and_falls_quiet() {
        let n = 8u32;
        let nodes = (0..n)
            .map(|i| {
                let mut renewal = Renewal::default();
                let hops = (i == 0).then_some(0);
                if i == 0 {
                    renewal.mark(0);
                }
                (
                    SElementId(i),
                    Point::new(f64::from(i), 0.0),
                    Hops { hops, renewal },
                )
            })
            .collect();
        let mut net = NodeNet::from_nodes(nodes, spec(), 1, Purpose::Radio);
        net.run_to_quiescence(100);
        let hops: Vec<Option<u8>> = net.nodes().iter().map(|h| h.hops).collect();
        let want: Vec<Option<u8>> = (0..8u8).map(Some).collect();
        assert_eq!(hops, want);
        // The last node changed in period 6, renews at 9, is settled after 9: 10 periods.
        assert!(net.quiescent());
        assert_eq!(net.periods(), 10);
        let t = net.radio().totals();
        // Each node sends its value and one renewal; inner nodes have 2 receivers, the ends 1.
        assert_eq!(t.sent, 16);
        assert_eq!(t.receptions, 2 * (2 * 6 + 2));
        let before = net.periods();
        net.run_period();
        assert_eq!(net.periods(), before + 1);
        assert_eq!(net.radio().totals(), t, "a quiescent net sends nothing");
    }

    /// A flood over 400 nodes (10 × 10 m, range 1.5 m, 250 kbit/s) on the shared medium:
    /// dilated, it counts the hops the ideal radio counts; undilated, every node renewing in
    /// the same period collides and counts come out wrong or missing.
    #[test]
    fn a_dilated_flood_on_the_shared_medium_counts_what_the_ideal_radio_counts() {
        let grid = |spec: RadioSpec, dilate: bool| {
            let nodes = (0..400u32)
                .map(|i| {
                    let mut renewal = Renewal::default();
                    let hops = (i == 0).then_some(0);
                    if i == 0 {
                        renewal.mark(0);
                    }
                    let p = Point::new(0.5 * f64::from(i % 20), 0.5 * f64::from(i / 20));
                    (SElementId(i), p, Hops { hops, renewal })
                })
                .collect();
            let mut net = NodeNet::from_nodes(nodes, spec, 3, Purpose::Radio);
            if !dilate {
                net = net.with_dilation(None);
            }
            let k = net.dilation().map_or(1, |d| d.k);
            net.run_to_quiescence(200 * k);
            let hops: Vec<Option<u8>> = net.nodes().iter().map(|h| h.hops).collect();
            (hops, net.radio().totals(), k, net.quiescent())
        };
        let ideal = RadioSpec {
            bandwidth: 250_000.0,
            ..spec()
        };
        let shared = RadioSpec {
            medium: crate::scenario::MediumKind::Shared,
            ..ideal
        };
        let (want, _, k1, q1) = grid(ideal, true);
        assert_eq!(k1, 1, "no dilation on the ideal radio");
        assert!(q1 && want.iter().all(Option::is_some));
        let (got, t, k, q) = grid(shared, true);
        // 400 nodes on 9.5 × 9.5 m within 3 m: about 125 neighbours; a 96-bit frame with
        // the mean first backoff, CCA and turnaround takes 1.8 ms: k = ⌈125 · 1.8 / 2.5⌉ ≈ 90.
        eprintln!("dilated k {k}: {t:?}");
        assert!((60..=120).contains(&k), "k = {k}");
        assert!(q, "the dilated flood settles");
        assert_eq!(got, want, "{t:?}");
        assert!(t.collided * 10 < t.receptions, "{t:?}");
        let (undilated, u, _, _) = grid(shared, false);
        eprintln!(
            "undilated: {u:?}, wrong {}",
            undilated.iter().zip(&want).filter(|(a, b)| a != b).count()
        );
        assert_ne!(undilated, want, "{u:?}");
        assert!(u.collided * 2 > u.receptions, "{u:?}");
    }

    /// Ranging noise changes the distances a program hears, from the receiver's stream, and
    /// keeps them positive.
    #[test]
    fn ranging_noise_comes_from_the_receivers_streams() {
        struct Ear(Vec<f64>);
        impl NodeProgram for Ear {
            fn on_period(&mut self, me: SElementId, now: u64) -> Option<Message> {
                (now == 0).then_some(Message::SElement {
                    new: true,
                    sender: me,
                    command: SElementCommand::RangeRequest,
                })
            }
            fn on_receive(&mut self, _: &Message, heard: Heard) {
                self.0.push(heard.distance);
            }
            fn is_quiet(&self, now: u64) -> bool {
                now > 0
            }
        }
        let make = |sigma: Option<f64>| {
            let nodes = (0..2u32)
                .map(|i| (SElementId(i), Point::new(f64::from(i), 0.0), Ear(vec![])))
                .collect();
            let mut net = NodeNet::from_nodes(nodes, spec(), 1, Purpose::Radio);
            if let Some(s) = sigma {
                net = net.with_ranging(s, 5);
            }
            net.run_period();
            net.nodes().iter().map(|e| e.0.clone()).collect::<Vec<_>>()
        };
        assert_eq!(make(None), vec![vec![1.0], vec![1.0]]);
        assert_eq!(make(Some(0.0)), vec![vec![1.0], vec![1.0]]);
        let noisy = make(Some(0.1));
        assert_eq!(noisy, make(Some(0.1)), "same seed, same draws");
        assert!(noisy.iter().all(|d| d[0] != 1.0 && d[0] > 0.0), "{noisy:?}");
        assert_ne!(
            noisy[0], noisy[1],
            "each receiver draws from its own stream"
        );
    }
}
