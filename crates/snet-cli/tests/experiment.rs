//! `snet campaign FILE`: the README's experiment file end to end — its outputs, the claim's
//! verdict flipping when its comparison is inverted (the runs reused, nothing simulated
//! again), `--jobs 1` = `--jobs 2`, two shards merged = one machine, and named errors for a
//! bad file.

mod common;
#[path = "common/files.rs"]
mod files;

use common::{output, scratch, snet, succeed};
use files::{copy_of, copy_of_example, read, repo, text, verdicts};
use std::path::{Path, PathBuf};

#[test]
fn the_readme_experiment_runs_and_its_verdict_follows_the_comparison() {
    let out = scratch("experiment-out");
    let file = repo().join("experiments/bandwidth-noise.toml");
    succeed(
        snet()
            .arg("campaign")
            .arg(&file)
            .args(["--jobs", "2", "--out"])
            .arg(&out),
    );
    for f in [
        "experiment.json",
        "claims.json",
        "report.md",
        "time-vs-bandwidth.png",
        "time-vs-bandwidth.svg",
        "final-distance-vs-noise.png",
        "snet/runs.csv",
        "snet/summary.csv",
        "snet/design.json",
        "onboard/runs.csv",
    ] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    // 3 bandwidths × 2 variances × 4 replications per mode.
    assert_eq!(text(&out.join("snet/runs.csv")).lines().count(), 1 + 24);
    let report = text(&out.join("report.md"));
    assert!(
        report.contains("## A slow radio slows the S-Net robot"),
        "{report}"
    );
    let first = verdicts(&out);
    assert_eq!(first.len(), 2);
    // Both claims hold in this build (they are the example's point; the S-Net's mean time at
    // 1 200 bit/s is above its time at 76 800 bit/s, a slower radio makes longer waits).
    assert_eq!(first, vec![true, true], "{report}");
    let reason = "look at the waiting part of the time split";
    assert!(
        !report.contains(reason),
        "a reason shown for a claim that holds:\n{report}"
    );

    // Inverted comparisons, into the same folder: the runs are kept, the verdicts flip.
    let dir = scratch("experiment-inverted");
    let inverted = copy_of_example(&dir, |t| {
        t.replace("op = \">\"", "op = \"TMP\"")
            .replace("op = \"<\"", "op = \">\"")
            .replace("op = \"TMP\"", "op = \"<\"")
    });
    let runs_before = read(&out.join("snet/runs.csv"));
    let o = succeed(snet().arg("campaign").arg(&inverted).arg("--out").arg(&out));
    let log = String::from_utf8_lossy(&o.stderr);
    assert!(!log.contains("] run "), "ran again:\n{log}");
    assert_eq!(read(&out.join("snet/runs.csv")), runs_before);
    assert_eq!(verdicts(&out), vec![false, false]);
    let report = text(&out.join("report.md"));
    assert!(report.contains("0 of 2 claims agree"), "{report}");
    assert!(
        report.contains(reason),
        "no reason for the claim that differs:\n{report}"
    );
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `file` at `--jobs 1`, `--jobs 2` and as two shards merged: `files` the same bytes in all.
fn same_on_threads_and_shards(dir: &Path, file: &Path, files: &[&str]) {
    let run = |name: &str, extra: &[&str]| {
        let out = dir.join(name);
        succeed(
            snet()
                .arg("campaign")
                .arg(file)
                .args(extra)
                .arg("--out")
                .arg(&out),
        );
        out
    };
    let one = run("j1", &["--jobs", "1"]);
    let two = run("j2", &["--jobs", "2"]);
    let s1 = run("s1", &["--shard", "1/2"]);
    let s2 = run("s2", &["--shard", "2/2"]);
    assert!(!s1.join("report.md").exists(), "a shard concludes nothing");
    let merged = dir.join("merged");
    succeed(
        snet()
            .arg("merge")
            .arg(&s1)
            .arg(&s2)
            .arg("--out")
            .arg(&merged),
    );
    for f in files {
        let a = read(&one.join(f));
        assert_eq!(a, read(&two.join(f)), "{f}: jobs 1 vs 2");
        assert_eq!(
            a,
            read(&merged.join(f)),
            "{f}: merged shards vs one machine"
        );
    }
}

#[test]
fn campaigns_are_the_same_bytes_on_one_or_two_threads_and_in_merged_shards() {
    let dir = scratch("experiment-shards");
    // A smaller copy: 2 replications, the second factor one value.
    let file = copy_of_example(&dir, |t| {
        t.replace("replications = 4", "replications = 2")
            .replace("values = [0, 10]", "values = [10]")
    });
    same_on_threads_and_shards(
        &dir,
        &file,
        &[
            "claims.json",
            "report.md",
            "time-vs-bandwidth.svg",
            "snet/runs.csv",
            "snet/summary.csv",
            "onboard/runs.csv",
        ],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A thesis part as `snet reproduce` runs it (§5.1, `experiments/thesis-5.1.toml`, at 2
/// replications): one machine, two threads and two merged shards give the same rows, claims,
/// figures and traces (the merge draws the traces from the scenarios `experiment.json` keeps).
#[test]
fn the_thesis_5_1_file_is_the_same_bytes_in_merged_shards() {
    let dir = scratch("experiment-thesis-5.1");
    let file = copy_of("thesis-5.1.toml", &dir, |t| {
        t.replace("replications = 12", "replications = 2")
    });
    same_on_threads_and_shards(
        &dir,
        &file,
        &[
            "claims.json",
            "report.md",
            "time.svg",
            "snet-clean-trace.svg",
            "onboard-noise10-trace.png",
            "snet/runs.csv",
            "onboard/runs.csv",
        ],
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A trace names one run: every factor given a value from its list, a mode of the file, a
/// replication below `replications`, a name no figure has.
#[test]
fn bad_traces_name_the_field() {
    let dir = scratch("experiment-bad-traces");
    let cases: [(&str, &str); 5] = [
        (
            "name = \"t\"\nmode = \"snet\"\nat = { \"radio.bandwidth\" = 1200 }",
            "traces[0].at: give selements.noise_variance a value",
        ),
        (
            "name = \"t\"\nmode = \"ship\"",
            "traces[0].mode: unknown mode \"ship\"",
        ),
        (
            "name = \"t\"\nmode = \"snet\"\nat = { \"radio.bandwidth\" = 1200, \"selements.noise_variance\" = 5 }",
            "traces[0].at: selements.noise_variance = 5 is not one of its values",
        ),
        (
            "name = \"t\"\nmode = \"snet\"\nreplication = 4\nat = { \"radio.bandwidth\" = 1200, \"selements.noise_variance\" = 0 }",
            "traces[0].replication: 4 is not below replications = 4",
        ),
        (
            "name = \"time-vs-bandwidth\"\nmode = \"snet\"\nat = { \"radio.bandwidth\" = 1200, \"selements.noise_variance\" = 0 }",
            "traces[0].name: \"time-vs-bandwidth\" is named twice",
        ),
    ];
    for (k, (trace, want)) in cases.iter().enumerate() {
        let file = copy_of_example(&dir.join(k.to_string()), |t| {
            format!("{t}\n[[traces]]\n{trace}\n")
        });
        let o = output(snet().arg("validate").arg(&file));
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{trace}: {err}");
        assert!(err.contains(want), "{trace}: wanted {want:?} in\n{err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Each bad file names the file, the field and the reason, with exit status 2.
#[test]
fn bad_experiment_files_name_the_field() {
    let dir = scratch("experiment-bad");
    let cases: [(&str, &str, &str); 9] = [
        (
            "name = \"onboard\"",
            "name = \"onboard\"\nset = { \"radio.medium\" = \"loud\" }",
            "modes[1].scenario",
        ),
        (
            "name = \"onboard\"",
            "name = \"onboard\"\nset = { \"robots[9].count\" = 2 }",
            "modes[1].set: robots[9].count: robots has 1 entries",
        ),
        (
            "metric = \"time_s\"",
            "metric = \"speed\"",
            "figures[0].metric: unknown metric \"speed\"",
        ),
        (
            "path = \"radio.bandwidth\"",
            "path = \"radio.bandwith\"",
            "factors[0]",
        ),
        (
            "mode = \"onboard\"",
            "mode = \"on-board\"",
            "claims[1].right.mode: unknown mode \"on-board\"",
        ),
        (
            "\"radio.bandwidth\" = 1200",
            "\"radio.bandwidth\" = 1300",
            "claims[0].left.at: radio.bandwidth = 1300 is not one of its values",
        ),
        (
            "replications = 4",
            "replications = 0",
            "replications: must be at least 1",
        ),
        (
            "x = \"radio.bandwidth\"",
            "x = \"robots[0].count\"",
            "figures[0].x: \"robots[0].count\" is not a factor",
        ),
        ("op = \">\"", "op = \"=>\"", "unknown variant"),
    ];
    for (k, (from, to, want)) in cases.iter().enumerate() {
        let file = copy_of_example(&dir.join(k.to_string()), |t| t.replacen(from, to, 1));
        let o = output(
            snet()
                .arg("campaign")
                .arg(&file)
                .arg("--out")
                .arg(dir.join(format!("out-{k}"))),
        );
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{to}: {err}");
        assert!(err.contains(want), "{to}: wanted {want:?} in\n{err}");
        assert!(
            err.contains("experiment.toml"),
            "{to}: no file named in\n{err}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `snet schema --experiment` accepts every shipped experiment file and rejects a misspelt
/// key, a wrong type and a missing required key.
#[test]
fn the_experiment_schema_accepts_the_shipped_files() {
    let o = succeed(snet().args(["schema", "--experiment"]));
    let schema: serde_json::Value =
        serde_json::from_slice(&o.stdout).unwrap_or_else(|e| panic!("{e}"));
    let validator = jsonschema::validator_for(&schema).unwrap_or_else(|e| panic!("{e}"));
    let as_json = |text: &str| -> serde_json::Value {
        let v: toml::Value = toml::from_str(text).unwrap_or_else(|e| panic!("{e}"));
        serde_json::to_value(v).unwrap_or_else(|e| panic!("{e}"))
    };
    let mut files: Vec<PathBuf> = std::fs::read_dir(repo().join("experiments"))
        .unwrap_or_else(|e| panic!("{e}"))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(!files.is_empty());
    for f in &files {
        let t = text(f);
        let errors: Vec<String> = validator
            .iter_errors(&as_json(&t))
            .map(|e| e.to_string())
            .collect();
        assert!(errors.is_empty(), "{}: {errors:?}", f.display());
    }
    let base = text(&files[0]);
    for bad in [
        base.replacen("replications =", "replication =", 1),
        base.replacen("replications = 4", "replications = \"four\"", 1),
        base.replacen("name = \"Go", "title = \"Go", 1),
    ] {
        assert!(!validator.is_valid(&as_json(&bad)), "{bad}");
    }
}

/// `snet validate` checks experiment files as `snet campaign` does, beside scenario files.
#[test]
fn validate_checks_experiment_files_too() {
    let good = succeed(
        snet()
            .arg("validate")
            .arg(repo().join("experiments/bandwidth-noise.toml"))
            .arg(repo().join("scenarios/thesis-5.1-snet.toml")),
    );
    let out = String::from_utf8_lossy(&good.stdout);
    assert!(out.contains("ok (experiment Go to source"), "{out}");
    assert!(out.contains("2 modes, 48 runs"), "{out}");
    assert!(
        out.contains("thesis-5.1-snet.toml: ok (thesis-5.1-snet, 1 robots)"),
        "{out}"
    );
    let dir = scratch("experiment-validate");
    let bad = copy_of_example(&dir, |t| {
        t.replacen("metric = \"time_s\"", "metric = \"speed\"", 1)
    });
    let o = output(snet().arg("validate").arg(&bad));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("figures[0].metric: unknown metric"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
