//! Finding Home over the radio (§5.3): snet-core's flood of extremes
//! ([`snet_core::flood::ExtremesNode`]) run by every s-element on its own radio channel (a layer of the one node-program driver, [`NodeNet`])
//! with the scenario's range, bandwidth, loss and bit errors, each pair a real encoded
//! message (snet extension "extremes", X1001100).
//!
//! Every s-element starts knowing itself as the hottest and, when it is an s-clique origin,
//! as the coldest origin; a node whose pair changed broadcasts it in the next period, and
//! (as the distributed Eikonal does) repeats it every 16 periods, twice
//! ([`crate::renewals::HOME`]), so that a lost message delays the flood but does not stop it. The
//! network runs before the robots start ([`HomeNet::run_to_quiescence`]); Home and the hottest
//! s-element are then the pair most s-elements hold (all of them on a connected S-Net).

use crate::node_net::{Heard, NodeNet, NodeProgram};
use crate::renewals::{HOME, Renewal};
use crate::rng::Purpose;
use crate::scenario::RadioSpec;
use snet_core::clique::CliqueSet;
use snet_core::flood::ExtremesNode;
use snet_core::ids::SElementId;
use snet_core::math::Point;
use snet_core::protocol::{Message, Reading, SElementCommand};
use std::collections::BTreeMap;

/// One s-element's side of the flood: snet-core's node and its renewals.
pub struct HomeNode {
    /// The node program.
    pub node: ExtremesNode,
    renewal: Renewal,
}

impl NodeProgram for HomeNode {
    fn on_period(&mut self, me: SElementId, now: u64) -> Option<Message> {
        let node = self.node;
        // A node that knows no origin yet waits for one.
        self.renewal.message(me, now, HOME, || {
            let coldest = node.coldest?;
            Some(SElementCommand::Extremes {
                coldest: (coldest.1, coldest.0),
                hottest: (node.hottest.1, node.hottest.0),
            })
        })
    }

    fn on_receive(&mut self, message: &Message, heard: Heard) {
        let Message::SElement {
            command: SElementCommand::Extremes { coldest, hottest },
            ..
        } = message
        else {
            return;
        };
        if self
            .node
            .on_message(Some((coldest.1, coldest.0)), (hottest.1, hottest.0))
        {
            self.renewal.mark(heard.now);
        }
    }

    fn is_quiet(&self, now: u64) -> bool {
        self.renewal.settled(now, HOME)
    }
}

/// The flood of one run.
pub type HomeNet = NodeNet<HomeNode>;

impl HomeNet {
    /// The flood over the s-elements at `positions` (their `readings`, the origins of
    /// `cliques`) on a radio with `spec` and streams of `seed`.
    #[must_use]
    pub fn new(
        positions: &BTreeMap<SElementId, Point>,
        readings: &BTreeMap<SElementId, f64>,
        cliques: &CliqueSet,
        spec: RadioSpec,
        seed: u64,
    ) -> Self {
        let origins: std::collections::BTreeSet<SElementId> =
            cliques.cliques().iter().map(|c| c.origin).collect();
        let nodes = positions
            .iter()
            .map(|(id, p)| {
                let r = Reading::saturating(readings.get(id).copied().unwrap_or(0.0));
                // Every node has its pair from the start.
                let mut renewal = Renewal::default();
                renewal.mark(0);
                let node = ExtremesNode::new(*id, r, origins.contains(id));
                (*id, *p, HomeNode { node, renewal })
            })
            .collect();
        NodeNet::from_nodes(nodes, spec, seed, Purpose::HomeRadio)
    }

    /// Home and the hottest s-element: the `(coldest origin, hottest)` pair most s-elements
    /// hold (ties: the smaller IDs); `None` when no s-element knows an origin.
    #[must_use]
    pub fn result(&self) -> Option<(SElementId, SElementId)> {
        let mut votes: BTreeMap<(SElementId, SElementId), usize> = BTreeMap::new();
        for n in self.nodes() {
            if let Some(c) = n.node.coldest {
                *votes.entry((c.1, n.node.hottest.1)).or_default() += 1;
            }
        }
        votes
            .into_iter()
            .max_by(|a, b| a.1.cmp(&b.1).then(b.0.cmp(&a.0)))
            .map(|(pair, _)| pair)
    }
}
