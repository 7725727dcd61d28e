//! `snet reproduce` end to end: the same bytes twice, resuming after an interruption, the
//! report's verdicts and the chapter-3, §5.1–§5.3 outputs against their closed forms.

mod common;

use common::{output, scratch, snet, succeed};
use std::path::{Path, PathBuf};

/// The §5.2 rows and summary, the report (14 verdicts without §5.3, the radio section, the
/// range claim) and the §5.1 sweep rows (each robot's time the sum of its parts) of two
/// reproduce folders: the same bytes, the expected shapes.
fn same_outputs(a: &Path, b: &Path) {
    let read = |p: PathBuf| std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    // §5.2 on the campaign engine, a mode per mode and swept field: one row per run, (2
    // modes × 15 sweep points + the 5-robot team's 2 noise levels) × 2 seeds, the same bytes
    // twice.
    let mut rows52 = 0;
    for mode in [
        "snet-count",
        "snet-range",
        "snet-noise",
        "onboard-count",
        "onboard-range",
        "onboard-noise",
        "snet5",
    ] {
        let f = format!("thesis-5.2/{mode}/runs.csv");
        let bytes = read(a.join(&f));
        assert_eq!(bytes, read(b.join(&f)), "{f}");
        rows52 += String::from_utf8_lossy(&bytes).lines().count() - 1;
    }
    assert_eq!(rows52, (2 * 15 + 2) * 2);
    for f in [
        "thesis-5.2/claims.json",
        "thesis-5.2/snet-noise/summary.csv",
    ] {
        assert_eq!(read(a.join(f)), read(b.join(f)), "{f}");
    }
    // The report: every testable claim quoted with a verdict, the same bytes twice.
    let report = read(a.join("report.md"));
    assert_eq!(report, read(b.join("report.md")));
    let report = String::from_utf8_lossy(&report);
    assert_eq!(report.matches("**Verdict: ").count(), 14, "{report}");
    assert!(
        report.contains("## How much of the §5.1 S-Net time is the radio"),
        "{report}"
    );
    // The S-Net behaviours no thesis part runs, each with its limit (issue 22): 4 × 2 seeds,
    // the same bytes twice, and a row with a time / limit in the report for each.
    let limits = read(a.join("limits.csv"));
    assert_eq!(limits, read(b.join("limits.csv")));
    assert_eq!(String::from_utf8_lossy(&limits).lines().count(), 1 + 4 * 2);
    for b in [
        "follow-path-snet-wall",
        "follow-path-snet-road",
        "to-source-snet-gradient",
        "go-to-clique-point",
    ] {
        let line = report
            .lines()
            .find(|l| l.starts_with(&format!("| other | {b} |")))
            .unwrap_or_else(|| panic!("no limit row for {b}: {report}"));
        assert!(!line.ends_with("| — | — |"), "{line}");
    }
    // The shipped experiment files, on the campaign engine (2 seeds cap their replications).
    assert!(report.contains("## Experiment files"), "{report}");
    for f in [
        "experiment-bandwidth-noise-r2/report.md",
        "experiment-bandwidth-noise-r2/claims.json",
        "experiment-bandwidth-noise-r2/snet/runs.csv",
        "experiment-bandwidth-noise-r2/time-vs-bandwidth.svg",
    ] {
        assert_eq!(read(a.join(f)), read(b.join(f)), "{f}");
    }
    // §5.1 sweeps on the campaign engine, a mode per swept field: one row per run, (5 counts
    // + 6 bandwidths + 5 periods) × 2 seeds, the same bytes twice; each robot's time is the
    // sum of its parts (the parts are counted in time steps of 0.01 s: within 1e-6).
    let mut rows = 0;
    for (mode, cells) in [("count", 5), ("bandwidth", 6), ("period", 5)] {
        let f = format!("thesis-5.1-sweeps/{mode}/runs.csv");
        let bytes = read(a.join(&f));
        assert_eq!(bytes, read(b.join(&f)), "{f}");
        let runs = String::from_utf8_lossy(&bytes).into_owned();
        assert_eq!(runs.lines().count(), 1 + cells * 2, "{runs}");
        let head: Vec<&str> = runs.lines().next().unwrap_or_default().split(',').collect();
        let col = |name: &str| {
            head.iter()
                .position(|h| *h == name)
                .unwrap_or_else(|| panic!("no column {name}"))
        };
        for line in runs.lines().skip(1) {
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
            assert!((parts - v[col("time_s")]).abs() <= 1e-6, "{line}");
            rows += 1;
        }
    }
    assert_eq!(rows, 16 * 2);
    for f in [
        "thesis-5.1-sweeps/claims.json",
        "thesis-5.1-sweeps/radio.bandwidth-time-split.svg",
    ] {
        assert_eq!(read(a.join(f)), read(b.join(f)), "{f}");
    }
    assert!(
        report.contains("> range does not affect the results much"),
        "{report}"
    );
}

/// Every part of `snet reproduce` but §5.3 (its own test runs it `--quick`).
const PARTS: &str = "chapter3,5.1,limits,5.1-sweeps,5.2,experiments";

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
    // §5.1 on the campaign engine (`experiments/thesis-5.1.toml`): each mode's rows, the
    // claims and the report, the same bytes twice.
    let s51 = [
        "thesis-5.1/onboard/runs.csv",
        "thesis-5.1/snet/runs.csv",
        "thesis-5.1/snet/summary.csv",
        "thesis-5.1/claims.json",
        "thesis-5.1/report.md",
    ];
    let first: Vec<Vec<u8>> = s51.iter().map(|f| read(a.join(f))).collect();
    for (f, bytes) in s51.iter().zip(&first) {
        assert_eq!(bytes, &read(b.join(f)), "{f}");
    }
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
        "thesis-5.2/snet-trace.svg",
        "thesis-5.2/snet-trace.png",
        "thesis-5.2/selements.noise_variance-time.svg",
        "thesis-5.2/selements.noise_variance-time.png",
    ] {
        let bytes = read(a.join(fig));
        assert!(
            bytes.starts_with(b"\x89PNG") || bytes.starts_with(b"<svg"),
            "{fig}"
        );
        assert_eq!(bytes, read(b.join(fig)), "{fig}");
    }
    for fig in [
        "thesis-5.1/time.svg",
        "thesis-5.1/time.png",
        "thesis-5.1/snet-clean-trace.svg",
        "thesis-5.1/snet-clean-trace.png",
        "thesis-5.1/onboard-noise10-trace.svg",
    ] {
        let bytes = read(a.join(fig));
        assert!(
            bytes.starts_with(b"<svg") || bytes.starts_with(b"\x89PNG"),
            "{fig}"
        );
        assert_eq!(bytes, read(b.join(fig)), "{fig} differs between runs");
    }
    let snet_trace =
        String::from_utf8(read(a.join("thesis-5.1/snet-clean-trace.svg"))).unwrap_or_default();
    assert!(
        snet_trace.contains("<polyline") && snet_trace.matches("<circle").count() >= 200,
        "a path and at least the 200 s-elements"
    );
    // Each mode: 2 noise levels × 2 seeds; noise-free on-board runs succeed (the §5.1 finding).
    let onboard = String::from_utf8(first[0].clone()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(onboard.lines().count(), 1 + 2 * 2, "{onboard}");
    let head: Vec<&str> = onboard
        .lines()
        .next()
        .unwrap_or_default()
        .split(',')
        .collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap_or(usize::MAX);
    let clean: Vec<&str> = onboard
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(col("selements.noise_variance")) == Some("0"))
        .collect();
    assert_eq!(clean.len(), 2, "{onboard}");
    assert!(
        clean
            .iter()
            .all(|l| l.split(',').nth(col("successes")) == Some("1")),
        "{onboard}"
    );

    // Interrupt the S-Net mode: its runs.csv gone, the journal holding the header, one run
    // and half a line; the rerun runs the other three and writes the same bytes.
    let snet_runs = String::from_utf8(first[1].clone()).unwrap_or_else(|e| panic!("{e}"));
    let lines: Vec<&str> = snet_runs.lines().collect();
    let mode = b.join("thesis-5.1/snet");
    for f in ["runs.csv", "summary.csv"] {
        std::fs::remove_file(mode.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
    }
    let cut = format!("{}\n{}\n{}", lines[0], lines[1], &lines[2][..10]);
    std::fs::write(mode.join("runs.journal.csv"), cut).unwrap_or_else(|e| panic!("{e}"));
    let out = output(
        snet()
            .args(["reproduce", "--seeds", "2", "--only", PARTS, "--out"])
            .arg(&b),
    );
    assert!(out.status.success());
    let log = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        log.matches("] run ").count(),
        3,
        "only the missing runs ran: {log}"
    );
    for (f, bytes) in s51.iter().zip(&first) {
        assert_eq!(bytes, &read(b.join(f)), "{f} after the resume");
    }
    same_outputs(&a, &b);
    for fig in [
        "thesis-5.2/snet-trace.svg",
        "thesis-5.2/snet-trace.png",
        "thesis-5.2/selements.noise_variance-time.svg",
        "thesis-5.2/selements.noise_variance-time.png",
    ] {
        let bytes = read(a.join(fig));
        assert!(
            bytes.starts_with(b"\x89PNG") || bytes.starts_with(b"<svg"),
            "{fig}"
        );
        assert_eq!(bytes, read(b.join(fig)), "{fig}");
    }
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
        "thesis-5.3-time-snet-rd.csv",
        "thesis-5.3-snet-rd-trace.png",
        "thesis-5.3-rd-stripes.png",
        "thesis-5.3-rd-stripes.json",
        "report.md",
    ] {
        assert_eq!(read(a.join(f)), read(b.join(f)), "{f}");
    }
    // 3 modes (S-Net on analytic and on RD stripes, on board) × robots {1, 3} × trips {1, 3}
    // × 3 seeds.
    let text = String::from_utf8_lossy(&read(a.join("thesis-5.3.csv"))).to_string();
    assert_eq!(text.lines().count(), 1 + 3 * 2 * 2 * 3, "{text}");
    let tables = String::from_utf8_lossy(&read(a.join("thesis-5.3-tables.md"))).to_string();
    assert_eq!(tables.matches("### ").count(), 6, "{tables}");
    // Both stripe methods on every seed: 3 layouts × 2.
    let stripes = String::from_utf8_lossy(&read(a.join("thesis-5.3-rd-stripes.json"))).to_string();
    assert_eq!(stripes.matches("\"seed\"").count(), 6, "{stripes}");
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
