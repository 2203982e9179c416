#!/usr/bin/env bash
# `flexlink info` describes what `run` refuses, and Ctrl-C works in every long phase before the
# time stepping:
#  - a four-bar that closes nowhere (tests/bad_inputs/54): exit 0, grashof none, crank range none,
#    the start failure and "run refused";
#  - a non-Grashof four-bar started outside its crank range, and one that starts inside but is
#    driven past its limit: the range 250.5288 .. 469.4712 deg, the start or motion line, and for
#    the second the stability lines over the part of the motion that assembles;
#  - a 20 000-point link (POINTS, default 20000): info finishes (banded omega_max, no dense
#    eigensolve), timed;
#  - SIGINT during info, validate and run of that scene before any step: exit 130, one line naming
#    the phase, nothing written.
#   tests/cli/check_info.sh build/flexlink input/vesal_fourbar.yaml tests/bad_inputs [POINTS]
set -uo pipefail
bin=$(realpath "$1") scene=$(realpath "$2") bad=$(realpath "$3") points=${4:-20000}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0 failed=0
check() {  # description, command...
  local what=$1; shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL: $what"; fi
}
has() { grep -qF -- "$1" "$work/stdout"; }

"$bin" info "$bad/54_cannot_assemble_at_start.yaml" >"$work/stdout" 2>"$work/stderr"
check "closes nowhere: exit 0" test $? -eq 0
check "closes nowhere: grashof none" has "grashof      none: the loop cannot close (the longest link, 3 m"
check "closes nowhere: crank range none" has "crank range  none"
check "closes nowhere: start line" has "start        the four-bar cannot assemble at crank angle 30 deg"
check "closes nowhere: run refused" has "run          refused: the linkage cannot start"
check "closes nowhere: stderr empty" test ! -s "$work/stderr"

nongrashof=(--set mechanism.links.crank.length=0.5 --set mechanism.links.coupler.length=0.45
            --set mechanism.links.rocker.length=0.45 --set mechanism.ground_length=0.6)
"$bin" info "$scene" "${nongrashof[@]}" --set mechanism.drive.theta0_deg=180 >"$work/stdout" 2>"$work/stderr"
check "outside the range: exit 0" test $? -eq 0
check "outside the range: the range" has "crank range  250.5288 .. 469.4712 deg (through 0 deg); the crank cannot turn fully"
check "outside the range: start line" has "start        the four-bar cannot assemble at crank angle 180 deg"

"$bin" info "$scene" "${nongrashof[@]}" --set mechanism.drive.theta0_deg=10 --set mechanism.drive.omega0=2 \
  --set mechanism.drive.alpha=0 >"$work/stdout" 2>"$work/stderr"
check "driven past the limit: exit 0" test $? -eq 0
check "driven past the limit: motion line" grep -Eq '^motion       .*(cannot assemble|toggle)' "$work/stdout"
check "driven past the limit: run refused" has "run          refused: the motion stops after t = "
check "driven past the limit: stable_dt" has "stable_dt    central_difference"
check "driven past the limit: frequencies" has "frequency    coupler"

# A 20 000-point coupler over 2000 steps: 2001 instants of omega_max.
long=(--set mechanism.links.coupler.mass_points="$points" --set time.steps=2000)
start=$(date +%s%N)
"$bin" info "$scene" "${long[@]}" >"$work/stdout" 2>"$work/stderr"
code=$?
ms=$(( ($(date +%s%N) - start) / 1000000 ))
check "$points points: exit 0" test "$code" -eq 0
check "$points points: 2001 samples" has "2001 samples)"
check "$points points: frequency" has "frequency    coupler"
echo "info, $points-point coupler, 2001 instants: ${ms} ms"

interrupt() {  # name, seconds to wait, command...
  local name=$1 wait=$2; shift 2
  "$@" >"$work/stdout" 2>"$work/stderr" &
  local pid=$!
  sleep "$wait"
  kill -INT "$pid" 2>/dev/null
  wait "$pid"
  local code=$?
  mapfile -t lines <"$work/stderr"
  check "$name: exit 130 (got $code)" test "$code" -eq 130
  check "$name: one line on stderr" test ${#lines[@]} -eq 1
  check "$name: names the signal" test "${lines[0]:0:31}" = "flexlink: interrupted by SIGINT"
  echo "$name: ${lines[0]:-}"
}
# rk4 makes validate and run check the stable step (the stability analysis over 2001 instants).
explicit=(--set "integrator={type: rk4}" --set time.steps=2000 --set mechanism.links.coupler.mass_points="$points")
interrupt "info" 1.0 "$bin" info "$scene" "${long[@]}"
interrupt "validate" 1.0 "$bin" validate "$scene" "${explicit[@]}"
interrupt "run" 1.0 "$bin" run "$scene" "${explicit[@]}" --out "$work/out"
shopt -s nullglob dotglob
left=("$work"/out/*)
check "run: nothing written" test ${#left[@]} -eq 0
echo "info: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
