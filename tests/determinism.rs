//! Golden state digest (after rapier's `snapshot_portability.rs`): a fixed scenario with
//! sensor noise runs 300 steps; the size and FNV-1a digest of every step's true poses are
//! pinned. A size change means the encoding changed; the same size with another digest means
//! the simulation's numbers changed (physics, sensing, behaviour or random streams). Update the
//! constants only for an intended change, and say why in the commit.

use snet_sim::scenario::Scenario;
use snet_sim::sim::Simulation;
use std::path::Path;

/// Pinned on 2026-12-13 (x86_64, rustc 1.95, rapier2d 0.36.1 with enhanced-determinism);
/// re-pinned the same day when the per-agent streams moved from ChaCha8 to PCG-64 MCG (other
/// noise draws; was 0x4b4f_9cc0_9ee1_95d4).
const GOLDEN_SIZE: usize = 300 * 24;
const GOLDEN_DIGEST: u64 = 0xbbda_4786_90ba_0124;

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

fn trace(seed: u64) -> Vec<u8> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/thesis-5.1-onboard.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut s =
        Scenario::from_toml("thesis-5.1-onboard.toml", &text).unwrap_or_else(|e| panic!("{e}"));
    s.seed = seed;
    if let Some(e) = s.selements.as_mut() {
        e.noise_variance = 10.0;
    }
    let mut sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{e}"));
    let mut bytes = Vec::new();
    for _ in 0..300 {
        sim.step().unwrap_or_else(|e| panic!("{e}"));
        let p = sim.pose(0).unwrap_or_else(|e| panic!("{e}"));
        for v in [p.x, p.y, p.heading] {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
    }
    bytes
}

#[test]
fn golden_trace_digest() {
    let t = trace(5);
    assert_eq!(t.len(), GOLDEN_SIZE);
    assert_eq!(fnv1a(&t), GOLDEN_DIGEST, "digest {:#018x}", fnv1a(&t));
}

#[test]
fn reruns_are_byte_identical_and_seeds_differ() {
    assert_eq!(trace(5), trace(5));
    assert_ne!(trace(5), trace(6));
}
