//! Campaigns end to end: factorial sweeps in parallel and in shards, merging, SIGKILL and
//! resume, the Slurm script and the README's GNU parallel line.

mod common;

use common::{output, scratch, snet, succeed};
use std::path::PathBuf;
use std::process::Command;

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

/// `--format`: `both` writes Parquet twins of `runs.csv` and `summary.csv` (the same bytes of
/// CSV as `csv`); Parquet-only shards merge into the Parquet of one machine (and a merge of
/// them to CSV gives its CSV); a Parquet-only sweep run again is complete and unchanged.
#[test]
fn parquet_results_are_written_merged_and_resumed() {
    let scenario =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/thesis-5.1-onboard.toml");
    let names = ["pq-csv", "pq-both", "pq-s1", "pq-s2", "pq-merged"];
    let d: Vec<PathBuf> = names.iter().map(|n| scratch(n)).collect();
    let read = |p: PathBuf| std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    succeed(&mut sweep_cmd(&scenario, &d[0], &[]));
    succeed(&mut sweep_cmd(&scenario, &d[1], &["--format", "both"]));
    for f in ["runs.csv", "summary.csv", "design.json"] {
        assert_eq!(read(d[0].join(f)), read(d[1].join(f)), "{f}");
    }
    for f in ["runs.parquet", "summary.parquet"] {
        let b = read(d[1].join(f));
        assert!(b.starts_with(b"PAR1") && b.ends_with(b"PAR1"), "{f}");
        assert!(!d[0].join(f).exists(), "{f} written without --format");
    }
    for (k, dir) in [(1, &d[2]), (2, &d[3])] {
        succeed(&mut sweep_cmd(
            &scenario,
            dir,
            &["--format", "parquet", "--shard", &format!("{k}/2")],
        ));
        assert!(!dir.join("runs.csv").exists());
    }
    succeed(
        snet()
            .arg("merge")
            .arg(&d[2])
            .arg(&d[3])
            .arg("--out")
            .arg(&d[4]),
    );
    for f in ["runs.parquet", "summary.parquet", "design.json"] {
        assert_eq!(
            read(d[1].join(f)),
            read(d[4].join(f)),
            "{f}: merged Parquet shards"
        );
    }
    assert!(!d[4].join("runs.csv").exists());
    // Run again on the Parquet-only folder: its runs are read back, nothing changes.
    let before = read(d[4].join("runs.parquet"));
    let out = output(
        sweep_cmd(&scenario, &d[4], &["--format", "both"])
            .arg("--jobs")
            .arg("1"),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(before, read(d[4].join("runs.parquet")));
    assert_eq!(read(d[0].join("runs.csv")), read(d[4].join("runs.csv")));
    for dir in &d {
        let _ = std::fs::remove_dir_all(dir);
    }
}
