//! Encoding and decoding of [`Message`]s (layout in the module docs of [`super`]).

use super::OVERHEAD_BYTES;
use super::crc::crc8;
use super::fixed::{Coord, Distance, GradientComponent, Reading};
use super::message::{Message, RobotCommand, SElementCommand};
use crate::ids::{RobotId, SElementId};
use thiserror::Error;

const NEW_BIT: u8 = 0x80;
const SELEMENT_BIT: u8 = 0x40;
const HEADER_RESERVED: u8 = 0x3F;
const COMMAND_RESERVED: u8 = 0x80;
const CODE_MASK: u8 = 0x3F;

/// A message that cannot be encoded.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum EncodeError {
    /// A list (talk-to-one targets, located members) is longer than its one-byte count holds.
    #[error("the message lists {0} s-elements; at most 255 fit the count byte")]
    TooManyTargets(usize),
}

/// Bytes that are not a valid message. Decoding never panics.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum DecodeError {
    /// Fewer bytes than header, ID, command and CRC.
    #[error("{got} bytes is shorter than the {min}-byte minimum message")]
    TooShort {
        /// Bytes received.
        got: usize,
        /// Minimum length.
        min: usize,
    },
    /// The CRC-8 trailer does not match: a corrupted message (§2.2 "bad bits").
    #[error("parity check failed: CRC-8 trailer {trailer:#04x}, computed {computed:#04x}")]
    Parity {
        /// The trailer received.
        trailer: u8,
        /// The CRC of the bytes before it.
        computed: u8,
    },
    /// A reserved bit of the header (bits 5–0) or the command byte (bit 7) is set.
    #[error("reserved bits set: header {header:#04x}, command {command:#04x}")]
    ReservedBits {
        /// Header byte.
        header: u8,
        /// Command byte.
        command: u8,
    },
    /// The command byte's table bit disagrees with the header's sender-kind bit.
    #[error("command {command:#04x} does not belong to a {} sender", if *.selement_sender { "s-element" } else { "robot" })]
    SenderMismatch {
        /// Command byte.
        command: u8,
        /// Whether the header says an s-element sent it.
        selement_sender: bool,
    },
    /// No command has this code.
    #[error("unknown command code {0:#04x}")]
    UnknownCommand(u8),
    /// The fields are shorter or longer than the command needs.
    #[error("command {command:#04x} needs {expected} field bytes, got {got}")]
    FieldLength {
        /// Command byte.
        command: u8,
        /// Field bytes the command needs.
        expected: usize,
        /// Field bytes present.
        got: usize,
    },
}

/// Encodes `msg` into a new buffer (layout in [`super`]).
pub fn encode(msg: &Message) -> Result<Vec<u8>, EncodeError> {
    let mut out = Vec::with_capacity(OVERHEAD_BYTES + 12);
    encode_into(msg, &mut out)?;
    Ok(out)
}

/// Appends the encoding of `msg` to `out`; on error `out` is left unchanged.
pub fn encode_into(msg: &Message, out: &mut Vec<u8>) -> Result<(), EncodeError> {
    let listed = match msg {
        Message::Robot {
            command: RobotCommand::TalkToOne { targets },
            ..
        } => targets.len(),
        Message::SElement {
            command: SElementCommand::Located { members },
            ..
        } => members.len(),
        Message::SElement {
            command: SElementCommand::Frame { anchors, .. },
            ..
        } => anchors.len(),
        _ => 0,
    };
    if listed > usize::from(u8::MAX) {
        return Err(EncodeError::TooManyTargets(listed));
    }
    let start = out.len();
    let (new, kind, id, code) = match msg {
        Message::Robot {
            new,
            sender,
            command,
        } => (*new, 0, sender.0, command.code()),
        Message::SElement {
            new,
            sender,
            command,
        } => (*new, SELEMENT_BIT, sender.0, SELEMENT_BIT | command.code()),
    };
    out.push(if new { NEW_BIT } else { 0 } | kind);
    out.extend_from_slice(&id.to_le_bytes());
    out.push(code);
    match msg {
        Message::Robot { command, .. } => put_robot_fields(command, out),
        Message::SElement { command, .. } => put_selement_fields(command, out),
    }
    let crc = crc8(&out[start..]);
    out.push(crc);
    Ok(())
}

fn put16(out: &mut Vec<u8>, v: u16) {
    out.extend_from_slice(&v.to_le_bytes());
}

fn puti16(out: &mut Vec<u8>, v: i16) {
    out.extend_from_slice(&v.to_le_bytes());
}

fn put_robot_fields(cmd: &RobotCommand, out: &mut Vec<u8>) {
    match cmd {
        RobotCommand::Reset | RobotCommand::IsAnybodyThere | RobotCommand::IsHomeAround => {}
        RobotCommand::TalkToOrigin { first, second } => {
            for (id, x, y) in [first, second] {
                put16(out, id.0);
                puti16(out, x.0);
                puti16(out, y.0);
            }
        }
        RobotCommand::TalkToOne { targets } => put_id_list(out, targets),
        RobotCommand::LocalPosition { origin, x, y } => {
            put16(out, origin.0);
            puti16(out, x.0);
            puti16(out, y.0);
        }
        RobotCommand::TalkToBlackOrigin { target } => put16(out, target.0),
        RobotCommand::Cooperation {
            first,
            second,
            distance_first,
            distance_second,
        } => {
            put16(out, first.0);
            put16(out, second.0);
            put16(out, distance_first.0);
            put16(out, distance_second.0);
        }
    }
}

/// A counted list of s-element IDs: count byte, then the IDs (talk-to-one, located).
fn put_id_list(out: &mut Vec<u8>, ids: &[SElementId]) {
    // Checked by encode_into: at most 255 IDs.
    out.push(u8::try_from(ids.len()).unwrap_or(u8::MAX));
    for id in ids {
        put16(out, id.0);
    }
}

/// Reads a counted ID list that must fill `fields` exactly.
fn read_id_list(command: u8, fields: &[u8]) -> Result<Vec<SElementId>, DecodeError> {
    let Some((&count, ids)) = fields.split_first() else {
        return Err(DecodeError::FieldLength {
            command,
            expected: 1,
            got: 0,
        });
    };
    let expected = 1 + 2 * usize::from(count);
    if fields.len() != expected {
        return Err(DecodeError::FieldLength {
            command,
            expected,
            got: fields.len(),
        });
    }
    Ok(ids
        .chunks_exact(2)
        .map(|c| SElementId(u16::from_le_bytes([c[0], c[1]])))
        .collect())
}

fn put_selement_fields(cmd: &SElementCommand, out: &mut Vec<u8>) {
    match cmd {
        SElementCommand::Reset
        | SElementCommand::RangeRequest
        | SElementCommand::OriginAssertion => {}
        SElementCommand::RangeResponse { asked, distance } => {
            put16(out, asked.0);
            put16(out, distance.0);
        }
        SElementCommand::Gradient { robot, gx, gy } => {
            put16(out, robot.0);
            puti16(out, gx.0);
            puti16(out, gy.0);
        }
        SElementCommand::Member { origin } => put16(out, origin.0),
        SElementCommand::Located { members } => put_id_list(out, members),
        SElementCommand::Eligible => {}
        SElementCommand::Reading { value } => puti16(out, value.0),
        SElementCommand::Frame { hottest, anchors } => {
            put16(out, hottest.0.0);
            puti16(out, hottest.1.0);
            puti16(out, hottest.2.0);
            puti16(out, hottest.3.0);
            // Checked by encode_into: at most 255 anchors.
            out.push(u8::try_from(anchors.len()).unwrap_or(u8::MAX));
            for (id, x, y) in anchors {
                put16(out, id.0);
                puti16(out, x.0);
                puti16(out, y.0);
            }
        }
    }
}

/// Reads little-endian fields from a slice whose length was checked beforehand.
struct Fields<'a> {
    bytes: &'a [u8],
}

impl Fields<'_> {
    fn u16(&mut self) -> u16 {
        match self.bytes {
            [a, b, rest @ ..] => {
                self.bytes = rest;
                u16::from_le_bytes([*a, *b])
            }
            // Unreachable after the length check; a zero keeps decode total.
            _ => 0,
        }
    }

    fn skip(&mut self, n: usize) {
        self.bytes = self.bytes.get(n..).unwrap_or_default();
    }

    fn i16(&mut self) -> i16 {
        i16::from_le_bytes(self.u16().to_le_bytes())
    }
}

/// Decodes one message from exactly `bytes` (CRC trailer included). Checks, in order: length,
/// CRC, reserved bits, sender kind, command code, field length.
pub fn decode(bytes: &[u8]) -> Result<Message, DecodeError> {
    let [body @ .., trailer] = bytes else {
        return Err(DecodeError::TooShort {
            got: 0,
            min: OVERHEAD_BYTES,
        });
    };
    if bytes.len() < OVERHEAD_BYTES {
        return Err(DecodeError::TooShort {
            got: bytes.len(),
            min: OVERHEAD_BYTES,
        });
    }
    let computed = crc8(body);
    if computed != *trailer {
        return Err(DecodeError::Parity {
            trailer: *trailer,
            computed,
        });
    }
    let [header, id0, id1, command, fields @ ..] = body else {
        return Err(DecodeError::TooShort {
            got: bytes.len(),
            min: OVERHEAD_BYTES,
        });
    };
    let (header, command) = (*header, *command);
    if header & HEADER_RESERVED != 0 || command & COMMAND_RESERVED != 0 {
        return Err(DecodeError::ReservedBits { header, command });
    }
    let new = header & NEW_BIT != 0;
    let selement_sender = header & SELEMENT_BIT != 0;
    if (command & SELEMENT_BIT != 0) != selement_sender {
        return Err(DecodeError::SenderMismatch {
            command,
            selement_sender,
        });
    }
    let id = u16::from_le_bytes([*id0, *id1]);
    let code = command & CODE_MASK;
    let expect_len = |expected: usize| {
        if fields.len() == expected {
            Ok(())
        } else {
            Err(DecodeError::FieldLength {
                command,
                expected,
                got: fields.len(),
            })
        }
    };
    let mut f = Fields { bytes: fields };
    if selement_sender {
        let cmd = match code {
            0 => SElementCommand::Reset,
            1 => SElementCommand::RangeRequest,
            2 => {
                expect_len(4)?;
                SElementCommand::RangeResponse {
                    asked: SElementId(f.u16()),
                    distance: Distance(f.u16()),
                }
            }
            3 => SElementCommand::OriginAssertion,
            4 => {
                expect_len(6)?;
                SElementCommand::Gradient {
                    robot: RobotId(f.u16()),
                    gx: GradientComponent(f.i16()),
                    gy: GradientComponent(f.i16()),
                }
            }
            5 => {
                expect_len(2)?;
                SElementCommand::Member {
                    origin: SElementId(f.u16()),
                }
            }
            6 => SElementCommand::Located {
                members: read_id_list(command, fields)?,
            },
            7 => SElementCommand::Eligible,
            8 => {
                expect_len(2)?;
                SElementCommand::Reading {
                    value: Reading(f.i16()),
                }
            }
            9 => {
                let count = fields.get(8).map_or(0, |&c| usize::from(c));
                expect_len(9 + 6 * count)?;
                let hottest = (
                    SElementId(f.u16()),
                    Coord(f.i16()),
                    Coord(f.i16()),
                    Reading(f.i16()),
                );
                f.skip(1);
                let anchors = (0..count)
                    .map(|_| (SElementId(f.u16()), Coord(f.i16()), Coord(f.i16())))
                    .collect();
                SElementCommand::Frame { hottest, anchors }
            }
            _ => return Err(DecodeError::UnknownCommand(command)),
        };
        expect_len(cmd.field_len())?;
        return Ok(Message::SElement {
            new,
            sender: SElementId(id),
            command: cmd,
        });
    }
    let cmd = match code {
        0 => RobotCommand::Reset,
        1 => RobotCommand::IsAnybodyThere,
        2 => {
            expect_len(12)?;
            let mut one = || (SElementId(f.u16()), Coord(f.i16()), Coord(f.i16()));
            let first = one();
            let second = one();
            RobotCommand::TalkToOrigin { first, second }
        }
        3 => RobotCommand::TalkToOne {
            targets: read_id_list(command, fields)?,
        },
        4 => {
            expect_len(6)?;
            RobotCommand::LocalPosition {
                origin: SElementId(f.u16()),
                x: Coord(f.i16()),
                y: Coord(f.i16()),
            }
        }
        5 => RobotCommand::IsHomeAround,
        6 => {
            expect_len(2)?;
            RobotCommand::TalkToBlackOrigin {
                target: SElementId(f.u16()),
            }
        }
        7 => {
            expect_len(8)?;
            RobotCommand::Cooperation {
                first: RobotId(f.u16()),
                second: RobotId(f.u16()),
                distance_first: Distance(f.u16()),
                distance_second: Distance(f.u16()),
            }
        }
        _ => return Err(DecodeError::UnknownCommand(command)),
    };
    expect_len(cmd.field_len())?;
    Ok(Message::Robot {
        new,
        sender: RobotId(id),
        command: cmd,
    })
}
