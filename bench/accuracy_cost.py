#!/usr/bin/env python3
"""Cost of the steady state's automatic step choice with its error estimate against a fixed step count,
side by side in one run (docs/analyses.md, "Accuracy"): alternating repetitions of

  A: BASE_FLEXLINK steady SCENE --steps-per-rev 4000   (the flexlink before the accuracy work)
  B: NEW_FLEXLINK  steady SCENE                        (automatic steps for accuracy 1e-3, with the estimate)

and the 100-speed sweep of the seed with estimates (B only, --jobs 2). Prints the medians of the
process CPU time (user + sys of the child) and of the wall time, and their ratios.

With --run-modes, BASE_FLEXLINK is a build without run's and modes' estimates, and the script also
times `run` on shipped scenes (as given, and the seed at 30000 steps) and `modes` (72 angles) with
both builds, alternately: the cost of the estimate (runs at half and a quarter of the steps; the
frozen cycle at 2 and 4 times the points).

usage: accuracy_cost.py BASE_FLEXLINK NEW_FLEXLINK SCENE [REPETITIONS] [--run-modes]
"""
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time


def timed(cmd):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, wall


def run_modes(base, new, reps, out):
    src = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    cs = "mechanism.drive={law: constant_speed, theta0_deg: 30, omega: 20}"
    cases = [("run: seed, 30000 steps", ["run", "input/vesal_fourbar.yaml", "--set", "time.steps=30000"]),
             ("run: FE seed, 3000 steps", ["run", "input/vesal_fourbar_fe.yaml"]),
             ("run: Ellenbroek rod, 2160 steps", ["run", "input/slider_crank_ellenbroek.yaml"]),
             ("run: Stephenson six-bar, 5000 steps", ["run", "input/stephenson_sixbar.yaml"]),
             ("modes: seed, 72 angles", ["modes", "input/vesal_fourbar.yaml", "--set", cs]),
             ("modes: FE seed, 72 angles", ["modes", "input/vesal_fourbar_fe.yaml", "--set", cs])]
    med = statistics.median
    print("| case | CPU before | CPU with the estimate | ratio |")
    print("|---|---|---|---|")
    for title, args in cases:
        a, b = [], []
        for _ in range(reps):
            a.append(timed([base, *args, "-o", os.path.join(out, "ra"), "-q"])[0])
            b.append(timed([new, *args, "-o", os.path.join(out, "rb"), "-q"])[0])
        print(f"| {title} | {med(a)*1e3:.0f} ms | {med(b)*1e3:.0f} ms | {med(b)/med(a):.2f} |")


def main():
    base, new, scene = (os.path.abspath(x) for x in sys.argv[1:4])
    reps = int(sys.argv[4]) if len(sys.argv) > 4 and sys.argv[4].isdigit() else 11
    if "--run-modes" in sys.argv:
        os.chdir(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
        run_modes(base, new, reps, tempfile.mkdtemp())
    out = tempfile.mkdtemp()
    a_cpu, a_wall, b_cpu, b_wall = [], [], [], []
    for _ in range(reps):
        c, w = timed([base, "steady", scene, "-o", os.path.join(out, "a"), "--steps-per-rev", "4000", "-q"])
        a_cpu.append(c), a_wall.append(w)
        c, w = timed([new, "steady", scene, "-o", os.path.join(out, "b"), "-q"])
        b_cpu.append(c), b_wall.append(w)
    med = statistics.median
    print(f"load average {os.getloadavg()}")
    print(f"fixed 4000 steps/rev (base): cpu {med(a_cpu)*1e3:.1f} ms, wall {med(a_wall)*1e3:.1f} ms")
    print(f"automatic + estimate (new):  cpu {med(b_cpu)*1e3:.1f} ms, wall {med(b_wall)*1e3:.1f} ms")
    print(f"ratio new / base: cpu {med(b_cpu)/med(a_cpu):.2f}, wall {med(b_wall)/med(a_wall):.2f}")
    sweeps = []
    for _ in range(3):
        sweeps.append(timed([new, "sweep", scene, "-o", os.path.join(out, "s"), "--speed", "5:59.45:0.55",
                             "--angles", "36", "--jobs", "2", "-q"]))
    print(f"100-speed sweep with estimates, 2 jobs: cpu {med([s[0] for s in sweeps]):.2f} s, "
          f"wall {med([s[1] for s in sweeps]):.2f} s (runs: {[round(s[1], 2) for s in sweeps]})")
    print(f"load average {os.getloadavg()}")


if __name__ == "__main__":
    main()
