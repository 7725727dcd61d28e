//! The distributed Eikonal of §3.3.1 over the simulator's radio: snet-core's node program
//! ([`EikonalNode`]) run by every s-element, each arrival time a real encoded message (snet
//! extension "arrival", X1001010) on its own radio channel (a layer of the one node-program driver, [`NodeNet`]) with the scenario's range,
//! bandwidth, loss and bit errors.
//!
//! The graph is the s-elements' measured ranges (line of sight only, [`crate::terrain`]);
//! each s-element's speed is `max_speed × F(x)` of the terrain at its position. The
//! s-elements within half a broadcast range of the target (in line of sight; at least the
//! nearest one) hear the target beacon and start at `T = |p − target| / F`. A node whose
//! value dropped broadcasts it in the next period; decision: it repeats its latest value
//! every 16 periods, 4 times after its last change ([`crate::renewals::EIKONAL`]), so that a lost
//! message delays the front but does not cut it, and then falls silent. The network is
//! [`EikonalNet::quiescent`] when no node has anything left to send.

use crate::net_layer::{NetLayer, ServiceInputs, for_each_matching};
use crate::node_net::{Heard, NodeNet, NodeProgram};
use crate::renewals::{EIKONAL, Renewal};
use crate::rng::Purpose;
use crate::scenario::RadioSpec;
use crate::snapshot::{Channel, SElementSnap};
use crate::terrain::Terrain;
use crate::view::SNetView;
use snet_core::eikonal::EikonalError;
use snet_core::eikonal::distributed::{EikonalNetwork, EikonalNode};
use snet_core::ids::SElementId;
use snet_core::math::Point;
use snet_core::protocol::{ArrivalTime, Message, SElementCommand};

/// One s-element's side of the distributed Eikonal: snet-core's node and its renewals.
pub struct ArrivalNode {
    /// The node program.
    pub node: EikonalNode,
    renewal: Renewal,
}

impl NodeProgram for ArrivalNode {
    fn on_period(&mut self, me: SElementId, now: u64) -> Option<Message> {
        let value = self.node.value();
        self.renewal.message(me, now, EIKONAL, || {
            let time = ArrivalTime::from_seconds(value).ok()?;
            Some(SElementCommand::Arrival { time })
        })
    }

    fn on_receive(&mut self, message: &Message, heard: Heard) {
        let Message::SElement {
            command: SElementCommand::Arrival { time },
            ..
        } = message
        else {
            return;
        };
        if self.node.on_message(heard.from, time.seconds()) {
            self.renewal.mark(heard.now);
        }
    }

    fn is_quiet(&self, now: u64) -> bool {
        self.renewal.settled(now, EIKONAL)
    }
}

/// The Eikonal network of one run.
pub type EikonalNet = NodeNet<ArrivalNode>;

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
        let agents: Vec<(SElementId, Point)> =
            view.positions.iter().map(|(i, p)| (*i, *p)).collect();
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
        let speed: Vec<f64> = agents
            .iter()
            .map(|(_, p)| max_speed * terrain.speed(*p))
            .collect();
        let mut nodes: Vec<ArrivalNode> = EikonalNetwork::new(&neighbours, &speed)?
            .into_nodes()
            .into_iter()
            .map(|node| ArrivalNode {
                node,
                renewal: Renewal::default(),
            })
            .collect();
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
            if nodes[i].node.set_source(t) {
                nodes[i].renewal.mark(0);
            }
        }
        let nodes = agents
            .into_iter()
            .zip(nodes)
            .map(|((id, p), n)| (id, p, n))
            .collect();
        Ok(NodeNet::from_nodes(
            nodes,
            spec,
            seed,
            Purpose::EikonalRadio,
        ))
    }

    /// Each s-element's arrival time (s; `∞` where the front never came), ascending ID.
    pub fn values(&self) -> impl Iterator<Item = (SElementId, f64)> + '_ {
        self.programs_by_id().map(|(id, n)| (id, n.node.value()))
    }

    /// The layer of `s`'s `[path]` over `view`, for robots of `max_speed`; `None` without
    /// `[path]`.
    pub fn of(
        s: &crate::scenario::Scenario,
        view: &SNetView,
        max_speed: f64,
    ) -> Result<Option<Self>, EikonalError> {
        let Some(p) = s.path else {
            return Ok(None);
        };
        let net = Self::new(
            view,
            &Terrain::of(s),
            Point::new(p.target[0], p.target[1]),
            max_speed,
            s.radio,
            s.seed,
        )?;
        Ok(Some(net.with_energy_per_bit(s.energy.radio_per_bit)))
    }
}

/// The distributed Eikonal as a layer: it runs until quiescent; the service then serves
/// `−T` in place of the readings; a snapshot shows each s-element's finite arrival time.
impl NetLayer for EikonalNet {
    fn channel(&self) -> Option<Channel> {
        Some(Channel::Eikonal)
    }

    fn radio(&self) -> Option<&crate::radio::Radio> {
        Some(NodeNet::radio(self))
    }

    fn set_threads(&mut self, threads: &crate::threads::Threads) {
        NodeNet::set_threads(self, threads);
    }

    fn run_until(&mut self, end: f64, period: f64) {
        while !self.quiescent() && (NodeNet::periods(self) as f64) * period < end - 1e-12 {
            self.run_period();
        }
    }

    fn periods(&self) -> u64 {
        NodeNet::periods(self)
    }

    fn settled(&self) -> bool {
        self.quiescent()
    }

    fn annotate(&self, selements: &mut [SElementSnap]) {
        let times = self.values().filter(|(_, t)| t.is_finite());
        for_each_matching(selements, times, |e, t| e.arrival = Some(t));
    }

    fn serve(&self, inputs: &mut ServiceInputs) {
        inputs.values = self.values().map(|(id, t)| (id, -t)).collect();
    }
}
