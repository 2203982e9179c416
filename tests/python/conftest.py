"""Shared fixtures: the CLI binary and the source tree, given by ctest through the environment
(FLEXLINK_CLI, FLEXLINK_SOURCE_DIR); the flexlink package comes from PYTHONPATH (<build>/python)."""
import os
from pathlib import Path
import subprocess

import numpy as np
import pytest

SOURCE = Path(os.environ.get("FLEXLINK_SOURCE_DIR", Path(__file__).resolve().parents[2]))
SEED = SOURCE / "input" / "vesal_fourbar.yaml"


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("FLEXLINK_CLI", str(SOURCE / "build" / "flexlink"))
    if not Path(path).is_file():
        pytest.fail(f"the flexlink CLI is not at {path} (set FLEXLINK_CLI)")
    return path


def run_cli(cli, scene, out, *args):
    """flexlink run scene --out out args...; returns the completed process (check=True)."""
    return subprocess.run([cli, "run", str(scene), "--out", str(out), "-q", *args], check=True,
                          capture_output=True, text=True)


def read_csv(path):
    """A CSV file written by flexlink: (header, float64 array parsed with float(), which reads the
    17-digit text back to the very double that was written)."""
    lines = Path(path).read_text().splitlines()
    header = lines[0].split(",")
    rows = [[float(x) for x in line.split(",")] for line in lines[1:]]
    return header, np.array(rows, dtype=np.float64)


def same_bits(a, b):
    a = np.ascontiguousarray(a, dtype=np.float64)
    b = np.ascontiguousarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))
