//! The distributed Eikonal of §3.3.1 over the simulator's radio: snet-core's node program
//! ([`EikonalNode`]) run by every s-element, each arrival time a real encoded message (snet
//! extension "arrival", X1001010) on its own [`Radio`] channel with the scenario's range,
//! bandwidth, loss and bit errors.
//!
//! The graph is the s-elements' measured ranges (line of sight only, [`crate::terrain`]);
//! each s-element's speed is `max_speed × F(x)` of the terrain at its position. The
//! s-elements within half a broadcast range of the target (in line of sight; at least the
//! nearest one) hear the target beacon and start at `T = |p − target| / F`. A node whose
//! value dropped broadcasts it in the next period; decision: it repeats its latest value
//! every [`RENEW_PERIODS`] periods, [`RENEWALS`] times after its last change, so that a lost
//! message delays the front but does not cut it, and then falls silent. The network is
//! [`EikonalNet::quiescent`] when no node has anything left to send.

use crate::assembly::SNetView;
use crate::radio::Radio;
use crate::renewals::Renewals;
use crate::rng::Purpose;
use crate::scenario::RadioSpec;
use crate::terrain::Terrain;
use snet_core::eikonal::EikonalError;
use snet_core::eikonal::distributed::{EikonalNetwork, EikonalNode};
use snet_core::ids::{AgentId, SElementId};
use snet_core::math::Point;
use snet_core::protocol::{ArrivalTime, Message, SElementCommand};

/// Periods between repeats of an unchanged value.
pub const RENEW_PERIODS: u64 = 16;

/// Repeats of a value after its last change.
pub const RENEWALS: u64 = 4;

/// The Eikonal network of one run.
pub struct EikonalNet {
    nodes: Vec<EikonalNode>,
    agents: Vec<(AgentId, Point)>,
    radio: Radio,
    /// When each node sends.
    sends: Renewals,
    periods: u64,
}

impl EikonalNet {
    /// The network over `view`'s s-elements and measured ranges towards `target`, on a radio
    /// with `spec` and streams of `seed`; robots of `max_speed` on `terrain`.
    pub fn new(
        view: &SNetView,
        terrain: &Terrain,
        target: Point,
        max_speed: f64,
        spec: RadioSpec,
        seed: u64,
    ) -> Result<Self, EikonalError> {
        let ids: Vec<SElementId> = view.positions.keys().copied().collect();
        let index = |id: SElementId| ids.binary_search(&id).ok();
        let neighbours: Vec<Vec<(usize, f64)>> = ids
            .iter()
            .map(|&a| {
                view.ranges
                    .neighbours(a)
                    .filter_map(|(b, d)| Some((index(b)?, d)))
                    .collect()
            })
            .collect();
        let agents: Vec<(AgentId, Point)> = view
            .positions
            .iter()
            .map(|(id, p)| (AgentId::SElement(*id), *p))
            .collect();
        let speed: Vec<f64> = agents
            .iter()
            .map(|(_, p)| max_speed * terrain.speed(*p))
            .collect();
        let mut nodes = EikonalNetwork::new(&neighbours, &speed)?.into_nodes();
        let mut sends = Renewals::new(nodes.len(), RENEW_PERIODS, RENEWALS);
        let near: Vec<usize> = (0..agents.len())
            .filter(|&i| {
                let p = agents[i].1;
                (p - target).norm() <= 0.5 * view.range && terrain.line_of_sight(p, target)
            })
            .collect();
        let seeds = if near.is_empty() {
            (0..agents.len())
                .min_by(|&a, &b| {
                    (agents[a].1 - target)
                        .norm()
                        .total_cmp(&(agents[b].1 - target).norm())
                })
                .into_iter()
                .collect()
        } else {
            near
        };
        if seeds.is_empty() {
            return Err(EikonalError::NoSource);
        }
        for i in seeds {
            let t = (agents[i].1 - target).norm() / speed[i];
            if nodes[i].set_source(t) {
                sends.mark(i, 0);
            }
        }
        Ok(Self {
            nodes,
            agents,
            radio: Radio::new(spec, seed).with_streams(Purpose::EikonalRadio),
            sends,
            periods: 0,
        })
    }

    /// The same network counting `joules` per bit sent.
    #[must_use]
    pub fn with_energy_per_bit(mut self, joules: f64) -> Self {
        self.radio = self.radio.with_energy_per_bit(joules);
        self
    }

    /// One radio period: nodes with a new value (or a renewal due) broadcast it; receivers
    /// update and mark themselves changed when their value dropped.
    pub fn run_period(&mut self) {
        let now = self.periods;
        let mut outbox = Vec::new();
        for (i, new) in self.sends.due(now) {
            let (Some((AgentId::SElement(id), _)), Some(node)) =
                (self.agents.get(i), self.nodes.get(i))
            else {
                continue;
            };
            let Ok(time) = ArrivalTime::from_seconds(node.value()) else {
                continue;
            };
            outbox.push(Message::SElement {
                new,
                sender: *id,
                command: SElementCommand::Arrival { time },
            });
        }
        for r in self.radio.period(&self.agents, outbox) {
            let Message::SElement {
                command: SElementCommand::Arrival { time },
                ..
            } = r.message.as_ref()
            else {
                continue;
            };
            if let Some(node) = self.nodes.get_mut(r.to_index)
                && node.on_message(r.from_index, time.seconds())
            {
                self.sends.mark(r.to_index, now);
            }
        }
        self.periods += 1;
    }

    /// Nothing left to send: every value is final and its renewals are over.
    #[must_use]
    pub fn quiescent(&self) -> bool {
        self.radio.is_idle() && self.sends.settled(self.periods)
    }

    /// Periods run.
    #[must_use]
    pub fn periods(&self) -> u64 {
        self.periods
    }

    /// Each s-element's arrival time (s; `∞` where the front never came), ascending ID.
    pub fn values(&self) -> impl Iterator<Item = (SElementId, f64)> + '_ {
        self.agents
            .iter()
            .zip(&self.nodes)
            .filter_map(|((a, _), n)| match a {
                AgentId::SElement(id) => Some((*id, n.value())),
                AgentId::Robot(_) => None,
            })
    }

    /// The channel's radio (counters).
    #[must_use]
    pub fn radio(&self) -> &Radio {
        &self.radio
    }
}
