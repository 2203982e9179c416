"""Process loads and springs from Python: the run's and the steady cycle's loads.csv rows in memory,
bit for bit the CLI's, and scene paths into mechanism.loads / mechanism.springs."""
import pytest

import flexlink
from conftest import SOURCE, read_csv, run_cli, same_bits

PRESS = SOURCE / "input" / "slider_crank_press.yaml"


def test_run_loads_equal_the_cli_csv(cli, tmp_path):
    run_cli(cli, PRESS, tmp_path, "--set", "time.steps=60")
    r = flexlink.run(flexlink.load(PRESS).set("time.steps", 60))
    header, csv = read_csv(tmp_path / "loads.csv")
    assert header == ["t", *r.columns["loads"]]
    assert header[1:5] == ["T", "T_inertia", "T_loads", "T_springs"] and header[-1] == "V_springs"
    assert same_bits(csv[:, 0], r.time)
    assert same_bits(csv[:, 1:], r.loads)
    assert same_bits(r.loads[:, 0], r.torque)  # loads.csv's T is reactions.csv's
    expected = r.to_pandas("loads")
    assert list(expected.columns) == header


def test_scene_paths_reach_the_loads():
    base = flexlink.load(PRESS).set("time.steps", 30)
    stiffer = base.copy().set("mechanism.springs.return.stiffness", 4000)
    a, b = flexlink.run(base), flexlink.run(stiffer)
    column = a.columns["loads"].index("T_springs")
    assert not same_bits(a.loads[:, column], b.loads[:, column])
    none = flexlink.run(base.copy().update({"mechanism.loads.press.force": [0, 0]}))
    assert (none.loads[:, none.columns["loads"].index("T_loads")] == 0).all()
    with pytest.raises(flexlink.SceneError, match="must not be negative"):
        flexlink.run(base.copy().set("mechanism.springs.return.stiffness", -1))


def test_steady_cycle_has_the_loads():
    s = flexlink.steady(flexlink.load(PRESS), steps_per_rev=60)
    assert s.verdict == "stable"
    assert s.loads is not None and s.loads.shape[0] == len(s.time)
    with pytest.raises(flexlink.SceneError, match="not periodic in the crank angle"):
        flexlink.steady(flexlink.load(PRESS).set("mechanism.loads.press.force", [{"time": [0, 1], "values": [0, 1]}, 0]),
                        steps_per_rev=60)
