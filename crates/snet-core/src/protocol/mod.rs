//! The S-Net message protocol of thesis §2.2 and its byte codec.
//!
//! # Wire layout
//!
//! | byte | content |
//! |---|---|
//! | 0 | header: bit 7 **N** new message (the thesis's "X" bit), bit 6 **K** sender kind (1 = s-element, 0 = robot), bit 5 **W** wide s-element IDs, bit 4 **R** wide robot IDs (both snet extensions), bits 3–0 reserved, always 0 |
//! | 1–2 | sender ID, `u16` little-endian (`u32`, bytes 1–4, when the wide bit of the sender's kind is set, W for an s-element, R for a robot; the layout below shifts by 2) |
//! | 3 | command: bit 7 reserved (0), bit 6 the table (1 = s-element command, must equal K), bits 5–0 the code |
//! | 4 … n−2 | the command's fields, little-endian |
//! | n−1 | CRC-8 of bytes 0 … n−2 (polynomial x⁸+x²+x+1 = 0x07, initial value 0, no reflection, no final xor: CRC-8/SMBUS) |
//!
//! The thesis puts the "X" bit in the command value (`X1000001`) and in the first byte; here it
//! lives in the header only and the command byte keeps the remaining seven bits of the thesis's
//! value, so robot commands are `0x00`–`0x07` and s-element commands `0x40`–`0x44`.
//!
//! | code | command | sender | fields (bytes) |
//! |---|---|---|---|
//! | `0x00` | reset | robot | — |
//! | `0x01` | is anybody there | robot | — |
//! | `0x02` | talk to origin | robot | 2× (s-element ID 2, x 2, y 2) |
//! | `0x03` | talk to one | robot | count 1, count × s-element ID 2 |
//! | `0x04` | local position | robot | origin ID 2, x 2, y 2 |
//! | `0x05` | is home around | robot | — |
//! | `0x06` | talk to black origin | robot | s-element ID 2 |
//! | `0x07` | cooperation (robot → robot) | robot | robot ID 2, robot ID 2, distance 2, distance 2 |
//! | `0x40` | reset | s-element | — |
//! | `0x41` | range request | s-element | — |
//! | `0x42` | range response | s-element | asking s-element ID 2, distance 2 |
//! | `0x43` | origin assertion | s-element | — |
//! | `0x44` | gradient to robot | s-element | robot ID 2, gradient x 2, gradient y 2 |
//! | `0x45` | clique member (snet extension) | s-element | origin ID 2 |
//! | `0x46` | located members (snet extension) | s-element | count 1, count × s-element ID 2 |
//! | `0x47` | eligible for rule 2 (snet extension) | s-element | — |
//! | `0x48` | reading (snet extension) | s-element | reading 2 |
//! | `0x49` | frame (snet extension) | s-element | hottest ID 2, x 2, y 2, reading 2, count 1, count × (anchor ID 2, x 2, y 2) |
//! | `0x4A` | arrival (snet extension) | s-element | arrival time 4 |
//! | `0x4B` | stripe (snet extension) | s-element | flags 1, along 2, across 2, far end 2 (Home frame, cm) |
//! | `0x4C` | extremes (snet extension) | s-element | coldest ID 2, reading 2, hottest ID 2, reading 2 |
//! | `0x4D` | morphogens (snet extension) | s-element | u 2, v 2 (readings) |
//!
//! **Wide IDs** (snet extension): the thesis's two-byte IDs cap a network at 65 536
//! s-elements and a team at 65 536 robots. When any s-element ID of a message (the sender's, or
//! one in its fields) exceeds 16 bits the encoder sets W and writes *every* s-element ID of that
//! message as `u32` little-endian (4 bytes); likewise R for robot IDs (a robot sender, the
//! gradient's addressee, the cooperating robots). Each bit is set only then, so each message has
//! exactly one encoding (a decoder rejects W or R on a message whose IDs of that kind all fit 16
//! bits), and networks of up to 65 536 s-elements and 65 536 robots send exactly the thesis's
//! layout.
//!
//! The thesis leaves codes for "is home around", "talk to black origin" and the robot
//! cooperation message open, and gives no byte count for the black origin's ID; the codes and
//! the two-byte ID above are snet's choice. "Clique member", "located members" and
//! "eligible" are snet extensions for the distributed election of `snet_core::clique` (see
//! `snet_sim::programs`): an s-element that joins a clique says so, an origin lists whom its
//! frame locates, and an unlocated s-element that could build a frame says so (rule 2).
//! "Reading" and "frame" serve the robots (`snet_sim::link`): the thesis's "talk to origin"
//! is for getting "information of s-elements in local frame" but its table gives no reply,
//! so an origin answers "is anybody there" with a frame message, and every other s-element
//! (and any s-element a robot talks to) with its reading. "Arrival" (X1001010) carries an
//! s-element's arrival time of the distributed Eikonal to its neighbours (§3.3.1). "Stripe"
//! (X1001011) answers a robot's "is Home around": the sender's pattern bit (flag bit 0),
//! whether it belongs to Home's s-clique (flag bit 1) and whether it is the hottest s-element
//! (flag bit 2), one byte, then its position in Home's frame (along the Home → hottest line
//! and across it) and the far end's (the hottest s-element's) distance along the line, three
//! [`HomeCoord`]s. "Extremes" (X1001100) floods
//! the coldest origin and the hottest s-element with their readings (`snet_core::flood`).
//! "Morphogens" (X1001101) carries an s-element's reaction–diffusion concentrations `(u, v)`
//! (two readings, 4 bytes) to its neighbours every period (`snet_core::rd`).
//!
//! # Fixed point
//!
//! - positions ([`Coord`]): `i16` millimetres, resolution 1 mm, range ±32.767 m (a local
//!   frame spans a few broadcast ranges, 1–2.5 m in §5);
//! - positions in Home's frame ([`HomeCoord`]): `i16` centimetres, range ±327.67 m (a
//!   whole §5.3 layout);
//! - distances ([`Distance`]): `u16` millimetres, resolution 1 mm, range 0–65.535 m;
//! - gradients ([`GradientComponent`]): `i16` in units of 0.02 temperature units per metre,
//!   range ±655.34 per m (the steepest slope of eq. 2.1 is `0.385·C`, so C ≤ 1700);
//! - readings ([`Reading`]): `i16` in units of 0.02, range ±655.34 (saturating);
//! - arrival times ([`ArrivalTime`]): `u32` in units of 0.1 ms, range 0–429 496.7295 s.
//!
//! Values are rounded to the nearest step; out-of-range or NaN values are an error when the
//! fixed-point value is made, so an encoded message always holds exactly what it says.
//!
//! # Parity
//!
//! The CRC-8 trailer detects every single-bit error and every error of odd weight at any
//! message length, and every burst of up to 8 bits; it detects every double-bit error in
//! messages of up to 15 bytes (codewords up to 127 bits), which covers every command except
//! talk-to-origin (17 bytes) and talk-to-one with five or more targets. The tests check all single-, double- and triple-bit errors of every
//! command exhaustively and pin both facts. A corrupted message is discarded by the
//! receiver and resent in the next period (§2.2 error model).

mod codec;
mod crc;
mod fixed;
mod message;

pub use codec::{DecodeError, EncodeError, decode, encode, encode_into};
pub use crc::crc8;
pub use fixed::{
    ArrivalTime, Coord, Distance, FixedPointError, GradientComponent, HomeCoord, Reading,
};
pub use message::{IdWidths, Message, RobotCommand, SElementCommand};

/// Bytes around the fields: header, two ID bytes, command byte, CRC byte.
pub const OVERHEAD_BYTES: usize = 5;

#[cfg(test)]
mod properties;
#[cfg(test)]
mod tests;
