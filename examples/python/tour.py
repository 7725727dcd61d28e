"""A notebook-style tour of snet from Python: load a shipped scenario, step it, plot a
snapshot with matplotlib, run a two-factor sweep into a pandas DataFrame and summarise it.

Run: python examples/python/tour.py [PNG]   (default docs/python-tour.png; CI writes under
target/). Needs the package (maturin develop in crates/snet-py), matplotlib, pandas, pyarrow.
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import snet  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


def main():
    png = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "docs" / "python-tour.png"

    # 1. A shipped scenario: the thesis §5.1 S-Net robot, which localises in s-clique frames.
    scenario = snet.Scenario.from_toml(ROOT / "scenarios" / "thesis-5.1-snet.toml")
    print(f"{scenario.name}: {scenario.robot_count} robot, seed {scenario.seed}")

    # 2. Step it, keeping the robot's path; a snapshot (NumPy arrays) at 1.5 s and at the end.
    sim = snet.Simulation(scenario)
    path, mid = [sim.snapshot()["robot_pose"][0, :2].copy()], None
    while not sim.over:
        sim.step(10)
        snap = sim.snapshot()
        path.append(snap["robot_pose"][0, :2].copy())
        if mid is None and snap["step"] >= 150:
            mid = snap
    end = sim.snapshot()
    m = sim.metrics()[0]
    print(
        f"t = {mid['time']:.2f} s: {mid['selement_position'].shape[0]} s-elements, "
        f"{len(set(mid['clique'][mid['clique'] >= 0]))} s-cliques; done at {m['time']:.2f} s, "
        f"{m['final_distance']:.2f} m from the source, {sim.run_metrics()['radio']['sent']} radio messages"
    )

    # 3. Plot the snapshot: s-elements coloured by reading, origins, the source, the path.
    fig, ax = plt.subplots(figsize=(6.4, 5.0), dpi=100)
    pos, reading = end["selement_position"], end["reading"]
    sc = ax.scatter(pos[:, 0], pos[:, 1], c=reading, s=10, cmap="inferno")
    fig.colorbar(sc, ax=ax, label="s-element reading (eq. 2.1)")
    o = end["origin"]
    ax.scatter(pos[o, 0], pos[o, 1], s=40, facecolors="none", edgecolors="tab:blue", label="s-clique origins")
    ax.scatter(*end["source_position"].T, marker="*", s=200, c="tab:red", label="source")
    path = np.array(path)
    ax.plot(path[:, 0], path[:, 1], c="tab:green", lw=2, label="robot path")
    (x0, y0), (x1, y1) = end["world"]
    ax.set(xlim=(x0, x1), ylim=(y0, y1), aspect="equal", xlabel="x (m)", ylabel="y (m)")
    ax.set_title(f"{scenario.name}, seed {scenario.seed}, t = {end['time']:.2f} s")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png)
    print(f"wrote {png}")

    # 4. A two-factor sweep (the paths of `snet sweep --vary`) into a DataFrame.
    df = snet.sweep(
        scenario,
        vary={"selements.count": [100, 200, 300], "radio.bandwidth": [1200, 9600]},
        seeds=3,
        jobs=2,
    )
    print(f"sweep: {len(df)} runs, columns {list(df.columns[:6])} ... {list(df.columns[-3:])}")
    summary = (
        df.groupby(["selements.count", "radio.bandwidth"])[["time_s", "time_over_limit", "messages"]]
        .agg(["mean", "std"])
        .round(3)
    )
    print(summary.to_string())


if __name__ == "__main__":
    main()
