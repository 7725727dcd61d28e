"""Tests of the Python package against snet's Rust side: the golden digest of the Rust
determinism test, `snet sweep`'s runs.csv, the Rust chemotaxis example's controller, and
the errors a user sees.

Run: `pytest crates/snet-py/tests` with the package installed (`maturin develop` in
crates/snet-py) and `SNET_BIN` naming a built `snet` (default: target/debug/snet).
"""

import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import snet

ROOT = Path(__file__).resolve().parents[3]
SCENARIOS = ROOT / "scenarios"
sys.path.insert(0, str(ROOT / "examples" / "python"))

import chemotaxis  # noqa: E402  (the example's controller and scenario)


def snet_bin() -> str:
    path = os.environ.get("SNET_BIN", str(ROOT / "target" / "debug" / "snet"))
    assert os.path.isfile(path), f"no snet binary at {path}: build it or set SNET_BIN"
    return path


def test_the_golden_digest_is_the_rust_tests_one():
    # tests/determinism.rs holds the constants the Rust test and the browser page check.
    text = (ROOT / "tests" / "determinism.rs").read_text()
    digest = int(re.search(r"const GOLDEN_DIGEST: u64 = (0x[0-9a-f_]+);", text).group(1).replace("_", ""), 16)
    a, b = re.search(r"const GOLDEN_SIZE: usize = ([0-9]+) \* ([0-9]+);", text).groups()
    size = int(a) * int(b)
    s = snet.Scenario.from_toml(SCENARIOS / "thesis-5.1-onboard.toml")
    assert snet.golden_digest(s) == (size, digest)


def test_errors_name_the_file_the_field_and_the_reason():
    path = SCENARIOS / "thesis-5.1-onboard.toml"
    s = snet.Scenario.from_toml(path)
    with pytest.raises(snet.ScenarioError) as e:
        s.with_number("robots[0].max_speed", -1.0)
    assert (e.value.file, e.value.field) == (str(path), "robots[0].max_speed")
    assert "must be finite and > 0" in e.value.reason
    with pytest.raises(snet.ScenarioError) as e:
        s.with_number("robots[0].max_sped", 1.0)
    assert e.value.field == "robots[0].max_sped"
    bad = path.read_text().replace("max_speed", "max_sped")
    with pytest.raises(snet.ScenarioError) as e:
        snet.Scenario.from_toml(bad)
    assert e.value.file == "<text>" and "unknown field `max_sped`" in str(e.value)
    with pytest.raises(snet.ScenarioError):
        snet.Scenario.from_toml(str(SCENARIOS / "no-such-file.toml"))
    # A ScenarioError is a ValueError: code that catches those catches it.
    assert issubclass(snet.ScenarioError, ValueError)


def test_with_number_changes_the_run_as_the_path_says():
    s = snet.Scenario.from_toml(SCENARIOS / "thesis-5.1-onboard.toml")
    slow = snet.Simulation(s.with_number("robots[0].max_speed", 0.5)).run().row()
    fast = snet.Simulation(s).run().row()
    # Half the speed, about twice the time on the same path (turns excepted): thesis §2.1's
    # primitives move at max_speed.
    assert 1.6 < slow["time_s"] / fast["time_s"] < 2.1
    assert slow["limit_s"] > fast["limit_s"]


def test_snapshots_are_numpy_arrays_that_agree_with_the_metrics():
    s = snet.Scenario.from_toml(SCENARIOS / "thesis-5.1-snet.toml")
    sim = snet.Simulation(s)
    sim.step(200)
    snap = sim.snapshot()
    n_el = snap["selement_position"].shape[0]
    assert snap["selement_position"].shape == (n_el, 2) and n_el > 0
    for k in ("reading", "pattern", "arrival", "clique", "origin", "selement_id"):
        assert snap[k].shape == (n_el,), k
    assert snap["robot_pose"].shape == (1, 3) and snap["robot_estimate"].shape == (1, 3)
    assert snap["robot_pose"].dtype == np.float64 and not snap["robot_pose"].flags.writeable
    assert snap["step"] == 200 and math.isclose(snap["time"], sim.time)
    # Readings follow eq. 2.1 with noise 0: C / sqrt(r^2 + 1) of the one source.
    src = snap["source_position"][0]
    r2 = ((snap["selement_position"] - src) ** 2).sum(axis=1)
    have = ~np.isnan(snap["reading"])
    assert have.any()
    np.testing.assert_allclose(snap["reading"][have], 100.0 / np.sqrt(r2[have] + 1.0), rtol=1e-9)
    # Every origin is in its own s-clique.
    origins = snap["origin"]
    assert (snap["clique"][origins] == snap["selement_id"][origins].astype(np.int64)).all()
    sim.run()
    m = sim.metrics()[0]
    end = sim.snapshot()["robot_pose"][0]
    assert math.isclose(m["final_distance"], float(np.hypot(*(end[:2] - src))), rel_tol=1e-9)


def test_a_python_controller_drives_like_the_rust_example():
    reg = snet.Registry()
    snet.register(chemotaxis.RunAndTumble, into=reg)
    s = snet.Scenario.from_toml(chemotaxis.SCENARIO, registry=reg)
    sim = snet.Simulation(s).run()
    m = sim.metrics()[0]
    # The Rust example's check: C/sqrt(r^2+1) = 80 at r = 0.75 m, the robot stops there.
    assert m["finished"] and abs(m["final_distance"] - 0.75) < 0.1
    assert sim.python_decisions > 100
    # Same seed, same bytes: a second run is identical.
    again = snet.Simulation(s).run()
    assert again.metrics() == sim.metrics()
    assert again.snapshot()["robot_pose"].tobytes() == sim.snapshot()["robot_pose"].tobytes()
    # Its declaration validates parameters like a Rust behaviour's.
    with pytest.raises(snet.ScenarioError) as e:
        snet.Scenario.from_toml(chemotaxis.SCENARIO.replace("tumble = 0.25", "tumble = 99.0"), registry=reg)
    assert e.value.field == "robots[0].params.tumble"
    with pytest.raises(snet.ScenarioError):
        snet.Scenario.from_toml(chemotaxis.SCENARIO.replace("tumble = 0.25", "tumbel = 0.25"), registry=reg)


def test_the_python_controller_equals_the_rust_example_run():
    # The Rust example (crates/snet-sim/examples/custom_behaviour.rs) runs the same
    # controller on the same scenario; its printed line must be this run's.
    example = Path(snet_bin()).parent / "examples" / "custom_behaviour"
    assert example.is_file(), f"build the Rust example first: {example}"
    out = subprocess.run([str(example)], check=True, capture_output=True, text=True).stdout
    line = next(x for x in out.splitlines() if x.startswith("run-and-tumble:"))
    reg = snet.Registry()
    snet.register(chemotaxis.RunAndTumble, into=reg)
    m = snet.Simulation(snet.Scenario.from_toml(chemotaxis.SCENARIO, registry=reg)).run().metrics()[0]
    mine = f"finished {str(m['finished']).lower()} after {m['time']:.2f} s"
    assert mine in line, (mine, line)
    assert f"{m['distance']:.2f} m travelled, {m['final_distance']:.2f} m from the source" in line


def test_controller_errors_reach_the_caller():
    class Broken(snet.Controller):
        NAME = "broken"
        TASK = "reach-source"

        def decide(self, obs):
            if obs.time > 0.05:
                raise KeyError("boom")
            return ["go-forward"]

    class Wrong(snet.Controller):
        NAME = "wrong"

        def decide(self, obs):
            return "go-forward"

    reg = snet.Registry()
    snet.register(Broken, into=reg)
    snet.register(Wrong, into=reg)
    text = chemotaxis.SCENARIO.replace('behaviour = "run-and-tumble", params = { tumble = 0.25 }', 'behaviour = "broken"')
    sim = snet.Simulation(snet.Scenario.from_toml(text, registry=reg))
    with pytest.raises(KeyError):
        sim.run()
    assert 0.05 < sim.time < 0.2
    wrong = snet.Simulation(snet.Scenario.from_toml(text.replace('"broken"', '"wrong"'), registry=reg))
    with pytest.raises(ValueError, match="not one string"):
        wrong.step(5)
    with pytest.raises(ValueError, match="already registered"):
        snet.register(Broken, into=reg)
    with pytest.raises(ValueError):
        snet.register(type("NoName", (snet.Controller,), {}), into=reg)


def test_sweep_is_snet_sweeps_runs_csv(tmp_path):
    scenario = SCENARIOS / "thesis-5.1-onboard.toml"
    vary = {"robots[0].max_speed": [0.5, 1.0], "selements.noise_variance": [0.0, 4.0]}
    out = tmp_path / "sweep"
    cmd = [snet_bin(), "sweep", str(scenario), "--seeds", "3", "--jobs", "1", "--out", str(out)]
    for path, values in vary.items():
        cmd += ["--vary", f"{path}={','.join(str(v) for v in values)}"]
    subprocess.run(cmd, check=True, capture_output=True)
    csv = pd.read_csv(out / "runs.csv")
    s = snet.Scenario.from_toml(scenario)
    df = snet.sweep(s, vary, seeds=3, jobs=1)
    assert list(df.columns) == list(csv.columns)
    assert len(df) == 12
    pd.testing.assert_frame_equal(df, csv, check_dtype=False, rtol=1e-12)
    # The thread count does not change a byte.
    two = snet.sweep(s, vary, seeds=3, jobs=2)
    pd.testing.assert_frame_equal(df, two)
    # A bad path is the scenario's error with the path named.
    with pytest.raises(snet.ScenarioError) as e:
        snet.sweep(s, {"robots[0].max_sped": [1.0]})
    assert e.value.field == "robots[0].max_sped"


def test_parquet_results_read_back_in_pandas_and_polars(tmp_path):
    import json

    import polars as pl
    import pyarrow.parquet as pq

    out = tmp_path / "pq"
    cmd = [snet_bin(), "sweep", str(SCENARIOS / "thesis-5.1-onboard.toml"), "--seeds", "3", "--format", "both",
           "--vary", "robots[0].max_speed=0.5,1", "--vary", "selements.noise_variance=0,4", "--out", str(out)]
    subprocess.run(cmd, check=True, capture_output=True)
    for table in ("runs", "summary"):
        csv = pd.read_csv(out / f"{table}.csv")
        pdf = pd.read_parquet(out / f"{table}.parquet")
        assert list(pdf.columns) == list(csv.columns)
        pd.testing.assert_frame_equal(pdf, csv, check_dtype=False, rtol=1e-15)
        plf = pl.read_parquet(out / f"{table}.parquet")
        assert plf.columns == list(csv.columns) and plf.height == len(csv)
        pd.testing.assert_frame_equal(plf.to_pandas(), pdf)
    runs = pd.read_parquet(out / "runs.parquet")
    # Typed columns: seeds and counts are unsigned 64-bit, times are reals, a missing value
    # (no polygon for one robot) is a null, not an empty string.
    assert str(runs["seed"].dtype) == "uint64" and str(runs["done"].dtype) == "uint64"
    assert runs["time_s"].dtype == np.float64 and runs["angle_spread"].isna().all()
    # The design rides along as file metadata: the design.json of the folder.
    meta = pq.read_metadata(out / "runs.parquet").metadata
    design = json.loads(meta[b"snet.design"])
    assert design == json.loads((out / "design.json").read_text())


def test_a_sweep_runs_python_controllers_on_its_threads_with_the_same_rows():
    reg = snet.Registry()
    snet.register(chemotaxis.RunAndTumble, into=reg)
    s = snet.Scenario.from_toml(chemotaxis.SCENARIO, registry=reg)
    vary = {"robots[0].params.tumble": [0.15, 0.25, 0.4]}
    one = snet.sweep(s, vary, seeds=2, jobs=1)
    two = snet.sweep(s, vary, seeds=2, jobs=2)
    pd.testing.assert_frame_equal(one, two)
    # Every run's robot reaches the 80-isotherm, as the example's does.
    assert len(one) == 6 and (one["done"] == 1).all() and (one["final_distance_m"] - 0.75).abs().max() < 0.1
    # A controller that raises fails the sweep with its own exception.
    class Broken(snet.Controller):
        NAME = "broken-in-sweep"

        def decide(self, obs):
            raise RuntimeError("decide failed")

    snet.register(Broken, into=reg)
    bad = snet.Scenario.from_toml(chemotaxis.SCENARIO.replace('"run-and-tumble", params = { tumble = 0.25 }', '"broken-in-sweep"'), registry=reg)
    with pytest.raises(RuntimeError, match="decide failed"):
        snet.sweep(bad, {"time_limit": [1.0, 2.0]}, seeds=1, jobs=2)
