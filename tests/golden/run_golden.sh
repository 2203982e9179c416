#!/usr/bin/env bash
# Golden outputs: every command (run, steady, modes, sweep, validate, info) on every scene of
# input/ at small step counts, and the Python module's run/steady/modes/sweep on two scenes. Every
# file written, stdout, stderr and the exit code go under OUT/<scene>/<command>/, so that two
# builds can be compared number for number (compare.py). One pass takes about a minute.
#   tests/golden/run_golden.sh BUILD_DIR OUT_DIR
set -u
build=$(cd "$1" && pwd)
out=$2
src=$(cd "$(dirname "$0")/../.." && pwd)
bin=$build/flexlink
rm -rf "$out"; mkdir -p "$out"
# A constant-speed drive for the scenes driven otherwise, so that steady/modes/sweep have work.
cs='mechanism.drive={law: constant_speed, theta0_deg: 0, omega: 20}'
one() {  # one DIR ARGS...: runs the CLI, its files into DIR/files
  local dir=$1; shift
  mkdir -p "$dir"
  (cd "$dir" && "$bin" "$@" >stdout 2>stderr; echo $? >rc)
}
for scene in "$src"/input/*.yaml; do
  name=$(basename "$scene" .yaml)
  d=$out/$name
  steps=$(grep -o 'steps: *[0-9]*' "$scene" | head -1 | grep -o '[0-9]*')
  small=$(( steps > 240 ? 240 : steps ))
  extra=()
  grep -q 'law: constant_speed' "$scene" || extra=(--set "$cs")
  one "$d/validate" validate "$scene" --set time.steps=$small
  one "$d/info" info "$scene" --set time.steps=$small
  one "$d/run" run "$scene" --set time.steps=$small -o files --report
  one "$d/steady" steady "$scene" "${extra[@]}" --steps-per-rev 48 -o files --report
  one "$d/modes" modes "$scene" "${extra[@]}" --angles 6 --modes 2 -o files --report
  one "$d/sweep" sweep "$scene" "${extra[@]}" --speed 140:150:5 --steps-per-rev 48 --angles 6 --modes 2 --jobs 2 -o files --report
done
# The fatigue analysis on the scene that has fatigue properties: one speed, and three.
fat=$src/input/slider_crank_fatigue.yaml
if [ -f "$fat" ]; then
  one "$out/fatigue/one" fatigue "$fat" --steps-per-rev 96 -o files --report
  one "$out/fatigue/speeds" fatigue "$fat" --steps-per-rev 64 --speed 40:60:10 --jobs 2 -o files
fi
# The defects of issue 22, recorded as they are.
ell=$src/input/slider_crank_ellenbroek.yaml
one "$out/defects/steady_deflection_only" steady "$ell" --set 'output.fields=[deflection]' --steps-per-rev 64 -o files
one "$out/defects/sweep_deflection_only" sweep "$ell" --set 'output.fields=[deflection]' --speed 150:150:1 --steps-per-rev 64 --angles 6 -o files
one "$out/defects/run_rpm" run "$ell" --set 'mechanism.drive={law: constant_speed, omega_rpm: 300}' --set time.steps=100 -o files
one "$out/defects/steady_rpm" steady "$ell" --set 'mechanism.drive={law: constant_speed, omega_rpm: 300}' --steps-per-rev 48 -o files
one "$out/defects/modes_rpm" modes "$ell" --set 'mechanism.drive={law: constant_speed, omega_rpm: 300}' --angles 6 -o files
one "$out/defects/sweep_rpm" sweep "$ell" --set 'mechanism.drive={law: constant_speed, omega_rpm: 300}' --speed 30:31:1 --steps-per-rev 48 --angles 6 -o files
# Python: the in-memory results as JSON.
if [ -d "$build/python/flexlink" ]; then
  mkdir -p "$out/python"
  PYTHONPATH=$build/python PYTHONDONTWRITEBYTECODE=1 /usr/bin/python3 "$src/tests/golden/python_golden.py" "$src" "$out/python" \
    >"$out/python/stdout" 2>"$out/python/stderr"; echo $? >"$out/python/rc"
fi
