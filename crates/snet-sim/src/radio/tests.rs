//! Tests of [`super`].
use super::reception::flip_bits;
use super::*;
use crate::rng::stream;
use rand::RngExt;
use rand::SeedableRng;
use snet_core::ids::SElementId;
use snet_core::protocol::SElementCommand;

fn spec(loss: f64, ber: f64, bandwidth: f64) -> RadioSpec {
    RadioSpec {
        range: 2.0,
        bandwidth,
        loss,
        bit_error_rate: ber,
        period: 0.01,
        ..RadioSpec::default()
    }
}

/// `n` s-elements uniform on a 10 m square (also the shared medium's tests' layout).
pub(super) fn layout(n: u16, seed: u64) -> Vec<(AgentId, Point)> {
    let mut rng = AgentRng::seed_from_u64(seed);
    (0..n)
        .map(|i| {
            (
                AgentId::SElement(SElementId(u32::from(i))),
                Point::new(10.0 * rng.random::<f64>(), 10.0 * rng.random::<f64>()),
            )
        })
        .collect()
}

/// S-element `i`'s range request.
pub(super) fn request(i: u16) -> Message {
    Message::SElement {
        new: true,
        sender: SElementId(u32::from(i)),
        command: SElementCommand::RangeRequest,
    }
}

fn everyone(n: u16) -> Vec<Message> {
    (0..n).map(request).collect()
}

#[test]
fn perfect_radio_reaches_exactly_the_agents_in_range() {
    let pos = layout(60, 1);
    let mut radio = Radio::new(spec(0.0, 0.0, 1e6), 9);
    let rx = radio.period(&pos, everyone(60));
    let mut expected = 0;
    for (a, pa) in &pos {
        for (b, pb) in &pos {
            if a != b && (pa - pb).norm() < 2.0 {
                expected += 1;
                assert!(
                    rx.iter().any(|r| r.to == *b && r.message.sender() == *a),
                    "{a} → {b}"
                );
            }
        }
    }
    assert_eq!(rx.len(), expected);
    let t = radio.totals();
    assert_eq!(
        (t.sent, t.delivered, t.lost, t.dropped),
        (60, expected as u64, 0, 0)
    );
    assert_eq!(t.bits, 60 * 40);
}

#[test]
fn loss_probability_is_honoured() {
    let pos = layout(40, 2);
    let mut radio = Radio::new(spec(0.3, 0.0, 1e6), 3);
    for _ in 0..200 {
        radio.period(&pos, everyone(40));
    }
    let t = radio.totals();
    let share = t.lost as f64 / (t.lost + t.delivered) as f64;
    assert!(
        (share - 0.3).abs() < 0.02,
        "lost share {share} of {}",
        t.lost + t.delivered
    );
}

#[test]
fn bit_errors_hit_the_real_bytes_and_the_crc_catches_them() {
    let pos = layout(40, 4);
    let ber = 0.005;
    let mut radio = Radio::new(spec(0.0, ber, 1e6), 5);
    for _ in 0..200 {
        radio.period(&pos, everyone(40));
    }
    let t = radio.totals();
    let receptions = (t.delivered + t.corrupted_detected + t.corrupted_undetected) as f64;
    let corrupted = (t.corrupted_detected + t.corrupted_undetected) as f64 / receptions;
    // A 40-bit message survives with probability (1 − BER)⁴⁰.
    let expect = 1.0 - (1.0 - ber).powi(40);
    assert!(
        (corrupted - expect).abs() < 0.02,
        "corrupted {corrupted}, expected {expect}"
    );
    // Single flips are always detected; undetected ones need ≥ 2 flips and a CRC collision.
    assert!(t.corrupted_undetected * 100 < t.corrupted_detected, "{t:?}");
}

#[test]
fn bandwidth_queues_then_drops() {
    let pos = layout(2, 6);
    // 100 bits per 0.01 s period: two 40-bit messages.
    let mut radio = Radio::new(spec(0.0, 0.0, 10_000.0), 7);
    let burst: Vec<Message> = (0..7).map(|_| request(0)).collect();
    radio.period(&pos, burst);
    let c = radio.counters(AgentId::SElement(SElementId(0)));
    assert_eq!(
        (c.sent, c.dropped),
        (2, 3),
        "the queue keeps 4, the budget sends 2"
    );
    radio.period(&pos, vec![]);
    let c = radio.counters(AgentId::SElement(SElementId(0)));
    assert_eq!((c.sent, c.dropped), (4, 3), "the other 2 go next period");
    radio.period(&pos, vec![]);
    assert_eq!(radio.counters(AgentId::SElement(SElementId(0))).sent, 4);
}

#[test]
fn a_message_longer_than_one_budget_goes_out_later() {
    use snet_core::ids::RobotId;
    use snet_core::protocol::{Coord, RobotCommand};
    let pos = vec![
        (AgentId::Robot(RobotId(0)), Point::new(0.0, 0.0)),
        (AgentId::SElement(SElementId(1)), Point::new(1.0, 0.0)),
    ];
    // 9600 bit/s and 0.01 s periods: 96 bits per period; talk-to-origin is 17 bytes.
    let mut radio = Radio::new(spec(0.0, 0.0, 9600.0), 1);
    let m = Message::Robot {
        new: true,
        sender: RobotId(0),
        command: RobotCommand::TalkToOrigin {
            first: (SElementId(1), Coord(1), Coord(2)),
            second: (SElementId(2), Coord(3), Coord(4)),
        },
    };
    assert!(
        radio.period(&pos, vec![m.clone()]).is_empty(),
        "136 bits do not fit 96"
    );
    let rx = radio.period(&pos, vec![]);
    assert_eq!(rx.len(), 1, "sent with two periods' budget");
    assert_eq!(*rx[0].message, m);
    assert_eq!(radio.totals().sent, 1);
}

#[test]
fn same_seed_same_receptions() {
    let pos = layout(30, 8);
    let run = || {
        let mut radio = Radio::new(spec(0.2, 0.01, 1e6), 11);
        (0..20)
            .flat_map(|_| radio.period(&pos, everyone(30)))
            .collect::<Vec<_>>()
    };
    assert_eq!(run(), run());
}

/// The gap sampling flips each bit independently with probability `ber`: the flip count
/// matches `n·ber` and every bit position is hit about equally often.
#[test]
fn bit_flips_are_independent_with_the_given_rate() {
    let mut rng = stream(9, None, Purpose::Radio);
    let bytes = [0u8; 10];
    let (trials, ber) = (20_000, 0.01);
    let mut per_bit = [0u32; 80];
    let mut clean = 0;
    for _ in 0..trials {
        match flip_bits(&bytes, ber, &mut rng) {
            None => clean += 1,
            Some(rx) => {
                for (k, hit) in per_bit.iter_mut().enumerate() {
                    *hit += u32::from(rx[k / 8] >> (k % 8) & 1);
                }
            }
        }
    }
    let total: u32 = per_bit.iter().sum();
    let expected = f64::from(trials) * 80.0 * ber; // 16 000
    assert!(
        (f64::from(total) - expected).abs() < 4.0 * expected.sqrt(),
        "{total}"
    );
    let per = expected / 80.0; // 200 per bit
    assert!(
        per_bit
            .iter()
            .all(|&h| (f64::from(h) - per).abs() < 5.0 * per.sqrt())
    );
    let p_clean = (1.0 - ber).powi(80);
    assert!((f64::from(clean) / f64::from(trials) - p_clean).abs() < 0.01);
    assert_eq!(flip_bits(&bytes, 0.0, &mut rng), None);
    assert_eq!(flip_bits(&bytes, 1.0, &mut rng), Some(vec![0xff; 10]));
}

/// The agent list may change between periods: an agent that is absent keeps its counters
/// and its waiting message, which goes out once it is back.
#[test]
fn agents_that_leave_keep_their_state_and_send_when_back() {
    let mut radio = Radio::new(spec(0.0, 0.0, 1e6), 1);
    let all = layout(80, 4);
    let r = radio.period(&all, vec![request(3)]);
    assert!(!r.is_empty());
    let sent = radio.counters(AgentId::SElement(SElementId(3))).sent;
    assert_eq!(sent, 1);
    // Agent 3 leaves; a message it hands over waits.
    let without: Vec<_> = all
        .iter()
        .copied()
        .filter(|(a, _)| *a != AgentId::SElement(SElementId(3)))
        .collect();
    assert!(radio.period(&without, vec![request(3)]).is_empty());
    assert!(!radio.is_idle());
    assert_eq!(radio.counters(AgentId::SElement(SElementId(3))).sent, 1);
    // Back: the waiting message goes out without a new one.
    let back = radio.period(&all, vec![]);
    assert_eq!(back.len(), r.len());
    assert_eq!(radio.counters(AgentId::SElement(SElementId(3))).sent, 2);
    assert!(radio.is_idle());
    assert_eq!(radio.totals().sent, 2);
}

/// The O(1) running totals count what the per-agent sum counts, on a run with losses, bit
/// errors and resends, full queues (a narrow band) and agents leaving and coming back.
#[test]
fn running_totals_equal_the_sum_over_agents() {
    let pos = layout(40, 7);
    let mut radio = Radio::new(spec(0.1, 0.004, 6000.0), 9);
    for k in 0..150 {
        // Every third period the last ten agents are away; their messages wait.
        let here = if k % 3 == 0 { &pos[..30] } else { &pos[..] };
        radio.period(here, everyone(40));
    }
    let (t, r) = (radio.totals(), radio.running_totals());
    assert!(
        t.dropped > 0 && t.lost > 0 && t.corrupted_detected > 0,
        "{t:?}"
    );
    assert_eq!(
        (t.sent, t.receptions, t.delivered, t.lost),
        (r.sent, r.receptions, r.delivered, r.lost)
    );
    assert_eq!(
        (
            t.corrupted_detected,
            t.corrupted_undetected,
            t.dropped,
            t.bits
        ),
        (
            r.corrupted_detected,
            r.corrupted_undetected,
            r.dropped,
            r.bits
        )
    );
    // Summed in another order: equal to a few ulps.
    approx::assert_relative_eq!(t.energy, r.energy, max_relative = 1e-12);
}

/// The fixed agent list (`Radio::fix_agents`): periods handed it deliver exactly what periods
/// handed an equal copy deliver, on both media; a period handed another list (one agent
/// moved next to another) is not mistaken for it, and the moved agent is heard where it is.
#[test]
fn the_fixed_agent_list_skips_only_checks() {
    use crate::scenario::MediumKind;
    for medium in [MediumKind::Ideal, MediumKind::Shared] {
        let s = RadioSpec {
            medium,
            ..spec(0.1, 0.0, 9_600.0)
        };
        let pos = layout(80, 3);
        let fixed: Arc<[(AgentId, Point)]> = pos.clone().into();
        let mut a = Radio::new(s, 5);
        a.fix_agents(Arc::clone(&fixed));
        let mut b = Radio::new(s, 5);
        let key = |r: &Reception| (r.to_index, r.from_index, r.message.sender());
        for round in 0..6 {
            let out: Vec<(usize, Message)> = (0..80u16)
                .filter(|i| (i + round) % 3 == 0)
                .map(|i| (usize::from(i), request(i)))
                .collect();
            let ra = a.period_indexed(&fixed, out.clone());
            let rb = b.period_indexed(&pos, out);
            assert_eq!(
                ra.iter().map(key).collect::<Vec<_>>(),
                rb.iter().map(key).collect::<Vec<_>>(),
                "{medium:?}, round {round}"
            );
        }
        // Agent 0 moves onto agent 40: a new list, whose receptions follow the move.
        let mut moved = pos.clone();
        moved[0].1 = pos[40].1 + snet_core::math::Vector::new(0.01, 0.0);
        let far_from_40: Vec<usize> = (1..80)
            .filter(|&k| {
                (pos[k].1 - pos[0].1).norm() < 2.0 && (pos[k].1 - moved[0].1).norm() >= 2.0
            })
            .collect();
        assert!(
            !far_from_40.is_empty(),
            "agent 0 moves out of someone's range"
        );
        let mut heard_by = Vec::new();
        for _ in 0..40 {
            let rx = a.period_indexed(&moved, vec![(0, request(0))]);
            heard_by.extend(rx.iter().filter(|r| r.from_index == 0).map(|r| r.to_index));
        }
        assert!(
            heard_by.contains(&40),
            "{medium:?}: agent 0 heard next to agent 40"
        );
        assert!(
            heard_by.iter().all(|k| !far_from_40.contains(k)),
            "{medium:?}: agent 0 heard where it was"
        );
    }
}
