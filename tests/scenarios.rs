//! Every file in `scenarios/` parses, validates and round-trips through TOML, and the thesis
//! constants they claim are the ones in them.

use snet_sim::scenario::Scenario;
use std::path::{Path, PathBuf};

fn scenario_files_in(sub: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../scenarios")
        .join(sub);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
}

fn scenario_files() -> Vec<PathBuf> {
    scenario_files_in("")
}

use crate::common::load;

#[test]
fn every_shipped_scenario_is_valid_and_round_trips() {
    let files = scenario_files();
    assert_eq!(files.len(), 11, "{files:?}");
    for f in files {
        let name = f
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or_default()
            .to_string();
        let s = load(&name);
        assert_eq!(format!("{}.toml", s.name), name, "name matches the file");
        let again = Scenario::from_toml(&name, &s.to_toml().unwrap_or_default());
        assert_eq!(again.as_ref().ok(), Some(&s), "{name}: {again:?}");
    }
}

#[test]
fn thesis_constants() {
    let s = load("thesis-5.1-snet.toml");
    assert_eq!(s.sources[0].position, [3.0, 2.0]);
    assert_eq!(s.robots[0].start, [0.0, 0.0]);
    assert_eq!(
        (s.robots[0].max_speed, s.robots[0].max_turn_rate),
        (1.0, std::f64::consts::PI)
    );
    assert_eq!(s.time_limit, 15.0);
    let s = load("thesis-5.2-snet.toml");
    let starts: Vec<[f64; 2]> = s.robots.iter().map(|r| r.start).collect();
    assert_eq!(starts, vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]);
    assert_eq!(s.robots[2].heading, std::f64::consts::FRAC_PI_2);
}

/// `snet schema`'s JSON Schema accepts every shipped scenario (TOML read as JSON) and rejects
/// a misspelt key, a wrong type and a missing required key.
#[test]
fn the_json_schema_accepts_every_shipped_scenario() {
    let schema =
        serde_json::to_value(snet_sim::scenario::json_schema()).unwrap_or_else(|e| panic!("{e}"));
    let validator = jsonschema::validator_for(&schema).unwrap_or_else(|e| panic!("{e}"));
    let as_json = |text: &str| -> serde_json::Value {
        let v: toml::Value = toml::from_str(text).unwrap_or_else(|e| panic!("{e}"));
        serde_json::to_value(v).unwrap_or_else(|e| panic!("{e}"))
    };
    let files = scenario_files();
    assert!(files.len() >= 8, "{files:?}");
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap_or_else(|e| panic!("{e}"));
        let errors: Vec<String> = validator
            .iter_errors(&as_json(&text))
            .map(|e| e.to_string())
            .collect();
        assert!(errors.is_empty(), "{}: {errors:?}", f.display());
    }
    let base = "version = 1\nname = \"s\"\ntime_limit = 5.0\nworld = { min = [0.0, 0.0], max = [4.0, 4.0] }\n";
    assert!(validator.is_valid(&as_json(base)));
    for bad in [
        format!("{base}radio = {{ bandwith = 9600.0 }}\n"),
        format!("{base}seed = \"one\"\n"),
        base.replace("time_limit = 5.0\n", ""),
        base.replace("max = [4.0, 4.0]", "max = [4.0]"),
    ] {
        assert!(!validator.is_valid(&as_json(&bad)), "{bad}");
    }
}
