#!/usr/bin/env bash
# Runs the seed scene through flexlink and through the independent NumPy implementation of the
# seed's moment form (seed_moment_form.py) at several step counts; fails unless deflection.csv
# agrees to 1e-8 relative.  Usage: run_crosscheck.sh FLEXLINK_BINARY SOURCE_DIR WORK_DIR
set -euo pipefail
flexlink=$1 src=$2 work=$3
mkdir -p "$work"
for steps in 30 300 3000; do
  "$flexlink" --quiet run "$src/input/vesal_fourbar.yaml" --out "$work/$steps" --set time.steps=$steps
  /usr/bin/python3 "$src/tests/crosscheck/seed_moment_form.py" --steps $steps \
    --compare "$work/$steps/deflection.csv" --out /dev/null
done
