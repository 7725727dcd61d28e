"""snet from Python: Smart Sensor Network (S-Net) scenarios, simulations and sweeps.

The simulator is snet's own Rust code (``snet._snet``); this module gives it Python shapes:
snapshots as NumPy arrays, metrics as dicts, sweeps as pandas DataFrames (through a pyarrow
table, no CSV in between), and controllers written in Python.

    import snet
    s = snet.Scenario.from_toml("scenarios/thesis-5.1-onboard.toml")
    s = s.with_number("robots[0].max_speed", 2.0)   # the paths of ``snet sweep --vary``
    sim = snet.Simulation(s)
    sim.step(100)
    snap = sim.snapshot()                            # dict of NumPy arrays
    sim.run()
    sim.metrics()                                    # list of per-robot dicts

A controller is a class declared once, like a Rust behaviour: ``NAME``, ``SUMMARY``,
``PARAMS`` (name -> ``param(default, min, max, unit, summary)``) and ``TASK`` (what the
run's physical limit measures: ``"reach-source"``, ``"reach-hottest"``, ``"final-place"`` or
``"open"``). Register it with :func:`register`; scenarios then name it as ``behaviour``.
``decide(observation)`` returns primitive names (see :class:`Controller`).
"""

from __future__ import annotations

import json
import os
from typing import Dict, Iterable, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _snet
from ._snet import Observation, Registry, ScenarioError, SimulationError

__all__ = [
    "Controller",
    "Observation",
    "Registry",
    "Scenario",
    "ScenarioError",
    "Simulation",
    "SimulationError",
    "PRIMITIVES",
    "golden_digest",
    "param",
    "register",
    "registry",
    "sweep",
]

__version__ = _snet.__version__

#: The primitive names a controller's ``decide`` may return (thesis §2.1), and ``"done"``.
PRIMITIVES = ("go-forward", "go-backward", "stop-go", "turn-ccw", "turn-cw", "stop-turn", "done")

#: The registry scenarios validate against unless told otherwise: snet's behaviours and the
#: controllers given to :func:`register`.
registry = Registry()


def param(default: float, min: float, max: float, unit: str = "1", summary: str = "") -> tuple:
    """One controller parameter's declaration: its default, valid range ``[min, max]``, unit."""
    return (float(default), float(min), float(max), str(unit), str(summary))


class Controller:
    """Base class of a controller written in Python.

    The simulator makes one instance per robot that runs it, ``cls(params, robot)``:
    ``params`` maps each declared parameter to the scenario's value (its default where the
    scenario gives none), ``robot`` is the robot's index. Every step it calls
    ``decide(observation)`` with an :class:`Observation` (``x``, ``y``, ``heading`` of the
    pose estimate, ``onboard`` readings ``(+x, +y, -x, -y)``, ``home`` readings or ``None``,
    ``sensor_offset``, ``time``, ``robot``) and applies the returned primitive names in order
    (at most four, see :data:`PRIMITIVES`); returning ``"done"`` among them ends the task.
    """

    NAME: str = ""
    SUMMARY: str = ""
    PARAMS: Mapping[str, tuple] = {}
    TASK: str = "open"

    def __init__(self, params: Dict[str, float], robot: int):
        self.params = dict(params)
        self.robot = robot

    def decide(self, observation: Observation) -> Sequence[str]:  # pragma: no cover - abstract
        raise NotImplementedError("a Controller subclass must define decide(observation)")


def register(cls: type, into: Optional[Registry] = None) -> type:
    """Registers controller class ``cls`` (into :data:`registry` by default); returns it, so
    it can decorate the class."""
    target = registry if into is None else into
    name = getattr(cls, "NAME", "")
    if not isinstance(name, str) or not name:
        raise ValueError(f"{cls.__name__}: NAME must be the behaviour's name (kebab-case)")
    params = []
    for pname, spec in dict(getattr(cls, "PARAMS", {})).items():
        spec = tuple(spec)
        if not 3 <= len(spec) <= 5:
            raise ValueError(f"{name}: PARAMS[{pname!r}] must be param(default, min, max, unit, summary)")
        default, lo, hi = (float(x) for x in spec[:3])
        unit = str(spec[3]) if len(spec) > 3 else "1"
        summary = str(spec[4]) if len(spec) > 4 else ""
        params.append((str(pname), default, lo, hi, unit, summary))
    target.register(name, str(getattr(cls, "SUMMARY", "")), params, str(getattr(cls, "TASK", "open")), cls)
    return cls


class Scenario:
    """A validated scenario (the TOML format of ``snet validate``; ``snet schema`` has its JSON
    Schema). Errors are :class:`ScenarioError` with ``file``, ``field`` and ``reason``."""

    def __init__(self, native: "_snet.Scenario"):
        self._native = native

    @classmethod
    def from_toml(cls, path_or_text: Union[str, os.PathLike], registry: Optional[Registry] = None) -> "Scenario":
        """A scenario from a file path or from TOML text."""
        reg = globals()["registry"] if registry is None else registry
        text, file = _text_of(path_or_text)
        return cls(_snet.Scenario.from_toml(text, file, reg))

    def with_number(self, path: str, value: float) -> "Scenario":
        """This scenario with the number at ``path`` set (the paths of ``snet sweep --vary``)."""
        return Scenario(self._native.with_number(path, float(value)))

    def with_seed(self, seed: int) -> "Scenario":
        """This scenario with another seed."""
        return Scenario(self._native.with_seed(int(seed)))

    def validate(self) -> None:
        """Validates again; raises :class:`ScenarioError` naming the first problem."""
        self._native.validate()

    def to_toml(self) -> str:
        """The canonical TOML text."""
        return self._native.to_toml()

    name = property(lambda self: self._native.name, doc="The scenario's name.")
    seed = property(lambda self: self._native.seed, doc="The scenario's seed.")
    file = property(lambda self: self._native.file, doc="The file it came from.")
    robot_count = property(lambda self: self._native.robot_count, doc="Robots, copies included.")

    def __repr__(self) -> str:
        return repr(self._native)


def golden_digest(scenario: Scenario) -> Tuple[int, int]:
    """The golden trajectory digest of ``scenario`` (the shipped ``thesis-5.1-onboard.toml``):
    ``(trace bytes, digest)``, the pair snet's Rust determinism test and the browser page
    check."""
    return _snet.golden_digest(scenario._native)


def _text_of(path_or_text: Union[str, os.PathLike]) -> Tuple[str, str]:
    if isinstance(path_or_text, os.PathLike) or (
        isinstance(path_or_text, str) and "\n" not in path_or_text and os.path.isfile(path_or_text)
    ):
        path = os.fspath(path_or_text)
        with open(path, encoding="utf-8") as f:
            return f.read(), path
    if isinstance(path_or_text, str) and "=" in path_or_text:
        return path_or_text, "<text>"
    raise ScenarioError(f"{path_or_text}: no such file (and not TOML text)")


def _array(col: tuple) -> np.ndarray:
    data, dtype, shape = col
    return np.frombuffer(data, dtype=np.dtype(dtype)).reshape(shape)


class Simulation:
    """One run of a scenario: the fixed-step loop of thesis §2.4, with the scenario's
    controllers (snet's and Python's). ``threads``: the S-Net layers' thread count (0: every
    core); the results are the same for any count."""

    def __init__(self, scenario: Scenario, threads: int = 1):
        self._native = _snet.Simulation(scenario._native, threads)

    def step(self, n: int = 1) -> int:
        """Advances up to ``n`` steps (fewer once the run is over); returns the steps taken."""
        return self._native.step(int(n))

    def run(self) -> "Simulation":
        """Steps until every robot is done or the time limit; returns ``self``."""
        self._native.run()
        return self

    time = property(lambda self: self._native.time, doc="Simulated time, s.")
    steps = property(lambda self: self._native.steps, doc="Steps taken.")
    over = property(lambda self: self._native.over, doc="Whether the run is over.")
    python_decisions = property(
        lambda self: self._native.python_decisions, doc="Decisions made by Python controllers."
    )

    def snapshot(self) -> Dict[str, object]:
        """The current step as NumPy arrays (read-only views of one buffer per column, no
        per-element copy): ``robot_pose`` and ``robot_estimate`` (n×3: x, y, heading),
        ``robot_id``, ``robot_done``; ``selement_position`` (m×2), ``reading`` (NaN: none),
        ``pattern`` (-1: none, 0 black, 1 white), ``arrival`` (NaN: not reached), ``clique``
        (-1: none), ``origin``, ``selement_id``; ``source_position``, ``obstacle`` (centre x,
        y, edge); and ``time``, ``step``, ``world``, ``robot_behaviour``."""
        out: Dict[str, object] = {}
        for k, v in self._native.snapshot_columns().items():
            out[k] = _array(v) if isinstance(v, tuple) and len(v) == 3 and isinstance(v[0], bytes) else v
        return out

    def metrics(self) -> list:
        """Every robot's metrics (``metrics.json``'s ``robots``)."""
        return json.loads(self._native.metrics_json())

    def run_metrics(self) -> dict:
        """The run's metrics (``metrics.json``'s ``run``)."""
        return json.loads(self._native.run_metrics_json())

    def row(self) -> dict:
        """The run's metric columns of a campaign row (``runs.csv``)."""
        return json.loads(self._native.row_json())


def sweep(
    scenario: Scenario,
    vary: Mapping[str, Iterable[float]],
    seeds: int = 1,
    jobs: int = 1,
    master_seed: Optional[int] = None,
):
    """The full factorial of ``vary`` (path -> values, the first slowest) × ``seeds``
    replications, run on ``jobs`` threads: a pandas DataFrame with the rows and columns of
    ``snet sweep``'s ``runs.csv`` for the same design (run, cell, replication, seed, the
    factors, the metrics; NaN where a run has no value). Built through a pyarrow table."""
    import pyarrow as pa

    factors = [(str(p), [float(v) for v in values]) for p, values in vary.items()]
    cols = _snet.sweep_columns(scenario._native, factors, int(seeds), int(jobs), master_seed)
    table = pa.table({name: np.frombuffer(data, dtype=np.dtype(dtype)) for name, data, dtype in cols})
    return table.to_pandas()
