#!/usr/bin/env bash
# Unit slips a new user makes, warned about by name (analyses/Warnings):
#  - the seed four-bar written in millimetres: every implausible length (the three links and the
#    ground), E and the density in one warning each, not only the longest link;
#  - a 10 m deep section on 0.3 m links (a diameter in millimetres read as metres): the depth
#    against the link's length (beam theory fails); the stress limit: test_analyses_unit_warnings.cpp;
#  - none of these on the scenes of input/ (validate prints no warning about units there).
#   tests/cli/check_unit_warnings.sh build/flexlink input
set -uo pipefail
bin=$(realpath "$1") input=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0 failed=0
check() {
  if [ "$2" -eq 0 ]; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL $1 ${3:-}"; fi
}
seed=$input/vesal_fourbar.yaml

# In millimetres: lengths x 1000, E in N/mm^2 (MPa), density in t/mm^3, I in mm^4.
mm=(--set mechanism.ground_length=700 --set mechanism.links.crank.length=300 --set mechanism.links.coupler.length=800
    --set mechanism.links.rocker.length=600 --set mechanism.material.E=200000 --set mechanism.material.density=7.8e-9
    --set mechanism.section.I=200 --set mechanism.section.fibre_distance=4)
"$bin" validate "$seed" "${mm[@]}" >"$work/stdout" 2>"$work/stderr"
code=$?
w=$(grep "lengths are read in metres" "$work/stderr")
[ "$code" -eq 0 ] && [[ "$w" == *"the crank is 300 m long"* ]] && [[ "$w" == *"the coupler is 800 m long"* ]] &&
  [[ "$w" == *"the rocker is 600 m long"* ]] && [[ "$w" == *"the ground is 700 m long"* ]]
check "a scene in millimetres: every long link and the ground named" $? "(exit $code: $(cat "$work/stderr"))"
grep -q "E = 200000 Pa is outside" "$work/stderr" && grep -q "density 7.8e-09 kg/m^3 is outside" "$work/stderr"
check "a scene in millimetres: E and the density" $? "($(cat "$work/stderr"))"

# A 10 m diameter on the seed's links: the section is deeper than its links are long.
"$bin" run "$seed" --set 'mechanism.section={circle: {diameter: 10}}' --set time.steps=60 --out "$work/deep" \
  >"$work/stdout" 2>"$work/stderr"
code=$?
w=$(grep "beam theory" "$work/stderr")
[ "$code" -eq 0 ] && [[ "$w" == *"the crank's section is 10 m deep on a 0.3 m link (3.33e+03 % of its length)"* ]] &&
  [[ "$w" == *"the coupler's section is 10 m deep on a 0.8 m link"* ]] && [[ "$w" == *"the rocker's section is 10 m deep"* ]]
check "a 10 m section on 0.3 m links: depth against length" $? "(exit $code: $(cat "$work/stderr"))"
python3 - "$work/deep/summary.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
assert any("beam theory" in w for w in s["warnings"]), s["warnings"]
EOF
check "the depth warning in summary.json" $?

# The shipped scenes: no unit warning.
for scene in "$input"/*.yaml; do
  "$bin" validate "$scene" >"$work/stdout" 2>"$work/stderr"
  ! grep -q -e "read in metres" -e "beam theory" -e "is outside" "$work/stderr"
  check "no unit warning on $(basename "$scene")" $? "($(cat "$work/stderr"))"
done

echo "unit_warnings: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
