"""A robot controller written in Python, registered and run by snet's loop: bacterial
run-and-tumble chemotaxis with one sensor reading, the controller of the Rust example
crates/snet-sim/examples/custom_behaviour.rs, line for line.

Drive straight while the mean on-board reading rises; when it falls, tumble (turn left for a
while); stop once the reading reaches a level. Declared once (name, summary, parameters with
units, defaults and ranges, task): validation, the simulation and the help read it.

Run: python examples/python/chemotaxis.py   (with the package installed: maturin develop)
It prints the run and what a step costs (median of 20 whole runs); the Rust example prints the
same for the same controller in Rust, and the difference per step is the cost of a Python
decision (one decision per step). For a figure, build both in release: `maturin develop
--release` and `cargo run --release -p snet-sim --example custom_behaviour`.
"""

import time

import snet


@snet.register
class RunAndTumble(snet.Controller):
    NAME = "run-and-tumble"
    SUMMARY = "Bacterial chemotaxis: run while the reading rises, tumble when it falls."
    PARAMS = {
        "stop_level": snet.param(80.0, 0.0, 1e6, "temperature", "mean reading at which the robot stops"),
        "tumble": snet.param(0.3, 0.01, 10.0, "s", "how long a tumble turns"),
    }
    # Its task is to reach the source: the run reports its time against the straight drive.
    TASK = "reach-source"

    def __init__(self, params, robot):
        super().__init__(params, robot)
        self.stop_level = params["stop_level"]
        self.tumble = params["tumble"]
        self.last = float("-inf")
        self.tumbling_until = 0.0

    def decide(self, obs):
        mean = sum(obs.onboard) / 4.0
        if mean >= self.stop_level:
            return ["stop-go", "stop-turn", "done"]
        if obs.time >= self.tumbling_until and mean < self.last:
            self.tumbling_until = obs.time + self.tumble
        self.last = mean
        if obs.time < self.tumbling_until:
            return ["stop-go", "turn-ccw"]
        return ["stop-turn", "go-forward"]


# The Rust example's scenario.
SCENARIO = """
version = 1
name = "chemotaxis"
time_limit = 60.0
world = { min = [-2.0, -2.0], max = [6.0, 5.0] }
sources = [{ position = [3.0, 2.0], intensity = 100.0 }]
robots = [{ start = [0.0, 0.0], heading = 2.0, behaviour = "run-and-tumble", params = { tumble = 0.25 } }]
"""


def timed(scenario, repeats=20):
    """Median wall time of a whole run, and the run."""
    times, sim = [], None
    for _ in range(repeats):
        sim = snet.Simulation(scenario)
        t0 = time.perf_counter()
        sim.run()
        times.append(time.perf_counter() - t0)
    times.sort()
    return times[len(times) // 2], sim


def main():
    scenario = snet.Scenario.from_toml(SCENARIO)
    t_py, sim = timed(scenario)
    m = sim.metrics()[0]
    print(
        f"run-and-tumble (Python): finished {str(m['finished']).lower()} after {m['time']:.2f} s, "
        f"{m['distance']:.2f} m travelled, {m['final_distance']:.2f} m from the source"
    )
    if not (m["finished"] and abs(m["final_distance"] - 0.75) < 0.1):
        raise SystemExit(f"the chemotaxis robot did not reach the 80-isotherm: {m}")
    print(
        f"per step (median of 20 runs): {t_py / sim.steps * 1e6:.1f} us ({sim.steps} steps, "
        f"{sim.python_decisions} Python decisions)"
    )


if __name__ == "__main__":
    main()
