//! One reception through loss and bit errors ([`hear`]): the draws the ideal and the shared
//! medium make alike.

use super::RadioCounters;
use crate::rng::AgentRng;
use crate::scenario::RadioSpec;
use rand::RngExt;
use snet_core::protocol::{Message, decode};

/// What a receiver made of one reception.
pub(super) enum Heard {
    /// Lost (the loss probability).
    Lost,
    /// Bits flipped and the CRC failed: discarded.
    Detected,
    /// No bit flipped: exactly what was sent.
    Clean,
    /// Bits flipped and it still decoded: to what was sent, or (undetected) to another message.
    Decoded(Message),
}

/// One reception of `bytes` (encoding `sent`) through `spec`'s loss and bit errors, drawn
/// from `rng` (the loss first, then the flips), counted in `c` (delivered, lost, corrupted).
pub(super) fn hear(
    spec: &RadioSpec,
    bytes: &[u8],
    sent: &Message,
    rng: &mut AgentRng,
    c: &mut RadioCounters,
) -> Heard {
    if spec.loss > 0.0 && rng.random::<f64>() < spec.loss {
        c.lost += 1;
        return Heard::Lost;
    }
    match flip_bits(bytes, spec.bit_error_rate, rng) {
        None => {
            c.delivered += 1;
            Heard::Clean
        }
        Some(rx) => match decode(&rx) {
            Ok(m) => {
                if m == *sent {
                    c.delivered += 1;
                } else {
                    c.corrupted_undetected += 1;
                }
                Heard::Decoded(m)
            }
            Err(_) => {
                c.corrupted_detected += 1;
                Heard::Detected
            }
        },
    }
}

/// The received copy of `bytes` when at least one bit flipped, each independently with
/// probability `ber`; `None` when none did. The gaps between flips are drawn directly
/// (geometric, `⌊ln U / ln(1 − ber)⌋`), so a clean message costs one draw, not one per bit.
pub(super) fn flip_bits(bytes: &[u8], ber: f64, rng: &mut AgentRng) -> Option<Vec<u8>> {
    if ber <= 0.0 {
        return None;
    }
    let nbits = 8 * bytes.len();
    let mut rx: Option<Vec<u8>> = None;
    let log_q = (-ber).ln_1p();
    let mut pos = 0usize;
    loop {
        let gap = if ber >= 1.0 {
            0.0
        } else {
            // U in (0, 1]: ln U ≤ 0, the gap is ≥ 0.
            let u = 1.0 - rng.random::<f64>();
            (u.ln() / log_q).floor()
        };
        // (A NaN gap cannot arise: ln U is finite for U in (0, 1] and log_q < 0.)
        if gap >= (nbits - pos) as f64 {
            return rx;
        }
        pos += gap as usize;
        let v = rx.get_or_insert_with(|| bytes.to_vec());
        v[pos / 8] ^= 1 << (pos % 8);
        pos += 1;
        if pos >= nbits {
            return rx;
        }
    }
}
