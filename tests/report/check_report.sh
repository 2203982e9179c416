#!/usr/bin/env bash
# Renders report.html in headless Chromium and checks that it is complete and alive: every plot
# is present with its data lines, the animation script ran (the deflected links have points), the
# page logged no console error and fetched nothing. Saves a screenshot of the page and one of
# the animation at t = 2.1 s into OUTDIR.
#   tests/report/check_report.sh build/flexlink input/vesal_fourbar.yaml OUTDIR [chromium]
set -uo pipefail
bin=$(realpath "$1") scene=$(realpath "$2") outdir=$3 chromium=${4:-chromium}
mkdir -p "$outdir"; outdir=$(realpath "$outdir")
rm -rf "$outdir/run" "$outdir/profile"
"$bin" run "$scene" --out "$outdir/run" --report --quiet --set time.steps=3000 || { echo "FAIL: run"; exit 1; }
page="file://$outdir/run/report.html"
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
       --disable-component-update --disable-sync --user-data-dir="$outdir/profile"
       --enable-logging=stderr --v=0 --virtual-time-budget=3000)
timeout 120 "$chromium" "${flags[@]}" --dump-dom "$page#t=2.1" >"$outdir/dom.html" 2>"$outdir/console.log"
code=$?
timeout 120 "$chromium" "${flags[@]}" --window-size=1360,4300 --screenshot="$outdir/report.png" "$page" \
  >/dev/null 2>>"$outdir/console.log"
timeout 120 "$chromium" "${flags[@]}" --window-size=960,1100 --screenshot="$outdir/animation.png" \
  "$page#t=2.1&animation-only" >/dev/null 2>>"$outdir/console.log"
passed=0 failed=0
check() {  # description, condition (exit status of the rest)
  local what=$1; shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL: $what"; fi
}
count() { grep -o "$1" "$outdir/dom.html" | wc -l; }
links=3
check "chromium exit code $code" test "$code" -eq 0
check "animation script ran" grep -q 'data-animation="ready"' "$outdir/dom.html"
check "animation has frames" grep -Eq 'data-frames="[0-9]{2,}"' "$outdir/dom.html"
check "deflection-time plots" test "$(count '<svg class="plot deflection-time"')" -eq "$links"
check "shape plots" test "$(count '<svg class="plot shape"')" -eq "$links"
check "stress plots" test "$(count '<svg class="plot stress"')" -eq "$links"
check "torque plot" test "$(count '<svg class="plot torque"')" -eq 1
check "every plot has data lines" test "$(count '<polyline class="series"[^>]*points="[0-9]')" -ge $((3 * links + 1))
check "deflected links drawn" test "$(count '<polyline class="flex"[^>]*points="[-0-9]')" -eq "$links"
check "hinges placed" test "$(count '<circle class="hinge"[^>]*cx=')" -eq $((2 * links))
check "rigid chords drawn" test "$(count '<line class="chord"[^>]*x1=')" -eq "$links"
check "clock shows t = 2.1 s" grep -q 't = 2.09[0-9] s, crank angle' "$outdir/dom.html"
check "no console message" bash -c "! grep -E 'CONSOLE|Uncaught' '$outdir/console.log'"
check "nothing fetched from the network" bash -c "! grep -Eq '(src|href)=\"(https?:)?//' '$outdir/run/report.html'"
check "screenshot of the page" test -s "$outdir/report.png"
check "screenshot of the animation" test -s "$outdir/animation.png"
echo "report: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
