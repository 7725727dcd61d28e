//! The node-program driver's tests: floods over a line and a grid, dilation on the shared
//! medium, ranging noise from the receivers' streams.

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

/// The dilation's slots: every node speaks exactly once a program period (the speakers of
/// the `k` slots partition the nodes, ascending within a slot), and the slots are drawn
/// anew each program period (two nodes sharing a slot once rarely share the next).
#[test]
fn dilated_slots_partition_the_nodes_and_change_every_program_period() {
    let agents: Vec<(AgentId, Point)> = (0..400u32)
        .map(|i| {
            let p = Point::new(0.5 * f64::from(i % 20), 0.5 * f64::from(i / 20));
            (AgentId::SElement(SElementId(i)), p)
        })
        .collect();
    let spec = RadioSpec {
        bandwidth: 250_000.0,
        medium: crate::scenario::MediumKind::Shared,
        ..spec()
    };
    let mut d = Dilation::for_radio(&spec, &agents, 7, Purpose::Radio)
        .unwrap_or_else(|| panic!("a dilation"));
    let mut previous: Option<Vec<u64>> = None;
    for t in 0..4 {
        d.draw(t);
        let mut seen = vec![0u32; agents.len()];
        for phase in 0..d.k {
            let s = d.speakers(phase);
            assert!(
                s.windows(2).all(|w| w[0] < w[1]),
                "ascending in slot {phase}"
            );
            for &i in s {
                assert_eq!(d.slots[i as usize], phase);
                seen[i as usize] += 1;
            }
        }
        assert!(seen.iter().all(|&c| c == 1), "period {t}: {seen:?}");
        if let Some(p) = &previous {
            // Same slot twice by chance: 1 / k of the nodes (k ≈ 90 here).
            let same = p.iter().zip(&d.slots).filter(|(a, b)| a == b).count();
            assert!(same * 20 < agents.len(), "{same} kept their slot");
        }
        previous = Some(d.slots.clone());
    }
}

/// A dilated program period's receptions reach the programs at its end (`deferred.rs`): no
/// node has heard anything of the period when its own slot comes, every reception carries
/// the period its frame ended in, and the programs hear the same receptions, distances (ranging
/// noise from the receivers' streams) and order on one thread as on two and three.
#[test]
fn a_dilated_period_hands_its_receptions_over_at_its_end_alike_on_any_thread_count() {
    /// What a node heard (sender, distance bits, period), and how much it had heard when
    /// it spoke.
    #[derive(Default)]
    struct Log {
        heard: Vec<(usize, u64, u64)>,
        before_speaking: Option<usize>,
    }
    impl NodeProgram for Log {
        const DILATE_ON_SHARED: bool = true;
        fn on_period(&mut self, me: SElementId, now: u64) -> Option<Message> {
            (now == 0).then(|| {
                self.before_speaking = Some(self.heard.len());
                Message::SElement {
                    new: true,
                    sender: me,
                    command: SElementCommand::RangeRequest,
                }
            })
        }
        fn on_receive(&mut self, _: &Message, heard: Heard) {
            self.heard
                .push((heard.from, heard.distance.to_bits(), heard.now));
        }
        fn is_quiet(&self, now: u64) -> bool {
            now > 0
        }
    }
    let run = |threads: usize| {
        // 1 200 nodes: over two chunks of `MIN_CHUNK`, so a pool hands over in parallel.
        let nodes = (0..1_200u32)
            .map(|i| {
                let p = Point::new(0.5 * f64::from(i % 40), 0.5 * f64::from(i / 40));
                (SElementId(i), p, Log::default())
            })
            .collect();
        let spec = RadioSpec {
            bandwidth: 250_000.0,
            medium: crate::scenario::MediumKind::Shared,
            ..spec()
        };
        let mut net = NodeNet::from_nodes(nodes, spec, 7, Purpose::Radio).with_ranging(0.05, 11);
        if threads > 1 {
            net.set_threads(&Threads::new(threads).unwrap_or_else(|e| panic!("{e}")));
        }
        let k = net.dilation().map_or(1, |d| d.k);
        assert!(k > 1, "dilated");
        net.run_to_quiescence(4 * k);
        net.nodes()
            .iter()
            .map(|l| (l.heard.clone(), l.before_speaking))
            .collect::<Vec<_>>()
    };
    let one = run(1);
    for (heard, before) in &one {
        assert_eq!(
            *before,
            Some(0),
            "a node hears its period's receptions only at its end"
        );
        assert!(!heard.is_empty(), "every node has neighbours in range");
        // Heard in the period the frame ended in: 0, or 1 for a frame whose backoffs carried
        // it past 0's end (nothing is sent in 1), in that order.
        assert!(heard.iter().all(|h| h.2 <= 1), "{heard:?}");
        assert!(heard.windows(2).all(|w| w[0].2 <= w[1].2), "{heard:?}");
    }
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
}
