//! Prints when each robot's task changes in one run: `task_timeline SCENARIO.toml SEED`.
//!
//! A debugging aid for controllers: every line is the simulated time and the robots' task
//! states (the behaviours' `Behaviour::task`, phase names only), printed when any changes.
//! For example `target/debug/examples/task_timeline scenarios/thesis-5.2-snet.toml 1` shows
//! the S-Net surround's approach, announcement and vertex phases per robot.

use snet_sim::scenario::Scenario;
use snet_sim::sim::Simulation;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let (Some(path), Some(seed)) = (args.get(1), args.get(2)) else {
        return Err("usage: task_timeline SCENARIO.toml SEED".into());
    };
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let mut s = Scenario::from_toml(path, &text)?;
    s.seed = seed.parse().map_err(|e| format!("seed {seed:?}: {e}"))?;
    let mut sim = Simulation::new(&s)?;
    let mut last: Vec<String> = Vec::new();
    while !sim.over() {
        sim.step()?;
        let tasks: Vec<String> = sim
            .snapshot()
            .robots
            .iter()
            .map(|r| r.task.split(" {").next().unwrap_or_default().to_string())
            .collect();
        if tasks != last {
            println!("{:7.2} {}", sim.time(), tasks.join("  "));
            last = tasks;
        }
    }
    Ok(())
}
