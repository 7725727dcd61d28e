//! The reference S-Net of a run ([`SNetView`]): the s-elements' layout
//! ([`selement_positions`]), each one's temperature reading (eq. 2.2), their measured ranges
//! (line of sight only) and the s-cliques the core reference forms from them, and nothing of
//! the layers built on it ([`crate::net_layer`]). What the S-Net layers
//! and the robot service are built from; robots never read it directly.

use crate::rng::{Purpose, stream};
use crate::scenario::Scenario;
use crate::sensors::TemperatureSensor;
use snet_core::clique::CliqueSet;
use snet_core::field::SourceField;
use snet_core::ids::{AgentId, SElementId};
use snet_core::math::Point;
use std::collections::BTreeMap;

/// The S-Net of a run as the simulation builds it: the s-cliques (from the s-elements'
/// measured ranges), the s-elements' true positions and their readings. The s-elements serve
/// it to robots over the radio ([`crate::link`]); robots never read it directly.
pub struct SNetView {
    /// The cliques.
    pub cliques: CliqueSet,
    /// True positions (world frame).
    pub positions: BTreeMap<SElementId, Point>,
    /// Each s-element's temperature reading.
    pub readings: BTreeMap<SElementId, f64>,
    /// Radio range, m.
    pub range: f64,
    /// The measured ranges the cliques were formed from (line of sight only).
    pub ranges: snet_core::clique::RangeTable,
    /// The s-element part of every [`crate::snapshot::Snapshot`] of this view but the arrival
    /// times, made at the first (a view does not change once assembled).
    pub(crate) snapshot_base: std::cell::OnceCell<crate::snapshot::SElementBase>,
}

/// Lays out the scenario's s-elements: explicit positions, or `count` uniform in the world
/// outside every obstacle, from the run's s-element layout stream. `None` without s-elements
/// (or with more than 2³² of them).
pub fn selement_positions(s: &Scenario) -> Option<Vec<(SElementId, Point)>> {
    use rand::RngExt;
    let spec = s.selements.as_ref()?;
    // Outside every obstacle, the explicit and the random ones.
    let terrain = crate::terrain::Terrain::of(s);
    let free = |p: &Point| !terrain.blocked(*p);
    let mut positions: Vec<(SElementId, Point)> = Vec::new();
    match (&spec.positions, spec.count) {
        (Some(list), _) => {
            for (i, q) in list.iter().enumerate() {
                positions.push((SElementId(u32::try_from(i).ok()?), Point::new(q[0], q[1])));
            }
        }
        (None, Some(n)) => {
            let mut rng = stream(s.seed, None, Purpose::SElementLayout);
            let [min, max] = spec.area.unwrap_or([s.world.min, s.world.max]);
            let mut tries = 0u64;
            while positions.len() < n as usize && tries < 1000 * u64::from(n) {
                tries += 1;
                let p = Point::new(
                    min[0] + (max[0] - min[0]) * rng.random::<f64>(),
                    min[1] + (max[1] - min[1]) * rng.random::<f64>(),
                );
                if free(&p) {
                    positions.push((SElementId(u32::try_from(positions.len()).ok()?), p));
                }
            }
        }
        (None, None) => return None,
    }
    Some(positions)
}

/// The s-elements of [`selement_positions`], each reading the temperature once (eq. 2.2 with
/// the scenario's noise), their ranges measured (with `ranging_sigma`) and the s-cliques
/// formed by the core reference.
pub(crate) fn snet_view(s: &Scenario, field: &SourceField) -> Option<SNetView> {
    use snet_core::clique::{RangeTable, form_cliques};
    let spec = s.selements.as_ref()?;
    let positions = selement_positions(s)?;
    let sensor = TemperatureSensor {
        mean: 0.0,
        variance: spec.noise_variance,
    };
    let readings = positions
        .iter()
        .map(|&(id, p)| {
            let mut rng = stream(s.seed, Some(AgentId::SElement(id)), Purpose::Sensing);
            (id, sensor.read(field, &p, &mut rng))
        })
        .collect();
    let mut rng = stream(s.seed, None, Purpose::Ranging);
    let mut table = RangeTable::measure(
        &positions,
        spec.broadcast_range,
        spec.ranging_sigma,
        &mut rng,
    )
    .ok()?;
    // Ranging needs line of sight ([`crate::terrain`]): drop the pairs a wall separates.
    let terrain = crate::terrain::Terrain::of(s);
    if !terrain.obstacles().is_empty() {
        let at: BTreeMap<SElementId, Point> = positions.iter().copied().collect();
        let mut sighted = RangeTable::new(positions.iter().map(|p| p.0)).ok()?;
        for &(a, pa) in &positions {
            for (b, d) in table.neighbours(a) {
                if a < b && at.get(&b).is_some_and(|pb| terrain.line_of_sight(pa, *pb)) {
                    sighted.insert(a, b, d).ok()?;
                }
            }
        }
        table = sighted;
    }
    Some(SNetView {
        cliques: form_cliques(&table),
        positions: positions.into_iter().collect(),
        readings,
        range: spec.broadcast_range,
        ranges: table,
        snapshot_base: std::cell::OnceCell::new(),
    })
}
