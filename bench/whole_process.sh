#!/usr/bin/env bash
# Whole-process measurements with /usr/bin/time: the seed scene end to end against the cost of
# starting the process (flexlink --version), and peak memory against the number of mass points.
#   bench/whole_process.sh [BUILD_DIR] [REPEATS]      -> prints Markdown tables
set -euo pipefail
build=${1:-build} repeats=${2:-21}
flexlink=$build/flexlink
seed=input/vesal_fourbar.yaml
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
elapsed() { /usr/bin/time -f "%e %M" "$@" 2>&1 >/dev/null | tail -1; }

# Start-up against the seed scene: medians of interleaved runs, timed to the microsecond.
/usr/bin/python3 - "$flexlink" "$seed" "$out/run" "$repeats" <<'PY'
import statistics, subprocess, sys, time
flexlink, seed, out, repeats = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
cmds = {"flexlink --version": [flexlink, "--version"],
        "flexlink run (seed scene)": [flexlink, "--quiet", "run", seed, "--out", out]}
times = {k: [] for k in cmds}
for _ in range(repeats):
    for k, c in cmds.items():
        t = time.perf_counter()
        subprocess.run(c, check=True, stdout=subprocess.DEVNULL)
        times[k].append(time.perf_counter() - t)
print("| command | median wall (ms) | min (ms) |")
print("|---|---|---|")
for k, v in times.items():
    print(f"| {k} | {1e3 * statistics.median(v):.2f} | {1e3 * min(v):.2f} |")
v, r = statistics.median(times["flexlink --version"]), statistics.median(times["flexlink run (seed scene)"])
print(f"\nseed scene end to end / process start = {r / v:.2f}")
PY
echo
echo "| n (mass points) | steps | wall (s) | peak RSS (MB) | RSS per DOF (bytes) |"
echo "|---|---|---|---|---|"
for s in 1 36 357 3572 35715; do
  n=$((28 * s))
  r=$(elapsed "$flexlink" --quiet run $seed --out "$out/big" --set time.steps=20 --set output.every=20 \
        --set mechanism.links.crank.mass_points=$((5 * s)) --set mechanism.links.coupler.mass_points=$((13 * s)) \
        --set mechanism.links.rocker.mass_points=$((10 * s)))
  t=${r% *}; m=${r#* }
  echo "| $n | 20 | $t | $(awk "BEGIN {print $m / 1024}") | $(awk "BEGIN {printf \"%.0f\", $m * 1024 / $n}") |"
done
