//! The `report.md` section that sets each controller's time against its physical limit
//! ([`snet_sim::limit`]): what a robot with perfect knowledge would need on the same run.

use crate::summaries::{ConfigSummary, Estimate};
use crate::thesis_5_3::Shuttle;
use std::fmt::Write as _;

/// One table row: `| part | configuration | runs | time | limit | time / limit [90 %] |`.
fn row(
    md: &mut String,
    part: &str,
    config: &str,
    runs: usize,
    time: &Estimate,
    limit: Option<&Estimate>,
    ratio: Option<&Estimate>,
) {
    let (Some(l), Some(q)) = (limit, ratio) else {
        let _ = writeln!(
            md,
            "| {part} | {config} | {runs} | {:.2} | — | — |",
            time.mean
        );
        return;
    };
    let _ = writeln!(
        md,
        "| {part} | {config} | {runs} | {:.2} | {:.2} | {:.2} [{:.2}, {:.2}] |",
        time.mean, l.mean, q.mean, q.ci90_low, q.ci90_high
    );
}

/// The rows of every mode × cell of a thesis part run as an experiment file.
fn campaign_rows(md: &mut String, part: &str, done: &[(String, crate::experiment::Concluded)]) {
    for c in done.iter().flat_map(|(_, c)| &c.cells) {
        if let Some(time) = c.get("time_s") {
            row(
                md,
                part,
                &c.config,
                c.runs,
                time,
                c.get("limit_s"),
                c.get("time_over_limit"),
            );
        }
    }
}

/// The section: §5.1's configurations, the behaviours no thesis part runs
/// ([`crate::limits`]), every §5.2 cell and §5.3's corner cells (1 robot × 1 trip and the
/// largest team × the most trips), both modes each.
pub(crate) fn section(
    s51: &[(String, crate::experiment::Concluded)],
    limits: &[ConfigSummary],
    s52: &[(String, crate::experiment::Concluded)],
    s53: Option<&Shuttle>,
) -> String {
    let mut md = String::from(
        "## Time against the physical limit\n\nThe limit of a run is what a robot with perfect knowledge would need: straight segments at `max_speed` between the points its task must visit (§5.1 and `to-source-snet-gradient`: start → the hottest s-element, or the source without the S-Net; `follow-path-snet`: the grid fast-marching time of the fastest path to the `[path]` target; `go-to-clique-point`: start → where the clique's frame puts the point; §5.2: each robot's start → where it ended, the largest; §5.3: start → out → Home per round trip), plus the turns on the spot at `max_turn_rate`. `time / limit` is per run (§5.1 and other: per robot and run); mean and 90 % interval.\n\n| part | configuration | runs | time (s) | limit (s) | time / limit |\n|---|---|---|---|---|---|\n",
    );
    campaign_rows(&mut md, "§5.1", s51);
    for c in limits {
        row(
            &mut md,
            "other",
            c.config.trim_start_matches("limits-"),
            c.runs,
            &c.time_s,
            c.limit_s.as_ref(),
            c.time_over_limit.as_ref(),
        );
    }
    campaign_rows(&mut md, "§5.2", s52);
    if let Some(s) = s53 {
        let corners = [
            (s.robots.first().copied(), s.trips.first().copied()),
            (s.robots.last().copied(), s.trips.last().copied()),
        ];
        for (n, k) in corners {
            let (Some(n), Some(k)) = (n, k) else { continue };
            for mode in ["snet", "onboard"] {
                if let Some(c) = s.cell(mode, n, k) {
                    let name = format!("{mode}, {n} robots × {k} trips");
                    row(
                        &mut md,
                        "§5.3",
                        &name,
                        c.runs,
                        &c.time_s,
                        c.limit_s.as_ref(),
                        c.time_over_limit.as_ref(),
                    );
                }
            }
        }
    }
    md.push('\n');
    md
}
