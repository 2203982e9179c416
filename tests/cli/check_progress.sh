#!/usr/bin/env bash
# The progress line appears on a terminal (a pseudo-terminal from script(1)) for a run longer than
# a second, and nothing of it reaches stderr when stderr is a pipe or a file.
# STEPS (default 1 500 000, several seconds in a release build) must make a run longer than that.
#   tests/cli/check_progress.sh build/flexlink input/vesal_fourbar.yaml [STEPS]
set -uo pipefail
bin=$(realpath "$1") scene=$(realpath "$2") steps=${3:-1500000}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# accuracy 0.1: at 1 500 000 steps the undamped seed's crank peaks differ by 3 % from those at half the
# steps (rounding at dt = 2e-6 s), and run warns on stderr; this check is about the progress line only.
args="run $scene --out $work/out --set time.steps=$steps --set output.every=10000 --set accuracy=0.1"
fail=0
script -qec "$bin $args" "$work/tty.log" >/dev/null 2>&1 || { echo "FAIL: run on a terminal"; fail=1; }
grep -aq $'\r\[#*\.*\] step [0-9]*/'"$steps"'  t = .* s  ETA [0-9]* s' "$work/tty.log" ||
  { echo "FAIL: no progress line on the terminal"; fail=1; }
"$bin" $args 2>"$work/stderr" >/dev/null || { echo "FAIL: run with stderr to a file"; fail=1; }
[ ! -s "$work/stderr" ] || { echo "FAIL: stderr to a file got: $(head -c 200 "$work/stderr")"; fail=1; }
[ "$fail" -eq 0 ] && echo "progress: 1 passed, 0 failed"
exit "$fail"
