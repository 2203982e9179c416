#!/usr/bin/env bash
# The constant-speed analyses (steady, modes, sweep) on inputs a new user gets wrong:
#  - whole numbers on the command line are decimal: --steps-per-rev 016 is 16 steps (CLI11 read
#    it as octal, 14), --angles/--modes/--harmonics 010 are 10 (were 8);
#  - a speed with no cycle (resonant, or a cycle that does not close) has no peak: null in
#    summary.json, empty fields in sweep.csv (not 0, not a crank angle of 0);
#  - sweep.csv has a residual column: a cycle that closes has it far below 1e-6 and its peaks,
#    one that does not (1 step per revolution) has it above and no peaks;
#  - the steady state is computed by its own scheme (analyses/Accuracy), whatever the scene's
#    transient integrator: an explicit scheme, rk4 at a step past its stable limit and
#    modal_exponential give the cycle of the default scene (they were refused, or looped on an
#    exploding map, before the steady state chose its scheme);
#  - SIGTERM or SIGINT during the continuation of a linkage whose crank turns 16 revolutions per
#    step (validate): exit 130 (SIGINT) or 143 (SIGTERM) within a second.
#   tests/cli/check_cycle_inputs.sh build/flexlink input
set -uo pipefail
bin=$(realpath "$1") input=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
scene=$input/slider_crank_ellenbroek.yaml
passed=0 failed=0
check() {  # check NAME CONDITION-STATUS [DETAIL]
  if [ "$2" -eq 0 ]; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL $1 ${3:-}"; fi
}
py() { python3 - "$@"; }

# Decimal whole numbers.
"$bin" steady "$scene" -q --steps-per-rev 016 --out "$work/s16"
check "steady --steps-per-rev 016 runs" $?
py "$work/s16/summary.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
sys.exit(0 if s["steps_per_revolution"] == 16 else f"steps_per_revolution {s['steps_per_revolution']}")
EOF
check "--steps-per-rev 016 is 16" $?
"$bin" modes "$scene" -q --angles 010 --modes 010 --out "$work/m10"
check "modes --angles 010 --modes 010 runs" $?
py "$work/m10/modes.csv" <<'EOF'
import csv, sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
header = rows[0]
want = ["crank_deg", "t"] + [f"rod.omega{i}" for i in range(1, 11)]
sys.exit(0 if header == want and len(rows) == 11 else f"header {header}, {len(rows) - 1} rows")
EOF
check "--angles 010 and --modes 010 are 10" $?
"$bin" sweep "$scene" -q --speed 100:110:10 --steps-per-rev 90 --angles 2 --modes 1 --harmonics 010 --out "$work/h10"
check "sweep --harmonics 010 runs" $?
py "$work/h10/summary.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
sys.exit(0 if s["harmonics"] == 10 else f"harmonics {s['harmonics']}")
EOF
check "--harmonics 010 is 10" $?
for bad in "--steps-per-rev 0x10" "--steps-per-rev 1e3" "--steps-per-rev -3" "--angles 08x"; do
  # shellcheck disable=SC2086
  "$bin" steady "$scene" $bad --out "$work/bad" >"$work/stdout" 2>"$work/stderr"
  code=$?
  mapfile -t lines <"$work/stderr"
  [ "$code" -eq 2 ] && [ ${#lines[@]} -eq 1 ] && [ ${#lines[0]} -lt 200 ] && [[ "${lines[0]}" == *"is not a whole number"* ]]
  check "steady $bad refused in one short line" $? "(exit $code: ${lines[0]:-})"
done

# A resonant speed: without geometric stiffness and damping the rod's stiffness and mass are
# constant, so Newmark's one-revolution map of its first mode turns by N * 2 atan(w1 dt / 2); the
# crank speed where that is 12 pi (k = 6 turns a revolution) makes a multiplier 1 exactly.
nogeo=(--set model.geometric_stiffness=false --set damping.rayleigh_mass=0)
"$bin" modes "$scene" -q --angles 2 --modes 1 "${nogeo[@]}" --out "$work/m1"
check "modes of the rod without geometric stiffness" $?
omega=$(py "$work/m1/modes.csv" <<'EOF'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1], newline="")))
w = [float(r["rod.omega1"]) for r in rows]
assert max(w) == min(w), w  # constant over the revolution
n, k = 90, 6
print(repr(math.pi * w[0] / (n * math.tan(math.pi * k / n))))
EOF
)
check "the resonant speed" $? "$omega"
"$bin" steady "$scene" --steps-per-rev 90 "${nogeo[@]}" --set "mechanism.drive.omega=$omega" --out "$work/res" \
  >"$work/stdout" 2>"$work/stderr"
code=$?
[ "$code" -eq 1 ] && grep -q "resonance at omega" "$work/stderr"
check "steady at the resonant speed: exit 1, resonance" $? "(exit $code: $(cat "$work/stderr"))"
py "$work/res/summary.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
rod = s["links"]["rod"]
assert s["verdict"] == "resonant", s["verdict"]
for key in ("max_abs_deflection", "point", "crank_deg", "max_abs_stress", "stress_point", "stress_crank_deg"):
    assert rod[key] is None, (key, rod[key])
EOF
check "steady summary.json at resonance: no peak (null), no point 0" $?
"$bin" sweep "$scene" -q --speed "$omega:$omega:1" --steps-per-rev 90 --angles 2 --modes 1 "${nogeo[@]}" --out "$work/sres"
check "sweep at the resonant speed runs" $?
py "$work/sres/sweep.csv" <<'EOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1], newline="")))
r = rows[0]
assert r["verdict"] == "resonant", r["verdict"]
for key in ("residual", "rod.max_abs_deflection", "rod.deflection_crank_deg", "rod.max_abs_stress", "rod.stress_crank_deg"):
    assert r[key] == "", (key, r[key])
EOF
check "sweep.csv at resonance: empty peaks and crank angles" $?

# The residual column.
"$bin" sweep "$scene" -q --speed 100:150:50 --steps-per-rev 1 --angles 2 --modes 1 --out "$work/r1"
check "sweep at 1 step per revolution runs" $?
"$bin" sweep "$scene" -q --speed 100:150:50 --steps-per-rev 90 --angles 2 --modes 1 --out "$work/r90"
check "sweep at 90 steps per revolution runs" $?
py "$work/r1/sweep.csv" "$work/r90/sweep.csv" <<'EOF'
import csv, sys
bad = list(csv.DictReader(open(sys.argv[1], newline="")))
good = list(csv.DictReader(open(sys.argv[2], newline="")))
for r in bad:
    assert float(r["residual"]) > 1e-6, r["residual"]
    assert r["rod.max_abs_deflection"] == "" and r["rod.deflection_crank_deg"] == "", r
for r in good:
    assert 0 <= float(r["residual"]) < 1e-9, r["residual"]
    assert float(r["rod.max_abs_deflection"]) > 1e-4, r["rod.max_abs_deflection"]
EOF
check "sweep.csv residual: above 1e-6 without peaks at 1 step, below 1e-9 with peaks at 90" $?

# SIGTERM and SIGINT in the continuation: 100 rad (16 revolutions) per step of 0.1 s, 3000 steps
# (half a minute of continuation); the check between the steps used to come every 1024 steps.
fast=(--set mechanism.drive.omega0=1000 --set mechanism.drive.alpha=0 --set time.end=300 --set time.steps=3000)
for sig in TERM INT; do
  "$bin" validate "$input/linkage_vesal_fourbar.yaml" "${fast[@]}" >"$work/stdout" 2>"$work/stderr" &
  pid=$!
  sleep 1
  start=$(date +%s.%N)
  kill -"$sig" "$pid"
  wait "$pid"
  code=$?
  took=$(echo "$(date +%s.%N) - $start" | bc)
  mapfile -t lines <"$work/stderr"
  want=130; [ "$sig" = TERM ] && want=143; [ "$code" -eq "$want" ] && [ ${#lines[@]} -eq 1 ] && [[ "${lines[0]}" == "flexlink: interrupted by SIG$sig while checking the motion"* ]] &&
    [ "$(echo "$took < 1" | bc)" -eq 1 ]
  check "validate: SIG$sig in the continuation stops within 1 s" $? "(exit $code after $took s: ${lines[0]:-})"
done

# The scene's transient scheme does not enter the steady state: the same rho and peaks.
damped=(--set damping.rayleigh_mass=5 --set damping.rayleigh_stiffness=0)
"$bin" steady "$scene" -q "${damped[@]}" --steps-per-rev 64 --out "$work/ref"
check "steady, default scheme, runs" $?
for integ in central_difference rk4 modal_exponential; do
  "$bin" steady "$scene" -q "${damped[@]}" --steps-per-rev 64 --set "integrator.type=$integ" --out "$work/$integ"
  check "steady with integrator $integ runs" $?
  py "$work/ref/summary.json" "$work/$integ/summary.json" <<'EOF'
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
peaks = lambda s: [l.get("max_abs_deflection") for l in s["links"].values()]
same = a["rho"] == b["rho"] and peaks(a) == peaks(b)
sys.exit(0 if same and 0 < a["rho"] < 1 else f"rho {a['rho']} vs {b['rho']}")
EOF
  check "steady with integrator $integ gives the default scene's cycle" $?
done

echo "cycle_inputs: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
