//! Experiment files beyond one factorial: modes with factors of their own (one factor at a
//! time), figures of several metrics, `--quick` values, claims decided at each value of a
//! factor, over bounds or with a shifted side, and tables of a metric per two factors.

mod common;
#[path = "common/files.rs"]
mod files;

use common::{output, scratch, snet, succeed};
use files::{copy_of_example, read, repo, text, verdicts};

/// A one-factor-at-a-time file written from scratch: each mode its own factor. Its names are
/// checked per mode (a selection's factor, a figure's x, a metric figure of one mode, a
/// factor varied twice), and `snet campaign` runs each mode over its own factor only.
#[test]
fn modes_with_their_own_factors_are_checked_and_run_alone() {
    let dir = scratch("experiment-own-factors");
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    let scenario = repo().join("scenarios/thesis-5.1-onboard.toml");
    let good = format!(
        r#"name = "one factor at a time"
replications = 2

[[modes]]
name = "range"
scenario = "{s}"
factors = [{{ path = "selements.broadcast_range", values = [1.5, 2.0] }}]

[[modes]]
name = "noise"
scenario = "{s}"
factors = [{{ path = "selements.noise_variance", values = [0, 10, 20], quick = [0, 20] }}]

[[figures]]
name = "split"
metrics = ["time_s", "moving_s", "turning_s"]
modes = ["noise"]
x = "selements.noise_variance"

[[claims]]
name = "noise slows the on-board robot"
statement = "At noise variance 20 the on-board robot needs more time than without noise"
metric = "time_s"
left = {{ mode = "noise", at = {{ "selements.noise_variance" = 20 }} }}
op = ">"
right = {{ mode = "noise", at = {{ "selements.noise_variance" = 0 }} }}

[[claims]]
name = "each: never faster than without noise"
statement = "at every noise level at least the noise-free time"
metric = "time_s"
left = {{ mode = "noise" }}
each = "selements.noise_variance"
op = ">="
right = {{ mode = "noise", at = {{ "selements.noise_variance" = 0 }} }}

[[claims]]
name = "each: never slower than without noise"
statement = "at every noise level at most the noise-free time (fails where noise slows it)"
metric = "time_s"
left = {{ mode = "noise" }}
each = "selements.noise_variance"
op = "<="
right = {{ mode = "noise", at = {{ "selements.noise_variance" = 0 }} }}

[[claims]]
name = "bounds pool the noisy runs"
statement = "at noise variance 10 or more, more time than without noise"
metric = "time_s"
left = {{ mode = "noise", at = {{ "selements.noise_variance" = {{ min = 10 }} }} }}
op = ">"
right = {{ mode = "noise", at = {{ "selements.noise_variance" = 0 }} }}

[[claims]]
name = "plus raises the right side"
statement = "the noise-free time is at least itself plus half a second (false)"
metric = "time_s"
left = {{ mode = "noise", at = {{ "selements.noise_variance" = 0 }} }}
op = ">="
right = {{ mode = "noise", at = {{ "selements.noise_variance" = 0 }} }}
plus = 0.5

[[claims]]
name = "plus lowers the right side"
statement = "the noise-free time is at least itself minus half a second"
metric = "time_s"
left = {{ mode = "noise", at = {{ "selements.noise_variance" = 0 }} }}
op = ">="
right = {{ mode = "noise", at = {{ "selements.noise_variance" = 0 }} }}
plus = -0.5
"#,
        s = scenario.display()
    );
    let cases: [(&str, &str, &str); 7] = [
        (
            "left = { mode = \"noise\" }\neach",
            "left = { mode = \"noise\", at = { \"selements.noise_variance\" = 0 } }\neach",
            "claims[1].each: selements.noise_variance is fixed by left.at",
        ),
        (
            "= { min = 10 }",
            "= { max = -1 }",
            "claims[3].left.at: selements.noise_variance ≤ -1 takes none of its values",
        ),
        (
            "= { min = 10 }",
            "= { }",
            "claims[3].left.at: selements.noise_variance: give min or max",
        ),
        (
            "left = { mode = \"noise\"",
            "left = { mode = \"range\"",
            "claims[0].left.at: \"selements.noise_variance\" is not a factor of mode \"range\"",
        ),
        (
            "modes = [\"noise\"]",
            "modes = [\"noise\", \"range\"]",
            "figures[0].metrics: a line per metric is of one mode",
        ),
        (
            "metrics = [\"time_s\", \"moving_s\", \"turning_s\"]\nmodes = [\"noise\"]",
            "metric = \"time_s\"",
            "figures[0].x: \"selements.noise_variance\" is not a factor of mode \"range\"",
        ),
        (
            "path = \"selements.broadcast_range\", values = [1.5, 2.0] }",
            "path = \"selements.broadcast_range\", values = [1.5] }, { path = \"selements.broadcast_range\", values = [2.0] }",
            "modes[0].factors[1].path: is varied twice",
        ),
    ];
    for (k, (from, to, want)) in cases.iter().enumerate() {
        assert!(good.contains(from), "{from}");
        let file = dir.join(format!("bad-{k}.toml"));
        std::fs::write(&file, good.replacen(from, to, 1)).unwrap_or_else(|e| panic!("{e}"));
        let o = output(snet().arg("validate").arg(&file));
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{to}: {err}");
        assert!(err.contains(want), "{to}: wanted {want:?} in\n{err}");
    }
    let file = dir.join("good.toml");
    std::fs::write(&file, &good).unwrap_or_else(|e| panic!("{e}"));
    let out = dir.join("out");
    succeed(snet().arg("campaign").arg(&file).arg("--out").arg(&out));
    // Each mode ran its own cells only: 2 ranges, 3 noise levels (no --quick here), 2 each.
    for (mode, column, cells) in [
        ("range", "selements.broadcast_range", 2),
        ("noise", "selements.noise_variance", 3),
    ] {
        let runs = text(&out.join(mode).join("runs.csv"));
        let head = runs.lines().next().unwrap_or_default();
        assert!(head.contains(column), "{head}");
        assert_eq!(runs.lines().count(), 1 + cells * 2, "{runs}");
    }
    // --quick: the noise mode runs its quick values only, into a folder of its own.
    let quick = dir.join("quick");
    succeed(
        snet()
            .arg("campaign")
            .arg(&file)
            .arg("--quick")
            .arg("--out")
            .arg(&quick),
    );
    let runs = text(&quick.join("noise").join("runs.csv"));
    assert_eq!(runs.lines().count(), 1 + 2 * 2, "{runs}");
    let o = output(snet().arg("campaign").arg(&file).arg("--out").arg(&quick));
    assert_eq!(
        o.status.code(),
        Some(2),
        "the full runs are another experiment"
    );
    let svg = text(&out.join("split.svg"));
    for m in ["time_s", "moving_s", "turning_s"] {
        assert!(svg.contains(m), "the legend names {m}");
    }
    // The on-board robot fails at noise variance 20 (the §5.1 finding at 10) and needs more
    // time at every noise level than without: the claims hold where they say so, `each`
    // fails where one value fails (marked ✗), and `plus` moves the right side.
    assert_eq!(verdicts(&out), vec![true, true, false, true, false, true]);
    let claims: serde_json::Value =
        serde_json::from_slice(&read(&out.join("claims.json"))).unwrap_or_else(|e| panic!("{e}"));
    let at = |k: usize| -> Vec<bool> {
        claims[k]["each"]
            .as_array()
            .map(|a| a.iter().filter_map(|e| e["agrees"].as_bool()).collect())
            .unwrap_or_default()
    };
    assert_eq!(at(1), vec![true, true, true]);
    assert_eq!(at(2), vec![true, false, false]);
    assert_eq!(
        claims[3]["left"]["n"].as_u64(),
        Some(4),
        "noise 10 and 20, 2 runs each"
    );
    let report = text(&out.join("report.md"));
    assert!(
        report.contains("- factor `selements.noise_variance` of mode `noise`: 0, 10, 20"),
        "{report}"
    );
    assert!(report.contains("(n = 2) ✗"), "{report}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A table of one mode's metric per value of two factors: `NAME.csv` holds the mean of the
/// runs of each cell (checked against `runs.csv`), `report.md` the same table; a table over
/// one factor twice or over a factor the mode lacks is a named error.
#[test]
fn tables_hold_each_cells_mean() {
    let dir = scratch("experiment-tables");
    let table = "\n[[tables]]\nname = \"time\"\nmetric = \"time_s\"\nmode = \"snet\"\nrows = \"radio.bandwidth\"\ncolumns = \"selements.noise_variance\"\n";
    let file = copy_of_example(&dir, |t| {
        format!(
            "{}{table}",
            t.replace("replications = 4", "replications = 2")
        )
    });
    let out = dir.join("out");
    succeed(snet().arg("campaign").arg(&file).arg("--out").arg(&out));
    let csv = text(&out.join("time.csv"));
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "radio.bandwidth,0,10", "{csv}");
    assert_eq!(lines.len(), 4, "{csv}");
    // The cell means from runs.csv itself.
    let runs = text(&out.join("snet/runs.csv"));
    let head: Vec<&str> = runs.lines().next().unwrap_or_default().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap_or(usize::MAX);
    for line in &lines[1..] {
        let cells: Vec<&str> = line.split(',').collect();
        for (k, nv) in ["0", "10"].iter().enumerate() {
            let xs: Vec<f64> = runs
                .lines()
                .skip(1)
                .map(|l| l.split(',').collect::<Vec<_>>())
                .filter(|v| v[col("radio.bandwidth")] == cells[0])
                .filter(|v| v[col("selements.noise_variance")] == *nv)
                .filter_map(|v| v[col("time_s")].parse::<f64>().ok())
                .collect();
            assert_eq!(xs.len(), 2, "{line}");
            let mean = xs.iter().sum::<f64>() / 2.0;
            assert_eq!(cells[k + 1], format!("{mean:.4}"), "{line}");
        }
    }
    let report = text(&out.join("report.md"));
    assert!(
        report.contains("| radio.bandwidth \\ selements.noise_variance | 0 | 10 |"),
        "{report}"
    );
    for (k, (from, to, want)) in [
        (
            "columns = \"selements.noise_variance\"",
            "columns = \"radio.bandwidth\"",
            "tables[0].columns: is the rows' factor",
        ),
        (
            "rows = \"radio.bandwidth\"",
            "rows = \"radio.period\"",
            "tables[0].rows: \"radio.period\" is not a factor of mode \"snet\"",
        ),
    ]
    .iter()
    .enumerate()
    {
        let bad = copy_of_example(&dir.join(format!("bad-{k}")), |t| {
            format!("{t}{}", table.replacen(from, to, 1))
        });
        let o = output(snet().arg("validate").arg(&bad));
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{to}: {err}");
        assert!(err.contains(want), "{to}: wanted {want:?} in\n{err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
