#!/usr/bin/env python3
"""Turns bench_scaling's JSON (--benchmark_out) into the Markdown tables of docs/performance.md:
ns per DOF per step (medians of the repetitions, or the single run) per variant and n, ratios against the seed's dense
moment form, and the exponent p of a least-squares fit  time per step ~ n^p  over n = 1e3 .. 1e6.

    build/bench/bench_scaling --benchmark_repetitions=3 --benchmark_out=scaling.json
    bench/scaling_table.py scaling.json [more.json ...]   # several runs' results are combined
"""
import json
import math
import sys
from collections import defaultdict


def main(paths):
    runs = [r for path in paths for r in json.load(open(path))["benchmarks"]]
    ns = defaultdict(dict)  # variant -> n -> ns/DOF/step (median of repetitions, else the one run)
    single = defaultdict(dict)
    for r in runs:
        if not r["run_name"].startswith("newmark_step/"):
            continue
        variant = r["run_name"].split("/")[1]
        if r.get("error_occurred"):
            print(f"failed: {r['run_name']}: {r.get('error_message', '')}", file=sys.stderr)
            continue
        if r.get("aggregate_name") == "median":
            ns[variant][int(round(r["n"]))] = r["ns_per_dof_step"] * 1e9  # stored in seconds
        elif r.get("run_type", "iteration") == "iteration":
            single[variant][int(round(r["n"]))] = r["ns_per_dof_step"] * 1e9
    for variant, row in single.items():  # runs without repetitions
        for n, value in row.items():
            ns[variant].setdefault(n, value)
    sizes = sorted({n for v in ns.values() for n in v})
    print("| variant | " + " | ".join(f"n = {n}" for n in sizes) + " | fitted exponent (1e3..1e6) |")
    print("|---|" + "---|" * (len(sizes) + 1))
    for variant, row in ns.items():
        cells = [f"{row[n]:.1f}" if n in row else "—" for n in sizes]
        pts = [(math.log(n), math.log(row[n] * n)) for n in row if 1000 <= n <= 1_100_000]
        fit = "—"
        if len(pts) >= 3:
            mx = sum(x for x, _ in pts) / len(pts)
            my = sum(y for _, y in pts) / len(pts)
            fit = f"{sum((x - mx) * (y - my) for x, y in pts) / sum((x - mx) ** 2 for x, _ in pts):.3f}"
        print(f"| {variant} | " + " | ".join(cells) + f" | {fit} |")
    base = ns.get("seed_dense_moment_form", {})
    if base:
        print()
        print("| variant | " + " | ".join(f"n = {n}" for n in sorted(base)) + " |")
        print("|---|" + "---|" * len(base))
        for variant, row in ns.items():
            if variant == "seed_dense_moment_form":
                continue
            print(f"| {variant} | " + " | ".join(
                f"{base[n] / row[n]:.0f}x" if n in row else "—" for n in sorted(base)) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
