#!/usr/bin/env bash
# Renders report.html in headless Chromium and checks that it is complete and alive: every plot
# is present with its data lines, the animation script ran (the deflected links have points, a
# linkage's rigid body its polygon, a spring its zig-zag and a force its arrow), the page logged no console error and fetched nothing. Saves a screenshot of the page and one of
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

# A sweep's report (steady/modes/sweep share output/AnalysisReport): a small slider-crank sweep,
# rendered once; every chart present with its data, the crossings listed, no console message.
sweep_scene=$(realpath "$(dirname "$0")/../../input/slider_crank_ellenbroek.yaml")
rm -rf "$outdir/sweep"
"$bin" sweep "$sweep_scene" --speed 100:140:10 --steps-per-rev 90 --angles 8 --harmonics 10 --report --quiet \
  --out "$outdir/sweep" --set damping.rayleigh_mass=40 --set damping.rayleigh_stiffness=1e-6
check "sweep with --report" test $? -eq 0
timeout 120 "$chromium" "${flags[@]}" --dump-dom "file://$outdir/sweep/report.html" >"$outdir/sweep_dom.html" \
  2>"$outdir/sweep_console.log"
check "sweep: chromium exit code" test $? -eq 0
timeout 120 "$chromium" "${flags[@]}" --window-size=1360,2000 --screenshot="$outdir/sweep.png" \
  "file://$outdir/sweep/report.html" >/dev/null 2>>"$outdir/sweep_console.log"
scount() { grep -o "$1" "$outdir/sweep_dom.html" | wc -l; }
crossings=$(/usr/bin/python3 -c 'import json,sys; print(len(json.load(open(sys.argv[1]))["crossings"]))' "$outdir/sweep/summary.json")
check "sweep: peak, stability and Campbell charts" test "$(scount '<svg class="plot sweep-peak"')" -eq 1 \
  -a "$(scount '<svg class="plot stability"')" -eq 1 -a "$(scount '<svg class="plot campbell"')" -eq 1
check "sweep: data lines drawn" test "$(scount '<polyline class="series"[^>]*points="[0-9]')" -ge 2
check "sweep: three frequency bands" test "$(scount '<polygon class="band"[^>]*points="[0-9]')" -eq 3
check "sweep: ten harmonics" test "$(scount '<polyline class="guide"')" -eq 10
check "sweep: crossings found" test "$crossings" -gt 0
check "sweep: every crossing listed and marked" test "$(scount '<tr class="crossing">')" -eq "$crossings" \
  -a "$(scount '<circle class="marker"')" -eq "$crossings"
check "sweep: no console message" bash -c "! grep -E 'CONSOLE|Uncaught' '$outdir/sweep_console.log'"
check "sweep: nothing fetched" bash -c "! grep -Eq '(src|href)=\"(https?:)?//' '$outdir/sweep/report.html'"
check "sweep: screenshot" test -s "$outdir/sweep.png"
# A linkage with a rigid body (the Stephenson six-bar's ternary coupler): the animation draws it as a
# polygon of its three points, placed by the script at the frame shown.
plate_scene=$(realpath "$(dirname "$0")/../../input/stephenson_sixbar.yaml")
rm -rf "$outdir/plate"
"$bin" run "$plate_scene" --out "$outdir/plate" --report --quiet --set time.steps=200
check "six-bar with --report" test $? -eq 0
timeout 120 "$chromium" "${flags[@]}" --dump-dom "file://$outdir/plate/report.html#t=0.5" >"$outdir/plate_dom.html" \
  2>"$outdir/plate_console.log"
timeout 120 "$chromium" "${flags[@]}" --window-size=960,1100 --screenshot="$outdir/plate.png" \
  "file://$outdir/plate/report.html#t=0.5&animation-only" >/dev/null 2>>"$outdir/plate_console.log"
check "six-bar: the plate drawn with its three points" \
  grep -Eq '<polygon class="plate"[^>]*points="[-0-9.e]+,[-0-9.e]+ [-0-9.e]+,[-0-9.e]+ [-0-9.e]+,[-0-9.e]+"' "$outdir/plate_dom.html"
check "six-bar: no console message" bash -c "! grep -E 'CONSOLE|Uncaught' '$outdir/plate_console.log'"
# A scene with a spring-damper and a process force (the press): the script draws the spring as a
# zig-zag of 15 points between the ram and its ground point, and the press force as an arrow (a
# line and its head) at the frame shown (crank angle 320 deg of the second turn: -1000 N).
press_scene=$(realpath "$(dirname "$0")/../../input/slider_crank_press.yaml")
rm -rf "$outdir/press"
"$bin" run "$press_scene" --out "$outdir/press" --report --quiet --set time.steps=360
check "press with --report" test $? -eq 0
timeout 120 "$chromium" "${flags[@]}" --dump-dom "file://$outdir/press/report.html#t=0.1978" >"$outdir/press_dom.html" \
  2>"$outdir/press_console.log"
timeout 120 "$chromium" "${flags[@]}" --window-size=960,900 --screenshot="$outdir/press.png" \
  "file://$outdir/press/report.html#t=0.1978&animation-only" >/dev/null 2>>"$outdir/press_console.log"
check "press: the spring drawn as a zig-zag" \
  grep -Eq '<polyline class="spring"[^>]*points="([-0-9.e]+,[-0-9.e]+ ){14}[-0-9.e]+,[-0-9.e]+"' "$outdir/press_dom.html"
check "press: the force drawn as an arrow" \
  grep -Eq '<path class="force"[^>]*d="M[-0-9.e]+ [-0-9.e]+ L[-0-9.e]+ [-0-9.e]+ M[-0-9.e]+ [-0-9.e]+ L' "$outdir/press_dom.html"
check "press: the force legend" grep -q 'id="loads-legend"' "$outdir/press_dom.html"
check "press: no console message" bash -c "! grep -E 'CONSOLE|Uncaught' '$outdir/press_console.log'"
echo "report: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
