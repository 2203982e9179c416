#!/usr/bin/env python3
"""Plots chosen columns of a flexlink CSV against time as a self-contained SVG.

    scripts/plot_deflection.py out/vesal_fourbar/deflection.csv docs/seed_deflection.svg \
        coupler.7 coupler.2 rocker.6 crank.3
"""
import csv
import sys

W, H, PAD = 720, 360, 60
COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"]


def main(src, dst, columns):
    with open(src) as f:
        rows = list(csv.DictReader(f))
    t = [float(r["t"]) for r in rows]
    series = {c: [float(r[c]) * 1e6 for r in rows] for c in columns}  # micrometres
    lo = min(min(s) for s in series.values())
    hi = max(max(s) for s in series.values())
    span = hi - lo or 1.0

    def x(v):
        return PAD + (v - t[0]) / (t[-1] - t[0]) * (W - 2 * PAD)

    def y(v):
        return H - PAD - (v - lo) / span * (H - 2 * PAD)

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
           f'<rect width="{W}" height="{H}" fill="white"/>',
           f'<line x1="{PAD}" y1="{y(0):.1f}" x2="{W - PAD}" y2="{y(0):.1f}" stroke="#aaa"/>',
           f'<rect x="{PAD}" y="{PAD}" width="{W - 2 * PAD}" height="{H - 2 * PAD}" fill="none" stroke="#333"/>']
    for k in range(6):
        tv = t[0] + k * (t[-1] - t[0]) / 5
        out.append(f'<text x="{x(tv):.1f}" y="{H - PAD + 16}" text-anchor="middle">{tv:g}</text>')
        vv = lo + k * span / 5
        out.append(f'<text x="{PAD - 6}" y="{y(vv) + 4:.1f}" text-anchor="end">{vv:.1f}</text>')
    out.append(f'<text x="{W / 2}" y="{H - 12}" text-anchor="middle">t (s)</text>')
    out.append(f'<text x="16" y="{H / 2}" transform="rotate(-90 16 {H / 2})" text-anchor="middle">deflection (µm)</text>')
    for i, (name, s) in enumerate(series.items()):
        pts = " ".join(f"{x(a):.1f},{y(b):.1f}" for a, b in zip(t, s))
        colour = COLOURS[i % len(COLOURS)]
        out.append(f'<polyline fill="none" stroke="{colour}" stroke-width="1" points="{pts}"/>')
        out.append(f'<text x="{PAD + 10 + 110 * i}" y="{PAD - 10}" fill="{colour}">{name}</text>')
    out.append("</svg>")
    with open(dst, "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], sys.argv[3:])
