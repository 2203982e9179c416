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

echo "| run | median wall (s) | median peak RSS (MB) |"
echo "|---|---|---|"
for what in version seed; do
  : > "$out/$what"
  for _ in $(seq "$repeats"); do
    if [ $what = version ]; then elapsed "$flexlink" --version >> "$out/$what"
    else elapsed "$flexlink" --quiet run $seed --out "$out/run" >> "$out/$what"; fi
  done
  t=$(cut -d' ' -f1 "$out/$what" | median); m=$(cut -d' ' -f2 "$out/$what" | median)
  echo "| $what | $t | $(awk "BEGIN {print $m / 1024}") |"
done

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
