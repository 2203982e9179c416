#!/usr/bin/env python3
"""Rod mid-span deflection of input/slider_crank_ellenbroek.yaml over its three crank turns, and
its convergence in the number of rod mass points N and in the time step.

Runs build/flexlink (plain runs, one at a time), reads deflection.csv, prints the tables quoted in
docs/mechanisms.md and writes docs/slider_crank_ellenbroek.svg (plain SVG, no plotting library).
    python3 bench/slider_crank_ellenbroek.py [--flexlink build/flexlink] [--work /tmp/flexlink_ellenbroek]
"""
import argparse
import csv
import math
import os
import subprocess

SCENE = "input/slider_crank_ellenbroek.yaml"
L = 0.3
TURN = 2 * math.pi / 150.0
TURNS = 3


def run(flexlink, work, n, steps_per_turn, form="load"):
    out = os.path.join(work, f"N{n}_s{steps_per_turn}_{form}")
    subprocess.run([flexlink, "-q", "run", SCENE, "--out", out,
                    "--set", f"mechanism.links.rod.mass_points={n}",
                    "--set", f"time.steps={steps_per_turn * TURNS}",
                    "--set", f"model.form={form}",
                    "--set", "output.fields=[deflection]"], check=True)
    mid = f"rod.{(n + 1) // 2}"  # x = L/2 exactly for odd N
    t, v = [], []
    with open(os.path.join(out, "deflection.csv")) as f:
        for row in csv.DictReader(f):
            t.append(float(row["t"]))
            v.append(float(row[mid]) / L)
    return t, v


def on_grid(series, stride):
    t, v = series
    return v[::stride]


def svg(curves, path):
    W, H, ml, mr, mt, mb = 760, 420, 80, 20, 50, 50
    vmax = max(max(abs(x) for x in v) for _, _, v, _ in curves)
    vmax = math.ceil(vmax * 1000 / 2) * 2 / 1000  # round up to 0.002
    tmax = TURNS * TURN
    X = lambda t: ml + (W - ml - mr) * t / tmax
    Y = lambda v: mt + (H - mt - mb) * (0.5 - v / (2 * vmax))
    s = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
         f'<rect width="{W}" height="{H}" fill="white"/>']
    for k in range(TURNS + 1):  # crank turns
        x = X(k * TURN)
        s.append(f'<line x1="{x:.1f}" y1="{mt}" x2="{x:.1f}" y2="{H - mb}" stroke="#ddd"/>')
        s.append(f'<text x="{x:.1f}" y="{H - mb + 16}" text-anchor="middle">{k}</text>')
    steps = 4
    for k in range(-steps, steps + 1):
        v = vmax * k / steps
        y = Y(v)
        s.append(f'<line x1="{ml}" y1="{y:.1f}" x2="{W - mr}" y2="{y:.1f}" stroke="{"#999" if k == 0 else "#eee"}"/>')
        s.append(f'<text x="{ml - 6}" y="{y + 4:.1f}" text-anchor="end">{v:.4f}</text>')
    s.append(f'<text x="{(ml + W - mr) / 2}" y="{H - 12}" text-anchor="middle">crank turns (150 rad/s, '
             f'{TURN * 1000:.2f} ms per turn)</text>')
    s.append(f'<text x="16" y="{(mt + H - mb) / 2}" text-anchor="middle" transform="rotate(-90 16 '
             f'{(mt + H - mb) / 2})">rod mid-span deflection v(L/2) / L</text>')
    for i, (label, t, v, colour) in enumerate(curves):
        pts = " ".join(f"{X(a):.2f},{Y(b):.2f}" for a, b in zip(t, v))
        s.append(f'<polyline fill="none" stroke="{colour}" stroke-width="1.2" points="{pts}"/>')
        lx = ml + 160 * i  # legend in the top margin, one entry after the other
        s.append(f'<line x1="{lx}" y1="{mt - 22}" x2="{lx + 25}" y2="{mt - 22}" stroke="{colour}" stroke-width="2"/>')
        s.append(f'<text x="{lx + 30}" y="{mt - 18}">{label}</text>')
    s.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(s) + "\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--flexlink", default="build/flexlink")
    ap.add_argument("--work", default="/tmp/flexlink_ellenbroek")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)

    base = run(a.flexlink, a.work, 21, 720)
    print(f"N = 21, 720 steps/turn: max |v(L/2)|/L = {max(abs(x) for x in base[1]):.5e} "
          f"at t = {base[0][max(range(len(base[1])), key=lambda i: abs(base[1][i]))]:.6f} s")
    for k in range(1, TURNS + 1):
        i0, i1 = (k - 1) * 720, k * 720
        seg = base[1][i0:i1 + 1]
        print(f"  turn {k}: min {min(seg):+.5e}, max {max(seg):+.5e}")

    print("\nconvergence in N (720 steps per turn); differences on the common time grid:")
    byN = {n: run(a.flexlink, a.work, n, 720) for n in (11, 21, 41, 81)}
    ref = byN[81][1]
    for n in (11, 21, 41, 81):
        v = byN[n][1]
        d = max(abs(x - y) for x, y in zip(v, ref))
        print(f"  N = {n:3d}: max |v|/L = {max(abs(x) for x in v):.5e}, max |v - v(N=81)|/L = {d:.3e}")

    print("\nconvergence in dt (N = 21); differences at the 360-per-turn instants:")
    bydt = {s: run(a.flexlink, a.work, 21, s) for s in (360, 720, 1440, 2880)}
    ref = on_grid(bydt[2880], 8)
    for s in (360, 720, 1440, 2880):
        v = on_grid(bydt[s], s // 360)
        d = max(abs(x - y) for x, y in zip(v, ref))
        print(f"  {s:4d} steps/turn (dt = {TURN / s * 1e6:7.3f} us): max |v|/L = "
              f"{max(abs(x) for x in bydt[s][1]):.5e}, max |v - v(2880)|/L = {d:.3e}")

    moment = run(a.flexlink, a.work, 21, 720, "moment")
    d = max(abs(x - y) for x, y in zip(moment[1], base[1]))
    print(f"\nmoment form vs load form (N = 21, 720 steps/turn): max |difference|/L = {d:.3e}")

    svg([("N = 11", *byN[11], "#1f77b4"), ("N = 21 (scene)", *base, "#d62728"), ("N = 41", *byN[41], "#2ca02c")],
        "docs/slider_crank_ellenbroek.svg")
    print("wrote docs/slider_crank_ellenbroek.svg")


if __name__ == "__main__":
    main()
