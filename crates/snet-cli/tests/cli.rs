//! The `snet` binary end to end: runs and recorded runs, behaviours, validation, named
//! errors for bad input and a closed stdout pipe.

mod common;

use common::{output, scratch, snet, succeed};
use std::path::PathBuf;
use std::process::Command;

#[test]
fn bad_scenarios_are_named_errors() {
    let dir = scratch("bad");
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "version = 1\nname = \"x\"\ntime_limit = -1.0\nworld = { min = [0.0, 0.0], max = [1.0, 1.0] }\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let out = output(snet().arg("run").arg(&bad).arg("--out").arg(&dir));
    assert_eq!(out.status.code(), Some(2), "an input error");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.toml: time_limit:"), "{err}");
    let missing = output(snet().args(["run", "/nonexistent/s.toml"]));
    assert_eq!(missing.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("/nonexistent/s.toml: cannot read"));
    let seeds = output(snet().args(["run", "x.toml", "--seeds", "3..1"]));
    assert!(String::from_utf8_lossy(&seeds.stderr).contains("--seeds: empty range 3..1"));
    assert_eq!(seeds.status.code(), Some(2));
}

#[test]
fn run_writes_one_row_per_robot_and_seed() {
    let dir = scratch("run");
    let scenario =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/thesis-5.1-onboard.toml");
    let out = succeed(
        snet()
            .arg("run")
            .arg(&scenario)
            .args(["--seeds", "1..3", "--out"])
            .arg(&dir),
    );
    let csv = std::fs::read_to_string(dir.join("thesis-5.1-onboard.csv"))
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(csv.lines().count(), 4, "{csv}");
    assert_eq!(String::from_utf8_lossy(&out.stdout), csv);
}

/// `snet behaviours` prints the registry; a scenario naming a behaviour this build lacks fails
/// `snet run` before any run, naming the file, the field and the known behaviours.
#[test]
fn behaviours_are_listed_and_a_missing_one_is_a_named_error() {
    let out = succeed(snet().arg("behaviours"));
    let text = String::from_utf8_lossy(&out.stdout);
    for name in [
        "surround-snet",
        "surround-onboard",
        "to-source-snet",
        "go-to-clique-point",
    ] {
        assert!(text.contains(&format!("### `{name}`")), "{name}: {text}");
    }
    assert!(text.contains("| `radius` | m | 0.75 |"), "{text}");
    let dir = scratch("missing");
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    let file = dir.join("missing.toml");
    std::fs::write(
        &file,
        "version = 1\nname = \"missing\"\ntime_limit = 5.0\nworld = { min = [0.0, 0.0], max = [4.0, 4.0] }\nrobots = [{ start = [1.0, 1.0], behaviour = \"flock\" }]\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let out = output(snet().arg("run").arg(&file).arg("--out").arg(&dir));
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("missing.toml: robots[0].behaviour: unknown behaviour \"flock\" (known: back-and-forth-onboard, back-and-forth-snet,"),
        "{err}"
    );
    assert!(!dir.join("missing.csv").exists(), "a run started");
}

/// `snet run --seed N --out DIR`: `metrics.json` (seed, version, scenario hash, every metric)
/// and `trace.csv` (one row per robot and step, from the snapshots), the same bytes twice.
#[test]
fn a_recorded_run_writes_metrics_and_trace() {
    let scenario =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/thesis-5.2-onboard.toml");
    let (a, b) = (scratch("record-a"), scratch("record-b"));
    for d in [&a, &b] {
        succeed(
            snet()
                .arg("run")
                .arg(&scenario)
                .args(["--seed", "4", "--out"])
                .arg(d),
        );
    }
    let read = |p: PathBuf| std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    for f in ["metrics.json", "trace.csv"] {
        assert_eq!(read(a.join(f)), read(b.join(f)), "{f}");
    }
    let json = String::from_utf8(read(a.join("metrics.json"))).unwrap_or_default();
    for key in [
        "\"seed\": 4",
        "\"snet_version\"",
        "\"scenario_hash\"",
        "\"outcome\": \"done\"",
        "\"evenness\"",
    ] {
        assert!(json.contains(key), "{key}: {json}");
    }
    let trace = String::from_utf8(read(a.join("trace.csv"))).unwrap_or_default();
    let lines: Vec<&str> = trace.lines().collect();
    assert_eq!(
        lines[0],
        "time_s,agent,x_m,y_m,heading_rad,est_x_m,est_y_m,est_heading_rad"
    );
    assert_eq!((lines.len() - 1) % 3, 0, "three robots a step");
    assert!(
        lines[2].starts_with("0.0000,robot-1,1.000000,0.000000,"),
        "{}",
        lines[2]
    );
    for d in [&a, &b] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// `snet validate` reports every problem of every file and exits 2; a good file says ok.
#[test]
fn validate_reports_every_problem_of_every_file() {
    let dir = scratch("validate");
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "version = 1\nname = \"bad\"\ntime_limit = -1.0\nworld = { min = [0.0, 0.0], max = [4.0, 4.0] }\nradio = { loss = 2.0 }\n",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let good =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/thesis-5.2-snet.toml");
    let scale = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/scale-100k.toml");
    let out = output(
        snet()
            .arg("validate")
            .arg(&good)
            .arg(&scale)
            .arg(&bad)
            .arg(dir.join("missing.toml")),
    );
    assert_eq!(out.status.code(), Some(2));
    let (so, se) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(
        so.contains("thesis-5.2-snet.toml: ok (thesis-5.2-snet, 3 robots)"),
        "{so}"
    );
    // Copies count: one robot spec of 100 000 copies on a grid.
    assert!(
        so.contains("scale-100k.toml: ok (scale-100k, 100000 robots)"),
        "{so}"
    );
    for needle in [
        "bad.toml: time_limit: -1 must be finite and > 0",
        "bad.toml: radio.loss: 2 is not a probability",
        "missing.toml: cannot read",
        "2 of 4 files are invalid",
    ] {
        assert!(se.contains(needle), "{needle}: {se}");
    }
    assert_eq!(
        succeed(snet().arg("validate").arg(&good)).status.code(),
        Some(0)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `snet … | head`: when the reader is gone the command stops quietly, status 0.
#[test]
fn a_closed_stdout_pipe_ends_quietly() {
    // The reader closes its end at once; snet starts 0.2 s later and writes into a pipe no one
    // reads (EPIPE).
    let script = format!(
        "(sleep 0.2; exec '{}' behaviours) 2>err | (exec 0<&-; sleep 1); echo ${{PIPESTATUS[0]}}",
        env!("CARGO_BIN_EXE_snet")
    );
    let dir = scratch("pipe");
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    let out = output(
        Command::new("bash")
            .arg("-c")
            .arg(&script)
            .current_dir(&dir),
    );
    assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), "0");
    let err = std::fs::read_to_string(dir.join("err")).unwrap_or_default();
    assert!(err.is_empty(), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
