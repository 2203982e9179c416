"""Link and joint names head the columns of every CSV file (run, steady, modes, sweep). A property
test over random names (printable ASCII with quotes, commas, blanks and backslashes, and unicode):
every CSV file a command writes reads back with Python's csv module and with pandas to exactly the
columns the names make, in summary.json's link order; names that cannot head a column (empty,
blank, control characters) are refused when the scene is read, naming the key."""
import csv
import json
import random
import subprocess

import pandas as pd
import pytest

ALPHABET = (
    [chr(c) for c in range(0x20, 0x7f)]  # printable ASCII: quotes, commas, blanks, backslash, ...
    + list("éøßΩжא漢字ü") + ["\u0301", "🙂", "\u00a0", "\ufeff"]
    + ['"', ",", ",", '"', " "]  # the troublesome ones more often
)

MASS_POINTS = (5, 13, 10)
JOINT_POINTS = ("O1", "A", "B", "O2")


def random_name(rng, taken):
    while True:
        name = "".join(rng.choice(ALPHABET) for _ in range(rng.randint(1, 8)))
        if name.strip(" ") and name not in taken and name != "ground":
            taken.add(name)
            return name


def scene_text(links, joints):
    """The seed four-bar as a linkage (input/linkage_vesal_fourbar.yaml) at a constant, damped
    20 rad/s, with the given link and joint names as JSON strings (valid YAML double-quoted)."""
    def q(text):
        return json.dumps(text, ensure_ascii=False)  # UTF-8 as it is (YAML has no surrogate pairs)
    crank, coupler, rocker = links
    lines = [
        "schema: 1",
        "mechanism:",
        "  type: linkage",
        "  material: {E: 200.0e9, density: 7800}",
        "  section: {I: 2.0e-10, fibre_distance: 0.004}",
        "  points: {O1: [0.0, 0.0], O2: [0.7, 0.0], A: [0.26, 0.15], B: [0.96, 0.54]}",
        "  links:",
        f"    {q(crank)}: {{points: [O1, A], length: 0.3, mass: 0.118, mass_points: {MASS_POINTS[0]}}}",
        f"    {q(coupler)}: {{points: [A, B], length: 0.8, mass: 0.314, mass_points: {MASS_POINTS[1]}}}",
        f"    {q(rocker)}: {{points: [O2, B], length: 0.6, mass: 0.235, mass_points: {MASS_POINTS[2]}}}",
        "  joints:",
        f"    {q(joints[0])}: {{type: revolute, links: [ground, {q(crank)}], at: O1}}",
        f"    {q(joints[1])}: {{type: revolute, links: [{q(crank)}, {q(coupler)}], at: A}}",
        f"    {q(joints[2])}: {{type: revolute, links: [{q(coupler)}, {q(rocker)}], at: B}}",
        f"    {q(joints[3])}: {{type: revolute, links: [ground, {q(rocker)}], at: O2}}",
        f"  driven_joint: {q(joints[0])}",
        "  drive: {law: constant_speed, theta0_deg: 30, omega: 20}",
        "damping: {rayleigh_mass: 30, rayleigh_stiffness: 1.0e-5}",
        "time: {end: 0.3141592653589793, steps: 16}",
    ]
    return "\n".join(lines) + "\n"


def expected_columns(file, links, joints, modes):
    stations = [f"{name}.{i}" for name, n in zip(links, MASS_POINTS) for i in range(1, n + 1)]
    if file in ("deflection.csv", "moment.csv", "stress.csv"):
        return ["t", *stations]
    if file == "reactions.csv":
        return ["t", "T", *[f"{j}.{axis}" for j in joints for axis in "xy"]]
    if file == "modes.csv":
        return ["crank_deg", "t", *[f"{name}.omega{i}" for name in links for i in range(1, modes + 1)]]
    if file == "sweep.csv":
        out = ["omega", "rpm", "rho", "verdict", "rho_estimated_error", "steps_per_revolution", "residual"]
        for name in links:
            out += [f"{name}.{c}" for c in ("max_abs_deflection", "max_abs_deflection_estimated_error",
                                            "deflection_crank_deg", "max_abs_stress",
                                            "max_abs_stress_estimated_error", "stress_crank_deg", "rho")]
            out += [f"{name}.omega{i}_{end}" for i in range(1, modes + 1) for end in ("min", "max")]
        return out
    raise AssertionError(f"unexpected file {file}")


def check_set(out, links, joints, modes):
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert list(summary["links"]) == list(links)
    tables = [f for f in summary["files"] if f["name"].endswith(".csv")]
    assert tables
    for f in tables:
        path = out / f["name"]
        want = expected_columns(f["name"], links, joints, modes)
        with open(path, newline="", encoding="utf-8") as handle:
            rows = list(csv.reader(handle))
        assert rows[0] == want, (f["name"], rows[0])
        assert len(rows) - 1 == f["rows"]
        assert all(len(r) == len(want) for r in rows[1:]), f["name"]
        frame = pd.read_csv(path)
        assert list(frame.columns) == want, (f["name"], list(frame.columns))
        assert len(frame) == f["rows"]


@pytest.mark.parametrize("seed", range(12))
def test_random_names_read_back_from_every_csv(cli, tmp_path, seed):
    rng = random.Random(seed)
    taken = set()
    links = [random_name(rng, taken) for _ in range(3)]
    joints = [random_name(rng, set()) for _ in range(4)]
    scene = tmp_path / "names.yaml"
    scene.write_text(scene_text(links, joints), encoding="utf-8")
    modes = 2
    commands = {
        "run": [],
        "steady": ["--steps-per-rev", "16"],
        "modes": ["--angles", "3", "--modes", str(modes)],
        "sweep": ["--speed", "20:30:10", "--steps-per-rev", "16", "--angles", "3", "--modes", str(modes)],
    }
    for command, args in commands.items():
        out = tmp_path / command
        done = subprocess.run([cli, command, str(scene), "-q", "--out", str(out), *args], capture_output=True,
                              text=True, encoding="utf-8")
        assert done.returncode == 0, (command, links, joints, done.stderr)
        check_set(out, links, joints, modes)


@pytest.mark.parametrize("name, fragment", [
    ("", "a link needs a name that is not empty or blank"),
    ("   ", "a link needs a name that is not empty or blank"),
    ("a\nb", "holds the control character U+000A at character 2"),
    ("a\rb", "holds the control character U+000D at character 2"),
    ("tab\t", "holds the control character U+0009 at character 4"),
    ("\x00", "holds the control character U+0000 at character 1"),
    ("x\x7f", "holds the control character U+007F at character 2"),
    ("nel\u0085", "holds the control character U+0085 at character 4"),
    ("ls\u2028", "holds the control character U+2028 at character 3"),
])
def test_names_that_cannot_head_a_column_are_refused(cli, tmp_path, name, fragment):
    scene = tmp_path / "bad.yaml"
    scene.write_text(scene_text([name, "coupler", "rocker"], list(JOINT_POINTS)), encoding="utf-8")
    done = subprocess.run([cli, "validate", str(scene)], capture_output=True, text=True, encoding="utf-8")
    assert done.returncode == 2
    lines = done.stderr.splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith(f"flexlink: {scene}:8:") and fragment in lines[0], lines[0]
