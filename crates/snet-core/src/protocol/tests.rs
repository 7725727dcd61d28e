//! Codec tests: golden byte vectors, round trips of every command, header bits, wide IDs
//! and the typed errors (the parity and robustness tests are in `properties.rs`).

use super::*;
use crate::ids::{RobotId, SElementId};

fn hex(s: &str) -> Vec<u8> {
    s.split_whitespace()
        .map(|b| u8::from_str_radix(b, 16).expect("hex byte"))
        .collect()
}

fn m(metres: f64) -> Coord {
    Coord::from_metres(metres).expect("in range")
}

/// Golden vectors, CRCs computed by an independent CRC-8/SMBUS implementation.
pub(super) fn golden() -> Vec<(Message, Vec<u8>)> {
    vec![
        (
            Message::SElement {
                new: true,
                sender: SElementId(0x0102),
                command: SElementCommand::RangeRequest,
            },
            hex("C0 02 01 41 A9"),
        ),
        (
            // Wide robot ID (bit R): robot 65 536 as four bytes.
            Message::SElement {
                new: true,
                sender: SElementId(5),
                command: SElementCommand::Gradient {
                    robot: RobotId(65_536),
                    gx: GradientComponent(1),
                    gy: GradientComponent(-1),
                },
            },
            hex("D0 05 00 44 00 00 01 00 01 00 FF FF 25"),
        ),
        (
            Message::Robot {
                new: false,
                sender: RobotId(7),
                command: RobotCommand::LocalPosition {
                    origin: SElementId(0x0203),
                    x: m(1.5),
                    y: m(-0.25),
                },
            },
            hex("00 07 00 04 03 02 DC 05 06 FF CA"),
        ),
        (
            Message::SElement {
                new: true,
                sender: SElementId(9),
                command: SElementCommand::Gradient {
                    robot: RobotId(3),
                    gx: GradientComponent::from_per_metre(0.5).expect("ok"),
                    gy: GradientComponent::from_per_metre(-1.0).expect("ok"),
                },
            },
            hex("C0 09 00 44 03 00 19 00 CE FF 30"),
        ),
        (
            Message::SElement {
                new: true,
                sender: SElementId(9),
                command: SElementCommand::Arrival {
                    time: ArrivalTime::from_seconds(12.3456).expect("in range"),
                },
            },
            hex("C0 09 00 4A 40 E2 01 00 D5"),
        ),
        (
            Message::SElement {
                new: true,
                sender: SElementId(9),
                command: SElementCommand::Stripe {
                    white: true,
                    home: true,
                    hottest: false,
                    at: (HomeCoord(1234), HomeCoord(-500)),
                    far: HomeCoord(6100),
                },
            },
            // CRC-8 (poly 0x07, init 0) by an independent Python implementation.
            hex("C0 09 00 4B 03 D2 04 0C FE D4 17 B4"),
        ),
        (
            Message::SElement {
                new: true,
                sender: SElementId(9),
                command: SElementCommand::Stripe {
                    white: false,
                    home: false,
                    hottest: true,
                    at: (HomeCoord(6100), HomeCoord(0)),
                    far: HomeCoord(6100),
                },
            },
            hex("C0 09 00 4B 04 D4 17 00 00 D4 17 6D"),
        ),
        (
            Message::SElement {
                new: true,
                sender: SElementId(9),
                command: SElementCommand::Extremes {
                    coldest: (SElementId(3), Reading(-5)),
                    hottest: (SElementId(7), Reading(300)),
                },
            },
            hex("C0 09 00 4C 03 00 FB FF 07 00 2C 01 80"),
        ),
        (
            // u = 10.00, v = 9.20 (steps of 0.02); CRC by an independent CRC-8/SMBUS.
            Message::SElement {
                new: true,
                sender: SElementId(9),
                command: SElementCommand::Morphogens {
                    u: Reading(500),
                    v: Reading(460),
                },
            },
            hex("C0 09 00 4D F4 01 CC 01 4C"),
        ),
        (
            Message::Robot {
                new: true,
                sender: RobotId(1),
                command: RobotCommand::TalkToOne {
                    targets: vec![SElementId(5), SElementId(6)],
                },
            },
            hex("80 01 00 03 02 05 00 06 00 A8"),
        ),
        (
            Message::Robot {
                new: true,
                sender: RobotId(2),
                command: RobotCommand::Cooperation {
                    first: RobotId(3),
                    second: RobotId(4),
                    distance_first: Distance::from_metres(1.0).expect("ok"),
                    distance_second: Distance::from_metres(2.0).expect("ok"),
                },
            },
            hex("80 02 00 07 03 00 04 00 E8 03 D0 07 4B"),
        ),
        (
            Message::Robot {
                new: false,
                sender: RobotId(5),
                command: RobotCommand::TalkToOrigin {
                    first: (SElementId(10), m(1.0), m(0.5)),
                    second: (SElementId(11), m(-1.0), m(0.0)),
                },
            },
            hex("00 05 00 02 0A 00 E8 03 F4 01 0B 00 18 FC 00 00 EB"),
        ),
    ]
}

/// One message of every command, with arbitrary field values.
pub(super) fn every_command() -> Vec<Message> {
    let r = |command| Message::Robot {
        new: true,
        sender: RobotId(0xBEEF),
        command,
    };
    let s = |command| Message::SElement {
        new: false,
        sender: SElementId(0x1234),
        command,
    };
    vec![
        r(RobotCommand::Reset),
        r(RobotCommand::IsAnybodyThere),
        r(RobotCommand::TalkToOrigin {
            first: (SElementId(1), Coord(-3), Coord(4)),
            second: (SElementId(2), Coord(i16::MIN), Coord(i16::MAX)),
        }),
        r(RobotCommand::TalkToOne {
            targets: vec![SElementId(1), SElementId(65535), SElementId(3)],
        }),
        r(RobotCommand::LocalPosition {
            origin: SElementId(77),
            x: Coord(1),
            y: Coord(-1),
        }),
        r(RobotCommand::IsHomeAround),
        r(RobotCommand::TalkToBlackOrigin {
            target: SElementId(9),
        }),
        r(RobotCommand::Cooperation {
            first: RobotId(1),
            second: RobotId(2),
            distance_first: Distance(3),
            distance_second: Distance(u16::MAX),
        }),
        s(SElementCommand::Reset),
        s(SElementCommand::RangeRequest),
        s(SElementCommand::RangeResponse {
            asked: SElementId(5),
            distance: Distance(2500),
        }),
        s(SElementCommand::OriginAssertion),
        s(SElementCommand::Gradient {
            robot: RobotId(4),
            gx: GradientComponent(-7),
            gy: GradientComponent(8),
        }),
        s(SElementCommand::Member {
            origin: SElementId(77),
        }),
        s(SElementCommand::Located {
            members: vec![SElementId(3), SElementId(9)],
        }),
        s(SElementCommand::Eligible),
        Message::SElement {
            new: true,
            sender: SElementId(0x0012_3456),
            command: SElementCommand::Member {
                origin: SElementId(9),
            },
        },
        r(RobotCommand::LocalPosition {
            origin: SElementId(u32::MAX),
            x: Coord(5),
            y: Coord(-5),
        }),
        s(SElementCommand::Reading { value: Reading(-5) }),
        s(SElementCommand::Arrival {
            time: ArrivalTime(u32::MAX),
        }),
        s(SElementCommand::Frame {
            hottest: (
                SElementId(65535),
                Coord(i16::MIN),
                Coord(i16::MAX),
                Reading(5000),
            ),
            anchors: vec![
                (SElementId(2), Coord(1500), Coord(-2)),
                (SElementId(3), Coord(-700), Coord(900)),
            ],
        }),
    ]
}

#[test]
fn golden_byte_vectors() {
    for (msg, bytes) in golden() {
        assert_eq!(encode(&msg).expect("encodable"), bytes, "{msg:?}");
        assert_eq!(decode(&bytes).expect("valid"), msg);
    }
}

#[test]
fn every_command_round_trips() {
    for msg in every_command() {
        let bytes = encode(&msg).expect("encodable");
        let w = msg.id_widths();
        let len = match &msg {
            Message::Robot { command, .. } => w.robot - 2 + command.field_len_with(w),
            Message::SElement { command, .. } => w.selement - 2 + command.field_len_with(w),
        };
        assert_eq!(bytes.len(), OVERHEAD_BYTES + len);
        assert_eq!(bytes.len(), msg.encoded_len());
        assert_eq!(decode(&bytes), Ok(msg));
    }
}

#[test]
fn header_bits() {
    for msg in every_command() {
        let b = encode(&msg).expect("encodable");
        assert_eq!(b[0] & 0x80 != 0, msg.is_new());
        assert_eq!(b[0] & 0x40 != 0, matches!(msg, Message::SElement { .. }));
        let wide = b[0] & 0x20 != 0;
        let wide_robot = b[0] & 0x10 != 0;
        assert_eq!(b[0] & 0x0F, 0, "reserved header bits");
        let sender_wide = if msg.is_selement() { wide } else { wide_robot };
        let command = if sender_wide { b[5] } else { b[3] };
        assert_eq!(command & 0x80, 0, "reserved command bit");
    }
}

/// S-element IDs beyond 16 bits: the header's wide bit, four bytes per s-element ID (robot
/// IDs stay two), and only when needed.
#[test]
fn wide_selement_ids() {
    let narrow = Message::Robot {
        new: true,
        sender: RobotId(7),
        command: RobotCommand::TalkToOne {
            targets: vec![SElementId(1), SElementId(65_535)],
        },
    };
    let wide = Message::Robot {
        new: true,
        sender: RobotId(7),
        command: RobotCommand::TalkToOne {
            targets: vec![SElementId(1), SElementId(65_536)],
        },
    };
    let (n, w) = (encode(&narrow).expect("ok"), encode(&wide).expect("ok"));
    assert_eq!(n[0] & 0x20, 0);
    assert_eq!(w[0] & 0x20, 0x20);
    assert_eq!(w.len(), n.len() + 2 * 2);
    assert_eq!(decode(&w).expect("decodes"), wide);
    let sender = Message::SElement {
        new: false,
        sender: SElementId(1_000_000),
        command: SElementCommand::RangeResponse {
            asked: SElementId(3),
            distance: Distance(1500),
        },
    };
    let b = encode(&sender).expect("ok");
    assert_eq!(b.len(), OVERHEAD_BYTES + 2 + 4 + 2);
    assert_eq!(&b[1..5], &1_000_000u32.to_le_bytes());
    assert_eq!(decode(&b).expect("decodes"), sender);
    // The wide bit on IDs that all fit 16 bits is not a valid encoding.
    assert_eq!(
        decode(&sealed(&hex("60 01 00 00 00 41"))),
        Err(DecodeError::NotWide)
    );
}

/// Robot IDs beyond 16 bits: the header's wide robot bit R, four bytes per robot ID (sender,
/// gradient addressee, cooperating robots; s-element IDs keep their own width), and only
/// when needed.
#[test]
fn wide_robot_ids() {
    let gradient = |robot| Message::SElement {
        new: true,
        sender: SElementId(5),
        command: SElementCommand::Gradient {
            robot: RobotId(robot),
            gx: GradientComponent(1),
            gy: GradientComponent(-1),
        },
    };
    let (n, w) = (
        encode(&gradient(65_535)).expect("ok"),
        encode(&gradient(65_536)).expect("ok"),
    );
    assert_eq!(n[0] & 0x30, 0);
    assert_eq!(w[0] & 0x30, 0x10, "R only, not W");
    assert_eq!(w.len(), n.len() + 2);
    assert_eq!(&w[4..8], &65_536u32.to_le_bytes());
    assert_eq!(decode(&w).expect("decodes"), gradient(65_536));
    // A robot sender beyond 16 bits: its ID takes bytes 1–4, and the command byte follows.
    let sender = Message::Robot {
        new: false,
        sender: RobotId(99_999),
        command: RobotCommand::LocalPosition {
            origin: SElementId(70_000),
            x: Coord(1),
            y: Coord(2),
        },
    };
    let b = encode(&sender).expect("ok");
    assert_eq!(b[0], 0x30, "both wide bits");
    assert_eq!(&b[1..5], &99_999u32.to_le_bytes());
    assert_eq!(b[5], 0x04);
    assert_eq!(b.len(), OVERHEAD_BYTES + 2 + 4 + 4);
    assert_eq!(b.len(), sender.encoded_len());
    assert_eq!(decode(&b).expect("decodes"), sender);
    let coop = Message::Robot {
        new: true,
        sender: RobotId(1),
        command: RobotCommand::Cooperation {
            first: RobotId(2),
            second: RobotId(100_000),
            distance_first: Distance(10),
            distance_second: Distance(20),
        },
    };
    let c = encode(&coop).expect("ok");
    assert_eq!(c.len(), OVERHEAD_BYTES + 2 + 4 * 2 + 4);
    assert_eq!(decode(&c).expect("decodes"), coop);
    // R on a message whose robot IDs all fit 16 bits is not a valid encoding.
    assert_eq!(
        decode(&sealed(&hex("90 01 00 00 00 01"))),
        Err(DecodeError::NotWideRobot)
    );
}

#[test]
fn too_many_targets() {
    let msg = Message::Robot {
        new: true,
        sender: RobotId(1),
        command: RobotCommand::TalkToOne {
            targets: vec![SElementId(0); 256],
        },
    };
    assert_eq!(encode(&msg), Err(EncodeError::TooManyTargets(256)));
    let ok = Message::Robot {
        new: true,
        sender: RobotId(1),
        command: RobotCommand::TalkToOne {
            targets: vec![SElementId(0); 255],
        },
    };
    let b = encode(&ok).expect("255 fits");
    assert_eq!(decode(&b), Ok(ok));
}

/// Re-seals `body` with a correct CRC, to reach the checks after the parity check.
fn sealed(body: &[u8]) -> Vec<u8> {
    let mut v = body.to_vec();
    v.push(crc8(body));
    v
}

#[test]
fn typed_errors() {
    assert!(matches!(
        decode(&[]),
        Err(DecodeError::TooShort { got: 0, .. })
    ));
    assert!(matches!(
        decode(&[0xC0, 1, 0]),
        Err(DecodeError::TooShort { got: 3, .. })
    ));
    assert!(matches!(
        decode(&hex("C0 02 01 41 AA")),
        Err(DecodeError::Parity {
            trailer: 0xAA,
            computed: 0xA9
        })
    ));
    assert!(matches!(
        decode(&sealed(&hex("C1 02 01 41"))),
        Err(DecodeError::ReservedBits { .. })
    ));
    assert!(matches!(
        decode(&sealed(&hex("C0 02 01 C1"))),
        Err(DecodeError::ReservedBits { .. })
    ));
    assert!(matches!(
        decode(&sealed(&hex("C0 02 01 01"))),
        Err(DecodeError::SenderMismatch {
            selement_sender: true,
            ..
        })
    ));
    assert!(matches!(
        decode(&sealed(&hex("80 02 01 41"))),
        Err(DecodeError::SenderMismatch {
            selement_sender: false,
            ..
        })
    ));
    assert!(matches!(
        decode(&sealed(&hex("C0 02 01 4E"))),
        Err(DecodeError::UnknownCommand(0x4E))
    ));
    // "Stripe": a flag byte with unused bits set has no meaning.
    assert!(matches!(
        decode(&sealed(&hex("C0 02 01 4B 08 00 00 00 00 00 00"))),
        Err(DecodeError::BadFlags {
            command: 0x4B,
            flags: 8
        })
    ));
    assert!(matches!(
        decode(&sealed(&hex("80 02 01 08"))),
        Err(DecodeError::UnknownCommand(0x08))
    ));
    assert!(matches!(
        decode(&sealed(&hex("C0 02 01 41 00"))),
        Err(DecodeError::FieldLength {
            expected: 0,
            got: 1,
            ..
        })
    ));
    assert!(matches!(
        decode(&sealed(&hex("C0 02 01 42 01 00 02"))),
        Err(DecodeError::FieldLength {
            expected: 4,
            got: 3,
            ..
        })
    ));
    assert!(matches!(
        decode(&sealed(&hex("80 02 01 03 02 05 00"))),
        Err(DecodeError::FieldLength {
            expected: 5,
            got: 3,
            ..
        })
    ));
    assert!(matches!(
        decode(&sealed(&hex("80 02 01 03"))),
        Err(DecodeError::FieldLength {
            expected: 1,
            got: 0,
            ..
        })
    ));
}
