"""Every scene in tests/bad_inputs under the Python module: the same error as the CLI, word for
word (the CLI's stderr line without its "flexlink: " prefix), as a flexlink.SceneError; nothing
crashes the interpreter. The "# command:" and "# args:" header lines say what the CLI runs
(tests/bad_inputs/check.sh); the Python test does the same: load, set each --set, then
validate() or run()."""
from pathlib import Path
import subprocess

import pytest

import flexlink
from conftest import SOURCE

BAD = sorted((SOURCE / "tests" / "bad_inputs").glob("*.yaml"))
# Errors of the command line and of the output directory: the Python module has neither.
CLI_ONLY = {"63_unwritable_output_directory.yaml": "the output directory (Python results stay in memory)",
            "73_unknown_command_line_option.yaml": "a command-line option",
            "79_unknown_command.yaml": "a subcommand of the command line",
            "125_steady_steps_per_rev_zero.yaml": "a command-line number (steps_per_rev=0: test_steady.py)",
            "126_sweep_jobs_negative.yaml": "a command-line number (jobs=-1: test_steady.py)",
            "127_steady_steps_per_rev_hex.yaml": "a command-line number's text"}


def header(scene: Path) -> dict:
    out = {"command": "validate", "args": ""}
    for line in scene.read_text().splitlines():
        if not line.startswith("#"):
            break
        for key in ("command", "args"):
            if line.startswith(f"# {key}: "):
                out[key] = line[len(f"# {key}: "):]
    return out


def test_the_cli_only_cases_exist():
    names = {p.name for p in BAD}
    assert set(CLI_ONLY) <= names and len(BAD) >= 70


@pytest.mark.parametrize("scene", [p for p in BAD if p.name not in CLI_ONLY], ids=lambda p: p.stem)
def test_bad_input_raises_the_cli_message(cli, tmp_path, scene):
    h = header(scene)
    args = h["args"].replace("{self}", str(scene)).replace("{tmp}", str(tmp_path))
    # check.sh splits the args on blanks without globbing
    argv = args.split()
    cli_run = subprocess.run([cli, h["command"], str(scene), *argv], cwd=tmp_path, capture_output=True, text=True)
    assert cli_run.returncode != 0
    lines = cli_run.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("flexlink: ")
    expected = lines[0][len("flexlink: "):]

    sets = [argv[i + 1] for i, a in enumerate(argv) if a == "--set"]
    # Exit 2: bad input (SceneError); exit 1: the motion or the numbers fail (KinematicsError,
    # NumericalError), with the same text.
    expected_type = flexlink.SceneError if cli_run.returncode == 2 else flexlink.Error
    with pytest.raises(expected_type) as e:
        s = flexlink.load(scene)
        for text in sets:
            s.override(text)  # the CLI's text as given
        option = {a: argv[i + 1] for i, a in enumerate(argv[:-1]) if a.startswith("--")}
        steps = int(option["--steps-per-rev"]) if "--steps-per-rev" in option else None
        if h["command"] == "run":
            flexlink.run(s)
        elif h["command"] == "steady":
            flexlink.steady(s, steps_per_rev=steps)
        elif h["command"] == "sweep":
            flexlink.sweep(s, flexlink.speed_range(option["--speed"]), steps_per_rev=steps,
                           jobs=int(option.get("--jobs", 0)))
        elif h["command"] == "fatigue":
            flexlink.fatigue(s)
        elif h["command"] == "modes":
            flexlink.modes(s, angles=int(option.get("--angles", 72)))
        else:
            s.validate()
    assert str(e.value) == expected


def test_set_takes_the_same_text_as_the_cli():
    s = flexlink.load(SOURCE / "input" / "vesal_fourbar.yaml")
    with pytest.raises(flexlink.SceneError) as e:
        s.set("time.steps", "[1")
    assert str(e.value).startswith("--set time.steps: malformed value: ")
    with pytest.raises(flexlink.SceneError) as e:
        s.set("time..steps", 3)
    assert str(e.value) == "--set time..steps: empty key in 'time..steps'"
    with pytest.raises(flexlink.SceneError) as e:
        s.set("time.steps", None)
    assert str(e.value) == "--set time.steps: has no value"


def test_missing_file():
    with pytest.raises(flexlink.SceneError) as e:
        flexlink.load("no/such/scene.yaml")
    assert str(e.value) == "no/such/scene.yaml: cannot open the scene file"
