"""flexlink: kineto-elastodynamics of planar linkages with flexible links, from Python.

    import flexlink
    scene = flexlink.load("input/vesal_fourbar.yaml")
    scene.set("time.steps", 3000)              # like --set time.steps=3000
    result = flexlink.run(scene)               # numpy arrays, the numbers of the CLI's CSV files
    result.deflection[:, 0], result.to_pandas("stress")
    frame = flexlink.study(scene, grid={"mechanism.drive.alpha": [0.5, 0.85, 1.2]})

Scenes are read and checked by the same code as the CLI; bad input raises SceneError with the
CLI's message (file:line:col where there is a file). docs/python.md describes the whole API.
"""
from __future__ import annotations

from collections.abc import Mapping
import os

from . import _flexlink
from ._flexlink import Error, KinematicsError, NumericalError, SceneError, __version__

__all__ = ["Error", "SceneError", "KinematicsError", "NumericalError", "Scene", "Result", "load", "run",
           "study", "steady", "modes", "sweep", "__version__"]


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
    """

    __slots__ = ("_data", "time", "deflection", "moment", "stress", "reactions", "torque", "columns", "summary")

    def __init__(self, data: _flexlink.RunData):
        self._data = data
        arrays = data.arrays
        self.columns = dict(data.columns)
        self.summary = data.summary
        self.time = arrays["time"]
        self.deflection = arrays.get("deflection")
        self.moment = arrays.get("moment")
        self.stress = arrays.get("stress")
        block = arrays.get("reactions")
        self.torque = None if block is None else block[:, 0]
        self.reactions = None if block is None else block[:, 1:]
        if block is not None:
            self.columns["reactions"] = self.columns["reactions"][1:]

    def to_pandas(self, field: str | None = None):
        """field "deflection", "moment", "stress" or "reactions": that CSV file as a DataFrame (same
        columns, "t" first; reactions has "T" after "t"). Without a field: one frame indexed by t
        with two column levels (field, column)."""
        import pandas as pd

        fields = [f for f in ("deflection", "moment", "stress", "reactions") if f in self.columns]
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


def _not_here(analysis: str):
    raise NotImplementedError(f"flexlink.{analysis}: the {analysis} analysis is not part of this flexlink build")


def steady(scene: Scene, *args, **kwargs):
    """The periodic steady state and its Floquet multipliers (not in this build yet)."""
    _not_here("steady")


def modes(scene: Scene, *args, **kwargs):
    """Frozen-configuration natural frequencies (not in this build yet)."""
    _not_here("modes")


def sweep(scene: Scene, *args, **kwargs):
    """A speed sweep of the steady state (not in this build yet)."""
    _not_here("sweep")


from .study import study  # noqa: E402  (study uses Scene and run)
