#!/usr/bin/env bash
# The eigen-phases end within a second of SIGINT or SIGTERM: `modes --angles 100000` (frozen modes
# at 100 000 crank angles) exits 130 after SIGINT and 143 after SIGTERM, one line naming the phase,
# nothing published and no staging directory left; and a linkage whose driven joint lists ground
# second validates (it crashed with exit 139 before).
#   tests/cli/check_eigen_interrupt.sh build/flexlink SOURCE_DIR
set -uo pipefail
bin=$(realpath "$1") src=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0 failed=0
check() {  # description, command...
  local what=$1; shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL: $what"; fi
}
for sig in INT TERM; do
  out="$work/modes_$sig"
  "$bin" modes "$src/input/slider_crank_ellenbroek.yaml" --angles 100000 --out "$out" >"$work/stdout" 2>"$work/stderr" &
  pid=$!
  sleep 1.5
  start=$(date +%s%N)
  kill -$sig "$pid"
  wait "$pid"
  code=$?
  ms=$(( ($(date +%s%N) - start) / 1000000 ))
  want=$([ $sig = INT ] && echo 130 || echo 143)
  mapfile -t lines <"$work/stderr"
  check "modes SIG$sig: exit $want (got $code)" test "$code" -eq "$want"
  check "modes SIG$sig: within 1 s (took $ms ms)" test "$ms" -le 1000
  check "modes SIG$sig: one line" test ${#lines[@]} -eq 1
  check "modes SIG$sig: names the signal and the phase" grep -q "interrupted by SIG$sig during the modes analysis" "$work/stderr"
  shopt -s nullglob dotglob
  left=("$out"/*)
  shopt -u nullglob dotglob
  check "modes SIG$sig: nothing left in the output directory" test ${#left[@]} -eq 0
  echo "modes SIG$sig: exit $code after $ms ms: ${lines[0]:-}"
done
"$bin" validate "$src/input/linkage_vesal_fourbar.yaml" --set 'mechanism.joints.O1.links=[crank, ground]' \
  >"$work/stdout" 2>"$work/stderr"
code=$?
check "ground listed second on the driven joint: validate exits 0 (got $code)" test "$code" -eq 0
echo "eigen interrupt: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
