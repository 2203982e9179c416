"""Ctrl-C during a study: KeyboardInterrupt in the caller, and no process of the study left behind;
Ctrl-C stops a run, a steady analysis (either revolution) and a sweep, each after a whole step.

The study runs in a child Python in its own session; SIGINT goes to the whole process group, as a
terminal's Ctrl-C does. Every descendant seen while the cases run must be gone afterwards."""
import json
import os
import signal
import subprocess
import sys
import time

import psutil

from conftest import SEED

SCRIPT = f"""
import json, multiprocessing, flexlink
scene = flexlink.load({str(SEED)!r}).set("time.steps", 3000000)  # seconds per case
try:
    flexlink.study(scene, {{"mechanism.drive.alpha": [0.1 * i for i in range(1, 9)]}}, workers=2)
    print(json.dumps({{"interrupted": False}}))
except KeyboardInterrupt:
    print(json.dumps({{"interrupted": True, "children": [p.pid for p in multiprocessing.active_children()]}}))
"""


def alive(pid):
    try:
        return psutil.Process(pid).status() != psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return False


def test_keyboard_interrupt_leaves_no_worker_processes():
    p = subprocess.Popen([sys.executable, "-c", SCRIPT], stdout=subprocess.PIPE, text=True,
                         start_new_session=True, env=os.environ.copy())
    parent = psutil.Process(p.pid)
    seen, workers = set(), set()
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        kids = parent.children(recursive=True)
        seen.update(k.pid for k in kids)
        busy = [k for k in kids if k.cpu_times().user > 0.3]  # workers inside a case
        workers.update(k.pid for k in busy)
        if len(workers) >= 2:
            break
        time.sleep(0.1)
    assert len(workers) >= 2, "the study's workers never got busy"
    os.killpg(p.pid, signal.SIGINT)
    out, _ = p.communicate(timeout=30)
    report = json.loads(out.strip().splitlines()[-1])
    assert report == {"interrupted": True, "children": []}
    deadline = time.monotonic() + 10
    while any(alive(pid) for pid in seen) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert [pid for pid in seen if alive(pid)] == []


RUN_SCRIPT = f"""
import sys, time, flexlink
scene = flexlink.load({str(SEED)!r}).update({{"time.steps": 50000000, "output.every": 1000000}})
print("start", flush=True)
start = time.monotonic()
try:
    flexlink.run(scene)
    print("finished", flush=True)
except KeyboardInterrupt:
    print(f"interrupted {{time.monotonic() - start:.3f}}", flush=True)
"""


def test_keyboard_interrupt_stops_a_run():
    p = subprocess.Popen([sys.executable, "-c", RUN_SCRIPT], stdout=subprocess.PIPE, text=True,
                         start_new_session=True, env=os.environ.copy())
    assert p.stdout.readline().strip() == "start"
    time.sleep(1.0)  # inside the run, GIL released
    sent = time.monotonic()
    os.kill(p.pid, signal.SIGINT)
    out, _ = p.communicate(timeout=30)
    assert out.startswith("interrupted"), out
    assert time.monotonic() - sent < 5  # 50 million steps would take far longer


SWEEP_SCRIPT = f"""
import time, flexlink
scene = flexlink.load({str(SEED)!r}).update({{
    "mechanism.drive": {{"law": "constant_speed", "theta0_deg": 30, "omega": 20}},
    "damping.rayleigh_mass": 30, "damping.rayleigh_stiffness": 1e-5}})
print("start", flush=True)
start = time.monotonic()
try:
    flexlink.sweep(scene, flexlink.speed_range("10:2000:1"), jobs=2, steps_per_rev=400, angles=36)
    print("finished", flush=True)
except KeyboardInterrupt:
    print(f"interrupted {{time.monotonic() - start:.3f}}", flush=True)
"""


def test_keyboard_interrupt_stops_a_sweep():
    p = subprocess.Popen([sys.executable, "-c", SWEEP_SCRIPT], stdout=subprocess.PIPE, text=True,
                         start_new_session=True, env=os.environ.copy())
    try:
        assert p.stdout.readline().strip() == "start"
        time.sleep(1.0)  # inside the sweep's threads, GIL released
        os.kill(p.pid, signal.SIGINT)
        out, _ = p.communicate(timeout=60)
    finally:
        if p.poll() is None:  # the sweep did not stop: end it, do not leave it running
            p.kill()
            p.wait()
    assert out.startswith("interrupted"), out
    assert p.returncode == 0


STEADY_SCRIPT = f"""
import time, flexlink
scene = flexlink.load({str(SEED)!r}).update({{
    "mechanism.drive": {{"law": "constant_speed", "theta0_deg": 30, "omega": 20}},
    "damping.rayleigh_mass": 30, "damping.rayleigh_stiffness": 1e-5, "output.every": 100000}})
print("start", flush=True)
start = time.monotonic()
try:
    flexlink.steady(scene, steps_per_rev=5000000)  # minutes: the replicated revolution alone
    print("finished", flush=True)
except KeyboardInterrupt:
    print(f"interrupted {{time.monotonic() - start:.3f}}", flush=True)
"""


def test_keyboard_interrupt_stops_steady_in_its_replicated_revolution():
    p = subprocess.Popen([sys.executable, "-c", STEADY_SCRIPT], stdout=subprocess.PIPE, text=True,
                         start_new_session=True, env=os.environ.copy())
    try:
        assert p.stdout.readline().strip() == "start"
        time.sleep(1.0)  # inside the replicated revolution, GIL released
        os.kill(p.pid, signal.SIGINT)
        out, _ = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    assert out.startswith("interrupted"), out
    assert p.returncode == 0
