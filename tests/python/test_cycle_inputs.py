"""The Python API on inputs a new user gets wrong: values of the wrong type raise TypeError (never
run as a crank speed of 1 rad/s, never NaN), option values out of range ValueError naming them;
a cycle that does not close raises NumericalError; a speed without a cycle has no peaks (None in
the summary, missing in the sweep frame) and the sweep frame carries the closing residual."""
import math

import numpy as np
import pandas as pd
import pytest

import flexlink
from conftest import SOURCE

ELLENBROEK = SOURCE / "input" / "slider_crank_ellenbroek.yaml"
SEED = SOURCE / "input" / "vesal_fourbar.yaml"


def rod():
    return flexlink.load(ELLENBROEK)


@pytest.mark.parametrize("speeds", [["100"], [True], [100, None], 100.0, 100, np.float64(100), np.array(100.0),
                                    np.array(["100"]), np.array([True])], ids=repr)
def test_sweep_refuses_speeds_that_are_not_a_list_of_numbers(speeds):
    with pytest.raises(TypeError, match="list or array of"):
        flexlink.sweep(rod(), speeds)


def test_sweep_takes_numbers_of_every_kind():
    frame = flexlink.sweep(rod(), [np.float32(100), 110, np.int64(120)], steps_per_rev=90, modes=1, angles=2)
    assert list(frame["omega"]) == [100.0, 110.0, 120.0]
    frame = flexlink.sweep(rod(), range(100, 121, 10), steps_per_rev=90, modes=1, angles=2)
    assert list(frame["omega"]) == [100.0, 110.0, 120.0]


@pytest.mark.parametrize("value", [None, "100", True, [1, None], ["1"], {"a": 1}], ids=repr)
def test_rpm_refuses_what_is_not_a_number(value):
    with pytest.raises(TypeError):
        flexlink.rpm(value)


def test_rpm_converts_numbers():
    assert flexlink.rpm(30) == math.pi
    assert np.array_equal(flexlink.rpm([30, 60]), np.array([math.pi, 2 * math.pi]))
    assert np.array_equal(flexlink.rpm(np.array([30])), np.array([math.pi]))


@pytest.mark.parametrize("values", [None, [("time.steps", 10)], "time.steps=10", 3], ids=repr)
def test_update_takes_a_mapping(values):
    scene = flexlink.load(SEED)
    with pytest.raises(TypeError, match="mapping"):
        scene.update(values)
    assert scene.overrides == []


@pytest.mark.parametrize("chunksize, kind", [(0, ValueError), (-2, ValueError), (1.5, TypeError), (True, TypeError),
                                             ("2", TypeError)])
def test_study_chunksize(chunksize, kind):
    scene = flexlink.load(SEED).set("time.steps", 10)
    with pytest.raises(kind, match="chunksize"):
        flexlink.study(scene, {"mechanism.drive.alpha": [0.5, 0.6]}, workers=1, chunksize=chunksize)


def test_a_cycle_that_does_not_close_is_an_error():
    with pytest.raises(flexlink.NumericalError, match=r"does not close: .* above the limit 1e-06; 1 steps"):
        flexlink.steady(rod(), steps_per_rev=1)
    with pytest.raises(flexlink.NumericalError, match="does not close"):
        flexlink.steady(rod(), steps_per_rev=2)
    closed = flexlink.steady(rod(), steps_per_rev=90)
    assert closed.residual < 1e-9


def test_sweep_frame_has_the_residual_and_no_peaks_where_the_cycle_does_not_close():
    bad = flexlink.sweep(rod(), [100, 150], steps_per_rev=1, modes=1, angles=2)
    good = flexlink.sweep(rod(), [100, 150], steps_per_rev=90, modes=1, angles=2)
    assert list(bad.columns[:7]) == ["omega", "rpm", "rho", "verdict", "rho_estimated_error", "steps_per_revolution", "residual"]
    assert (bad["residual"] > 1e-6).all()
    for column in ("rod.max_abs_deflection", "rod.deflection_crank_deg", "rod.max_abs_stress", "rod.stress_crank_deg"):
        assert bad[column].isna().all(), column
        assert good[column].notna().all(), column
    assert (good["residual"] < 1e-9).all()


def resonant_speed(steps=90, k=6):
    """The crank speed at which Newmark's one-revolution map of the rod's first mode (constant
    without geometric stiffness) turns by 2 pi k: a multiplier 1 exactly."""
    scene = rod().update({"model.geometric_stiffness": False})
    w = flexlink.modes(scene, modes=1, angles=2)["rod.omega1"].astype(float)
    assert w.min() == w.max()
    return scene, math.pi * w.iloc[0] / (steps * math.tan(math.pi * k / steps))


def test_a_resonant_speed_has_no_peaks():
    scene, omega = resonant_speed()
    with pytest.raises(flexlink.NumericalError, match="resonance") as e:
        flexlink.steady(scene.copy().set("mechanism.drive.omega", omega), steps_per_rev=90)
    links = e.value.summary["links"]["rod"]
    for key in ("max_abs_deflection", "point", "crank_deg", "max_abs_stress", "stress_point", "stress_crank_deg"):
        assert links[key] is None, (key, links[key])
    frame = flexlink.sweep(scene, [omega, 100.0], steps_per_rev=90, modes=1, angles=2)
    assert list(frame["verdict"]) == ["resonant", "undamped-neutral"]
    for column in ("residual", "rod.max_abs_deflection", "rod.deflection_crank_deg", "rod.max_abs_stress",
                   "rod.stress_crank_deg"):
        assert pd.isna(frame[column].iloc[0]), column
        assert not pd.isna(frame[column].iloc[1]), column
