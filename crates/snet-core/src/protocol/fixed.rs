//! Fixed-point field types of the wire format (see the module docs for scales and ranges).

use thiserror::Error;

/// A value that has no fixed-point representation.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{what} = {value} is outside [{min}, {max}] or not a number")]
pub struct FixedPointError {
    /// Which kind of value.
    pub what: &'static str,
    /// The value given.
    pub value: f64,
    /// Smallest representable value.
    pub min: f64,
    /// Largest representable value.
    pub max: f64,
}

fn quantise(
    value: f64,
    step: f64,
    min: i32,
    max: i32,
    what: &'static str,
) -> Result<i32, FixedPointError> {
    let q = (value / step).round();
    if q.is_nan() || q < f64::from(min) || q > f64::from(max) {
        return Err(FixedPointError {
            what,
            value,
            min: f64::from(min) * step,
            max: f64::from(max) * step,
        });
    }
    // In range by the check above, so the cast is exact.
    Ok(q as i32)
}

/// `value / step` rounded to the nearest integer and clamped to the `i16` range (NaN is 0):
/// the saturating constructors' one rule.
fn saturate_i16(value: f64, step: f64) -> i16 {
    if value.is_nan() {
        return 0;
    }
    let q = (value / step)
        .round()
        .clamp(f64::from(i16::MIN), f64::from(i16::MAX));
    // Clamped into the i16 range above, so the cast is exact.
    q as i16
}

/// A position coordinate: `i16` millimetres (±32.767 m, 1 mm resolution).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Coord(pub i16);

impl Coord {
    /// Metres per step.
    pub const STEP: f64 = 1e-3;

    /// Rounds `metres` to the nearest millimetre.
    pub fn from_metres(metres: f64) -> Result<Self, FixedPointError> {
        quantise(
            metres,
            Self::STEP,
            i16::MIN.into(),
            i16::MAX.into(),
            "coordinate (m)",
        )
        .map(|q| Self(q as i16))
    }

    /// The value in metres.
    #[must_use]
    pub fn metres(self) -> f64 {
        f64::from(self.0) * Self::STEP
    }
}

/// A coordinate in Home's frame (the §5.3 stripe pattern's frame: along the Home → hottest
/// line and across it): `i16` centimetres (±327.67 m, 1 cm resolution). Snet extension: a
/// whole layout's extent, where [`Coord`] covers a local frame's.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct HomeCoord(pub i16);

impl HomeCoord {
    /// Metres per step.
    pub const STEP: f64 = 1e-2;

    /// Rounds `metres` to the nearest centimetre.
    pub fn from_metres(metres: f64) -> Result<Self, FixedPointError> {
        quantise(
            metres,
            Self::STEP,
            i16::MIN.into(),
            i16::MAX.into(),
            "Home-frame coordinate (m)",
        )
        .map(|q| Self(q as i16))
    }

    /// Rounds `metres` to the nearest centimetre, clamped to the range (NaN reads as 0).
    #[must_use]
    pub fn saturating(metres: f64) -> Self {
        Self(saturate_i16(metres, Self::STEP))
    }

    /// The value in metres.
    #[must_use]
    pub fn metres(self) -> f64 {
        f64::from(self.0) * Self::STEP
    }
}

/// A distance: `u16` millimetres (0–65.535 m, 1 mm resolution).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Distance(pub u16);

impl Distance {
    /// Metres per step.
    pub const STEP: f64 = 1e-3;

    /// Rounds `metres` to the nearest millimetre.
    pub fn from_metres(metres: f64) -> Result<Self, FixedPointError> {
        quantise(metres, Self::STEP, 0, u16::MAX.into(), "distance (m)").map(|q| Self(q as u16))
    }

    /// The value in metres.
    #[must_use]
    pub fn metres(self) -> f64 {
        f64::from(self.0) * Self::STEP
    }
}

/// A gradient component: `i16` steps of 0.02 temperature units per metre (±655.34 per m).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct GradientComponent(pub i16);

impl GradientComponent {
    /// Temperature units per metre per step.
    pub const STEP: f64 = 0.02;

    /// Rounds `per_metre` to the nearest step.
    pub fn from_per_metre(per_metre: f64) -> Result<Self, FixedPointError> {
        quantise(
            per_metre,
            Self::STEP,
            i16::MIN.into(),
            i16::MAX.into(),
            "gradient (1/m)",
        )
        .map(|q| Self(q as i16))
    }

    /// The value in temperature units per metre.
    #[must_use]
    pub fn per_metre(self) -> f64 {
        f64::from(self.0) * Self::STEP
    }
}

/// A sensed value (temperature, concentration): `i16` steps of 0.02 units (±655.34).
///
/// An arrival time of the distributed Eikonal (§3.3.1): `u32` in units of 0.1 ms, range
/// 0–429 496.7295 s (snet extension "arrival", X1001010).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct ArrivalTime(pub u32);

impl ArrivalTime {
    /// Seconds per step.
    pub const STEP: f64 = 1e-4;

    /// Rounds `seconds` to the nearest step.
    pub fn from_seconds(seconds: f64) -> Result<Self, FixedPointError> {
        let q = (seconds / Self::STEP).round();
        if q.is_nan() || q < 0.0 || q > f64::from(u32::MAX) {
            return Err(FixedPointError {
                what: "arrival time",
                value: seconds,
                min: 0.0,
                max: f64::from(u32::MAX) * Self::STEP,
            });
        }
        // In 0..=u32::MAX after the check, so the cast is exact.
        Ok(Self(q as u32))
    }

    /// The time, s.
    #[must_use]
    pub fn seconds(self) -> f64 {
        f64::from(self.0) * Self::STEP
    }
}

/// The thesis sends no readings (§2.2); snet's reading and frame messages need one. Readings
/// beyond the range saturate ([`Reading::saturating`]) rather than fail: an s-element next to
/// a very strong source still reports "as hot as can be said".
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Reading(pub i16);

impl Reading {
    /// Units per step.
    pub const STEP: f64 = 0.02;

    /// Rounds `value` to the nearest step.
    pub fn from_value(value: f64) -> Result<Self, FixedPointError> {
        quantise(
            value,
            Self::STEP,
            i16::MIN.into(),
            i16::MAX.into(),
            "reading",
        )
        .map(|q| Self(q as i16))
    }

    /// Rounds `value` to the nearest step, clamped to the range (NaN reads as 0).
    #[must_use]
    pub fn saturating(value: f64) -> Self {
        Self(saturate_i16(value, Self::STEP))
    }

    /// The value in the sensed quantity's units.
    #[must_use]
    pub fn value(self) -> f64 {
        f64::from(self.0) * Self::STEP
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn rounding_to_nearest_millimetre() {
        assert_eq!(Coord::from_metres(1.2344).expect("ok"), Coord(1234));
        assert_eq!(Coord::from_metres(-1.2346).expect("ok"), Coord(-1235));
        assert_relative_eq!(Coord(1500).metres(), 1.5);
        assert_eq!(Distance::from_metres(2.5).expect("ok"), Distance(2500));
        assert_eq!(GradientComponent::from_per_metre(-0.05).expect("ok").0, -3);
    }

    #[test]
    fn range_limits() {
        assert_eq!(Coord::from_metres(32.767).expect("ok"), Coord(i16::MAX));
        assert!(Coord::from_metres(32.768).is_err());
        assert!(Coord::from_metres(-32.7685).is_err());
        assert_eq!(HomeCoord::from_metres(61.234).expect("ok"), HomeCoord(6123));
        assert_relative_eq!(HomeCoord(-6123).metres(), -61.23);
        assert_eq!(
            HomeCoord::from_metres(327.67).expect("ok"),
            HomeCoord(i16::MAX)
        );
        assert!(HomeCoord::from_metres(327.68).is_err());
        assert_eq!(HomeCoord::saturating(400.0), HomeCoord(i16::MAX));
        assert_eq!(HomeCoord::saturating(-61.234), HomeCoord(-6123));
        assert!(Distance::from_metres(-0.001).is_err());
        assert_eq!(
            Distance::from_metres(-0.0004).expect("rounds to 0"),
            Distance(0)
        );
        assert!(Distance::from_metres(65.6).is_err());
        assert!(GradientComponent::from_per_metre(700.0).is_err());
        assert!(Coord::from_metres(f64::NAN).is_err());
        assert!(Distance::from_metres(f64::INFINITY).is_err());
        assert_eq!(Reading::from_value(100.009).expect("ok"), Reading(5000));
        assert_eq!(
            ArrivalTime::from_seconds(1.23456).expect("ok"),
            ArrivalTime(12346)
        );
        assert_relative_eq!(ArrivalTime(12346).seconds(), 1.2346, epsilon = 1e-12);
        assert!(ArrivalTime::from_seconds(-0.1).is_err());
        assert!(ArrivalTime::from_seconds(f64::INFINITY).is_err());
        assert!(ArrivalTime::from_seconds(5e5).is_err());
        assert!(Reading::from_value(700.0).is_err());
        assert_eq!(Reading::saturating(700.0), Reading(i16::MAX));
        assert_eq!(Reading::saturating(-1e9), Reading(i16::MIN));
        assert_eq!(Reading::saturating(f64::NAN), Reading(0));
        assert_relative_eq!(Reading::saturating(42.5).value(), 42.5);
    }

    #[test]
    fn error_names_the_range() {
        let e = Coord::from_metres(40.0).expect_err("out of range");
        assert_relative_eq!(e.max, 32.767);
        assert!(e.to_string().contains("coordinate"));
    }
}
