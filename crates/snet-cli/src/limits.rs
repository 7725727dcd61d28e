//! `snet reproduce --only limits`: the S-Net behaviours that no thesis part runs, against their
//! physical limit ([`snet_sim::limit`], issue 22): `follow-path-snet` on the two shipped path
//! scenarios (§3.3, the distributed Eikonal), `to-source-snet-gradient` (§4.1 by the s-elements'
//! gradient) and `go-to-clique-point` (a point given in the local frame of the s-clique nearest
//! the start) on the §5.1 layout, `--seeds` layouts each.
//!
//! Output: `limits.csv` (one robot row per run, the columns of `snet run`'s rows; resumable) and
//! `limits-summary.json`; their rows in report.md's "Time against the physical limit".

use crate::rows::RobotRow;
use crate::runner::{robot_rows, run_points};
use crate::shipped::{PATH_ROAD, PATH_WALL, THESIS_5_1_SNET};
use crate::summaries::{ConfigSummary, summarise};
use anyhow::{Context, Result};
use snet_core::math::Point;
use snet_sim::scenario::Scenario;
use std::path::Path;

/// One configuration: its name, the shipped scenario (file, text), and the behaviour its robot
/// runs instead of the file's (`None`: the file's).
struct Config {
    name: &'static str,
    file: &'static str,
    text: &'static str,
    behaviour: Option<&'static str>,
}

/// The behaviour whose goal is given per layout ([`clique_point`]).
const CLIQUE_POINT: &str = "go-to-clique-point";

const CONFIGS: [Config; 4] = [
    Config {
        name: "limits-follow-path-snet-wall",
        file: "scenarios/path-wall.toml",
        text: PATH_WALL,
        behaviour: None,
    },
    Config {
        name: "limits-follow-path-snet-road",
        file: "scenarios/path-road.toml",
        text: PATH_ROAD,
        behaviour: None,
    },
    Config {
        name: "limits-to-source-snet-gradient",
        file: "scenarios/thesis-5.1-snet.toml",
        text: THESIS_5_1_SNET,
        behaviour: Some("to-source-snet-gradient"),
    },
    Config {
        name: "limits-go-to-clique-point",
        file: "scenarios/thesis-5.1-snet.toml",
        text: THESIS_5_1_SNET,
        behaviour: Some(CLIQUE_POINT),
    },
];

/// The goal of a `go-to-clique-point` run on the layout of `s` (its seed): the clique whose
/// origin is nearest the robot's start (the behaviour needs that origin to answer where the
/// robot starts), and in its frame the located member farthest from the start (a point that
/// only the clique's frame names). The scenario's robots run `go-to-clique-point` there.
fn clique_point(s: &Scenario) -> Result<Scenario> {
    let sim = crate::io::simulation(s)?;
    let view = sim
        .snet_view()
        .context("go-to-clique-point: the layout has no S-Net")?;
    let start = s
        .robots
        .first()
        .map(|r| Point::new(r.start[0], r.start[1]))
        .context("go-to-clique-point: the scenario has no robot")?;
    let from = |id| view.positions.get(&id).map(|p| (*p - start).norm());
    let clique = view
        .cliques
        .cliques()
        .iter()
        .filter(|c| c.frame.is_some())
        .filter_map(|c| Some((from(c.origin)?, c)))
        .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.origin.cmp(&b.1.origin)))
        .map(|(_, c)| c)
        .context("go-to-clique-point: no clique has a frame")?;
    let (_, local) = clique
        .frame
        .iter()
        .flat_map(|f| &f.coordinates)
        .filter_map(|(id, p)| Some((from(*id)?, *p)))
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .context("go-to-clique-point: the clique has no located member")?;
    let mut out = s.clone();
    for r in &mut out.robots {
        r.behaviour = CLIQUE_POINT.into();
        r.params.insert("origin".into(), f64::from(clique.origin.0));
        r.params.insert("x".into(), local.x);
        r.params.insert("y".into(), local.y);
    }
    Ok(out)
}

/// Runs the configurations (resuming `limits.csv`), then summarises them.
pub(crate) fn reproduce(seeds: u64, out: &Path) -> Result<Vec<ConfigSummary>> {
    let csv = out.join("limits.csv");
    let mut scenarios = Vec::new();
    for c in &CONFIGS {
        let mut s = Scenario::from_toml(c.file, c.text)?;
        if let Some(b) = c.behaviour.filter(|b| *b != CLIQUE_POINT) {
            for r in &mut s.robots {
                r.behaviour = b.into();
            }
        }
        scenarios.push((c.name, s));
    }
    let pairs: Vec<(&str, &Scenario)> = scenarios.iter().map(|(n, s)| (*n, s)).collect();
    let per_layout = |config: &str| {
        CONFIGS
            .iter()
            .any(|c| c.name == config && c.behaviour == Some(CLIQUE_POINT))
    };
    run_points::<RobotRow>(&pairs, seeds, &csv, |config, s| {
        if per_layout(config) {
            robot_rows(config, &clique_point(s)?)
        } else {
            robot_rows(config, s)
        }
    })?;
    let names: Vec<String> = CONFIGS.iter().map(|c| c.name.to_string()).collect();
    let summaries = summarise(&csv, &names, seeds)?;
    let json = out.join("limits-summary.json");
    crate::io::write_json(&json, &summaries)?;
    for s in &summaries {
        crate::io::say(&format!(
            "{}: {} runs, time {:.2} s, {:.2}x its limit\n",
            s.config,
            s.runs,
            s.time_s.mean,
            s.time_over_limit.as_ref().map_or(f64::NAN, |e| e.mean)
        ))?;
    }
    eprintln!("wrote {} and {}", csv.display(), json.display());
    Ok(summaries)
}
