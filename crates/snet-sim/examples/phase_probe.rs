//! Temporary probe (not committed): when each robot's task changes.
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let text = std::fs::read_to_string(&args[1]).expect("read");
    let mut s = snet_sim::scenario::Scenario::from_toml(&args[1], &text).expect("parse");
    s.seed = args[2].parse().expect("seed");
    let mut sim = snet_sim::sim::Simulation::new(&s).expect("sim");
    let mut last: Vec<String> = Vec::new();
    for _ in 0..(s.time_limit / s.time_step) as usize {
        sim.step().expect("step");
        let snap = sim.snapshot();
        let tasks: Vec<String> = snap
            .robots
            .iter()
            .map(|r| r.task.split(" {").next().unwrap_or("").to_string())
            .collect();
        if tasks != last {
            println!("{:6.2} {:?}", sim.time(), tasks);
            last = tasks;
        }
    }
}
