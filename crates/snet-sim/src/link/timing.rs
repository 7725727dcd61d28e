//! When the s-elements of the robot service speak, and how long a robot listens
//! ([`Timing`]). On the ideal radio every answer goes out in the period after the request
//! and a robot listens for the nominal round trip. On the shared medium the answers to one
//! request all contend for one collision domain (they come from within the robot's range,
//! so from within twice the range of one another), and §2.2's "everyone answers at once"
//! collides away: each s-element then answers after a random delay in a window sized so
//! that the answers expected offer the channel a load of [`TARGET_LOAD`] (the low-load
//! regime where CSMA/CA delivers nearly all frames; the backoff's own spread is too short
//! for tens of answers), announces its reading at random periods of a window sized the same
//! way for every s-element within interference range, and only origins answer "is anybody
//! there" (a survey uses only their frames; the readings of the others were only ever
//! ranges). The robot listens for the reply window too.

use super::{FRAME_BYTES, REQUEST_BYTES};
use crate::scenario::{MediumKind, RadioSpec};
use snet_core::math::Point;
use snet_core::protocol::OVERHEAD_BYTES;

pub use crate::radio::load::TARGET_LOAD;
use crate::radio::load::{frame_slot, spread, within};

/// Bytes of a reading answer.
const READING_BYTES: usize = OVERHEAD_BYTES + 2;

/// The service's timing on one radio.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Timing {
    /// Periods over which each s-element announces its reading
    /// [`super::service::ANNOUNCEMENTS`] times.
    pub announce_window: u64,
    /// Periods over which an answer is delayed at random (1: the next period).
    pub reply_window: u64,
    /// Periods a robot listens beyond the nominal round trip.
    pub listen_extra: u64,
    /// Only origins answer "is anybody there".
    pub origins_only: bool,
}

impl Timing {
    /// The ideal radio's: announce in the first periods, answer at once.
    pub const IDEAL: Timing = Timing {
        announce_window: super::service::ANNOUNCEMENTS,
        reply_window: 1,
        listen_extra: 0,
        origins_only: false,
    };

    /// The timing on `spec`'s medium for s-elements at `positions` of which `origins` are
    /// s-clique origins: [`Timing::IDEAL`] on the ideal radio; on the shared medium the
    /// windows of the module doc, from the mean density of the s-elements over their
    /// bounding box.
    #[must_use]
    pub fn for_radio(spec: &RadioSpec, positions: &[Point], origins: usize) -> Timing {
        if spec.medium != MediumKind::Shared || positions.is_empty() {
            return Self::IDEAL;
        }
        let floor = spec.range * spec.range;
        let interference = spec.interference_range.unwrap_or(2.0 * spec.range);
        let window = |frames: f64, bytes: usize| spread(spec, frames, bytes).max(1);
        let origin_share = origins as f64 / positions.len() as f64;
        let surveyed = (within(positions, floor, spec.range) * origin_share).max(1.0);
        let reply_window = window(surveyed, FRAME_BYTES);
        let announce_window = window(
            within(positions, floor, interference) * super::service::ANNOUNCEMENTS as f64,
            READING_BYTES,
        )
        .max(super::service::ANNOUNCEMENTS);
        // The last answer's own access and airtime after its delay, and the request's.
        let tail = ((frame_slot(spec, FRAME_BYTES) + frame_slot(spec, REQUEST_BYTES)) / spec.period)
            .ceil() as u64;
        Timing {
            announce_window,
            reply_window,
            listen_extra: reply_window + tail,
            origins_only: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_follow_the_contention_and_the_ideal_radio_keeps_its_timing() {
        let grid: Vec<Point> = (0..200)
            .map(|i| Point::new(f64::from(i % 20) * 0.5, f64::from(i / 20) * 0.5))
            .collect();
        let ideal = RadioSpec::default();
        assert_eq!(Timing::for_radio(&ideal, &grid, 25), Timing::IDEAL);
        let shared = |bandwidth| RadioSpec {
            bandwidth,
            medium: MediumKind::Shared,
            ..RadioSpec::default()
        };
        let fast = Timing::for_radio(&shared(250_000.0), &grid, 25);
        let slow = Timing::for_radio(&shared(9_600.0), &grid, 25);
        assert!(fast.origins_only && slow.origins_only);
        // 200 s-elements on 9.5 × 4.5 m: 4.7 per m², 59 within the 2 m range, 7.4 of them
        // origins. At 250 kbit/s a frame answer (62 bytes, 496 bits: 2.0 ms) with its mean backoff
        // (1.1 ms) and CCA + turnaround (0.3 ms) takes 3.4 ms: 7.4 × 3.4 / (0.25 × 10) ≈ 10
        // periods. At 9 600 bit/s all of it is 26 times longer.
        assert!((8..=12).contains(&fast.reply_window), "{fast:?}");
        let ratio = slow.reply_window as f64 / fast.reply_window as f64;
        assert!((20.0..=30.0).contains(&ratio), "{slow:?} vs {fast:?}");
        assert!(fast.listen_extra > fast.reply_window);
        assert!(fast.announce_window > fast.reply_window);
    }
}
