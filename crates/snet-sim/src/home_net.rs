//! Finding Home over the radio (§5.3): snet-core's flood of extremes
//! ([`snet_core::flood::ExtremesNode`]) run by every s-element on its own [`Radio`] channel
//! with the scenario's range, bandwidth, loss and bit errors, each pair a real encoded
//! message (snet extension "extremes", X1001100).
//!
//! Every s-element starts knowing itself as the hottest and, when it is an s-clique origin,
//! as the coldest origin; a node whose pair changed broadcasts it in the next period, and
//! (as the distributed Eikonal does) repeats it every [`RENEW_PERIODS`] periods,
//! [`RENEWALS`] times, so that a lost message delays the flood but does not stop it. The
//! network runs before the robots start ([`HomeNet::run_to_quiescence`]); Home and the hottest
//! s-element are then the pair most s-elements hold (all of them on a connected S-Net).

use crate::assembly::SNetView;
use crate::radio::Radio;
use crate::renewals::Renewals;
use crate::rng::Purpose;
use crate::scenario::RadioSpec;
use snet_core::flood::ExtremesNode;
use snet_core::ids::{AgentId, SElementId};
use snet_core::math::Point;
use snet_core::protocol::{Message, Reading, SElementCommand};
use std::collections::BTreeMap;

/// Periods between repeats of an unchanged pair.
pub const RENEW_PERIODS: u64 = 16;

/// Repeats of a pair after its last change.
pub const RENEWALS: u64 = 2;

/// The flood of one run.
pub struct HomeNet {
    nodes: Vec<ExtremesNode>,
    agents: Vec<(AgentId, Point)>,
    radio: Radio,
    /// When each node sends.
    sends: Renewals,
    periods: u64,
}

impl HomeNet {
    /// The flood over `view`'s s-elements (their readings, its cliques' origins) on a radio
    /// with `spec` and streams of `seed`.
    #[must_use]
    pub fn new(view: &SNetView, spec: RadioSpec, seed: u64) -> Self {
        let origins: std::collections::BTreeSet<SElementId> =
            view.cliques.cliques().iter().map(|c| c.origin).collect();
        let agents: Vec<(AgentId, Point)> = view
            .positions
            .iter()
            .map(|(id, p)| (AgentId::SElement(*id), *p))
            .collect();
        let nodes = view
            .positions
            .keys()
            .map(|id| {
                let r = Reading::saturating(view.readings.get(id).copied().unwrap_or(0.0));
                ExtremesNode::new(*id, r, origins.contains(id))
            })
            .collect();
        // Every node has its pair from the start.
        let mut sends = Renewals::new(agents.len(), RENEW_PERIODS, RENEWALS);
        for i in 0..agents.len() {
            sends.mark(i, 0);
        }
        Self {
            nodes,
            agents,
            radio: Radio::new(spec, seed).with_streams(Purpose::HomeRadio),
            sends,
            periods: 0,
        }
    }

    /// The same network counting `joules` per bit sent.
    #[must_use]
    pub fn with_energy_per_bit(mut self, joules: f64) -> Self {
        self.radio = self.radio.with_energy_per_bit(joules);
        self
    }

    /// One radio period.
    pub fn run_period(&mut self) {
        let now = self.periods;
        let mut outbox = Vec::new();
        for (i, new) in self.sends.due(now) {
            let (Some((AgentId::SElement(id), _)), Some(node)) =
                (self.agents.get(i), self.nodes.get(i))
            else {
                continue;
            };
            // A node that knows no origin yet waits for one.
            let Some(coldest) = node.coldest else {
                continue;
            };
            outbox.push(Message::SElement {
                new,
                sender: *id,
                command: SElementCommand::Extremes {
                    coldest: (coldest.1, coldest.0),
                    hottest: (node.hottest.1, node.hottest.0),
                },
            });
        }
        for r in self.radio.period(&self.agents, outbox) {
            let Message::SElement {
                command: SElementCommand::Extremes { coldest, hottest },
                ..
            } = r.message.as_ref()
            else {
                continue;
            };
            if let Some(node) = self.nodes.get_mut(r.to_index)
                && node.on_message(Some((coldest.1, coldest.0)), (hottest.1, hottest.0))
            {
                self.sends.mark(r.to_index, now);
            }
        }
        self.periods += 1;
    }

    /// Nothing left to send.
    #[must_use]
    pub fn quiescent(&self) -> bool {
        self.radio.is_idle() && self.sends.settled(self.periods)
    }

    /// Runs periods until quiescent or `max_periods`.
    pub fn run_to_quiescence(&mut self, max_periods: u64) {
        while !self.quiescent() && self.periods < max_periods {
            self.run_period();
        }
    }

    /// Periods run.
    #[must_use]
    pub fn periods(&self) -> u64 {
        self.periods
    }

    /// Home and the hottest s-element: the `(coldest origin, hottest)` pair most s-elements
    /// hold (ties: the smaller IDs); `None` when no s-element knows an origin.
    #[must_use]
    pub fn result(&self) -> Option<(SElementId, SElementId)> {
        let mut votes: BTreeMap<(SElementId, SElementId), usize> = BTreeMap::new();
        for n in &self.nodes {
            if let Some(c) = n.coldest {
                *votes.entry((c.1, n.hottest.1)).or_default() += 1;
            }
        }
        votes
            .into_iter()
            .max_by(|a, b| a.1.cmp(&b.1).then(b.0.cmp(&a.0)))
            .map(|(pair, _)| pair)
    }

    /// Each s-element's pair, ascending ID.
    pub fn nodes(&self) -> impl Iterator<Item = (SElementId, &ExtremesNode)> + '_ {
        self.agents
            .iter()
            .zip(&self.nodes)
            .filter_map(|((a, _), n)| match a {
                AgentId::SElement(id) => Some((*id, n)),
                AgentId::Robot(_) => None,
            })
    }

    /// The channel's radio (counters).
    #[must_use]
    pub fn radio(&self) -> &Radio {
        &self.radio
    }
}
