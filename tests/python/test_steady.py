"""flexlink.steady, modes and sweep against the CLI's files (bit for bit, on the damped seed at a
constant crank speed), the options' errors, threads. study(analysis="steady"): test_study.py."""
import json
import math
import subprocess
import threading
import time

import numpy as np
import pandas as pd
import pytest

import flexlink
from conftest import SEED, read_csv, same_bits

# The seed four-bar at a constant 20 rad/s with Rayleigh damping (as tests/test_analyses_steady.cpp):
# every multiplier inside the unit circle, a steady cycle exists.
CONSTANT = {"mechanism.drive": {"law": "constant_speed", "theta0_deg": 30, "omega": 20},
            "damping.rayleigh_mass": 30, "damping.rayleigh_stiffness": 1e-5}
CLI_SET = ["--set", "mechanism.drive={law: constant_speed, theta0_deg: 30, omega: 20}",
           "--set", "damping.rayleigh_mass=30", "--set", "damping.rayleigh_stiffness=1e-5"]


def damped_seed():
    return flexlink.load(SEED).update(CONSTANT)


def cli_run(cli, command, out, *args):
    return subprocess.run([cli, command, str(SEED), *CLI_SET, "--out", str(out), "-q", *args], check=True,
                          capture_output=True, text=True)


def frame_from_csv(path, fixed):
    """A CSV written by flexlink as the package's frames hold it: the first `fixed` columns float64,
    the other numeric ones nullable Float64 (an empty field missing), text columns as string."""
    frame = pd.read_csv(path, float_precision="round_trip")
    for j, c in enumerate(frame.columns):
        if frame[c].dtype == object:
            frame[c] = frame[c].astype("string")
        else:
            frame[c] = frame[c].astype("Float64" if j >= fixed else "float64")
    return frame


@pytest.mark.parametrize("steps_per_rev", [None, 200])
def test_steady_equals_the_cli_files_bit_for_bit(cli, tmp_path, steps_per_rev):
    args = [] if steps_per_rev is None else ["--steps-per-rev", str(steps_per_rev)]
    cli_run(cli, "steady", tmp_path, *args)
    r = flexlink.steady(damped_seed(), steps_per_rev=steps_per_rev)
    # no count: chosen for the accuracy target (analyses/Accuracy), no longer from the scene's dt
    n = r.summary["steps_per_revolution"] if steps_per_rev is None else steps_per_rev
    assert (r.summary["accuracy"]["steps"] == "automatic") == (steps_per_rev is None)
    # the last row at T up to the rounding of T k / n (exact for some n only)
    assert len(r.time) == n + 1 and r.time[0] == 0 and r.time[-1] == pytest.approx(2 * math.pi / 20, rel=2e-16)
    for field, array in [("deflection", r.deflection), ("moment", r.moment), ("stress", r.stress)]:
        header, csv = read_csv(tmp_path / f"{field}.csv")
        assert header == ["t", *r.columns[field]]
        assert same_bits(csv[:, 0], r.time) and same_bits(csv[:, 1:], array), field
    header, csv = read_csv(tmp_path / "reactions.csv")
    assert header == ["t", "T", *r.columns["reactions"]]
    assert same_bits(csv[:, 1], r.torque) and same_bits(csv[:, 2:], r.reactions)
    for field in ("deflection", "moment", "stress", "reactions"):
        expected = pd.read_csv(tmp_path / f"{field}.csv", float_precision="round_trip")
        pd.testing.assert_frame_equal(r.to_pandas(field), expected, check_exact=True)
    # summary.json: every key but the wall time and the file list, the same values
    summary = json.loads((tmp_path / "summary.json").read_text())
    for key, value in summary.items():
        if key not in ("wall_seconds", "files", "links"):
            assert r.summary[key] == value, key
    assert r.summary["links"] == summary["links"]
    assert set(r.summary) == set(summary) - {"files"}
    assert r.verdict == "stable" and 0 < r.rho < 1 and r.residual < 1e-10
    # crank angle of each row: theta0 + omega t, the angles summary.json gives the peaks at
    assert np.allclose(r.crank_deg, np.mod(30 + np.degrees(20 * r.time), 360), rtol=0, atol=1e-9)
    peaks = r.peaks()
    assert list(peaks.index) == ["crank", "coupler", "rocker"]
    coupler = summary["links"]["coupler"]
    assert peaks.loc["coupler", "max_abs_stress"] == coupler["max_abs_stress"]
    # The summary's peak is the largest value between the steps too (the cubic through the steps'
    # values and rates, analyses/Accuracy): at least the recorded rows' largest, and next to it.
    j = r.columns["stress"].index(f"coupler.{coupler['stress_point']}")
    k = int(np.argmax(np.abs(r.stress[:, j])))
    assert coupler["max_abs_stress"] >= abs(r.stress[k, j]) > (1 - 1e-3) * coupler["max_abs_stress"]
    step_deg = math.degrees(2 * math.pi / n)
    assert abs((coupler["stress_crank_deg"] - r.crank_deg[k] + 180) % 360 - 180) <= step_deg


def test_steady_output_selection_like_the_cli(cli, tmp_path):
    keys = ["--set", "output.points=[coupler.7, rocker.6]", "--set", "output.every=4",
            "--set", "output.fields=[deflection]"]
    cli_run(cli, "steady", tmp_path, "--steps-per-rev", "64", *keys)
    r = flexlink.steady(damped_seed().update({"output.points": ["coupler.7", "rocker.6"], "output.every": 4,
                                              "output.fields": ["deflection"]}), steps_per_rev=64)
    header, csv = read_csv(tmp_path / "deflection.csv")
    assert header == ["t", "coupler.7", "rocker.6"] and same_bits(csv[:, 1:], r.deflection)
    assert len(r.time) == 17 and r.stress is None and r.reactions is None
    assert "max_abs_stress" not in r.links["coupler"]


def test_steady_arrays_are_read_only_views():
    r = flexlink.steady(damped_seed())
    for a in (r.time, r.crank_deg, r.deflection, r.stress, r.torque):
        assert not a.flags.owndata and not a.flags.writeable


def test_modes_equals_modes_csv(cli, tmp_path):
    cli_run(cli, "modes", tmp_path, "--angles", "36", "--modes", "2")
    frame = flexlink.modes(damped_seed(), modes=2, angles=36)
    expected = frame_from_csv(tmp_path / "modes.csv", 2)
    pd.testing.assert_frame_equal(frame, expected, check_exact=True)
    assert len(frame) == 36 and list(frame.columns[:2]) == ["crank_deg", "t"]
    summary = json.loads((tmp_path / "summary.json").read_text())
    limits = frame.attrs["limits"]
    for link in ("crank", "coupler", "rocker"):
        for i in range(2):
            column = f"{link}.omega{i + 1}"
            assert limits.loc[column, "omega_min"] == summary["links"][link]["omega_min"][i] == frame[column].min()
            assert limits.loc[column, "omega_max"] == summary["links"][link]["omega_max"][i] == frame[column].max()
    assert frame.attrs["summary"]["links"] == summary["links"]
    assert frame.attrs["summary"]["angles"] == summary["angles"] == 36


def test_modes_and_sweep_of_coupled_links_equal_the_cli(cli, tmp_path):
    """Finite-element links sharing hinges: one coupled system, named by its links."""
    scene_file = SEED.parent / "vesal_fourbar_fe.yaml"
    drive = "mechanism.drive={law: constant_speed, theta0_deg: 30, omega: 20}"
    scene = flexlink.load(scene_file).update({"mechanism.drive": CONSTANT["mechanism.drive"]})
    subprocess.run([cli, "modes", str(scene_file), "--set", drive, "--out", str(tmp_path / "m"), "-q", "--angles", "6"],
                   check=True)
    frame = flexlink.modes(scene, modes=3, angles=6)
    pd.testing.assert_frame_equal(frame, frame_from_csv(tmp_path / "m" / "modes.csv", 2), check_exact=True)
    system = "crank+coupler+rocker"
    assert list(frame.columns[2:]) == [f"{system}.omega{i}" for i in (1, 2, 3)]
    summary = json.loads((tmp_path / "m" / "summary.json").read_text())
    assert frame.attrs["summary"]["coupled"] == summary["coupled"]
    assert summary["coupled"][system]["links"] == ["crank", "coupler", "rocker"]
    assert frame.attrs["limits"].loc[f"{system}.omega1", "omega_min"] == frame[f"{system}.omega1"].min()
    subprocess.run([cli, "sweep", str(scene_file), "--set", drive, "--out", str(tmp_path / "s"), "-q", "--speed", "10:20:10",
                    "--steps-per-rev", "32", "--angles", "4", "--modes", "2", "--jobs", "1"], check=True)
    sweep = flexlink.sweep(scene, [10, 20], jobs=1, steps_per_rev=32, modes=2, angles=4)
    pd.testing.assert_frame_equal(sweep, frame_from_csv(tmp_path / "s" / "sweep.csv", 2), check_exact=True)
    assert list(sweep.columns[-4:]) == [f"{system}.omega1_min", f"{system}.omega1_max", f"{system}.omega2_min",
                                        f"{system}.omega2_max"]


def test_sweep_equals_sweep_csv_and_does_not_depend_on_jobs(cli, tmp_path):
    cli_run(cli, "sweep", tmp_path, "--speed", "10:30:5", "--steps-per-rev", "64", "--angles", "12", "--jobs", "2")
    expected = frame_from_csv(tmp_path / "sweep.csv", 2)
    speeds = flexlink.speed_range("10:30:5")
    assert speeds.tolist() == [10.0, 15.0, 20.0, 25.0, 30.0]
    serial = flexlink.sweep(damped_seed(), speeds, jobs=1, steps_per_rev=64, angles=12)
    pd.testing.assert_frame_equal(serial, expected, check_exact=True)
    both = flexlink.sweep(damped_seed(), [10, 15, 20, 25, 30], jobs=2, steps_per_rev=64, angles=12)
    pd.testing.assert_frame_equal(both, expected, check_exact=True)
    assert serial.attrs["jobs"] == 1 and both.attrs["jobs"] == 2
    assert (serial["verdict"] == "stable").all()
    # one row of a sweep is that speed's steady state
    r = flexlink.steady(damped_seed().set("mechanism.drive.omega", 20.0), steps_per_rev=64)
    row = serial.iloc[2]
    assert row["rho"] == r.rho and row["coupler.rho"] == r.links["coupler"]["rho"]


def test_rpm_is_the_clis_rpm_range():
    assert same_bits(flexlink.speed_range("600:1200:300rpm"), flexlink.rpm([600, 900, 1200]))
    assert flexlink.rpm(300) == math.pi / 30 * 300
    with pytest.raises(flexlink.SceneError) as e:
        flexlink.speed_range("10:5:1")
    assert str(e.value) == "--speed: '10:5:1': need 0 < FROM <= TO and STEP > 0"


def test_another_drive_law_is_refused_with_the_clis_message(cli, tmp_path):
    scene = flexlink.load(SEED)  # constant acceleration
    for command, call in [("steady", lambda: flexlink.steady(scene)), ("modes", lambda: flexlink.modes(scene)),
                          ("sweep", lambda: flexlink.sweep(scene, [10.0]))]:
        with pytest.raises(flexlink.SceneError) as e:
            call()
        args = ["--speed", "10:10:1"] if command == "sweep" else []
        p = subprocess.run([cli, command, str(SEED), "--out", str(tmp_path / command), *args],
                           capture_output=True, text=True)
        assert p.returncode == 2 and p.stderr == f"flexlink: {e.value}\n", command
        assert "constant_speed" in str(e.value)


def test_bad_options_raise_clear_python_errors():
    scene = damped_seed()
    cases = [
        (lambda: flexlink.steady(scene, steps_per_rev=0), ValueError, "steps_per_rev must be at least 1"),
        (lambda: flexlink.steady(scene, steps_per_rev=2.5), TypeError, "steps_per_rev must be a whole number"),
        (lambda: flexlink.steady(scene, steps_per_rev=True), TypeError, "steps_per_rev must be a whole number"),
        (lambda: flexlink.steady("input/vesal_fourbar.yaml"), TypeError, "takes a flexlink.Scene"),
        (lambda: flexlink.modes(scene, angles=0), ValueError, "angles must be from 1 to 100000"),
        (lambda: flexlink.modes(scene, modes=1001), ValueError, "modes must be from 1 to 1000"),
        (lambda: flexlink.sweep(scene, []), ValueError, "non-empty 1-D"),
        (lambda: flexlink.sweep(scene, [[10, 20]]), ValueError, "non-empty 1-D"),
        (lambda: flexlink.sweep(scene, [10, -5]), ValueError, r"speeds\[1\] = -5.0"),
        (lambda: flexlink.sweep(scene, [10, float("nan")]), ValueError, r"speeds\[1\] = nan"),
        (lambda: flexlink.sweep(scene, "10:20:5"), TypeError, "speed_range"),
        (lambda: flexlink.sweep(scene, ["fast"]), TypeError, "list or array of numbers"),
        (lambda: flexlink.sweep(scene, [10], jobs=-1), ValueError, "jobs must be at least 0"),
        (lambda: flexlink.study(scene, {"mechanism.drive.omega": [10]}, steps_per_rev=8), ValueError,
         "steps_per_rev is an option of analysis='steady'"),
        (lambda: flexlink.study(scene, {"mechanism.drive.omega": [10]}, analysis="steady", steps_per_rev=0),
         ValueError, "steps_per_rev must be at least 1"),
    ]
    for call, kind, text in cases:
        with pytest.raises(kind, match=text):
            call()
    # a scene key refused by the analysis' own checks: the CLI's message
    with pytest.raises(flexlink.SceneError, match="crank speed must be positive"):
        flexlink.steady(scene.copy().set("mechanism.drive.omega", -1.0))


def test_steady_in_two_threads_equals_serial():
    a = damped_seed()
    b = damped_seed().update({"mechanism.drive.omega": 30.0, "solver.type": "cholmod"})
    serial = [flexlink.steady(a, steps_per_rev=400), flexlink.steady(b, steps_per_rev=400)]
    out = [None, None]

    def work(i, scene):
        out[i] = flexlink.steady(scene, steps_per_rev=400)

    threads = [threading.Thread(target=work, args=(i, s)) for i, s in enumerate((a, b))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for s, t in zip(serial, out):
        for field in ("time", "crank_deg", "deflection", "stress", "reactions"):
            assert same_bits(getattr(s, field), getattr(t, field)), field
        assert s.summary["links"] == t.summary["links"]


def test_the_gil_is_released_during_the_analyses():
    """While an analysis runs in another thread, this thread keeps running Python: its longest wait
    is a small part of the analysis' time (holding the GIL, it would be all of it)."""
    scene = damped_seed()
    calls = [("steady", lambda: flexlink.steady(scene, steps_per_rev=4000)),
             ("modes", lambda: flexlink.modes(scene, angles=400)),
             ("sweep", lambda: flexlink.sweep(scene, [10.0, 15.0, 20.0, 25.0], jobs=1, steps_per_rev=400))]
    for name, call in calls:
        t = threading.Thread(target=call)
        start = last = time.perf_counter()
        worst, ticks = 0.0, 0
        t.start()
        while t.is_alive():
            sum(range(1000))
            now = time.perf_counter()
            worst, last, ticks = max(worst, now - last), now, ticks + 1
        t.join()
        took = time.perf_counter() - start
        assert ticks > 10 and worst < 0.5 * took, (name, took, worst, ticks)
