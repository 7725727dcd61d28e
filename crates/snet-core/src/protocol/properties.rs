//! Codec properties: every single-, double- (short messages) and triple-bit error is
//! detected, the decoder survives a million random and corrupted buffers, and generated
//! messages of every command round-trip (proptest).

use super::tests::{every_command, golden};
use super::*;
use crate::ids::{RobotId, SElementId};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn flip(bytes: &[u8], bits: &[usize]) -> Vec<u8> {
    let mut v = bytes.to_vec();
    for &b in bits {
        v[b / 8] ^= 1 << (b % 8);
    }
    v
}

/// Messages up to this many bytes (CRC included) have every double-bit error detected.
const DOUBLE_BIT_MAX_BYTES: usize = 15;

/// Every single- and triple-bit error of every command is detected (CRC-8 0x07 has the factor
/// x + 1, so all odd-weight errors are caught), and every double-bit error of messages up to
/// [`DOUBLE_BIT_MAX_BYTES`] (127-bit codewords are the limit of x⁸+x²+x+1); longer messages
/// (talk-to-origin, 17 bytes; talk-to-one with ≥ 5 targets) have undetectable double-bit
/// patterns, which the test also pins.
#[test]
fn parity_detects_all_one_two_and_three_bit_errors() {
    let mut checked = 0u64;
    let mut long_undetected = 0u64;
    let four = Message::Robot {
        new: true,
        sender: RobotId(3),
        command: RobotCommand::TalkToOne {
            targets: (1..=4).map(SElementId).collect(),
        },
    };
    let all = every_command()
        .into_iter()
        .chain(golden().into_iter().map(|g| g.0));
    for msg in all.chain([four]) {
        let b = encode(&msg).expect("encodable");
        let n = b.len() * 8;
        for i in 0..n {
            assert!(decode(&flip(&b, &[i])).is_err(), "1-bit {i} of {msg:?}");
            for j in i + 1..n {
                let detected = decode(&flip(&b, &[i, j])).is_err();
                if b.len() <= DOUBLE_BIT_MAX_BYTES {
                    assert!(detected, "2-bit {i},{j} of {msg:?}");
                } else if !detected {
                    long_undetected += 1;
                }
                for k in j + 1..n {
                    let f = flip(&b, &[i, j, k]);
                    assert!(
                        matches!(decode(&f), Err(DecodeError::Parity { .. })),
                        "3-bit"
                    );
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 100_000, "{checked}");
    assert!(
        long_undetected > 0,
        "messages over 15 bytes: the documented double-bit gap is gone"
    );
}

/// The always-on robustness test: 10⁶ random and bit-flipped buffers never make `decode`
/// panic, and whatever decodes re-encodes to the same bytes.
#[test]
fn decoder_survives_a_million_buffers() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5e7);
    let valid: Vec<Vec<u8>> = every_command()
        .iter()
        .map(|m| encode(m).expect("encodable"))
        .collect();
    let mut decoded = 0u32;
    let mut buf = Vec::with_capacity(64);
    for i in 0..1_000_000u32 {
        buf.clear();
        if i % 2 == 0 {
            let len = rng.random_range(0..40usize);
            buf.extend((0..len).map(|_| rng.random::<u8>()));
        } else {
            buf.extend_from_slice(&valid[rng.random_range(0..valid.len())]);
            let flips = rng.random_range(1..=8usize);
            for _ in 0..flips {
                let bit = rng.random_range(0..buf.len() * 8);
                buf[bit / 8] ^= 1 << (bit % 8);
            }
            if rng.random_bool(0.1) {
                let cut = rng.random_range(0..buf.len());
                buf.truncate(cut);
            }
        }
        if let Ok(msg) = decode(&buf) {
            decoded += 1;
            assert_eq!(encode(&msg).expect("decoded messages encode"), buf);
        }
    }
    // About 1/256 of random buffers pass the CRC; few of those are well formed.
    assert!(decoded < 20_000, "{decoded}");
}

fn arb_coord() -> impl Strategy<Value = Coord> {
    any::<i16>().prop_map(Coord)
}

fn arb_message() -> impl Strategy<Value = Message> {
    // Mostly 16-bit IDs (the thesis's width), sometimes wide ones.
    let sid = || {
        prop_oneof![
            3 => any::<u16>().prop_map(|v| SElementId(u32::from(v))),
            1 => any::<u32>().prop_map(SElementId),
        ]
    };
    let rid = || {
        prop_oneof![
            3 => any::<u16>().prop_map(|v| RobotId(u32::from(v))),
            1 => any::<u32>().prop_map(RobotId),
        ]
    };
    let robot_cmd =
        prop_oneof![
            Just(RobotCommand::Reset),
            Just(RobotCommand::IsAnybodyThere),
            Just(RobotCommand::IsHomeAround),
            (
                sid(),
                arb_coord(),
                arb_coord(),
                sid(),
                arb_coord(),
                arb_coord()
            )
                .prop_map(|(a, ax, ay, b, bx, by)| RobotCommand::TalkToOrigin {
                    first: (a, ax, ay),
                    second: (b, bx, by),
                }),
            proptest::collection::vec(sid(), 0..=255)
                .prop_map(|targets| RobotCommand::TalkToOne { targets }),
            (sid(), arb_coord(), arb_coord())
                .prop_map(|(origin, x, y)| RobotCommand::LocalPosition { origin, x, y }),
            sid().prop_map(|target| RobotCommand::TalkToBlackOrigin { target }),
            (rid(), rid(), any::<u16>(), any::<u16>()).prop_map(|(first, second, a, b)| {
                RobotCommand::Cooperation {
                    first,
                    second,
                    distance_first: Distance(a),
                    distance_second: Distance(b),
                }
            }),
        ];
    let s_cmd = prop_oneof![
        Just(SElementCommand::Reset),
        Just(SElementCommand::RangeRequest),
        Just(SElementCommand::OriginAssertion),
        (sid(), any::<u16>()).prop_map(|(asked, d)| SElementCommand::RangeResponse {
            asked,
            distance: Distance(d),
        }),
        sid().prop_map(|origin| SElementCommand::Member { origin }),
        Just(SElementCommand::Eligible),
        proptest::collection::vec(sid(), 0..=255)
            .prop_map(|members| SElementCommand::Located { members }),
        any::<i16>().prop_map(|v| SElementCommand::Reading { value: Reading(v) }),
        any::<u32>().prop_map(|t| SElementCommand::Arrival {
            time: ArrivalTime(t)
        }),
        (
            (any::<bool>(), any::<bool>(), any::<bool>()),
            (any::<i16>(), any::<i16>(), any::<i16>())
        )
            .prop_map(|((white, home, hottest), (a, c, far))| {
                SElementCommand::Stripe {
                    white,
                    home,
                    hottest,
                    at: (HomeCoord(a), HomeCoord(c)),
                    far: HomeCoord(far),
                }
            }),
        (any::<i16>(), any::<i16>()).prop_map(|(u, v)| SElementCommand::Morphogens {
            u: Reading(u),
            v: Reading(v),
        }),
        (sid(), any::<i16>(), sid(), any::<i16>()).prop_map(|(c, cr, h, hr)| {
            SElementCommand::Extremes {
                coldest: (c, Reading(cr)),
                hottest: (h, Reading(hr)),
            }
        }),
        (
            (sid(), arb_coord(), arb_coord(), any::<i16>()),
            proptest::collection::vec((sid(), arb_coord(), arb_coord()), 0..=255)
        )
            .prop_map(|((h, hx, hy, v), anchors)| SElementCommand::Frame {
                hottest: (h, hx, hy, Reading(v)),
                anchors,
            }),
        (rid(), any::<i16>(), any::<i16>()).prop_map(|(robot, x, y)| SElementCommand::Gradient {
            robot,
            gx: GradientComponent(x),
            gy: GradientComponent(y),
        }),
    ];
    prop_oneof![
        (any::<bool>(), rid(), robot_cmd).prop_map(|(new, sender, command)| Message::Robot {
            new,
            sender,
            command
        }),
        (any::<bool>(), sid(), s_cmd).prop_map(|(new, sender, command)| Message::SElement {
            new,
            sender,
            command
        }),
    ]
}

proptest! {
    #[test]
    fn round_trip(msg in arb_message()) {
        let bytes = encode(&msg);
        prop_assert!(bytes.is_ok());
        let bytes = bytes.unwrap_or_default();
        prop_assert_eq!(decode(&bytes), Ok(msg));
    }

    #[test]
    fn decode_never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        let _ = decode(&bytes);
    }

    #[test]
    fn single_bit_errors_are_detected(msg in arb_message(), bit in any::<prop::sample::Index>()) {
        let bytes = encode(&msg).unwrap_or_default();
        let i = bit.index(bytes.len() * 8);
        prop_assert!(decode(&flip(&bytes, &[i])).is_err());
    }
}
