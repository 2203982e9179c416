"""Parameter studies: every combination of a grid of scene keys, one row per case (docs/python.md).

    frame = flexlink.study(scene, grid={"mechanism.drive.omega": [50, 100, 150],
                                        "mechanism.links.coupler.mass_points": [9, 13]})

    frame = flexlink.study(scene, grid={"mechanism.drive.omega": [50, 100, 150]}, analysis="steady")

analysis="run" runs each case to its end (flexlink.run); "steady" computes each case's periodic
steady state at its constant crank speed and its Floquet multipliers (flexlink.steady); "fatigue"
each case's safety factor and life (flexlink.fatigue).
Cases run in local processes (executor=None: one per core), in any concurrent.futures executor,
or on a Dask cluster (a distributed.Client). Each case starts from the same scene with its values
set like --set, so its numbers do not depend on where or in which order it ran; only the
`seconds` column (its wall time) does. A case that fails is a row whose `error` holds the message;
it never stops the others.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
import concurrent.futures as cf
import itertools
import math
import numbers
import multiprocessing
import os
import signal
import time

from . import _flexlink

__all__ = ["study", "run_cases"]

ANALYSES = ("run", "steady", "fatigue")


def _result_columns(summary_links: Mapping) -> dict:
    out = {}
    for link, x in summary_links.items():
        if x.get("rigid"):
            continue
        if "max_abs_stress" in x:
            out[f"{link}.max_abs_stress"] = x["max_abs_stress"]
        out[f"{link}.max_abs_deflection"] = x["max_abs_deflection"]
    return out


def _steady_columns(summary: Mapping) -> dict:
    """A steady case's row: per elastic link its peaks and rho, then rho and the verdict; at a
    resonant speed (no periodic solution) the verdict and multipliers only, and the reason as error."""
    out = {}
    resonant = "error" in summary
    for link, x in summary["links"].items():
        if x.get("rigid"):
            continue
        if not resonant:
            if "max_abs_stress" in x:
                out[f"{link}.max_abs_stress"] = x["max_abs_stress"]
            out[f"{link}.max_abs_deflection"] = x["max_abs_deflection"]
        out[f"{link}.rho"] = x["rho"]
    out["rho"] = summary["rho"]
    out["verdict"] = summary["verdict"]
    out["error"] = summary.get("error")
    return out


def _fatigue_columns(summary: Mapping) -> dict:
    """A fatigue case's row (flexlink.fatigue's summary): per assessed link its smallest safety
    factor, critical point and life (inf: infinite life; missing: no life at that speed), then the
    verdict."""
    out = {}
    for link, x in summary["links"].items():
        if not x.get("assessed", True):
            continue
        has_life = "no_life" not in x
        infinite = has_life and x["infinite_life"]
        out[f"{link}.min_safety_factor"] = x["min_safety_factor"] if has_life else None
        if has_life and out[f"{link}.min_safety_factor"] is None:  # no alternating stress at all
            out[f"{link}.min_safety_factor"] = math.inf
        out[f"{link}.critical_point"] = x["critical_point"] if has_life else None
        out[f"{link}.life_revolutions"] = math.inf if infinite else x["life_revolutions"] if has_life else None
        out[f"{link}.life_hours"] = math.inf if infinite else x["life_hours"] if has_life else None
    out["verdict"] = summary["verdict"]
    return out


def run_cases(scene_core: _flexlink.Scene, keys: Sequence[str], cases: Sequence[tuple[int, tuple]],
              analysis: str = "run", steps_per_rev: int = 0) -> list[dict]:
    """Runs cases (index, values) of a study in this process; one dict per case. Workers call this."""
    rows = []
    for index, values in cases:
        start = time.perf_counter()
        row = {"case": index}
        try:
            scene = scene_core.copy()
            scene.set_overrides([_flexlink.Scene.override_text(k, v) for k, v in zip(keys, values)])
            if analysis == "steady":
                row.update(_steady_columns(_flexlink.steady(scene, steps_per_rev, False).summary))
            elif analysis == "fatigue":
                row.update(_fatigue_columns(_flexlink.fatigue(scene, steps_per_rev)["summary"]))
                row["error"] = None
            else:
                data = _flexlink.run(scene, False, False)
                row.update(_result_columns(data.summary["links"]))
                row["error"] = None
        except _flexlink.Error as e:
            row["error"] = str(e)
        except Exception as e:  # a bad grid value (TypeError), out of memory, ...: the case's own failure
            row["error"] = f"{type(e).__name__}: {e}"
        row["seconds"] = time.perf_counter() - start
        rows.append(row)
    return rows


def _ignore_sigint():
    # Ctrl-C reaches the whole process group; the parent stops the study and ends the workers.
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _local_workers() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def _is_dask_client(executor) -> bool:
    return type(executor).__module__.split(".")[0] == "distributed" and hasattr(executor, "scheduler_info")


def _end_pool(pool: cf.ProcessPoolExecutor) -> None:
    """Ends a process pool now: pending cases cancelled, running workers terminated and reaped."""
    # concurrent.futures keeps its worker processes in _processes (pid -> Process) and offers no
    # public way to stop a running task; without them, shutdown() would wait for every running case.
    processes = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for p in processes:
        if p.is_alive():
            p.terminate()
    for p in processes:
        p.join(5)
        if p.is_alive():
            p.kill()
            p.join()


def study(scene, grid: Mapping[str, Sequence], analysis: str = "run", executor=None, *,
          chunksize: int | None = None, workers: int | None = None, steps_per_rev: int | None = None):
    """Runs every combination of the grid's values and returns one pandas DataFrame.

    scene     a flexlink.Scene (not changed)
    grid      {"key.path": [values...]}: keys as --set takes them, values set like Scene.set
    analysis  "run" (a transient run per case); "steady" (the periodic steady state at the case's
              constant crank speed and its Floquet multipliers, like flexlink.steady)
    executor  None: local processes, `workers` of them (default: one per core); a
              concurrent.futures.Executor; or a Dask distributed.Client
    chunksize cases per task (default: about four tasks per worker, at most 64 cases a task)
    steps_per_rev  "steady" only: time steps per revolution (default: the scene's dt, rounded)

    Columns: the grid keys (one per key, in grid order), then per elastic link
    "<link>.max_abs_stress" (Pa, when stress is recorded) and "<link>.max_abs_deflection" (m), the
    peaks over every computed step as in summary.json; "seconds" (the case's wall time) and
    "error" (the message of a case that failed, else missing). Rows follow the grid's product order.
    Result columns are pandas' nullable Float64: a failed case has missing values, never NaN.
    "steady" adds "<link>.rho" per elastic link and "rho", "verdict" (text) after the link columns;
    its peaks are over the steady revolution (steady's summary.json). A resonant case keeps its
    rho and verdict, has no peaks, and its error says why.
    "fatigue" (flexlink.fatigue, docs/fatigue.md): per assessed link "<link>.min_safety_factor",
    "<link>.critical_point", "<link>.life_revolutions", "<link>.life_hours" (inf: infinite life;
    missing: no life at that speed, unstable), then "verdict"; a resonant case's error says why.
    """
    from . import Scene  # the package's Scene wrapper

    if not isinstance(scene, Scene):
        raise TypeError(f"study takes a flexlink.Scene, not a {type(scene).__name__}")
    if analysis not in ANALYSES:
        raise ValueError(f"analysis must be one of {', '.join(ANALYSES)}, not {analysis!r}")
    if steps_per_rev is not None and analysis not in ("steady", "fatigue"):
        raise ValueError("steps_per_rev is an option of analysis='steady' and 'fatigue'")
    from . import _steps_per_rev
    spr = _steps_per_rev(steps_per_rev)
    if not isinstance(grid, Mapping) or not grid:
        raise ValueError("grid must be a non-empty mapping of scene keys to lists of values")
    keys = [str(k) for k in grid]
    axes = []
    for k in keys:
        values = grid[k]
        if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
            raise ValueError(f"grid[{k!r}] must be a list of values, not {values!r}")
        values = list(values.tolist() if hasattr(values, "tolist") else values)
        if not values:
            raise ValueError(f"grid[{k!r}] has no values")
        axes.append(values)
    cases = list(enumerate(itertools.product(*axes)))
    core = scene._core

    if executor is None:
        n_workers = workers or _local_workers()
    elif _is_dask_client(executor):
        n_workers = max(1, sum(w.get("nthreads", 1) for w in executor.scheduler_info()["workers"].values()))
    else:
        n_workers = getattr(executor, "_max_workers", None) or _local_workers()
    if chunksize is None:
        chunksize = max(1, min(64, math.ceil(len(cases) / (4 * n_workers))))
    elif isinstance(chunksize, bool) or not isinstance(chunksize, numbers.Integral):
        raise TypeError(f"chunksize must be a whole number of cases, not {chunksize!r}")
    elif chunksize < 1:
        raise ValueError(f"chunksize must be at least 1 case a task, found {chunksize}")
    chunks = [cases[i:i + chunksize] for i in range(0, len(cases), chunksize)]

    rows: list[dict] = []
    if executor is None and n_workers == 1:
        for chunk in chunks:
            rows.extend(run_cases(core, keys, chunk, analysis, spr))
    elif executor is None:
        context = multiprocessing.get_context("forkserver")
        pool = cf.ProcessPoolExecutor(max_workers=min(n_workers, len(chunks)), mp_context=context,
                                      initializer=_ignore_sigint)
        try:
            futures = [pool.submit(run_cases, core, keys, chunk, analysis, spr) for chunk in chunks]
            for f in cf.as_completed(futures):
                rows.extend(f.result())
        except BaseException:
            _end_pool(pool)
            raise
        pool.shutdown(wait=True)
    elif _is_dask_client(executor):
        import distributed

        futures = [executor.submit(run_cases, core, keys, chunk, analysis, spr, pure=False) for chunk in chunks]
        try:
            for f in distributed.as_completed(futures):
                rows.extend(f.result())
        except BaseException:
            executor.cancel(futures)
            raise
    else:
        futures = [executor.submit(run_cases, core, keys, chunk, analysis, spr) for chunk in chunks]
        try:
            for f in cf.as_completed(futures):
                rows.extend(f.result())
        except BaseException:
            for f in futures:
                f.cancel()
            raise
    return _frame(keys, axes, cases, rows)


def _frame(keys, axes, cases, rows):
    import pandas as pd

    by_case = {r["case"]: r for r in rows}
    result_columns: list[str] = []
    for index, _ in cases:
        for c in by_case[index]:
            if c not in ("case", "error", "seconds") and c not in result_columns:
                result_columns.append(c)
    data = {}
    for j, k in enumerate(keys):
        data[k] = [values[j] for _, values in cases]
    for c in result_columns:
        values = [by_case[i].get(c) for i, _ in cases]
        text = c == "verdict"  # the steady verdict
        data[c] = pd.array(values, dtype="string" if text else "Float64")
    data["seconds"] = [by_case[i]["seconds"] for i, _ in cases]
    data["error"] = pd.array([by_case[i]["error"] for i, _ in cases], dtype="string")
    return pd.DataFrame(data)
