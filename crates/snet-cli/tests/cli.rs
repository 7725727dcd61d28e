//! The `snet` binary end to end: reproducible bytes, resuming an interrupted sweep, and named
//! errors for bad input.

use std::path::PathBuf;
use std::process::Command;

fn snet() -> Command {
    Command::new(env!("CARGO_BIN_EXE_snet"))
}

/// Runs the prepared command and returns its output.
fn output(cmd: &mut Command) -> std::process::Output {
    cmd.output().unwrap_or_else(|e| panic!("{e}"))
}

/// Runs the prepared command and asserts it succeeded.
fn succeed(cmd: &mut Command) -> std::process::Output {
    let out = output(cmd);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("snet-cli-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn reproduce_is_byte_identical_and_resumes_after_an_interruption() {
    let (a, b) = (scratch("a"), scratch("b"));
    for dir in [&a, &b] {
        let st = snet()
            .args(["reproduce", "--seeds", "2", "--out"])
            .arg(dir)
            .status()
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(st.success());
    }
    let read = |p: PathBuf| std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let csv = read(a.join("thesis-5.1.csv"));
    let json = read(a.join("thesis-5.1-summary.json"));
    assert_eq!(csv, read(b.join("thesis-5.1.csv")));
    assert_eq!(json, read(b.join("thesis-5.1-summary.json")));
    // §5.2: one row per run, 2 modes × 15 sweep points × 2 seeds, the same bytes twice.
    let csv52 = read(a.join("thesis-5.2.csv"));
    assert_eq!(csv52, read(b.join("thesis-5.2.csv")));
    assert_eq!(
        String::from_utf8_lossy(&csv52).lines().count(),
        1 + 2 * 15 * 2
    );
    assert_eq!(
        read(a.join("thesis-5.2-summary.json")),
        read(b.join("thesis-5.2-summary.json"))
    );
    for fig in [
        "thesis-5.2-snet-trace.svg",
        "thesis-5.2-onboard-selements.noise_variance-time.svg",
    ] {
        assert_eq!(read(a.join(fig)), read(b.join(fig)), "{fig}");
    }
    for fig in [
        "thesis-5.1-time.svg",
        "thesis-5.1-snet-clean-trace.svg",
        "thesis-5.1-onboard-noise10-trace.svg",
    ] {
        let svg = read(a.join(fig));
        assert!(
            svg.starts_with(b"<svg ") && svg.ends_with(b"</svg>\n"),
            "{fig}"
        );
        assert_eq!(svg, read(b.join(fig)), "{fig} differs between runs");
    }
    let snet_trace =
        String::from_utf8(read(a.join("thesis-5.1-snet-clean-trace.svg"))).unwrap_or_default();
    assert!(
        snet_trace.contains("<polyline") && snet_trace.matches("fill=\"#777\"").count() == 200,
        "path and 200 s-elements"
    );
    let text = String::from_utf8(csv.clone()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(text.lines().count(), 1 + 4 * 2, "{text}");
    // Noise-free on-board runs succeed (the §5.1 finding).
    assert!(
        text.lines()
            .filter(|l| l.starts_with("5.1-onboard-clean,"))
            .all(|l| l.split(',').nth(3) == Some("1"))
    );

    // Interrupt: keep the header, three runs and half a line; the rerun completes the rest.
    let lines: Vec<&str> = text.lines().collect();
    let cut = format!(
        "{}\n{}\n{}\n{}\n{}",
        lines[0],
        lines[1],
        lines[2],
        lines[3],
        &lines[4][..10]
    );
    std::fs::write(b.join("thesis-5.1.csv"), cut).unwrap_or_else(|e| panic!("{e}"));
    let out = output(snet().args(["reproduce", "--seeds", "2", "--out"]).arg(&b));
    assert!(out.status.success());
    let log = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        log.matches("] 5.1-").count(),
        5,
        "only the missing runs ran: {log}"
    );
    assert_eq!(csv, read(b.join("thesis-5.1.csv")));
    assert_eq!(json, read(b.join("thesis-5.1-summary.json")));
    // §5.2: one row per run, 2 modes × 15 sweep points × 2 seeds, the same bytes twice.
    let csv52 = read(a.join("thesis-5.2.csv"));
    assert_eq!(csv52, read(b.join("thesis-5.2.csv")));
    assert_eq!(
        String::from_utf8_lossy(&csv52).lines().count(),
        1 + 2 * 15 * 2
    );
    assert_eq!(
        read(a.join("thesis-5.2-summary.json")),
        read(b.join("thesis-5.2-summary.json"))
    );
    for fig in [
        "thesis-5.2-snet-trace.svg",
        "thesis-5.2-onboard-selements.noise_variance-time.svg",
    ] {
        assert_eq!(read(a.join(fig)), read(b.join(fig)), "{fig}");
    }
}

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
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.toml: time_limit:"), "{err}");
    let missing = output(snet().args(["run", "/nonexistent/s.toml"]));
    assert_eq!(missing.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("/nonexistent/s.toml: cannot read"));
    let seeds = output(snet().args(["run", "x.toml", "--seeds", "3..1"]));
    assert!(String::from_utf8_lossy(&seeds.stderr).contains("--seeds: empty range 3..1"));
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

#[test]
fn sweep_writes_rows_summary_and_figures_and_names_bad_parameters() {
    let (a, b) = (scratch("sweep-a"), scratch("sweep-b"));
    let scenario =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/thesis-5.1-snet.toml");
    for dir in [&a, &b] {
        succeed(
            snet()
                .arg("sweep")
                .arg(&scenario)
                .args([
                    "--param",
                    "selements.count",
                    "--values",
                    "100,300",
                    "--seeds",
                    "2",
                    "--out",
                ])
                .arg(dir),
        );
    }
    let stem = "thesis-5.1-snet-sweep-selements.count";
    for suffix in [
        ".csv",
        "-summary.json",
        "-time.svg",
        "-distance.svg",
        "-final-distance.svg",
    ] {
        let read = |d: &PathBuf| {
            std::fs::read(d.join(format!("{stem}{suffix}")))
                .unwrap_or_else(|e| panic!("{suffix}: {e}"))
        };
        assert_eq!(read(&a), read(&b), "{suffix} differs between runs");
    }
    let csv =
        std::fs::read_to_string(a.join(format!("{stem}.csv"))).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(csv.lines().count(), 1 + 2 * 2, "{csv}");
    assert!(csv.contains("\nselements.count=300,2,0,"), "{csv}");
    for (param, values, message) in [
        ("foo", "1", "unknown parameter \"foo\""),
        ("radio.loss", "0.5,2", "radio.loss: 2 is not a probability"),
        ("selements.count", "1.5", "1.5 is no s-element count"),
        ("radio.loss", "x", "--values: \"x\" is not a number"),
    ] {
        let out = output(
            snet()
                .arg("sweep")
                .arg(&scenario)
                .args(["--param", param, "--values", values, "--out"])
                .arg(&a),
        );
        assert_eq!(out.status.code(), Some(1));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(message), "{param} {values}: {err}");
    }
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
    assert!(text.contains("| `gather_radius` | m | 0.75 |"), "{text}");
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
        err.contains("missing.toml: robots[0].behaviour: unknown behaviour \"flock\" (known: follow-path-snet, go-to-clique-point,"),
        "{err}"
    );
    assert!(!dir.join("missing.csv").exists(), "a run started");
}
