//! The physical limit of every run (`snet_sim::limit`, issue 22): a robot that drives straight
//! to a known source meets it, and every shipped task gets one.

use crate::common::load;
use snet_sim::limit::Task;
use snet_sim::registry::Registry;
use snet_sim::scenario::{RobotSpec, Scenario, SourceSpec};
use snet_sim::sim::Simulation;

/// `go-to-source` knows where the source is and drives there: it must take its limit, less the
/// arrival tolerance it may stop short by (0.1 m at 1 m/s), and at most 5 % more (its steering
/// turns on the spot while the heading error exceeds a few degrees and corrects while it
/// drives; a run step is 0.01 s).
#[test]
fn a_robot_that_knows_the_source_takes_its_limit() {
    let tolerance = 0.1;
    for (start, heading) in [([0.0, 0.0], 0.0), ([6.0, -1.0], 2.0), ([-1.0, 4.0], -1.5)] {
        let mut s = Scenario::new("reference", [-3.0, -3.0], [8.0, 6.0], 30.0);
        s.sources.push(SourceSpec::new([3.0, 2.0], 100.0));
        let mut r = RobotSpec::new(start, "go-to-source").with_param("tolerance", tolerance);
        r.heading = heading;
        s.robots.push(r);
        let m = Simulation::new(&s)
            .unwrap_or_else(|e| panic!("{e}"))
            .run()
            .unwrap_or_else(|e| panic!("{e}"))[0];
        let limit = m
            .limit
            .unwrap_or_else(|| panic!("go-to-source has a limit"));
        let d = ((3.0 - start[0]).powi(2) + (2.0 - start[1]).powi(2)).sqrt();
        assert!(limit >= d, "limit {limit} below the straight drive {d}");
        assert!(m.finished, "{m:?}");
        assert!(
            m.time >= limit - tolerance - 0.02 && m.time <= 1.05 * limit,
            "start {start:?}: time {} against limit {limit}",
            m.time
        );
    }
}

/// Every built-in behaviour declares a task, and every shipped scenario's robots get a
/// positive limit from it.
#[test]
fn every_shipped_run_has_a_limit() {
    let registry = Registry::builtin();
    let open: Vec<&str> = registry
        .iter()
        .filter(|d| d.task == Task::Open)
        .map(|d| d.name)
        .collect();
    assert!(open.is_empty(), "{open:?}");
    for name in [
        "thesis-5.1-snet.toml",
        "thesis-5.1-onboard.toml",
        "thesis-5.3-snet.toml",
        "thesis-5.3-onboard.toml",
        "path-wall.toml",
    ] {
        let s = load(name);
        let sim = Simulation::new(&s).unwrap_or_else(|e| panic!("{name}: {e}"));
        for (k, m) in sim.robot_metrics().iter().enumerate() {
            let l = m
                .limit
                .unwrap_or_else(|| panic!("{name}: robot {k} has no limit"));
            assert!(l.is_finite() && l > 0.0, "{name}: robot {k}: limit {l}");
        }
        assert!(sim.run_metrics().limit.is_some_and(|l| l > 0.0), "{name}");
    }
}
