//! Helpers of the experiment-file tests: the repository, reading files, a shipped experiment
//! file copied with its scenario paths made absolute, and a campaign's verdicts.

use std::path::{Path, PathBuf};

pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

pub fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

pub fn text(p: &Path) -> String {
    String::from_utf8(read(p)).unwrap_or_default()
}

/// The shipped file with its scenario paths made absolute, written into `dir`, with `edit`.
pub fn copy_of_example(dir: &Path, edit: impl Fn(String) -> String) -> PathBuf {
    copy_of("bandwidth-noise.toml", dir, edit)
}

/// The shipped experiment file `name`, its scenario paths made absolute, written into `dir`
/// as `experiment.toml`, with `edit`.
pub fn copy_of(name: &str, dir: &Path, edit: impl Fn(String) -> String) -> PathBuf {
    let original = text(&repo().join("experiments").join(name));
    let scenarios = repo().join("scenarios");
    let t = original.replace("\"../scenarios/", &format!("\"{}/", scenarios.display()));
    std::fs::create_dir_all(dir).unwrap_or_else(|e| panic!("{e}"));
    let p = dir.join("experiment.toml");
    std::fs::write(&p, edit(t)).unwrap_or_else(|e| panic!("{e}"));
    p
}

pub fn verdicts(out: &Path) -> Vec<bool> {
    let v: serde_json::Value =
        serde_json::from_slice(&read(&out.join("claims.json"))).unwrap_or_else(|e| panic!("{e}"));
    v.as_array()
        .map(|a| a.iter().filter_map(|c| c["agrees"].as_bool()).collect())
        .unwrap_or_default()
}
