//! Golden state digest (after rapier's `snapshot_portability.rs`; `snet_sim::digest`): a fixed
//! scenario with sensor noise runs 300 steps; the size and FNV-1a digest of every step's true
//! poses are pinned (the browser test of `snet-viewer` checks the page computes the same). A size change means the encoding changed; the same size with another digest means
//! the simulation's numbers changed (physics, sensing, behaviour or random streams). Update the
//! constants only for an intended change, and say why in the commit.

use snet_sim::digest;
use snet_sim::scenario::Scenario;
use std::path::Path;

/// Pinned on 2026-12-13 (x86_64, rustc 1.95, rapier2d 0.36.1 with enhanced-determinism);
/// re-pinned the same day when the per-agent streams moved from ChaCha8 to PCG-64 MCG (other
/// noise draws; was 0x4b4f_9cc0_9ee1_95d4).
const GOLDEN_SIZE: usize = 300 * 24;
const GOLDEN_DIGEST: u64 = 0xbbda_4786_90ba_0124;

fn scenario() -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/thesis-5.1-onboard.toml");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    Scenario::from_toml("thesis-5.1-onboard.toml", &text).unwrap_or_else(|e| panic!("{e}"))
}

fn trace(seed: u64) -> Vec<u8> {
    let mut s = scenario();
    if let Some(e) = s.selements.as_mut() {
        e.noise_variance = digest::GOLDEN_NOISE_VARIANCE;
    }
    digest::pose_trace(&s, seed, digest::GOLDEN_STEPS).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn golden_trace_digest() {
    let t = trace(digest::GOLDEN_SEED);
    assert_eq!(t.len(), GOLDEN_SIZE);
    assert_eq!(
        digest::fnv1a(&t),
        GOLDEN_DIGEST,
        "digest {:#018x}",
        digest::fnv1a(&t)
    );
    // The library's golden run (what the web viewer computes in the browser) is this run.
    assert_eq!(
        digest::golden(&scenario()).unwrap_or_else(|e| panic!("{e}")),
        (GOLDEN_SIZE, GOLDEN_DIGEST)
    );
}
#[test]
fn reruns_are_byte_identical_and_seeds_differ() {
    assert_eq!(trace(5), trace(5));
    assert_ne!(trace(5), trace(6));
}
