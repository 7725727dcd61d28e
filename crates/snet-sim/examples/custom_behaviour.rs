//! A robot controller written outside snet, registered and run from a scenario that names it
//! — the way ARGoS and Kilombo users write controllers, without forking the simulator.
//!
//! The controller is bacterial *run-and-tumble* chemotaxis with one sensor reading: drive
//! straight while the mean on-board reading rises; when it falls, tumble (turn left for a
//! while); stop once the reading reaches a level. It is declared once — name, summary,
//! parameters with units, defaults and valid ranges, requirements, constructor — and the
//! scenario's validation, the simulation and the help text all read that declaration.
//!
//! Run: `cargo run -p snet-sim --example custom_behaviour`

use snet_sim::behaviour::{Behaviour, Decision, Observation, Primitives, Senses, halt};
use snet_sim::limit::{Target, Task};
use snet_sim::registry::{BehaviourDecl, ParamDecl, ParamDefault, Registry, Requirements};
use snet_sim::scenario::{RobotSpec, Scenario, SourceSpec};
use snet_sim::sim::Simulation;
use snet_sim::world::{Primitive, TurnDirection};

/// Run-and-tumble chemotaxis.
struct RunAndTumble {
    stop_level: f64,
    tumble: f64,
    last: f64,
    tumbling_until: f64,
}

impl Behaviour for RunAndTumble {
    fn decide(&mut self, obs: &Observation, _senses: &mut dyn Senses) -> Decision {
        let mean = obs.onboard.iter().sum::<f64>() / 4.0;
        if mean >= self.stop_level {
            return Decision {
                primitives: halt(),
                done: true,
            };
        }
        if obs.time >= self.tumbling_until && mean < self.last {
            self.tumbling_until = obs.time + self.tumble;
        }
        self.last = mean;
        let primitives = if obs.time < self.tumbling_until {
            Primitives::of([
                Primitive::StopGo,
                Primitive::Turn(TurnDirection::CounterClockwise),
            ])
        } else {
            Primitives::of([Primitive::StopTurn, Primitive::GoForward])
        };
        Decision {
            primitives,
            done: false,
        }
    }

    fn task(&self) -> String {
        "run-and-tumble".to_string()
    }
}

/// The declaration: the one place this behaviour is described.
const RUN_AND_TUMBLE: BehaviourDecl = BehaviourDecl {
    name: "run-and-tumble",
    summary: "Bacterial chemotaxis: run while the reading rises, tumble when it falls.",
    params: &[
        ParamDecl::real(
            "stop_level",
            "temperature",
            "mean reading at which the robot stops",
            ParamDefault::Value(80.0),
            0.0,
            1e6,
        ),
        ParamDecl::real(
            "tumble",
            "s",
            "how long a tumble turns",
            ParamDefault::Value(0.3),
            0.01,
            10.0,
        ),
    ],
    requires: Requirements::NONE,
    // Its task is to reach the source: the run reports its time against the straight drive
    // there (`RobotMetrics::limit`).
    task: Task::Reach(Target::Source),
    build: |c| {
        Box::new(RunAndTumble {
            stop_level: c.params.get("stop_level"),
            tumble: c.params.get("tumble"),
            last: f64::NEG_INFINITY,
            tumbling_until: 0.0,
        })
    },
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut registry = Registry::builtin();
    registry.register(RUN_AND_TUMBLE)?;

    // From a scenario file's text, validated against the extended registry…
    let text = r#"
        version = 1
        name = "chemotaxis"
        time_limit = 60.0
        world = { min = [-2.0, -2.0], max = [6.0, 5.0] }
        sources = [{ position = [3.0, 2.0], intensity = 100.0 }]
        robots = [{ start = [0.0, 0.0], heading = 2.0, behaviour = "run-and-tumble", params = { tumble = 0.25 } }]
    "#;
    let from_file = Scenario::from_toml_with("chemotaxis.toml", text, &registry)?;
    // …a misspelt parameter is a named error…
    let bad = text.replace("tumble = 0.25", "tumbel = 0.25");
    let err = Scenario::from_toml_with("chemotaxis.toml", &bad, &registry)
        .err()
        .ok_or("the misspelt parameter was accepted")?;
    println!("as expected: {err}");
    // …and the builtin registry does not know the behaviour at all.
    let unknown = Scenario::from_toml("chemotaxis.toml", text)
        .err()
        .ok_or("the builtin registry accepted run-and-tumble")?;
    println!("as expected: {unknown}");

    // The same scenario built in code, every unnamed field at its default.
    let mut in_code = Scenario::new("chemotaxis", [-2.0, -2.0], [6.0, 5.0], 60.0);
    in_code.sources.push(SourceSpec::new([3.0, 2.0], 100.0));
    let mut robot = RobotSpec::new([0.0, 0.0], "run-and-tumble").with_param("tumble", 0.25);
    robot.heading = 2.0;
    in_code.robots.push(robot);
    if in_code != from_file {
        return Err("the scenario built in code differs from the file's".into());
    }

    let mut sim = Simulation::with_registry(&in_code, &registry)?;
    let m = sim.run()?[0];
    println!(
        "run-and-tumble: finished {} after {:.2} s ({:.1}x the {:.2} s of a straight drive), {:.2} m travelled, {:.2} m from the source",
        m.finished,
        m.time,
        m.time_over_limit().unwrap_or(f64::NAN),
        m.limit.unwrap_or(f64::NAN),
        m.distance,
        m.final_distance
    );
    // What a run costs per step (median of 20 whole runs; examples/python/chemotaxis.py
    // times the same controller written in Python the same way).
    let mut times = Vec::new();
    let mut steps = 0;
    for _ in 0..20 {
        let mut sim = Simulation::with_registry(&in_code, &registry)?;
        let start = std::time::Instant::now();
        steps = 0;
        while !sim.over() {
            sim.step()?;
            steps += 1;
        }
        times.push(start.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    println!(
        "per step (median of 20 runs): {:.1} us ({steps} steps)",
        times[times.len() / 2] / f64::from(steps) * 1e6
    );
    // C/√(r²+1) = 80 at r = 0.75 m: the robot stops on that isotherm.
    if !(m.finished && (m.final_distance - 0.75).abs() < 0.1) {
        return Err(format!("the chemotaxis robot did not reach the 80-isotherm: {m:?}").into());
    }
    Ok(())
}
