"""flexlink.fatigue against the CLI's fatigue.csv and summary.json (the same numbers), and its errors."""
import json
import math
import subprocess

import pandas as pd
import pytest

import flexlink
from conftest import SOURCE

SCENE = SOURCE / "input" / "slider_crank_fatigue.yaml"


def test_fatigue_equals_the_cli(tmp_path, cli):
    speed = {"mechanism.drive.omega": 125.66370614359172}  # 1200 rpm: a finite life
    result = flexlink.fatigue(flexlink.load(SCENE).update(speed))
    subprocess.run([cli, "fatigue", str(SCENE), "--set", "mechanism.drive.omega=125.66370614359172", "--out",
                    str(tmp_path), "-q"], check=True, capture_output=True, text=True)
    summary = json.loads((tmp_path / "summary.json").read_text())
    rod, mine = summary["links"]["rod"], result.summary["links"]["rod"]
    for key in ("min_safety_factor", "critical_point", "critical_fibre", "damage_per_revolution", "life_revolutions",
                "life_hours", "yield_safety_factor", "max_abs_stress"):
        assert mine[key] == rod[key], key
    assert math.isfinite(rod["life_revolutions"]) and rod["min_safety_factor"] < 1
    assert summary["links"]["crank"] == {"assessed": False} == result.summary["links"]["crank"]
    csv = pd.read_csv(tmp_path / "fatigue.csv", float_precision="round_trip")
    assert len(csv) == len(result.points) == 40
    for column in ("x", "mean", "range", "max", "min", "damage_per_revolution", "safety_factor"):
        assert (csv[column].to_numpy() == result.points[column].to_numpy()).all(), column
    finite = csv["life_revolutions"].notna().to_numpy()
    assert (result.points["life_revolutions"].to_numpy()[~finite] == math.inf).all()
    assert (csv["life_revolutions"].to_numpy()[finite] == result.points["life_revolutions"].to_numpy()[finite]).all()


def test_fatigue_names_a_missing_key():
    scene = flexlink.load(SOURCE / "input" / "slider_crank_ellenbroek.yaml")
    with pytest.raises(flexlink.SceneError, match="needs endurance_limit"):
        flexlink.fatigue(scene)


def test_study_fatigue_rows_are_the_single_cases():
    scene = flexlink.load(SCENE)
    speeds = [62.83185307179586, 125.66370614359172]  # 600 rpm: infinite life; 1200 rpm: finite
    frame = flexlink.study(scene, grid={"mechanism.drive.omega": speeds}, analysis="fatigue", workers=2)
    for k, omega in enumerate(speeds):
        rod = flexlink.fatigue(scene.update({"mechanism.drive.omega": omega})).summary["links"]["rod"]
        assert frame["rod.min_safety_factor"][k] == rod["min_safety_factor"]
        assert frame["rod.critical_point"][k] == rod["critical_point"]
        expected = math.inf if rod["infinite_life"] else rod["life_revolutions"]
        assert frame["rod.life_revolutions"][k] == expected
    assert frame["rod.life_revolutions"][0] == math.inf and math.isfinite(frame["rod.life_revolutions"][1])
    assert list(frame["verdict"]) == ["stable", "stable"]
