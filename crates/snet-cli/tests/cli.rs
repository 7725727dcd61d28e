//! The `snet` binary end to end: reproducible bytes, resuming an interrupted sweep, and named
//! errors for bad input.

use std::path::{Path, PathBuf};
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

/// The §5.2 rows and summary, the report (8 verdicts without §5.3, the radio section, the
/// range claim) and the §5.1 sweep rows (each robot's time the sum of its parts) of two
/// reproduce folders: the same bytes, the expected shapes.
fn same_outputs(a: &Path, b: &Path) {
    let read = |p: PathBuf| std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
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
    // The report: every testable claim quoted with a verdict, the same bytes twice.
    let report = read(a.join("report.md"));
    assert_eq!(report, read(b.join("report.md")));
    let report = String::from_utf8_lossy(&report);
    assert_eq!(report.matches("**Verdict: ").count(), 8, "{report}");
    assert!(
        report.contains("## How much of the §5.1 S-Net time is the radio"),
        "{report}"
    );
    // §5.1 sweeps: one row per run, (5 counts + 6 bandwidths + 5 periods) × 2 seeds; each
    // robot's time is the sum of its parts (within the 4-decimal rounding of the rows).
    let sweeps = read(a.join("thesis-5.1-sweeps.csv"));
    assert_eq!(sweeps, read(b.join("thesis-5.1-sweeps.csv")));
    let sweeps = String::from_utf8_lossy(&sweeps);
    assert_eq!(sweeps.lines().count(), 1 + 16 * 2, "{sweeps}");
    let head: Vec<&str> = sweeps
        .lines()
        .next()
        .unwrap_or_default()
        .split(',')
        .collect();
    let col = |name: &str| {
        head.iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    for line in sweeps.lines().skip(1) {
        let v: Vec<f64> = line
            .split(',')
            .map(|x| x.parse().unwrap_or(f64::NAN))
            .collect();
        let parts: f64 = [
            "moving_s",
            "turning_s",
            "waiting_s",
            "exploring_s",
            "idle_s",
        ]
        .iter()
        .map(|c| v[col(c)])
        .sum();
        assert!((parts - v[col("time_s")]).abs() <= 0.011, "{line}");
    }
    assert!(
        report.contains("> range does not affect the results much"),
        "{report}"
    );
}

/// Every part of `snet reproduce` but §5.3 (its own test runs it `--quick`).
const PARTS: &str = "chapter3,5.1,5.1-sweeps,5.2";

#[test]
fn reproduce_is_byte_identical_and_resumes_after_an_interruption() {
    let (a, b) = (scratch("a"), scratch("b"));
    for dir in [&a, &b] {
        let st = snet()
            .args(["reproduce", "--seeds", "2", "--only", PARTS, "--out"])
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
    same_outputs(&a, &b);
    // Chapter 3: both figures the same bytes twice; the numbers against their closed forms.
    for fig in [
        "chapter3-patterns.png",
        "chapter3-patterns.svg",
        "chapter3-paths.png",
        "chapter3-paths.svg",
        "chapter3-summary.json",
    ] {
        assert_eq!(read(a.join(fig)), read(b.join(fig)), "{fig}");
    }
    let ch3: serde_json::Value = serde_json::from_slice(&read(a.join("chapter3-summary.json")))
        .unwrap_or_else(|e| panic!("{e}"));
    let ones = |k: usize| ch3["patterns"][k]["ones"].as_f64().unwrap_or(f64::NAN);
    // 4 × 4 boxes of 50 × 50 cells: exactly half set. 5 m stripes at 45° across a 50 m
    // square: whole stripe pairs are half set; what is left over lies in the two corners
    // beyond the last whole pair, each within a triangle of area w² = 25 m², so the share is
    // 0.5 within 2 · 25 / 2500 = 0.02.
    assert_eq!(ones(0), 0.5, "{ch3}");
    assert!((ones(1) - 0.5).abs() < 0.02, "{ch3}");
    // The grown patterns: u spread far beyond the 1 % start (0.377), both bits present.
    for g in 0..2 {
        let spread = ch3["growth"][g]["u_spread"].as_f64().unwrap_or(0.0);
        assert!(spread > 10.0 * 0.377, "{ch3}");
    }
    for k in [2, 5] {
        assert!(ones(k) > 0.1 && ones(k) < 0.9, "{ch3}");
    }
    // Paths: never shorter than the straight line (both go round something).
    for p in 0..2 {
        let (len, straight) = (
            ch3["paths"][p]["length_m"].as_f64().unwrap_or(0.0),
            ch3["paths"][p]["straight_m"]
                .as_f64()
                .unwrap_or(f64::INFINITY),
        );
        assert!(len >= straight, "{ch3}");
    }
    for fig in [
        "thesis-5.2-snet-trace.svg",
        "thesis-5.2-snet-trace.png",
        "thesis-5.2-selements.noise_variance-time.svg",
        "thesis-5.2-selements.noise_variance-time.png",
    ] {
        let bytes = read(a.join(fig));
        assert!(
            bytes.starts_with(b"\x89PNG") || bytes.starts_with(b"<svg"),
            "{fig}"
        );
        assert_eq!(bytes, read(b.join(fig)), "{fig}");
    }
    for fig in [
        "thesis-5.1-time.svg",
        "thesis-5.1-time.png",
        "thesis-5.1-snet-clean-trace.svg",
        "thesis-5.1-snet-clean-trace.png",
        "thesis-5.1-onboard-noise10-trace.svg",
    ] {
        let bytes = read(a.join(fig));
        assert!(
            bytes.starts_with(b"<svg") || bytes.starts_with(b"\x89PNG"),
            "{fig}"
        );
        assert_eq!(bytes, read(b.join(fig)), "{fig} differs between runs");
    }
    let snet_trace =
        String::from_utf8(read(a.join("thesis-5.1-snet-clean-trace.svg"))).unwrap_or_default();
    assert!(
        snet_trace.contains("<polyline") && snet_trace.matches("<circle").count() >= 200,
        "a path and at least the 200 s-elements"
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
    let out = output(
        snet()
            .args(["reproduce", "--seeds", "2", "--only", PARTS, "--out"])
            .arg(&b),
    );
    assert!(out.status.success());
    let log = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        log.matches("] 5.1-").count(),
        5,
        "only the missing runs ran: {log}"
    );
    assert_eq!(csv, read(b.join("thesis-5.1.csv")));
    assert_eq!(json, read(b.join("thesis-5.1-summary.json")));
    same_outputs(&a, &b);
    for fig in [
        "thesis-5.2-snet-trace.svg",
        "thesis-5.2-snet-trace.png",
        "thesis-5.2-selements.noise_variance-time.svg",
        "thesis-5.2-selements.noise_variance-time.png",
    ] {
        let bytes = read(a.join(fig));
        assert!(
            bytes.starts_with(b"\x89PNG") || bytes.starts_with(b"<svg"),
            "{fig}"
        );
        assert_eq!(bytes, read(b.join(fig)), "{fig}");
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

fn sweep_cmd(scenario: &PathBuf, out: &PathBuf, extra: &[&str]) -> Command {
    let mut c = snet();
    c.arg("sweep").arg(scenario).args([
        "--vary",
        "robots[0].max_speed=0.5,1",
        "--vary",
        "selements.noise_variance=0:10:10",
        "--seeds",
        "3",
    ]);
    c.args(extra).arg("--out").arg(out);
    c
}

/// A factorial sweep over two paths: the same bytes with 1 and 2 threads, two shards merged
/// give the single run's bytes, a cut journal resumes to the same bytes, bad factors are named.
#[test]
fn sweeps_are_factorial_parallel_shardable_and_resumable() {
    let scenario =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/thesis-5.1-onboard.toml");
    let dirs: Vec<PathBuf> = ["j1", "j2", "s1", "s2", "merged", "cut"]
        .iter()
        .map(|n| scratch(&format!("sweep-{n}")))
        .collect();
    succeed(&mut sweep_cmd(&scenario, &dirs[0], &["--jobs", "1"]));
    succeed(&mut sweep_cmd(&scenario, &dirs[1], &["--jobs", "2"]));
    let read = |p: PathBuf| std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    for f in ["runs.csv", "summary.csv", "design.json"] {
        assert_eq!(
            read(dirs[0].join(f)),
            read(dirs[1].join(f)),
            "{f}: jobs 1 vs 2"
        );
    }
    let runs = String::from_utf8(read(dirs[0].join("runs.csv"))).unwrap_or_default();
    let lines: Vec<&str> = runs.lines().collect();
    assert_eq!(lines.len(), 1 + 2 * 2 * 3, "{runs}");
    assert!(
        lines[0].starts_with(
            "run,cell,replication,seed,robots[0].max_speed,selements.noise_variance,robots,done,"
        ),
        "{}",
        lines[0]
    );
    // Cell 1 = (0.5, 10): run 3 is its first replication, with replication 0's seed.
    let cols = |l: &str| l.split(',').map(str::to_string).collect::<Vec<_>>();
    let (r0, r3) = (cols(lines[1]), cols(lines[4]));
    assert_eq!(
        (r3[0].as_str(), r3[1].as_str(), r3[2].as_str()),
        ("3", "1", "0")
    );
    assert_eq!(r0[3], r3[3], "common random numbers");
    assert_eq!((r3[4].as_str(), r3[5].as_str()), ("0.5", "10"));
    let summary = String::from_utf8(read(dirs[0].join("summary.csv"))).unwrap_or_default();
    assert_eq!(summary.lines().count(), 1 + 4, "{summary}");
    assert!(
        summary
            .lines()
            .next()
            .is_some_and(|h| h.contains(",n,robots_mean,"))
    );
    // Shards 1/2 and 2/2, merged.
    succeed(&mut sweep_cmd(&scenario, &dirs[2], &["--shard", "1/2"]));
    succeed(&mut sweep_cmd(
        &scenario,
        &dirs[3],
        &["--shard", "2/2", "--jobs", "2"],
    ));
    succeed(
        snet()
            .arg("merge")
            .arg(&dirs[2])
            .arg(&dirs[3])
            .arg("--out")
            .arg(&dirs[4]),
    );
    for f in ["runs.csv", "summary.csv", "design.json"] {
        assert_eq!(
            read(dirs[0].join(f)),
            read(dirs[4].join(f)),
            "{f}: merged shards"
        );
    }
    // One shard alone is not the whole design; another design is refused.
    let out = output(snet().arg("merge").arg(&dirs[2]).arg("--out").arg(&dirs[4]));
    assert!(String::from_utf8_lossy(&out.stderr).contains("runs are in no shard"));
    let other = scratch("sweep-other");
    succeed(
        snet()
            .arg("sweep")
            .arg(&scenario)
            .args(["--vary", "radio.range=1,2", "--seeds", "1", "--out"])
            .arg(&other),
    );
    let out = output(
        snet()
            .arg("merge")
            .arg(&dirs[2])
            .arg(&other)
            .arg("--out")
            .arg(&dirs[4]),
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("another design"));
    // Interrupted: a journal with the header, five runs and half a line; the rerun ends with
    // the same bytes and runs only the seven missing runs.
    std::fs::create_dir_all(&dirs[5]).unwrap_or_else(|e| panic!("{e}"));
    std::fs::copy(dirs[0].join("design.json"), dirs[5].join("design.json"))
        .unwrap_or_else(|e| panic!("{e}"));
    let cut = format!("{}\n{}", lines[..6].join("\n"), &lines[6][..12]);
    std::fs::write(dirs[5].join("runs.journal.csv"), cut).unwrap_or_else(|e| panic!("{e}"));
    let out = succeed(&mut sweep_cmd(&scenario, &dirs[5], &["--jobs", "2"]));
    let log = String::from_utf8_lossy(&out.stderr);
    assert_eq!(log.matches("] run ").count(), 7, "{log}");
    assert_eq!(
        read(dirs[0].join("runs.csv")),
        read(dirs[5].join("runs.csv"))
    );
    assert!(!dirs[5].join("runs.journal.csv").exists());
    // Bad factors: named before any run.
    for (vary, message) in [
        ("radio.bandwith=1", "radio.bandwith: no field \"bandwith\""),
        (
            "radio.loss=0.5,2",
            "radio.loss: 2 makes the scenario invalid: radio.loss",
        ),
        ("selements.count=1.5", "not a whole number"),
        ("radio.loss=x", "\"x\" is not a number"),
        ("robots[3].max_speed=1", "index 3 is out of range"),
    ] {
        let dir = scratch("sweep-bad");
        let out = output(
            snet()
                .arg("sweep")
                .arg(&scenario)
                .args(["--vary", vary, "--out"])
                .arg(&dir),
        );
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(message), "{vary}: {err}");
        assert!(!dir.join("runs.csv").exists());
    }
    for d in dirs.iter().chain([&other]) {
        let _ = std::fs::remove_dir_all(d);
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

/// A sweep killed with SIGKILL at five moments and resumed each time ends with the bytes of an
/// uninterrupted sweep: no row lost, none duplicated, no half row kept.
#[test]
fn a_sweep_killed_and_resumed_ends_with_the_same_bytes() {
    let scenario =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/thesis-5.1-snet.toml");
    let (whole, killed) = (scratch("kill-whole"), scratch("kill-killed"));
    let args = |out: &PathBuf| {
        let mut c = snet();
        c.arg("sweep")
            .arg(&scenario)
            .args([
                "--vary",
                "selements.count=100:300:100",
                "--seeds",
                "100",
                "--jobs",
                "2",
                "--out",
            ])
            .arg(out);
        c
    };
    succeed(&mut args(&whole));
    // Kill each attempt once its journal has grown by this many rows (polling it), resuming
    // each time from what is on disk: kills land mid-sweep at varying points.
    let rows = |p: &PathBuf| {
        std::fs::read(p.join("runs.journal.csv"))
            .map_or(0, |b| b.iter().filter(|&&c| c == b'\n').count())
    };
    let mut interrupted = 0;
    for grow in [15usize, 40, 25, 60, 10] {
        let before = rows(&killed);
        let mut child = args(&killed)
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap_or_else(|e| panic!("{e}"));
        let start = std::time::Instant::now();
        while rows(&killed) < before + grow
            && child.try_wait().ok().flatten().is_none()
            && start.elapsed() < std::time::Duration::from_secs(60)
        {
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        let _ = child.kill();
        let _ = child.wait();
        // Killed mid-sweep: the journal is there and runs.csv not yet.
        if killed.join("runs.journal.csv").exists() && !killed.join("runs.csv").exists() {
            interrupted += 1;
        }
    }
    assert!(
        interrupted >= 4,
        "only {interrupted} kills hit a running sweep"
    );
    succeed(&mut args(&killed));
    let read = |p: PathBuf| std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    for f in ["runs.csv", "summary.csv", "design.json"] {
        assert_eq!(read(whole.join(f)), read(killed.join(f)), "{f}");
    }
    for d in [&whole, &killed] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// The Slurm job-array script, run as two separate processes (the array's tasks), then
/// merged: the bytes of one machine's sweep.
#[test]
fn the_slurm_script_runs_shards_that_merge() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scenario = root.join("scenarios/thesis-5.1-onboard.toml");
    let (single, array, merged) = (
        scratch("slurm-single"),
        scratch("slurm-array"),
        scratch("slurm-merged"),
    );
    let vary = ["--vary", "robots[0].max_speed=0.5:1.5:0.5", "--seeds", "2"];
    succeed(
        snet()
            .arg("sweep")
            .arg(&scenario)
            .args(vary)
            .arg("--out")
            .arg(&single),
    );
    for k in ["1", "2"] {
        succeed(
            Command::new("bash")
                .arg(root.join("scripts/slurm-sweep.sh"))
                .arg(&scenario)
                .arg(&array)
                .args(vary)
                .env("SNET", env!("CARGO_BIN_EXE_snet"))
                .env("SLURM_ARRAY_TASK_ID", k)
                .env("SLURM_ARRAY_TASK_COUNT", "2"),
        );
    }
    succeed(
        snet()
            .arg("merge")
            .arg(array.join("shard-1"))
            .arg(array.join("shard-2"))
            .arg("--out")
            .arg(&merged),
    );
    let read = |p: PathBuf| std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    for f in ["runs.csv", "summary.csv", "design.json"] {
        assert_eq!(read(single.join(f)), read(merged.join(f)), "{f}");
    }
    for d in [&single, &array, &merged] {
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
    let out = output(
        snet()
            .arg("validate")
            .arg(&good)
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
    for needle in [
        "bad.toml: time_limit: -1 must be finite and > 0",
        "bad.toml: radio.loss: 2 is not a probability",
        "missing.toml: cannot read",
        "2 of 3 files are invalid",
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

/// The README's GNU parallel line (four shards as separate processes, then `snet merge`) gives
/// the bytes of one machine's sweep. `.ci/run` installs GNU parallel; without it (and outside
/// CI) the test says so and stops, in CI it fails.
#[test]
fn the_gnu_parallel_line_of_the_readme_runs_shards_that_merge() {
    if Command::new("parallel").arg("--version").output().is_err() {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must install GNU parallel"
        );
        eprintln!("GNU parallel is not installed: not run");
        return;
    }
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap_or_default();
    assert!(
        readme.contains("--seeds 10 --shard {}/4 --out shard-{} ::: 1 2 3 4"),
        "the README's parallel line changed"
    );
    let dir = scratch("parallel");
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    let snet = env!("CARGO_BIN_EXE_snet");
    let scenario = root.join("scenarios/thesis-5.1-onboard.toml");
    let script = format!(
        "parallel '{snet}' sweep '{}' --vary robots[0].max_speed=0.5:2:0.5 --seeds 10 --shard {{}}/4 --out shard-{{}} ::: 1 2 3 4 \
         && '{snet}' merge shard-1 shard-2 shard-3 shard-4 --out sweep \
         && '{snet}' sweep '{}' --vary robots[0].max_speed=0.5:2:0.5 --seeds 10 --out single",
        scenario.display(),
        scenario.display()
    );
    succeed(
        Command::new("bash")
            .arg("-c")
            .arg(&script)
            .current_dir(&dir),
    );
    let read = |p: PathBuf| std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    for f in ["runs.csv", "summary.csv", "design.json"] {
        assert_eq!(
            read(dir.join("sweep").join(f)),
            read(dir.join("single").join(f)),
            "{f}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `snet reproduce --quick --only 5.3`: the §5.3 rows, the four tables, the traces and the
/// cost curves, the same bytes twice; a run cut short is completed, not repeated; an unknown
/// part is a usage error.
#[test]
fn reproduce_5_3_quick_is_byte_identical_and_resumes() {
    let (a, b) = (scratch("53a"), scratch("53b"));
    for dir in [&a, &b] {
        succeed(
            snet()
                .args(["reproduce", "--quick", "--only", "5.3", "--out"])
                .arg(dir),
        );
    }
    let read = |p: PathBuf| std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    for f in [
        "thesis-5.3.csv",
        "thesis-5.3-summary.json",
        "thesis-5.3-tables.md",
        "thesis-5.3-time-snet.csv",
        "thesis-5.3-distance-onboard.csv",
        "thesis-5.3-snet-trace.png",
        "thesis-5.3-onboard-noise-trace.svg",
        "thesis-5.3-cost-linear.png",
        "report.md",
    ] {
        assert_eq!(read(a.join(f)), read(b.join(f)), "{f}");
    }
    // 2 modes × robots {1, 3} × trips {1, 3} × 3 seeds.
    let text = String::from_utf8_lossy(&read(a.join("thesis-5.3.csv"))).to_string();
    assert_eq!(text.lines().count(), 1 + 2 * 2 * 2 * 3, "{text}");
    let tables = String::from_utf8_lossy(&read(a.join("thesis-5.3-tables.md"))).to_string();
    assert_eq!(tables.matches("### ").count(), 4, "{tables}");
    let report = String::from_utf8_lossy(&read(a.join("report.md"))).to_string();
    assert_eq!(report.matches("**Verdict: ").count(), 4, "{report}");
    // Cut the last row in half: only that run is done again, the bytes come back.
    let cut = &text[..text.len() - 10];
    std::fs::write(b.join("thesis-5.3.csv"), cut).unwrap_or_else(|e| panic!("{e}"));
    succeed(
        snet()
            .args(["reproduce", "--quick", "--only", "5.3", "--out"])
            .arg(&b),
    );
    assert_eq!(text.as_bytes(), read(b.join("thesis-5.3.csv")).as_slice());
    let out = output(snet().args(["reproduce", "--only", "5.4", "--out"]).arg(&b));
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--only: unknown part \"5.4\""));
}
