"""flexlink.study: the same frame whatever runs the cases (local processes, threads, a Dask
LocalCluster on the loopback interface), a failing case as one row with its error; for
analysis="run" and "steady" (the damped seed at constant speed, as in test_steady.py)."""
import concurrent.futures as cf

import pandas as pd
import pytest

import flexlink
from conftest import SEED
from test_steady import damped_seed

GRID = {"mechanism.drive.alpha": [0.5, 0.85, 1.2],
        "mechanism.links.coupler.length": [0.8, 0.1, 0.75],  # 0.1: cannot assemble at the start
        "time.steps": [30, 45]}


def numbers(frame):
    """Everything but the wall time, which is the one column that depends on where a case ran."""
    return frame.drop(columns=["seconds"])


@pytest.fixture(scope="module")
def local_frame():
    return flexlink.study(flexlink.load(SEED), GRID)


def test_rows_columns_and_the_failing_cases(local_frame):
    f = local_frame
    assert len(f) == 3 * 3 * 2
    assert list(f.columns[:3]) == list(GRID)
    assert [tuple(r) for r in f[list(GRID)].itertuples(index=False)][:3] == [(0.5, 0.8, 30), (0.5, 0.8, 45),
                                                                              (0.5, 0.1, 30)]
    for link in ("crank", "coupler", "rocker"):
        assert f"{link}.max_abs_stress" in f and f"{link}.max_abs_deflection" in f
    failed = f[f["error"].notna()]
    assert len(failed) == 6 and (failed["mechanism.links.coupler.length"] == 0.1).all()
    assert failed["error"].str.contains("cannot assemble at crank angle 30 deg").all()
    assert failed["coupler.max_abs_stress"].isna().all()  # missing, not NaN
    ok = f[f["error"].isna()]
    assert (ok["coupler.max_abs_stress"] > 0).all() and (ok["seconds"] > 0).all()
    assert str(f["coupler.max_abs_stress"].dtype) == "Float64"


def test_a_case_equals_its_single_run(local_frame):
    row = local_frame.iloc[1]
    scene = flexlink.load(SEED).update({k: row[k] for k in GRID})
    links = flexlink.run(scene).summary["links"]
    for link in ("crank", "coupler", "rocker"):
        assert row[f"{link}.max_abs_stress"] == links[link]["max_abs_stress"]
        assert row[f"{link}.max_abs_deflection"] == links[link]["max_abs_deflection"]


def test_serial_threads_and_chunks_give_the_same_frame(local_frame):
    scene = flexlink.load(SEED)
    serial = flexlink.study(scene, GRID, workers=1)
    pd.testing.assert_frame_equal(numbers(serial), numbers(local_frame), check_exact=True)
    with cf.ThreadPoolExecutor(2) as pool:
        threaded = flexlink.study(scene, GRID, executor=pool, chunksize=1)
    pd.testing.assert_frame_equal(numbers(threaded), numbers(local_frame), check_exact=True)


@pytest.fixture(scope="module")
def dask_client():
    """One Dask LocalCluster (2 processes on the loopback interface) for this file's tests: starting
    one costs seconds."""
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None, worker_dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        yield client


def test_dask_local_cluster_gives_the_same_frame(local_frame, dask_client):
    frame = flexlink.study(flexlink.load(SEED), GRID, executor=dask_client, chunksize=2)
    pd.testing.assert_frame_equal(numbers(frame), numbers(local_frame), check_exact=True)


def test_bad_grids_and_analyses():
    scene = flexlink.load(SEED)
    with pytest.raises(ValueError, match="analysis must be one of"):
        flexlink.study(scene, GRID, analysis="modal")
    with pytest.raises(ValueError, match="has no values"):
        flexlink.study(scene, {"time.steps": []})
    # a value the scene refuses is that case's error, like a linkage that cannot assemble
    f = flexlink.study(scene, {"time.steps": [30, -1, "abc"]}, workers=1)
    assert f["error"].tolist()[1:] == [
        "--set time.steps: 'time.steps': must be between 1 and 2000000000, found '-1'",
        "--set time.steps: 'time.steps': expected a number, found 'abc'"]
    assert pd.isna(f["error"][0])


STEADY_GRID = {"mechanism.drive.omega": [10.0, 20.0, -4.0],  # -4: refused, that case's error
               "mechanism.links.coupler.mass_points": [9, 13]}


@pytest.fixture(scope="module")
def steady_frame():
    return flexlink.study(damped_seed(), STEADY_GRID, analysis="steady", steps_per_rev=64)


def test_steady_study_rows_and_the_failing_case(steady_frame):
    f = steady_frame
    assert len(f) == 6 and list(f.columns[:2]) == list(STEADY_GRID)
    columns = list(f.columns)
    for link in ("crank", "coupler", "rocker"):
        for c in ("max_abs_stress", "max_abs_deflection", "rho"):
            assert str(f[f"{link}.{c}"].dtype) == "Float64"
    assert columns[-4:] == ["rho", "verdict", "seconds", "error"]
    assert str(f["verdict"].dtype) == "string" and str(f["error"].dtype) == "string"
    failed = f[f["error"].notna()]
    assert len(failed) == 2 and (failed["mechanism.drive.omega"] == -4.0).all()
    assert failed["error"].str.contains("the crank speed must be positive").all()
    assert failed["coupler.max_abs_stress"].isna().all() and failed["verdict"].isna().all()
    ok = f[f["error"].isna()]
    assert (ok["verdict"] == "stable").all() and (ok["rho"] < 1).all() and (ok["seconds"] > 0).all()
    # a row is that case's flexlink.steady
    row = f.iloc[3]  # omega 20, 13 mass points: the damped seed itself
    r = flexlink.steady(damped_seed().update({k: row[k] for k in STEADY_GRID}), steps_per_rev=64)
    for link in ("crank", "coupler", "rocker"):
        assert row[f"{link}.max_abs_stress"] == r.links[link]["max_abs_stress"]
        assert row[f"{link}.max_abs_deflection"] == r.links[link]["max_abs_deflection"]
        assert row[f"{link}.rho"] == r.links[link]["rho"]
    assert row["rho"] == r.rho and row["verdict"] == r.verdict


def test_steady_study_same_frame_serial_threads_and_dask(steady_frame, dask_client):
    scene = damped_seed()
    serial = flexlink.study(scene, STEADY_GRID, analysis="steady", steps_per_rev=64, workers=1)
    pd.testing.assert_frame_equal(numbers(serial), numbers(steady_frame), check_exact=True)
    with cf.ThreadPoolExecutor(2) as pool:
        threaded = flexlink.study(scene, STEADY_GRID, analysis="steady", steps_per_rev=64, executor=pool,
                                  chunksize=1)
    pd.testing.assert_frame_equal(numbers(threaded), numbers(steady_frame), check_exact=True)
    frame = flexlink.study(scene, STEADY_GRID, analysis="steady", steps_per_rev=64, executor=dask_client,
                           chunksize=2)
    pd.testing.assert_frame_equal(numbers(frame), numbers(steady_frame), check_exact=True)


def test_steady_study_of_a_scene_without_constant_speed_is_one_error_row_per_case():
    f = flexlink.study(flexlink.load(SEED), {"time.steps": [30, 60]}, analysis="steady", workers=1)
    assert len(f) == 2 and f["error"].str.contains("drive.law: constant_speed").all()
    assert list(f.columns) == ["time.steps", "seconds", "error"]
