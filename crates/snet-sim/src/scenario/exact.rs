//! Points read with their length checked. serde's `[f64; 2]` takes the first two elements of a
//! longer array and drops the rest, so `start = [1.0, 2.0, 3.0]` would be accepted as
//! `[1.0, 2.0]` (issue 21); every point of the scenario format goes through these instead,
//! and an array of another length is a named error.

use serde::de::{Deserialize, Deserializer, Error};

/// What a point must be, for the error message.
const POINT: &str = "2 numbers [x, y]";

fn exact<E: Error>(v: &[f64]) -> Result<[f64; 2], E> {
    <[f64; 2]>::try_from(v).map_err(|_| E::invalid_length(v.len(), &POINT))
}

/// A point `[x, y]`.
pub(super) fn point<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    exact(&Vec::<f64>::deserialize(d)?)
}

/// An optional rectangle `[[x, y], [x, y]]`.
pub(super) fn rectangle<'de, D: Deserializer<'de>>(
    d: D,
) -> Result<Option<[[f64; 2]; 2]>, D::Error> {
    let Some(corners) = Option::<Vec<Vec<f64>>>::deserialize(d)? else {
        return Ok(None);
    };
    match corners.as_slice() {
        [a, b] => Ok(Some([exact(a)?, exact(b)?])),
        _ => Err(D::Error::invalid_length(
            corners.len(),
            &"2 corners [[x, y], [x, y]]",
        )),
    }
}

/// An optional list of points.
pub(super) fn points<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<[f64; 2]>>, D::Error> {
    Option::<Vec<Vec<f64>>>::deserialize(d)?
        .map(|list| list.iter().map(|p| exact(p)).collect())
        .transpose()
}
