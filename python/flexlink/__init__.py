"""flexlink: kineto-elastodynamics of planar linkages with flexible links, from Python.

    import flexlink
    scene = flexlink.load("input/vesal_fourbar.yaml")
    scene.set("time.steps", 3000)              # like --set time.steps=3000
    result = flexlink.run(scene)               # numpy arrays, the numbers of the CLI's CSV files
    result.deflection[:, 0], result.to_pandas("stress")
    frame = flexlink.study(scene, grid={"mechanism.drive.alpha": [0.5, 0.85, 1.2]})
    # at constant speed (drive: {law: constant_speed}): flexlink.steady, modes, sweep

Scenes are read and checked by the same code as the CLI; bad input raises SceneError with the
CLI's message (file:line:col where there is a file). docs/python.md describes the whole API.
"""
from __future__ import annotations

from collections.abc import Mapping
import math
import numbers
import os

from . import _flexlink
from ._flexlink import Error, KinematicsError, NumericalError, SceneError, __version__

__all__ = ["Error", "SceneError", "KinematicsError", "NumericalError", "Scene", "Result", "SteadyResult", "load",
           "run", "study", "steady", "modes", "sweep", "rpm", "speed_range", "__version__",
           "fatigue", "FatigueResult"]


class Scene:
    """A checked scene: what a YAML file (or a dict of its keys) says, plus the overrides set since.

    Every change is checked at once, as the CLI checks a file with --set: a bad key or value raises
    SceneError and leaves the scene as it was. Scenes pickle (they carry their text, not a path), so
    they travel to worker processes and Dask workers.
    """

    __slots__ = ("_core",)

    def __init__(self, core: _flexlink.Scene):
        self._core = core

    @classmethod
    def load(cls, path: str | os.PathLike) -> "Scene":
        """Reads and checks a scene file (what `flexlink validate` checks, short of walking the motion)."""
        return cls(_flexlink.Scene.load(os.fspath(path)))

    @classmethod
    def from_dict(cls, scene: Mapping, name: str = "<dict>") -> "Scene":
        """A scene from its YAML keys as nested dicts and lists, with the same checks and messages
        as a file; errors name `name` and the key instead of file:line:col."""
        if not isinstance(scene, Mapping):
            raise TypeError(f"a scene is a mapping of its keys, not a {type(scene).__name__}")
        return cls(_flexlink.Scene.from_dict(_plain(scene), name))

    def set(self, key: str, value) -> "Scene":
        """Sets one key like `--set key=value` and checks the scene; returns the scene.

        A str value is used as the text after '=' (so "3000" and 3000 mean the same); other values
        (numbers, booleans, lists, dicts) are written as YAML."""
        return self.update({key: value})

    def update(self, values: Mapping) -> "Scene":
        """Sets several keys at once (in order) and checks the scene once; returns the scene."""
        if not isinstance(values, Mapping):
            raise TypeError(f"update takes a mapping of keys to values, not {type(values).__name__}")
        texts = [_flexlink.Scene.override_text(str(k), _plain(v)) for k, v in values.items()]
        self._core.set_overrides(texts)
        return self

    def override(self, text: str) -> "Scene":
        """Applies one override written exactly as --set takes it ("time.steps=3000")."""
        self._core.set_overrides([str(text)])
        return self

    def copy(self) -> "Scene":
        return Scene(self._core.copy())

    def validate(self) -> None:
        """What `flexlink validate` does: every check, then the rigid motion at every step (a linkage
        that cannot assemble during the motion raises KinematicsError)."""
        self._core.validate()

    @property
    def file(self) -> str:
        """The file the scene was read from, or the name given to from_dict."""
        return self._core.file

    @property
    def overrides(self) -> list[str]:
        """The overrides applied so far, as --set would take them ("key=value")."""
        return list(self._core.overrides)

    def __reduce__(self):
        return (Scene, (self._core,))

    def __repr__(self) -> str:
        extra = "".join(f" --set {o}" for o in self._core.overrides)
        return f"<flexlink.Scene {self._core.file}{extra}>"


class Result:
    """One run recorded in memory: the rows the CLI writes to its CSV files, as numpy arrays.

    time (n,), deflection and moment (n, columns), stress (n, stress columns), reactions (n, 2 per
    hinge) and torque (n,), each None when the scene's output.fields leaves the field out. The
    arrays are read-only views on the run's memory (torque and reactions share reactions.csv's
    block); columns[field] names them as the CSV header does. summary holds summary.json's keys.
    loads (n, loads.csv's columns): the drive torque and its parts, the process loads, the springs
    and their energy, when the mechanism has loads or springs (None otherwise).
    """

    __slots__ = ("_data", "time", "deflection", "moment", "stress", "reactions", "torque", "loads", "columns",
                 "summary")

    def __init__(self, data: _flexlink.RunData):
        self._data = data
        arrays = data.arrays
        self.columns = dict(data.columns)
        self.summary = data.summary
        self.time = arrays["time"]
        self.deflection = arrays.get("deflection")
        self.moment = arrays.get("moment")
        self.stress = arrays.get("stress")
        self.loads = arrays.get("loads")
        block = arrays.get("reactions")
        self.torque = None if block is None else block[:, 0]
        self.reactions = None if block is None else block[:, 1:]
        if block is not None:
            self.columns["reactions"] = self.columns["reactions"][1:]

    def to_pandas(self, field: str | None = None):
        """field "deflection", "moment", "stress", "reactions" or "loads": that CSV file as a DataFrame (same
        columns, "t" first; reactions has "T" after "t"). Without a field: one frame indexed by t
        with two column levels (field, column)."""
        import pandas as pd

        fields = [f for f in ("deflection", "moment", "stress", "reactions", "loads") if f in self.columns]
        if field is None:
            frames = {f: self.to_pandas(f).set_index("t") for f in fields}
            return pd.concat(frames, axis=1, names=["field", "column"])
        if field not in fields:
            raise KeyError(f"no {field} in this result (recorded: {', '.join(fields) or 'nothing'})")
        arrays = self._data.arrays
        columns = list(self._data.columns[field])
        frame = pd.DataFrame(arrays[field], columns=columns, copy=False)
        frame.insert(0, "t", arrays["time"])
        return frame

    def __repr__(self) -> str:
        return (f"<flexlink.Result {self.summary['scene']}: {len(self.time)} recorded steps, "
                f"{self.summary['dofs']} DOFs>")


def _plain(value):
    """Scene values as the compiled module takes them (mappings as dicts)."""
    if isinstance(value, Mapping) and not isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def load(path: str | os.PathLike) -> Scene:
    """Reads and checks a scene file; see Scene.load."""
    return Scene.load(path)


def run(scene: Scene, force: bool = False) -> Result:
    """Runs the scene to its end like `flexlink run` (without writing files) and returns its Result.

    Refuses, like the CLI, a conditionally stable integrator whose step exceeds its stable step
    unless force=True. The GIL is released during the run."""
    if not isinstance(scene, Scene):
        raise TypeError(f"flexlink.run takes a flexlink.Scene, not a {type(scene).__name__}")
    return Result(_flexlink.run(scene._core, force, True))


# ---------------------------------------------------------------------------------------------
# The constant-speed analyses (docs/analyses.md): the scene's drive must be {law: constant_speed}.

def _count(name: str, value, low: int, high: int | None = None) -> int:
    """An option that is a whole number in [low, high]; TypeError/ValueError naming the option."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be a whole number, not {value!r}")
    value = int(value)
    if value < low or (high is not None and value > high):
        bound = f"from {low} to {high}" if high is not None else f"at least {low}"
        raise ValueError(f"{name} must be {bound}, found {value}")
    return value


def _steps_per_rev(value) -> int:
    return 0 if value is None else _count("steps_per_rev", value, 1)


def _scene_core(scene, what: str):
    if not isinstance(scene, Scene):
        raise TypeError(f"flexlink.{what} takes a flexlink.Scene, not a {type(scene).__name__}")
    return scene._core


class SteadyResult(Result):
    """The periodic steady cycle at the scene's constant crank speed (`flexlink steady`), one
    revolution recorded in memory: the rows the CLI writes to steady's CSV files, as numpy arrays.

    The arrays and columns are a Result's (time from 0 to the period T; deflection, moment, stress,
    reactions, torque as the scene's output keys select), plus crank_deg (n,): the crank angle of
    each row, theta0 + omega t in degrees in [0, 360). summary holds steady's summary.json keys; rho
    (the largest Floquet multiplier's modulus), verdict and residual are its top-level ones, links
    its per-link peaks, and peaks() the same as a DataFrame.
    """

    __slots__ = ("crank_deg",)

    def __init__(self, data: _flexlink.RunData):
        super().__init__(data)
        self.crank_deg = data.arrays.get("crank_deg")

    @property
    def rho(self) -> float:
        return self.summary["rho"]

    @property
    def verdict(self) -> str:
        return self.summary["verdict"]

    @property
    def residual(self) -> float:
        return self.summary["residual"]

    @property
    def links(self) -> dict:
        return self.summary["links"]

    def peaks(self):
        """One row per elastic link: max_abs_deflection (m) at point (station) and crank_deg,
        max_abs_stress (Pa) at stress_point and stress_crank_deg (when stress is recorded), the
        link's rho and verdict; as in summary.json."""
        import pandas as pd

        rows = {name: x for name, x in self.links.items() if not x.get("rigid")}
        return pd.DataFrame.from_dict(rows, orient="index").rename_axis("link")

    def __repr__(self) -> str:
        return (f"<flexlink.SteadyResult {self.summary['scene']}: omega {self.summary['omega']:.6g} rad/s, "
                f"{len(self.time)} rows, rho {self.rho:.6g} ({self.verdict})>")


def steady(scene: Scene, steps_per_rev: int | None = None) -> SteadyResult:
    """The periodic steady state at the scene's constant crank speed, like `flexlink steady`: the
    one-revolution cycle by shooting and its Floquet verdict (docs/analyses.md).

    steps_per_rev: time steps per revolution (default: the scene's dt, rounded to a whole number per
    revolution, at least 16), like --steps-per-rev. A scene whose drive is not constant_speed raises
    SceneError naming drive.law. A resonant speed (no periodic solution) raises NumericalError; the
    exception's `summary` attribute holds the multipliers' verdict per link. The GIL is released
    during the analysis; Ctrl-C raises KeyboardInterrupt after a whole step."""
    data = _flexlink.steady(_scene_core(scene, "steady"), _steps_per_rev(steps_per_rev), True)
    if "error" in data.summary:
        error = NumericalError(data.summary["error"])
        error.summary = data.summary
        raise error
    return SteadyResult(data)


def _frame(columns, values, fixed: int, extra=None):
    """A DataFrame of a CSV's numeric table: the first `fixed` columns float64 (never missing), the
    others nullable Float64, missing (pd.NA) where the CSV has an empty field; extra = (position,
    name, list) inserts a text column."""
    import pandas as pd

    data = {}
    for j, name in enumerate(columns):
        column = values[:, j]
        data[name] = column.copy() if j < fixed else pd.array(column, dtype="Float64")
    frame = pd.DataFrame(data)
    if extra is not None:
        at, name, texts = extra
        frame.insert(at, name, pd.array(texts, dtype="string"))
    return frame


class FatigueResult:
    """`flexlink fatigue` in memory (docs/fatigue.md): `summary`, the keys of its summary.json (per
    link `min_safety_factor`, `critical_point`, `critical_fibre`, `damage_per_revolution`,
    `life_revolutions`, `life_hours`, `yield_safety_factor`, ...; None where summary.json has null),
    and `points`, a DataFrame with fatigue.csv's columns (inf where the CSV field is empty: infinite
    life, no alternating stress)."""

    def __init__(self, data):
        import pandas as pd

        self.summary = data["summary"]
        points = pd.DataFrame(data["points"])
        points["link"] = points["link"].astype("string")
        points["fibre"] = points["fibre"].astype("string")
        points["cycles"] = points["cycles"].astype("int64")
        self.points = points

    def __repr__(self):
        return (f"<flexlink.FatigueResult {self.summary['scene']}: omega {self.summary['omega']:.6g} rad/s, "
                f"{len(self.points)} points, mean stress {self.summary['mean_stress']}>")


def fatigue(scene: Scene, steps_per_rev: int | None = None) -> FatigueResult:
    """Fatigue life and safety factors of every elastic link from its steady cycle, like
    `flexlink fatigue` (docs/fatigue.md): the same numbers as its fatigue.csv and summary.json.
    A link without a fatigue property it needs raises SceneError naming the key; a resonant speed
    raises NumericalError; a parametrically unstable link has `life` None and `no_life` (the reason)
    in its summary and no points. The GIL is released during the analysis; Ctrl-C raises
    KeyboardInterrupt after a whole step."""
    return FatigueResult(_flexlink.fatigue(_scene_core(scene, "fatigue"), _steps_per_rev(steps_per_rev)))


def modes(scene: Scene, modes: int = 3, angles: int = 72):
    """Natural frequencies of every elastic link frozen at `angles` crank angles over one
    revolution, like `flexlink modes` (docs/analyses.md): a DataFrame equal to modes.csv (crank_deg,
    t, then "<link>.omega<i>" in rad/s, or "<a+b+c>.omega<i>" for the coupled system of
    finite-element links that share hinges; nullable Float64, missing where the CSV has an empty
    field).

    frame.attrs["limits"]: a DataFrame indexed by those columns with omega_min and omega_max over
    the revolution (summary.json's per-link and "coupled" lists); frame.attrs["summary"]:
    summary.json's keys.
    modes: frequencies per link (1 to 1000); angles: 1 to 100000. The GIL is released."""
    import pandas as pd

    core = _scene_core(scene, "modes")
    d = _flexlink.modes(core, _count("modes", modes, 1, 1000), _count("angles", angles, 1, 100000))
    frame = _frame(d["columns"], d["values"], 2)
    summary = d["summary"]
    limits = {}
    for link, x in [*summary["links"].items(), *summary.get("coupled", {}).items()]:
        for i, (lo, hi) in enumerate(zip(x.get("omega_min", []), x.get("omega_max", []))):
            limits[f"{link}.omega{i + 1}"] = {"omega_min": lo, "omega_max": hi}
    frame.attrs["limits"] = pd.DataFrame.from_dict(limits, orient="index", columns=["omega_min", "omega_max"])
    frame.attrs["summary"] = summary
    return frame


def rpm(speeds):
    """Crank speeds in rpm as rad/s (pi/30 per rpm, the factor the CLI's "...rpm" ranges use): a
    float for a number, a numpy array for a list or array."""
    import numpy as np

    factor = math.pi / 30
    if _is_number(speeds):
        return factor * float(speeds)
    return factor * _numbers_array(speeds, "rpm() takes a number of rpm or a list or array of them")


def _is_number(x) -> bool:
    """A real number: not a bool (True is no speed), not None, not a string."""
    import numpy as np

    return isinstance(x, (numbers.Real, np.integer, np.floating)) and not isinstance(x, (bool, np.bool_))


def _numbers_array(values, what: str):
    """values (a list, tuple, range or array of real numbers) as a float64 array; TypeError naming
    the first value that is not one (a string, a bool, None), or when values is not a sequence."""
    import numpy as np

    if isinstance(values, np.ndarray):
        if values.dtype.kind not in "iuf":
            raise TypeError(f"{what}, not an array of {values.dtype}")
        return values.astype(np.float64)
    if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
        raise TypeError(f"{what}, not {values!r}")
    items = list(values)
    for i, x in enumerate(items):
        if isinstance(x, (list, tuple, np.ndarray)):  # nested: the caller's shape check names it
            try:
                return np.asarray(items, dtype=np.float64)
            except (TypeError, ValueError):
                raise TypeError(f"{what}: item {i} is {x!r}") from None
        if not _is_number(x):
            raise TypeError(f"{what}: item {i} is {x!r}, not a number")
    return np.array([float(x) for x in items], dtype=np.float64)


def speed_range(text: str):
    """The speeds of the CLI's --speed FROM:TO:STEP (rad/s) or FROM:TO:STEPrpm, as a numpy array
    (the very doubles `flexlink sweep --speed` uses); SceneError naming --speed for a bad range."""
    import numpy as np

    return np.array(_flexlink.speed_range(str(text)), dtype=np.float64)


def sweep(scene: Scene, speeds, jobs: int | None = None, steps_per_rev: int | None = None, modes: int = 3,
          angles: int = 72):
    """Steady state, Floquet verdict and frozen frequencies at every speed, like `flexlink sweep`:
    a DataFrame equal to sweep.csv, one row per speed in the order given (omega, rpm, rho, verdict,
    then per elastic link its peaks, the crank angles of the peaks, rho and the frequency bands).

    speeds: crank speeds in rad/s (a list or 1-D array of positive numbers; rpm() converts,
    speed_range() takes the CLI's FROM:TO:STEP text). jobs: threads (default: every core; the
    frame does not depend on it). steps_per_rev, modes, angles as for steady() and modes().
    Peaks at a resonant speed are missing (pd.NA). The GIL is released; Ctrl-C raises
    KeyboardInterrupt after a whole step."""
    import numpy as np

    core = _scene_core(scene, "sweep")
    if isinstance(speeds, (str, bytes)):
        raise TypeError("speeds must be a list or array of crank speeds in rad/s (speed_range() reads "
                        "the CLI's FROM:TO:STEP text)")
    if _is_number(speeds) or (isinstance(speeds, np.ndarray) and speeds.ndim == 0):
        raise TypeError(f"speeds must be a list or array of crank speeds in rad/s, not the number {speeds!r} "
                        f"(write [{speeds!r}])")
    values = _numbers_array(speeds, "speeds must be a list or array of numbers (crank speeds in rad/s)")
    if values.ndim != 1 or values.size == 0:
        raise ValueError(f"speeds must be a non-empty 1-D list of crank speeds, found shape {values.shape}")
    if values.size > 100000:
        raise ValueError(f"speeds has {values.size} values (at most 100000)")
    bad = ~(np.isfinite(values) & (values > 0))
    if bad.any():
        i = int(np.argmax(bad))
        raise ValueError(f"speeds[{i}] = {values[i]!r}: every crank speed must be a positive finite number (rad/s)")
    jobs = 0 if jobs is None else _count("jobs", jobs, 0)
    d = _flexlink.sweep(core, values.tolist(), jobs, _steps_per_rev(steps_per_rev),
                        _count("modes", modes, 1, 1000), _count("angles", angles, 1, 100000))
    frame = _frame(d["columns"], d["values"], 2, (3, "verdict", d["verdict"]))
    frame.attrs["jobs"] = d["jobs"]
    return frame


from .study import study  # noqa: E402  (study uses Scene and run)
