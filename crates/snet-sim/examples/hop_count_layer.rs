//! A new S-Net service in one file: a node program that every s-element runs over its own
//! radio channel, driven by snet's one node-program driver (`snet_sim::node_net::NodeNet`).
//!
//! The program floods hop counts from one s-element (the discrete Eikonal: every link one
//! unit): a node whose count dropped broadcasts it in the next period and repeats it on the
//! flooding layers' schedule (`snet_sim::renewals`), so a lost message delays the flood but
//! does not cut it. The example lays out the s-elements of a scenario, runs the flood to
//! quiescence on a perfect and on a lossy radio, and checks every count against a
//! breadth-first search over the same radio links, read back through the layer trait
//! (`snet_sim::net_layer::NetLayer`) as a snapshot would show them.
//!
//! Run: `cargo run -p snet-sim --example hop_count_layer`

use snet_core::ids::SElementId;
use snet_core::math::Point;
use snet_core::protocol::{ArrivalTime, Message, SElementCommand};
use snet_sim::net_layer::{NetLayer, for_each_matching};
use snet_sim::node_net::{Heard, NodeNet, NodeProgram};
use snet_sim::renewals::{EIKONAL, Renewal};
use snet_sim::rng::Purpose;
use snet_sim::scenario::{RadioSpec, Scenario, SelementSpec};
use snet_sim::snapshot::{Channel, SElementSnap};
use std::collections::VecDeque;

/// One s-element's side of the flood.
struct HopCount {
    hops: Option<u32>,
    renewal: Renewal,
}

impl NodeProgram for HopCount {
    fn on_period(&mut self, me: SElementId, now: u64) -> Option<Message> {
        let hops = self.hops;
        // The count travels in the Eikonal's message (a value per node, 1 ms resolution).
        self.renewal.message(me, now, EIKONAL, || {
            let time = ArrivalTime::from_seconds(f64::from(hops?)).ok()?;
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
        let h = time.seconds().round() as u32 + 1;
        if self.hops.is_none_or(|mine| h < mine) {
            self.hops = Some(h);
            self.renewal.mark(heard.now);
        }
    }

    fn is_quiet(&self, now: u64) -> bool {
        self.renewal.settled(now, EIKONAL)
    }
}

/// The flood as an S-Net layer of a run ([`NetLayer`]): what the loop, the snapshot and the
/// metrics read of it. A layer inside snet-sim implements the trait on its `NodeNet` type
/// directly; outside the crate the orphan rule asks for this wrapper.
struct HopLayer(NodeNet<HopCount>);

impl NetLayer for HopLayer {
    fn channel(&self) -> Option<Channel> {
        None
    }

    fn radio(&self) -> Option<&snet_sim::radio::Radio> {
        Some(self.0.radio())
    }

    fn run_until(&mut self, end: f64, period: f64) {
        while !self.0.quiescent() && (self.0.periods() as f64) * period < end {
            self.0.run_period();
        }
    }

    fn periods(&self) -> u64 {
        self.0.periods()
    }

    fn settled(&self) -> bool {
        self.0.quiescent()
    }

    /// Each s-element's hop count, shown where a snapshot shows arrival times.
    fn annotate(&self, selements: &mut [SElementSnap]) {
        let hops = self
            .0
            .programs_by_id()
            .filter_map(|(id, n)| Some((id, f64::from(n.hops?))));
        for_each_matching(selements, hops, |e, h| e.arrival = Some(h));
    }
}

/// Hop counts from `positions[0]` by breadth-first search over links shorter than `range`.
fn reference(positions: &[(SElementId, Point)], range: f64) -> Vec<Option<u32>> {
    let mut hops = vec![None; positions.len()];
    let mut queue = VecDeque::from([0usize]);
    hops[0] = Some(0);
    while let Some(i) = queue.pop_front() {
        for j in 0..positions.len() {
            if hops[j].is_none() && (positions[i].1 - positions[j].1).norm() <= range {
                hops[j] = hops[i].map(|h| h + 1);
                queue.push_back(j);
            }
        }
    }
    hops
}

/// The flood over `positions` on `radio`, from `positions[0]`: counts and periods.
fn flood(
    positions: &[(SElementId, Point)],
    radio: RadioSpec,
    seed: u64,
) -> (Vec<Option<u32>>, u64) {
    let nodes = positions
        .iter()
        .enumerate()
        .map(|(i, &(id, p))| {
            let mut renewal = Renewal::default();
            if i == 0 {
                renewal.mark(0);
            }
            let hops = (i == 0).then_some(0);
            (id, p, HopCount { hops, renewal })
        })
        .collect();
    let mut layer = HopLayer(NodeNet::from_nodes(nodes, radio, seed, Purpose::Radio));
    // At most 10 000 periods, as the loop would run it.
    layer.run_until(10_000.0 * radio.period, radio.period);
    let t = layer.totals();
    println!(
        "  loss {:.1}: settled {} after {} periods; {} messages, {} receptions, {} lost",
        radio.loss,
        layer.settled(),
        layer.periods(),
        t.sent,
        t.receptions,
        t.lost
    );
    // The counts as a snapshot of the run shows them (positions are in ID order here).
    let mut snaps: Vec<SElementSnap> = positions
        .iter()
        .map(|(id, _)| SElementSnap {
            id: id.0,
            ..SElementSnap::default()
        })
        .collect();
    layer.annotate(&mut snaps);
    let hops = snaps.iter().map(|e| e.arrival.map(|h| h as u32)).collect();
    (hops, layer.periods())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut s = Scenario::new("hop-count", [0.0, 0.0], [12.0, 12.0], 10.0);
    s.seed = 7;
    s.selements = Some(SelementSpec::random(600, 1.0));
    let positions = snet_sim::assembly::selement_positions(&s).ok_or("no layout")?;
    let want = reference(&positions, s.radio.range);
    let reached = want.iter().filter(|h| h.is_some()).count();
    println!(
        "{} s-elements, range {} m: {reached} reachable from s-element 0, at most {} hops",
        positions.len(),
        s.radio.range,
        want.iter().flatten().max().copied().unwrap_or(0)
    );
    let perfect = RadioSpec {
        loss: 0.0,
        ..s.radio
    };
    let (got, _) = flood(&positions, perfect, s.seed);
    let wrong = got.iter().zip(&want).filter(|(g, w)| g != w).count();
    println!("  perfect radio: {wrong} counts differ from the breadth-first search");
    if wrong > 0 {
        return Err(format!("{wrong} hop counts differ on a perfect radio").into());
    }
    let lossy = RadioSpec {
        loss: 0.3,
        ..s.radio
    };
    let (got, _) = flood(&positions, lossy, s.seed);
    let wrong = got.iter().zip(&want).filter(|(g, w)| g != w).count();
    println!("  loss 0.3: {wrong} counts differ (a lost message can make a count too long)");
    Ok(())
}
