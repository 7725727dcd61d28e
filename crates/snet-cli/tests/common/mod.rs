//! Helpers the `snet` binary's tests share: running it, and scratch folders.

use std::path::PathBuf;
use std::process::Command;

/// The `snet` binary of this build.
pub fn snet() -> Command {
    Command::new(env!("CARGO_BIN_EXE_snet"))
}

/// Runs the prepared command and returns its output.
pub fn output(cmd: &mut Command) -> std::process::Output {
    cmd.output().unwrap_or_else(|e| panic!("{e}"))
}

/// Runs the prepared command and asserts it succeeded.
pub fn succeed(cmd: &mut Command) -> std::process::Output {
    let out = output(cmd);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// A fresh scratch folder for one test (removed if it exists).
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("snet-cli-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}
