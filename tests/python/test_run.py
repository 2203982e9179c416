"""flexlink.run against the CLI: the same numbers, bit for bit, and the numpy/pandas views on them."""
import copy
import pickle

import numpy as np
import pandas as pd
import pytest
import yaml

import flexlink
from conftest import SEED, read_csv, run_cli, same_bits


@pytest.mark.parametrize("steps", [30, 3000])
def test_seed_run_equals_cli_csv_bit_for_bit(cli, tmp_path, steps):
    run_cli(cli, SEED, tmp_path, "--set", f"time.steps={steps}")
    scene = flexlink.load(SEED).set("time.steps", steps)
    r = flexlink.run(scene)
    for field, array in [("deflection", r.deflection), ("moment", r.moment), ("stress", r.stress)]:
        header, csv = read_csv(tmp_path / f"{field}.csv")
        assert header == ["t", *r.columns[field]]
        assert same_bits(csv[:, 0], r.time), field
        assert same_bits(csv[:, 1:], array), field
    header, csv = read_csv(tmp_path / "reactions.csv")
    assert header == ["t", "T", *r.columns["reactions"]]
    assert same_bits(csv[:, 1], r.torque)
    assert same_bits(csv[:, 2:], r.reactions)
    assert len(r.time) == steps + 1 and r.time[-1] == 3.0
    # summary.json's numbers too
    import json
    summary = json.loads((tmp_path / "summary.json").read_text())
    for link, x in summary["links"].items():
        for key, value in x.items():
            assert r.summary["links"][link][key] == value, (link, key)
    assert r.summary["dofs"] == summary["dofs"] and r.summary["factorizations"] == summary["factorizations"]


def test_to_pandas_equals_read_csv(cli, tmp_path):
    run_cli(cli, SEED, tmp_path)
    r = flexlink.run(flexlink.load(SEED))
    for field in ("deflection", "moment", "stress", "reactions"):
        expected = pd.read_csv(tmp_path / f"{field}.csv", float_precision="round_trip")
        pd.testing.assert_frame_equal(r.to_pandas(field), expected, check_exact=True)
    both = r.to_pandas()
    assert both[("stress", "coupler.7")].tolist() == r.stress[:, r.columns["stress"].index("coupler.7")].tolist()
    assert list(both.index) == r.time.tolist()
    with pytest.raises(KeyError):
        flexlink.run(flexlink.load(SEED).set("output.fields", ["deflection"])).to_pandas("stress")


def test_arrays_are_read_only_views():
    r = flexlink.run(flexlink.load(SEED))
    for a in (r.time, r.deflection, r.moment, r.stress, r.reactions, r.torque):
        assert not a.flags.owndata and not a.flags.writeable
    assert r.torque.base is r.reactions.base  # views on one block, laid out as reactions.csv
    assert r.deflection.shape == (31, 5 + 13 + 10) and r.stress.shape == (31, 28)


def test_output_selection_like_the_cli(cli, tmp_path):
    args = {"output.points": ["coupler.7", "rocker.6"], "output.every": 3, "output.fields": ["deflection", "stress"]}
    run_cli(cli, SEED, tmp_path, *[a for k, v in args.items()
                                   for a in ("--set", f"{k}={v}".replace("'", ""))])
    r = flexlink.run(flexlink.load(SEED).update(args))
    header, csv = read_csv(tmp_path / "deflection.csv")
    assert header == ["t", "coupler.7", "rocker.6"] and same_bits(csv[:, 1:], r.deflection)
    assert r.moment is None and r.reactions is None and r.torque is None
    assert r.time.tolist() == csv[:, 0].tolist() == [0.3 * k for k in range(11)][:1] + r.time.tolist()[1:]
    assert len(r.time) == 11  # steps 0, 3, ..., 30


def test_from_dict_equals_the_file():
    tree = yaml.safe_load(SEED.read_text())
    a = flexlink.run(flexlink.load(SEED))
    b = flexlink.run(flexlink.Scene.from_dict(tree))
    assert same_bits(a.deflection, b.deflection) and same_bits(a.reactions, b.reactions)


def test_from_dict_errors_name_the_key():
    tree = yaml.safe_load(SEED.read_text())
    bad = copy.deepcopy(tree)
    bad["time"]["stpes"] = 30
    with pytest.raises(flexlink.SceneError) as e:
        flexlink.Scene.from_dict(bad)
    assert str(e.value) == ("<dict>: unknown key 'time.stpes' (did you mean 'steps'?); valid keys here: end, steps, revolutions, steps_per_revolution")
    bad = copy.deepcopy(tree)
    bad["mechanism"]["links"]["coupler"]["length"] = -0.8
    with pytest.raises(flexlink.SceneError) as e:
        flexlink.Scene.from_dict(bad, name="study.py")
    assert str(e.value) == "study.py: 'mechanism.links.coupler.length': must be positive, found '-0.8'"
    bad = copy.deepcopy(tree)
    bad["time"]["end"] = float("nan")
    with pytest.raises(flexlink.SceneError, match="expected a finite number"):
        flexlink.Scene.from_dict(bad)
    bad["time"]["end"] = object()
    with pytest.raises(TypeError, match="'time.end': cannot be a object"):
        flexlink.Scene.from_dict(bad)


def test_set_is_like_the_cli_set(cli, tmp_path):
    run_cli(cli, SEED, tmp_path, "--set", "mechanism.drive.alpha=1.7", "--set", "time.steps=60")
    header, csv = read_csv(tmp_path / "deflection.csv")
    scene = flexlink.load(SEED)
    scene.set("mechanism.drive.alpha", 1.7).set("time.steps", "60")
    assert scene.overrides == ["mechanism.drive.alpha=1.7", "time.steps=60"]
    assert same_bits(csv[:, 1:], flexlink.run(scene).deflection)
    # a refused value leaves the scene as it was
    with pytest.raises(flexlink.SceneError, match=r"^--set time.steps: 'time.steps': must be between 1"):
        scene.set("time.steps", 0)
    assert scene.overrides == ["mechanism.drive.alpha=1.7", "time.steps=60"]
    assert same_bits(csv[:, 1:], flexlink.run(scene).deflection)


def test_numpy_values_and_copies():
    scene = flexlink.load(SEED)
    other = scene.copy().set("time.steps", np.int64(60)).set("mechanism.drive.alpha", np.float32(1.5))
    assert other.overrides == ["time.steps=60", "mechanism.drive.alpha=1.5"] and scene.overrides == []
    again = pickle.loads(pickle.dumps(other))
    assert same_bits(flexlink.run(again).deflection, flexlink.run(other).deflection)
    dict_scene = flexlink.Scene.from_dict(yaml.safe_load(SEED.read_text()))
    with pytest.raises(flexlink.SceneError) as e:
        pickle.loads(pickle.dumps(dict_scene)).set("time.end", -1)
    assert str(e.value) == "--set time.end: 'time.end': must be positive, found '-1'"


def test_run_refuses_an_unstable_explicit_step_unless_forced(cli, tmp_path):
    scene = flexlink.load(SEED).set("integrator", {"type": "central_difference"})
    with pytest.raises(flexlink.SceneError) as e:
        flexlink.run(scene)
    import subprocess
    p = subprocess.run([cli, "run", str(SEED), "--set", "integrator={type: central_difference}", "--out",
                        str(tmp_path)], capture_output=True, text=True)
    assert p.returncode == 2 and p.stderr == f"flexlink: {e.value}\n"


@pytest.mark.parametrize("name", ["fourbar_crossed", "quick_return_shaper", "slider_crank_ellenbroek"])
def test_every_shipped_scene_equals_the_cli(cli, tmp_path, name):
    scene_file = SEED.parent / f"{name}.yaml"
    run_cli(cli, scene_file, tmp_path)
    r = flexlink.run(flexlink.load(scene_file))
    for field, array in [("deflection", r.deflection), ("moment", r.moment), ("stress", r.stress)]:
        if not (tmp_path / f"{field}.csv").exists():
            assert array is None
            continue
        header, csv = read_csv(tmp_path / f"{field}.csv")
        assert header == ["t", *r.columns[field]] and same_bits(csv[:, 1:], array), field
    if r.torque is not None:
        header, csv = read_csv(tmp_path / "reactions.csv")
        assert same_bits(csv[:, 1], r.torque) and same_bits(csv[:, 2:], r.reactions)


def test_run_summary_has_the_warnings_of_summary_json(cli, tmp_path):
    # One result document for summary.json and the Python summary: the run's warnings too (the
    # seed's 30 steps do not resolve the links' vibration), which the Python summary lacked.
    import json
    run_cli(cli, SEED, tmp_path)
    summary = json.loads((tmp_path / "summary.json").read_text())
    r = flexlink.run(flexlink.load(SEED))
    assert summary["warnings"], summary
    assert r.summary["warnings"] == summary["warnings"]
    assert set(r.summary) == set(summary) - {"files"}


def test_set_checks_the_output_selection_as_validate_does():
    # One check of what needs the built model (analyses/SceneChecks) for the CLI's validate and the
    # module's load/set: a column the model does not have is refused when it is set, not at run().
    s = flexlink.load(SEED)
    with pytest.raises(flexlink.SceneError, match="output.points"):
        s.set("output.points", ["coupler.99"])
    assert "output.points" not in " ".join(s.overrides)  # the scene stays as it was
