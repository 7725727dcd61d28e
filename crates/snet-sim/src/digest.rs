//! The golden state digest (after rapier's `snapshot_portability.rs`): a fixed scenario with
//! sensor noise runs [`GOLDEN_STEPS`] steps; the FNV-1a digest of every step's true pose
//! (x, y, heading as little-endian f64) names the trajectory's bits. `tests/determinism.rs`
//! pins it natively; the web viewer computes it in the browser and shows it, and the browser
//! test compares the two: the page's run is the native run.

use crate::scenario::Scenario;
use crate::sim::{SimError, Simulation};

/// Steps of the golden run.
pub const GOLDEN_STEPS: usize = 300;
/// The golden run's seed.
pub const GOLDEN_SEED: u64 = 5;
/// Its s-elements' sensor noise variance (σ², so that the noise streams feed the state).
pub const GOLDEN_NOISE_VARIANCE: f64 = 10.0;

/// FNV-1a, 64 bits.
#[must_use]
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Robot 0's true pose after each of `steps` steps of `scenario` with `seed`, as bytes.
pub fn pose_trace(scenario: &Scenario, seed: u64, steps: usize) -> Result<Vec<u8>, SimError> {
    let mut s = scenario.clone();
    s.seed = seed;
    let mut sim = Simulation::new(&s)?;
    let mut bytes = Vec::with_capacity(steps * 24);
    for _ in 0..steps {
        sim.step()?;
        let p = sim.pose(0)?;
        for v in [p.x, p.y, p.heading] {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
    }
    Ok(bytes)
}

/// The golden run of `scenario` (the shipped `thesis-5.1-onboard.toml`): its noise variance set
/// to [`GOLDEN_NOISE_VARIANCE`], seed [`GOLDEN_SEED`], [`GOLDEN_STEPS`] steps. Returns the
/// trace's size in bytes and its digest.
pub fn golden(scenario: &Scenario) -> Result<(usize, u64), SimError> {
    let mut s = scenario.clone();
    if let Some(e) = s.selements.as_mut() {
        e.noise_variance = GOLDEN_NOISE_VARIANCE;
    }
    let t = pose_trace(&s, GOLDEN_SEED, GOLDEN_STEPS)?;
    Ok((t.len(), fnv1a(&t)))
}
