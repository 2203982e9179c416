#!/usr/bin/env python3
"""The default steady-state verdicts of two finite-element scenes against converged ones
(docs/analyses.md, "Default verdicts on finite-element scenes"). For each scene, at constant speed
with Rayleigh damping (5 1/s, 2e-5 s), three sweeps over the same speeds:

  A  default: accuracy 1e-3, the steps per revolution chosen by flexlink;
  B  converged in steps: accuracy 1e-4 (about three times the steps, a tenth of the error);
  C  converged in elements: every link at twice its elements, accuracy 1e-3;

then the verdicts speed by speed (A = B = C asked), rho of each, and for every speed the parametric
resonance conditions (w_i + w_j) / k = omega (i = j: the principal ones 2 w_i / k) met by the frozen
frequency bands of A's sweep.csv (w_i from its min to its max over the revolution, i, j = 1..3,
k = 1..20): whether the unstable speeds are those where the coupled structure's frequencies meet
such a condition. Exit 1 when a verdict differs.

usage: fe_verdicts.py FLEXLINK [SPEEDS] [JOBS] [SCENES]
       (SPEEDS default 100:900:20rpm, JOBS 2, SCENES: "seed", "sixbar" or "both", the default)
"""
import csv
import json
import os
import subprocess
import sys
import tempfile
import time

SRC = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DAMPING = ["--set", "damping.rayleigh_mass=5", "--set", "damping.rayleigh_stiffness=2e-5"]


def sixbar_fe(tmp):
    """input/stephenson_sixbar.yaml with hermite_fe links of 4 elements each (the rigid coupler kept)."""
    text = open(os.path.join(SRC, "input", "stephenson_sixbar.yaml")).read()
    for n in ("5", "9", "7"):
        text = text.replace(f"mass_points: {n}", "elements: 4")
    text = text.replace("model: {form: load,", "model: {element: hermite_fe,")
    path = os.path.join(tmp, "stephenson_sixbar_fe.yaml")
    open(path, "w").write(text)
    return path


SCENES = [
    ("coupled FE seed", os.path.join(SRC, "input", "vesal_fourbar_fe.yaml"),
     "mechanism.drive={law: constant_speed, theta0_deg: 30, omega: 20}",
     {"crank": 4, "coupler": 8, "rocker": 6}),
    ("FE Stephenson six-bar", None, "mechanism.drive={law: constant_speed, theta0_deg: 0, omega: 20}",
     {"crank": 4, "rocker": 4, "link": 4, "output": 4}),
]


def sweep(flexlink, scene, drive, extra, speeds, jobs, out):
    cmd = [flexlink, "sweep", scene, "--set", drive, *DAMPING, *extra, "--speed", speeds, "--angles", "4",
           "--modes", "3", "--jobs", str(jobs), "-o", out, "-q"]
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True)
    wall = time.perf_counter() - t0
    with open(os.path.join(out, "sweep.csv")) as f:
        rows = list(csv.DictReader(f))
    return rows, wall


def frozen_first(flexlink, scene, drive, rpm, tmp):
    """The first frozen frequency's range over the revolution at rpm (modes, 72 angles): negative
    where the frozen stiffness K(t), with the axial-force and centrifugal terms, is not definite."""
    out = os.path.join(tmp, f"m{rpm:g}")
    at = drive.replace("omega: 20", f"omega_rpm: {rpm:.17g}")
    subprocess.run([flexlink, "modes", scene, "--set", at, *DAMPING, "--angles", "72", "--modes", "1", "-o", out, "-q"],
                   check=True)
    d = json.load(open(os.path.join(out, "summary.json")))
    sets = list(d.get("coupled", {}).values()) or [l for l in d["links"].values() if "omega_min" in l]
    return min(x["omega_min"][0] for x in sets), min(x["omega_max"][0] for x in sets)


def conditions(row, omega, kmax=20):
    """The conditions (w_i + w_j) / k = omega met by the frequency bands of one sweep.csv row."""
    bands = []
    for name in row:
        if name.endswith("_min") and ".omega" in name:
            base = name[:-4]
            if base + "_max" in row and row[name] and row[base + "_max"]:
                bands.append((base, float(row[name]), float(row[base + "_max"])))
    met = []
    for a in range(len(bands)):
        for b in range(a, len(bands)):
            lo, hi = bands[a][1] + bands[b][1], bands[a][2] + bands[b][2]
            for k in range(1, kmax + 1):
                if lo / k <= omega <= hi / k:
                    label = f"2*{bands[a][0]}/{k}" if a == b else f"({bands[a][0]}+{bands[b][0]})/{k}"
                    met.append(label)
    return met


def main():
    flexlink = os.path.abspath(sys.argv[1])
    speeds = sys.argv[2] if len(sys.argv) > 2 else "100:900:20rpm"
    jobs = int(sys.argv[3]) if len(sys.argv) > 3 else 2
    which = sys.argv[4] if len(sys.argv) > 4 else "both"
    tmp = tempfile.mkdtemp()
    differ = 0
    for n, (title, scene, drive, elements) in enumerate(SCENES):
        if which != "both" and which != ("seed", "sixbar")[n]:
            continue
        scene = scene or sixbar_fe(tmp)
        refined = []
        for link, n in elements.items():
            refined += ["--set", f"mechanism.links.{link}.elements={2 * n}"]
        a, wa = sweep(flexlink, scene, drive, [], speeds, jobs, os.path.join(tmp, "a"))
        b, wb = sweep(flexlink, scene, drive, ["--set", "accuracy=1e-4"], speeds, jobs, os.path.join(tmp, "b"))
        c, wc = sweep(flexlink, scene, drive, refined, speeds, jobs, os.path.join(tmp, "c"))
        print(f"## {title}: {len(a)} speeds {speeds}; wall A {wa:.1f} s, B {wb:.1f} s, C {wc:.1f} s")
        print("| rpm | A rho (est. error) | A steps | B rho (1e-4) | C rho (2x elements) | verdict A / B / C | "
              "frozen w1 min..max (rad/s) | conditions met |")
        print("|---|---|---|---|---|---|---|---|")
        unstable = with_condition = stable_with_condition = 0
        for ra, rb, rc in zip(a, b, c):
            va, vb, vc = ra["verdict"], rb["verdict"], rc["verdict"]
            same = va == vb == vc
            differ += not same
            met = conditions(ra, float(ra["omega"]))
            if va != "stable":
                unstable += 1
                with_condition += bool(met)
            else:
                stable_with_condition += bool(met)
            w1 = frozen_first(flexlink, scene, drive, float(ra["rpm"]), tmp)
            print(f"| {float(ra['rpm']):.0f} | {float(ra['rho']):.6g} ({ra['rho_estimated_error']}) | "
                  f"{ra['steps_per_revolution']} | {float(rb['rho']):.6g} | {float(rc['rho']):.6g} | "
                  f"{va} / {vb} / {vc}{'' if same else ' DIFFER'} | {w1[0]:.1f}..{w1[1]:.1f} | "
                  f"{', '.join(met[:4])}{' ...' if len(met) > 4 else ''} |")
        print(f"\n{unstable} speeds not stable, {with_condition} of them meet a condition; "
              f"{stable_with_condition} of {len(a) - unstable} stable speeds meet one too\n")
    print("verdicts differ at", differ, "speeds")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
