//! The shipped scenario files (`scenarios/*.toml`), compiled in by the build script: the web
//! viewer's menu, and the desktop viewer's list beside "open a file".

/// `(file name, TOML text)` of every shipped scenario, by name.
pub const SHIPPED: &[(&str, &str)] = include!(concat!(env!("OUT_DIR"), "/scenarios.rs"));

/// The text of the shipped scenario `name` (e.g. `thesis-5.1-snet.toml`).
#[must_use]
pub fn shipped(name: &str) -> Option<&'static str> {
    SHIPPED.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every file of `scenarios/` is compiled in, and each one validates.
    #[test]
    fn every_shipped_scenario_is_compiled_in_and_valid() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
        let mut on_disk: Vec<String> = std::fs::read_dir(dir)
            .unwrap_or_else(|e| panic!("{e}"))
            .filter_map(Result::ok)
            .filter_map(|e| e.file_name().into_string().ok())
            .filter(|n| n.ends_with(".toml"))
            .collect();
        on_disk.sort();
        let names: Vec<&str> = SHIPPED.iter().map(|(n, _)| *n).collect();
        assert_eq!(names, on_disk);
        for (n, t) in SHIPPED {
            snet_sim::scenario::Scenario::from_toml(n, t).unwrap_or_else(|e| panic!("{e}"));
        }
        assert!(shipped("thesis-5.1-snet.toml").is_some());
    }
}
