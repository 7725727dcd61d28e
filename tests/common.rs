//! Helpers the integration tests share.

use snet_sim::scenario::Scenario;
use std::path::Path;

/// The shipped scenario `scenarios/<name>`, parsed and validated (a test fails naming it
/// otherwise).
pub fn load(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    Scenario::from_toml(name, &text).unwrap_or_else(|e| panic!("{e}"))
}

/// Each run's time over its physical limit (issue 22's yardstick), and their mean; a run
/// without a limit fails the test.
pub fn over_limit(runs: &[snet_sim::metrics::RobotMetrics]) -> (Vec<f64>, f64) {
    let ratios: Vec<f64> = runs
        .iter()
        .map(|m| {
            m.time
                / m.limit
                    .unwrap_or_else(|| panic!("a run without a limit: {m:?}"))
        })
        .collect();
    let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
    (ratios, mean)
}
