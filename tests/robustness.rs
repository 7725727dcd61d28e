//! Random mutations of the shipped scenarios (but the scale world): each either fails validation (or construction)
//! with a named field, or runs; never a panic, and within 10 s.

use proptest::prelude::*;
use snet_sim::scenario::Scenario;
use snet_sim::sim::Simulation;
use std::path::Path;

fn shipped() -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let mut v: Vec<(String, String)> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{e}"))
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        // Not the scale world (100 000 robots over 1 000 000 s-elements): building it takes
        // minutes and gigabytes by design, so its mutants cannot run within the 10 s bound;
        // its validation is `tests/scenarios.rs`'s, its run `peers world-snet`'s.
        .filter(|p| {
            !p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with("scale-"))
        })
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{e}"));
            (p.display().to_string(), text)
        })
        .collect();
    v.sort();
    v
}

/// Every leaf of `v` as a path of keys and indices.
fn leaves(v: &toml::Value, at: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    match v {
        toml::Value::Table(t) => {
            for (k, x) in t {
                at.push(k.clone());
                leaves(x, at, out);
                at.pop();
            }
        }
        toml::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                at.push(format!("#{i}"));
                leaves(x, at, out);
                at.pop();
            }
        }
        _ => out.push(at.clone()),
    }
}

fn leaf_mut<'a>(v: &'a mut toml::Value, path: &[String]) -> Option<&'a mut toml::Value> {
    let Some((first, rest)) = path.split_first() else {
        return Some(v);
    };
    let child = match (first.strip_prefix('#'), v) {
        (Some(i), toml::Value::Array(a)) => a.get_mut(i.parse::<usize>().ok()?)?,
        (None, toml::Value::Table(t)) => t.get_mut(first)?,
        _ => return None,
    };
    leaf_mut(child, rest)
}

/// The replacement values: boundaries, huge, tiny, negative, wrong types.
fn replacement(k: u8) -> toml::Value {
    use toml::Value::{Boolean, Float, Integer, String as S};
    match k % 16 {
        0 => Float(0.0),
        1 => Float(-1.0),
        2 => Float(1e300),
        3 => Float(f64::NAN),
        4 => Float(f64::INFINITY),
        5 => Float(1e-300),
        6 => Integer(0),
        7 => Integer(-5),
        8 => Integer(4_000_000_000),
        9 => Integer(i64::MAX),
        10 => S("x".into()),
        11 => Boolean(true),
        12 => Float(0.5),
        13 => Integer(3),
        14 => Float(1e6),
        _ => toml::Value::Array(vec![]),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn mutated_scenarios_run_or_name_a_field(file in 0usize..64, leaf in 0usize..10_000, k in 0u8..64, second in 0usize..10_000, k2 in 0u8..64) {
        let all = shipped();
        let (name, text) = &all[file % all.len()];
        let mut v: toml::Value = toml::from_str(text).unwrap_or_else(|e| panic!("{e}"));
        let mut paths = Vec::new();
        leaves(&v, &mut Vec::new(), &mut paths);
        for (pick, kind) in [(leaf, k), (second, k2)] {
            let path = paths[pick % paths.len()].clone();
            if let Some(x) = leaf_mut(&mut v, &path) {
                *x = replacement(kind);
            }
        }
        let mutated = toml::to_string(&v).unwrap_or_default();
        let start = std::time::Instant::now();
        match Scenario::from_toml(name, &mutated) {
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(msg.starts_with(name.as_str()), "{msg}");
            }
            Ok(s) => {
                if let Ok(mut sim) = Simulation::new(&s) {
                    for _ in 0..300 {
                        if sim.over() {
                            break;
                        }
                        if sim.step().is_err() {
                            break;
                        }
                    }
                }
            }
        }
        prop_assert!(start.elapsed() < std::time::Duration::from_secs(10), "{:?}", start.elapsed());
    }
}
