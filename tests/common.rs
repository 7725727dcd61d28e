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
