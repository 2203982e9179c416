#!/usr/bin/env bash
# SIGINT during a run: exit code 130, one line naming the step and time, and no output file left
# behind (neither a complete-looking one nor a hidden partial one).
#   tests/cli/check_interrupt.sh build/flexlink input/vesal_fourbar.yaml
set -uo pipefail
bin=$(realpath "$1") scene=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Long enough to be interrupted (a million steps), short rows (every 1000th step recorded).
"$bin" run "$scene" --out "$work/out" --report --set time.steps=1000000 --set output.every=1000 \
  >"$work/stdout" 2>"$work/stderr" &
pid=$!
# Wait until the run has opened its partial files (in its staging directory), then interrupt.
for _ in $(seq 2400); do  # the runs of the accuracy estimate come first (analyses/RunAccuracy): tens of seconds under the sanitizers
  compgen -G "$work/out/.flexlink-run-*/.*.partial" >/dev/null && break
  sleep 0.05
done
sleep 0.3
kill -INT "$pid"
wait "$pid"
code=$?
fail=0
[ "$code" -eq 130 ] || { echo "FAIL: exit code $code, expected 130"; fail=1; }
mapfile -t lines <"$work/stderr"
[ ${#lines[@]} -eq 1 ] || { echo "FAIL: stderr has ${#lines[@]} lines"; fail=1; }
[[ "${lines[0]:-}" == "flexlink: interrupted by SIGINT at step "*"no output of this run was kept" ]] ||
  { echo "FAIL: message: ${lines[0]:-}"; fail=1; }
shopt -s nullglob dotglob
left=("$work"/out/*)
[ ${#left[@]} -eq 0 ] || { echo "FAIL: files left: ${left[*]}"; fail=1; }
echo "stderr: ${lines[0]:-}"

# SIGINT during the first revolution of a steady-state analysis (the one-revolution map of a
# 1500-point rod at 20 000 steps takes far longer than the wait): 130, one line, nothing published.
ellenbroek=$(dirname "$scene")/slider_crank_ellenbroek.yaml
"$bin" steady "$ellenbroek" --out "$work/steady" --steps-per-rev 20000 --set mechanism.links.rod.mass_points=1500 \
  >"$work/stdout" 2>"$work/stderr" &
pid=$!
sleep 1.5
kill -INT "$pid"
wait "$pid"
code=$?
[ "$code" -eq 130 ] || { echo "FAIL: steady exit code $code, expected 130"; fail=1; }
mapfile -t lines <"$work/stderr"
[ ${#lines[@]} -eq 1 ] || { echo "FAIL: steady stderr has ${#lines[@]} lines"; fail=1; }
[[ "${lines[0]:-}" == "flexlink: interrupted by SIGINT during the steady analysis; nothing was written" ]] ||
  { echo "FAIL: steady message: ${lines[0]:-}"; fail=1; }
left=("$work"/steady/*)
[ ${#left[@]} -eq 0 ] || { echo "FAIL: steady files left: ${left[*]}"; fail=1; }
echo "stderr: ${lines[0]:-}"

# SIGINT between the frozen instants of `modes` (which asked no cancel token before the analyses
# shared one: a long modes ran to its end): 130, one line, nothing published.
"$bin" modes "$ellenbroek" --out "$work/modes" --angles 100000 --set mechanism.links.rod.mass_points=400 \
  >"$work/stdout" 2>"$work/stderr" &
pid=$!
sleep 1.5
kill -INT "$pid"
wait "$pid"
code=$?
[ "$code" -eq 130 ] || { echo "FAIL: modes exit code $code, expected 130"; fail=1; }
mapfile -t lines <"$work/stderr"
[ ${#lines[@]} -eq 1 ] || { echo "FAIL: modes stderr has ${#lines[@]} lines"; fail=1; }
[[ "${lines[0]:-}" == "flexlink: interrupted by SIGINT during the modes analysis; nothing was written" ]] ||
  { echo "FAIL: modes message: ${lines[0]:-}"; fail=1; }
left=("$work"/modes/*)
[ ${#left[@]} -eq 0 ] || { echo "FAIL: modes files left: ${left[*]}"; fail=1; }
echo "stderr: ${lines[0]:-}"
[ "$fail" -eq 0 ] && echo "interrupt: 3 passed, 0 failed"
exit "$fail"
