//! Tests of the radio on the shared medium ([`super`]).
use super::super::tests::{layout, request};
use super::super::{Radio, RadioCounters};
use super::unicast_to;
use crate::scenario::{MediumKind, RadioSpec};
use snet_core::ids::AgentId;
use snet_core::ids::{RobotId, SElementId};
use snet_core::math::Point;
use snet_core::protocol::Message;
use snet_core::protocol::{GradientComponent, SElementCommand};

fn shared(loss: f64, bandwidth: f64, acks: bool) -> RadioSpec {
    RadioSpec {
        range: 2.0,
        bandwidth,
        loss,
        period: 0.01,
        medium: MediumKind::Shared,
        acks,
        ..RadioSpec::default()
    }
}

fn adds_up(t: &RadioCounters) {
    assert_eq!(
        t.receptions,
        t.delivered
            + t.lost
            + t.corrupted_detected
            + t.corrupted_undetected
            + t.collided
            + t.duplicates,
        "{t:?}"
    );
}

#[test]
fn a_lone_broadcast_arrives_once_after_its_backoff_and_airtime() {
    let pos = vec![
        (AgentId::SElement(SElementId(0)), Point::new(0.0, 0.0)),
        (AgentId::SElement(SElementId(1)), Point::new(1.0, 0.0)),
    ];
    let mut radio = Radio::new(shared(0.0, 250_000.0, true), 4);
    let mut got = Vec::new();
    for k in 0..4 {
        let out = if k == 0 { vec![request(0)] } else { vec![] };
        got.extend(radio.period(&pos, out).into_iter().map(|r| (k, r.to)));
    }
    // Ready at the sender's phase in the first period, then at most 7 unit backoff periods
    // (2.24 ms), the CCA and turnaround (0.32 ms) and 40 bits of airtime (0.16 ms): in the
    // first period or, from a late phase, the second.
    assert_eq!(got.len(), 1, "{got:?}");
    assert!(got[0].0 <= 1 && got[0].1 == pos[1].0);
    let t = radio.totals();
    adds_up(&t);
    assert_eq!(
        (t.sent, t.receptions, t.delivered, t.backoffs),
        (1, 1, 1, 1)
    );
    assert_eq!((t.collided, t.acks, t.cca_busy), (0, 0, 0));
    // A broadcast is never acknowledged; its airtime is its bits over the bandwidth.
    assert!((t.airtime - t.bits as f64 / 250_000.0).abs() < 1e-12);
    assert!(radio.is_idle());
}

#[test]
fn under_load_receptions_collide_and_still_add_up() {
    let pos = layout(60, 1);
    let n = pos.len() as u16;
    let mut ideal = Radio::new(
        RadioSpec {
            medium: MediumKind::Ideal,
            ..shared(0.0, 9_600.0, true)
        },
        3,
    );
    let mut radio = Radio::new(shared(0.0, 9_600.0, true), 3);
    for _ in 0..100 {
        ideal.period(&pos, (0..n).map(request).collect());
        radio.period(&pos, (0..n).map(request).collect());
    }
    let (i, t) = (ideal.totals(), radio.totals());
    println!("loaded: ideal {i:?}\nshared {t:?}");
    adds_up(&t);
    // 60 agents on 100 m², each offering a 40-bit frame every 10 ms at 9 600 bit/s: about
    // 4.7 frames per frame time within one interference range, far beyond what any MAC
    // carries (CSMA/CA's peak is below one).
    assert!(
        t.collided > 0 && t.cca_busy > 0 && t.access_failed > 0,
        "{t:?}"
    );
    assert!(t.delivered < i.delivered / 2, "shared {t:?} vs ideal {i:?}");
    // Who sent is on the air: no agent sends two frames at once, so airtime ≤ 1 s per agent.
    assert!(t.airtime <= 60.0 * 100.0 * 0.01 + 1e-9);
    // Same seed, same run.
    let mut again = Radio::new(shared(0.0, 9_600.0, true), 3);
    for _ in 0..100 {
        again.period(&pos, (0..n).map(request).collect());
    }
    assert_eq!(again.totals(), t);
}

#[test]
fn a_light_load_gets_through_as_on_the_ideal_radio() {
    let pos = layout(60, 2);
    let mut ideal = Radio::new(
        RadioSpec {
            medium: MediumKind::Ideal,
            ..shared(0.0, 250_000.0, true)
        },
        5,
    );
    let mut radio = Radio::new(shared(0.0, 250_000.0, true), 5);
    // Each agent sends once every 30 periods, agents staggered over them: two new frames a
    // period in all, on a channel whose frames last 0.16 ms.
    for k in 0..300u16 {
        let out = || {
            (0..60u16)
                .filter(|i| i % 30 == k % 30)
                .map(request)
                .collect::<Vec<_>>()
        };
        ideal.period(&pos, out());
        radio.period(&pos, out());
    }
    for _ in 0..3 {
        radio.period(&pos, vec![]);
    }
    let (i, t) = (ideal.totals(), radio.totals());
    println!("light: ideal {i:?}\nshared {t:?}");
    adds_up(&t);
    assert_eq!(t.sent, i.sent);
    // Two frames a period, 0.16 ms each, within interference range of each other at random
    // phases: a pair overlaps with probability about 2 · 0.16 / 10 = 3 %, and carrier sense
    // prevents most of that.
    assert!(
        t.delivered as f64 >= 0.97 * i.delivered as f64,
        "shared {t:?} vs ideal {i:?}"
    );
}

/// `n` gradient answers from s-element 0 to robot 0 a metre away, one every 5 periods, over
/// `spec`: the share the robot got, and the counters.
fn answers(spec: RadioSpec, n: usize, seed: u64) -> (f64, RadioCounters) {
    let pos = vec![
        (AgentId::Robot(RobotId(0)), Point::new(1.0, 0.0)),
        (AgentId::SElement(SElementId(0)), Point::new(0.0, 0.0)),
    ];
    let gradient = Message::SElement {
        new: true,
        sender: SElementId(0),
        command: SElementCommand::Gradient {
            robot: RobotId(0),
            gx: GradientComponent(1),
            gy: GradientComponent(2),
        },
    };
    assert_eq!(unicast_to(&gradient), Some(AgentId::Robot(RobotId(0))));
    let mut radio = Radio::new(spec, seed);
    let mut got = 0;
    for k in 0..5 * n + 20 {
        let out = if k % 5 == 0 && k < 5 * n {
            vec![gradient.clone()]
        } else {
            vec![]
        };
        got += radio
            .period(&pos, out)
            .iter()
            .filter(|r| r.to == AgentId::Robot(RobotId(0)))
            .count();
    }
    (got as f64 / n as f64, radio.totals())
}

#[test]
fn acknowledged_unicast_recovers_losses_and_drops_duplicates() {
    let n = 2000;
    let (with, t) = answers(shared(0.3, 250_000.0, true), n, 11);
    let (without, u) = answers(shared(0.3, 250_000.0, false), n, 11);
    println!("unicast at loss 0.3: with {with} {t:?}\nwithout {without} {u:?}");
    adds_up(&t);
    adds_up(&u);
    // Without acknowledgements a frame gets through with probability 0.7. With them and
    // macMaxFrameRetries = 3, it is lost only when all four tries are: 0.3⁴ = 0.8 %; a try
    // whose acknowledgement was lost (0.7 · 0.3) is tried again, and the receiver drops
    // the copy.
    assert!(
        (without - 0.7).abs() < 0.04,
        "without acknowledgements {without}"
    );
    assert!((0.98..=1.0).contains(&with), "with acknowledgements {with}");
    assert!(t.retries > 0 && t.duplicates > 0 && t.acks > 0, "{t:?}");
    assert_eq!((u.retries, u.acks, u.duplicates), (0, 0, 0));
    // Every frame delivered was acknowledged at least once.
    assert!(t.acks >= (with * n as f64) as u64);
}

/// A reading (a broadcast by its content, [`unicast_to`] names nobody) handed to the radio
/// with a MAC address ([`super::super::Outgoing`]): on the shared medium with
/// acknowledgements it is retried like the gradient, while a second robot in range still
/// overhears it; the ideal radio sends the same bytes whatever the address.
#[test]
fn a_frame_addressed_at_the_mac_layer_is_acknowledged_and_still_overheard() {
    let reading = Message::SElement {
        new: true,
        sender: SElementId(0),
        command: SElementCommand::Reading {
            value: snet_core::protocol::Reading::from_value(21.5).unwrap_or_default(),
        },
    };
    assert_eq!(unicast_to(&reading), None);
    let pos = vec![
        (AgentId::Robot(RobotId(0)), Point::new(1.0, 0.0)),
        (AgentId::Robot(RobotId(1)), Point::new(0.0, 1.0)),
        (AgentId::SElement(SElementId(0)), Point::new(0.0, 0.0)),
    ];
    let run = |spec: RadioSpec, address: Option<AgentId>| {
        let mut radio = Radio::new(spec, 5);
        let (mut addressee, mut bystander) = (0usize, 0usize);
        let n = 2000;
        for k in 0..5 * n + 20 {
            let mut out = Vec::new();
            if k % 5 == 0 && k < 5 * n {
                out.push((2usize, reading.clone(), address));
            }
            radio.period_indexed_with(&pos, &mut out, |d| match d.to {
                AgentId::Robot(RobotId(0)) => addressee += 1,
                _ => bystander += 1,
            });
        }
        let t = radio.totals();
        adds_up(&t);
        (addressee as f64 / n as f64, bystander as f64 / n as f64, t)
    };
    let to = Some(AgentId::Robot(RobotId(0)));
    let (a, b, t) = run(shared(0.3, 250_000.0, true), to);
    println!("addressed, acks: addressee {a}, bystander {b}, {t:?}");
    // Four tries: 1 − 0.3⁴ ≈ 0.992 reach the addressee. A try ends the frame when the frame
    // and its acknowledgement both arrive (0.7² = 0.49), so it takes K tries, K geometric
    // with p = 0.49 capped at 4, and the bystander, hearing each try with probability 0.7,
    // misses the frame with probability E[0.3^K] = 0.49·0.3 + 0.51·0.49·0.09 +
    // 0.51²·0.49·0.027 + 0.51³·0.0081 ≈ 0.174: it hears 0.826 (more than the 0.7 of one try).
    assert!((0.98..=1.0).contains(&a), "addressee {a}");
    assert!((b - 0.826).abs() < 0.03, "bystander {b}");
    assert!(t.acks > 0 && t.retries > 0 && t.duplicates > 0, "{t:?}");
    let (a, b, t) = run(shared(0.3, 250_000.0, true), None);
    assert!((a - 0.7).abs() < 0.04 && (b - 0.7).abs() < 0.04, "{a} {b}");
    assert_eq!((t.acks, t.retries), (0, 0));
    let ideal = RadioSpec {
        medium: MediumKind::Ideal,
        ..shared(0.3, 250_000.0, true)
    };
    let (a1, b1, t1) = run(ideal, to);
    let (a2, b2, t2) = run(ideal, None);
    assert_eq!(
        (a1, b1, t1.bits, t1.delivered),
        (a2, b2, t2.bits, t2.delivered)
    );
}
