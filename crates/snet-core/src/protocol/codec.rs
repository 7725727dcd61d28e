//! Encoding and decoding of [`Message`]s (layout in the module docs of [`super`]).

use super::OVERHEAD_BYTES;
use super::crc::crc8;
use super::fixed::{ArrivalTime, Coord, Distance, GradientComponent, HomeCoord, Reading};
use super::message::{IdWidths, Message, RobotCommand, SElementCommand};
use crate::ids::{RobotId, SElementId};
use thiserror::Error;

const NEW_BIT: u8 = 0x80;
const SELEMENT_BIT: u8 = 0x40;
const WIDE_BIT: u8 = 0x20;
const WIDE_ROBOT_BIT: u8 = 0x10;
const HEADER_RESERVED: u8 = 0x0F;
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
    /// A reserved bit of the header (bits 3–0) or the command byte (bit 7) is set.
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
    /// The wide-ID bit W is set but every s-element ID of the message fits two bytes (the
    /// encoder sets it only when one does not, so each message has one encoding).
    #[error("wide s-element IDs flagged, but every s-element ID fits 16 bits")]
    NotWide,
    /// The wide-robot-ID bit R is set but every robot ID of the message fits two bytes.
    #[error("wide robot IDs flagged, but every robot ID fits 16 bits")]
    NotWideRobot,
    /// A flag byte has bits set that no flag uses (each message has one encoding).
    #[error("command {command:#04x}: flag byte {flags:#04x} has unused bits set")]
    BadFlags {
        /// Command byte.
        command: u8,
        /// The flag byte.
        flags: u8,
    },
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
    let w = msg.id_widths();
    let start = out.len();
    let (new, kind, code) = match msg {
        Message::Robot { new, command, .. } => (*new, 0, command.code()),
        Message::SElement { new, command, .. } => {
            (*new, SELEMENT_BIT, SELEMENT_BIT | command.code())
        }
    };
    let wide = if w.selement == 4 { WIDE_BIT } else { 0 };
    let wide_robot = if w.robot == 4 { WIDE_ROBOT_BIT } else { 0 };
    out.push(if new { NEW_BIT } else { 0 } | kind | wide | wide_robot);
    match msg {
        Message::Robot { sender, .. } => put_rid(out, *sender, w),
        Message::SElement { sender, .. } => put_sid(out, *sender, w),
    }
    out.push(code);
    match msg {
        Message::Robot { command, .. } => put_robot_fields(command, out, w),
        Message::SElement { command, .. } => put_selement_fields(command, out, w),
    }
    let crc = crc8(&out[start..]);
    out.push(crc);
    Ok(())
}

/// Writes an s-element ID in the message's width (narrow only when every s-element ID of
/// the message fits 16 bits: [`Message::id_widths`]).
fn put_sid(out: &mut Vec<u8>, id: SElementId, w: IdWidths) {
    put_id(out, id.0, w.selement);
}

/// Writes a robot ID in the message's width.
fn put_rid(out: &mut Vec<u8>, id: RobotId, w: IdWidths) {
    put_id(out, id.0, w.robot);
}

fn put_id(out: &mut Vec<u8>, id: u32, bytes: usize) {
    if bytes == 4 {
        out.extend_from_slice(&id.to_le_bytes());
    } else {
        put16(out, u16::try_from(id).unwrap_or(u16::MAX));
    }
}

fn put16(out: &mut Vec<u8>, v: u16) {
    out.extend_from_slice(&v.to_le_bytes());
}

fn puti16(out: &mut Vec<u8>, v: i16) {
    out.extend_from_slice(&v.to_le_bytes());
}

fn put_robot_fields(cmd: &RobotCommand, out: &mut Vec<u8>, w: IdWidths) {
    match cmd {
        RobotCommand::Reset | RobotCommand::IsAnybodyThere | RobotCommand::IsHomeAround => {}
        RobotCommand::TalkToOrigin { first, second } => {
            for (id, x, y) in [first, second] {
                put_sid(out, *id, w);
                puti16(out, x.0);
                puti16(out, y.0);
            }
        }
        RobotCommand::TalkToOne { targets } => put_id_list(out, targets, w),
        RobotCommand::LocalPosition { origin, x, y } => {
            put_sid(out, *origin, w);
            puti16(out, x.0);
            puti16(out, y.0);
        }
        RobotCommand::TalkToBlackOrigin { target } => put_sid(out, *target, w),
        RobotCommand::Cooperation {
            first,
            second,
            distance_first,
            distance_second,
        } => {
            put_rid(out, *first, w);
            put_rid(out, *second, w);
            put16(out, distance_first.0);
            put16(out, distance_second.0);
        }
    }
}

/// A counted list of s-element IDs: count byte, then the IDs (talk-to-one, located).
fn put_id_list(out: &mut Vec<u8>, ids: &[SElementId], w: IdWidths) {
    // Checked by encode_into: at most 255 IDs.
    out.push(u8::try_from(ids.len()).unwrap_or(u8::MAX));
    for id in ids {
        put_sid(out, *id, w);
    }
}

/// Reads a counted ID list that must fill `fields` exactly.
fn read_id_list(command: u8, fields: &[u8], w: IdWidths) -> Result<Vec<SElementId>, DecodeError> {
    let Some((&count, ids)) = fields.split_first() else {
        return Err(DecodeError::FieldLength {
            command,
            expected: 1,
            got: 0,
        });
    };
    let expected = 1 + w.selement * usize::from(count);
    if fields.len() != expected {
        return Err(DecodeError::FieldLength {
            command,
            expected,
            got: fields.len(),
        });
    }
    let mut f = Fields { bytes: ids };
    Ok((0..count).map(|_| f.sid(w)).collect())
}

fn put_selement_fields(cmd: &SElementCommand, out: &mut Vec<u8>, w: IdWidths) {
    match cmd {
        SElementCommand::Reset
        | SElementCommand::RangeRequest
        | SElementCommand::OriginAssertion => {}
        SElementCommand::RangeResponse { asked, distance } => {
            put_sid(out, *asked, w);
            put16(out, distance.0);
        }
        SElementCommand::Gradient { robot, gx, gy } => {
            put_rid(out, *robot, w);
            puti16(out, gx.0);
            puti16(out, gy.0);
        }
        SElementCommand::Member { origin } => put_sid(out, *origin, w),
        SElementCommand::Located { members } => put_id_list(out, members, w),
        SElementCommand::Eligible => {}
        SElementCommand::Reading { value } => puti16(out, value.0),
        SElementCommand::Arrival { time } => out.extend_from_slice(&time.0.to_le_bytes()),
        SElementCommand::Stripe {
            white,
            home,
            hottest,
            at,
            far,
        } => {
            out.push(u8::from(*white) | (u8::from(*home) << 1) | (u8::from(*hottest) << 2));
            puti16(out, at.0.0);
            puti16(out, at.1.0);
            puti16(out, far.0);
        }
        SElementCommand::Extremes { coldest, hottest } => {
            put_sid(out, coldest.0, w);
            puti16(out, coldest.1.0);
            put_sid(out, hottest.0, w);
            puti16(out, hottest.1.0);
        }
        SElementCommand::Morphogens { u, v } => {
            puti16(out, u.0);
            puti16(out, v.0);
        }
        SElementCommand::Frame { hottest, anchors } => {
            put_sid(out, hottest.0, w);
            puti16(out, hottest.1.0);
            puti16(out, hottest.2.0);
            puti16(out, hottest.3.0);
            // Checked by encode_into: at most 255 anchors.
            out.push(u8::try_from(anchors.len()).unwrap_or(u8::MAX));
            for (id, x, y) in anchors {
                put_sid(out, *id, w);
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

    fn u32(&mut self) -> u32 {
        match self.bytes {
            [a, b, c, d, rest @ ..] => {
                self.bytes = rest;
                u32::from_le_bytes([*a, *b, *c, *d])
            }
            _ => 0,
        }
    }

    fn id(&mut self, bytes: usize) -> u32 {
        if bytes == 4 {
            self.u32()
        } else {
            u32::from(self.u16())
        }
    }

    fn sid(&mut self, w: IdWidths) -> SElementId {
        SElementId(self.id(w.selement))
    }

    fn rid(&mut self, w: IdWidths) -> RobotId {
        RobotId(self.id(w.robot))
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
    let [header, rest @ ..] = body else {
        return Err(DecodeError::TooShort {
            got: bytes.len(),
            min: OVERHEAD_BYTES,
        });
    };
    let header = *header;
    if header & HEADER_RESERVED != 0 {
        return Err(DecodeError::ReservedBits {
            header,
            command: rest.get(2).copied().unwrap_or(0),
        });
    }
    let new = header & NEW_BIT != 0;
    let selement_sender = header & SELEMENT_BIT != 0;
    let w = IdWidths {
        selement: if header & WIDE_BIT != 0 { 4 } else { 2 },
        robot: if header & WIDE_ROBOT_BIT != 0 { 4 } else { 2 },
    };
    let id_len = if selement_sender { w.selement } else { w.robot };
    let (Some(id_bytes), Some((&command, fields))) = (
        rest.get(..id_len),
        rest.get(id_len..).and_then(<[u8]>::split_first),
    ) else {
        return Err(DecodeError::TooShort {
            got: bytes.len(),
            min: OVERHEAD_BYTES + id_len - 2,
        });
    };
    if command & COMMAND_RESERVED != 0 {
        return Err(DecodeError::ReservedBits { header, command });
    }
    if (command & SELEMENT_BIT != 0) != selement_sender {
        return Err(DecodeError::SenderMismatch {
            command,
            selement_sender,
        });
    }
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
    let msg = if selement_sender {
        let sender = Fields { bytes: id_bytes }.sid(w);
        let cmd = match code {
            0 => SElementCommand::Reset,
            1 => SElementCommand::RangeRequest,
            2 => {
                expect_len(w.selement + 2)?;
                SElementCommand::RangeResponse {
                    asked: f.sid(w),
                    distance: Distance(f.u16()),
                }
            }
            3 => SElementCommand::OriginAssertion,
            4 => {
                expect_len(w.robot + 4)?;
                SElementCommand::Gradient {
                    robot: f.rid(w),
                    gx: GradientComponent(f.i16()),
                    gy: GradientComponent(f.i16()),
                }
            }
            5 => {
                expect_len(w.selement)?;
                SElementCommand::Member { origin: f.sid(w) }
            }
            6 => SElementCommand::Located {
                members: read_id_list(command, fields, w)?,
            },
            7 => SElementCommand::Eligible,
            8 => {
                expect_len(2)?;
                SElementCommand::Reading {
                    value: Reading(f.i16()),
                }
            }
            10 => {
                expect_len(4)?;
                SElementCommand::Arrival {
                    time: ArrivalTime(f.u32()),
                }
            }
            12 => {
                expect_len(2 * w.selement + 4)?;
                let coldest = (f.sid(w), Reading(f.i16()));
                let hottest = (f.sid(w), Reading(f.i16()));
                SElementCommand::Extremes { coldest, hottest }
            }
            13 => {
                expect_len(4)?;
                SElementCommand::Morphogens {
                    u: Reading(f.i16()),
                    v: Reading(f.i16()),
                }
            }
            11 => {
                expect_len(7)?;
                let flags = fields.first().copied().unwrap_or(0);
                if flags > 7 {
                    return Err(DecodeError::BadFlags { command, flags });
                }
                f.skip(1);
                SElementCommand::Stripe {
                    white: flags & 1 != 0,
                    home: flags & 2 != 0,
                    hottest: flags & 4 != 0,
                    at: (HomeCoord(f.i16()), HomeCoord(f.i16())),
                    far: HomeCoord(f.i16()),
                }
            }
            9 => {
                let count = fields.get(w.selement + 6).map_or(0, |&c| usize::from(c));
                expect_len(w.selement + 7 + (w.selement + 4) * count)?;
                let hottest = (f.sid(w), Coord(f.i16()), Coord(f.i16()), Reading(f.i16()));
                f.skip(1);
                let anchors = (0..count)
                    .map(|_| (f.sid(w), Coord(f.i16()), Coord(f.i16())))
                    .collect();
                SElementCommand::Frame { hottest, anchors }
            }
            _ => return Err(DecodeError::UnknownCommand(command)),
        };
        expect_len(cmd.field_len_with(w))?;
        Message::SElement {
            new,
            sender,
            command: cmd,
        }
    } else {
        let sender = Fields { bytes: id_bytes }.rid(w);
        let cmd = match code {
            0 => RobotCommand::Reset,
            1 => RobotCommand::IsAnybodyThere,
            2 => {
                expect_len(2 * (w.selement + 4))?;
                let mut one = || (f.sid(w), Coord(f.i16()), Coord(f.i16()));
                let first = one();
                let second = one();
                RobotCommand::TalkToOrigin { first, second }
            }
            3 => RobotCommand::TalkToOne {
                targets: read_id_list(command, fields, w)?,
            },
            4 => {
                expect_len(w.selement + 4)?;
                RobotCommand::LocalPosition {
                    origin: f.sid(w),
                    x: Coord(f.i16()),
                    y: Coord(f.i16()),
                }
            }
            5 => RobotCommand::IsHomeAround,
            6 => {
                expect_len(w.selement)?;
                RobotCommand::TalkToBlackOrigin { target: f.sid(w) }
            }
            7 => {
                expect_len(2 * w.robot + 4)?;
                RobotCommand::Cooperation {
                    first: f.rid(w),
                    second: f.rid(w),
                    distance_first: Distance(f.u16()),
                    distance_second: Distance(f.u16()),
                }
            }
            _ => return Err(DecodeError::UnknownCommand(command)),
        };
        expect_len(cmd.field_len_with(w))?;
        Message::Robot {
            new,
            sender,
            command: cmd,
        }
    };
    // One encoding per message: a wide bit only when an ID of its kind needs it.
    let needed = msg.id_widths();
    if w.selement == 4 && needed.selement != 4 {
        return Err(DecodeError::NotWide);
    }
    if w.robot == 4 && needed.robot != 4 {
        return Err(DecodeError::NotWideRobot);
    }
    Ok(msg)
}
