#!/usr/bin/env bash
# Assembling a `type: linkage` from its link lengths (docs/cli.md, `assemble`, `info`):
#  - the Watt six-bar with its first coupler lengthened from 0.35 m to 0.40 m: run's checks
#    (validate) warn naming point B, its distance from the drawing and the longest member; the
#    shipped drawing gives no such warning;
#  - `assemble` prints the points; pasted into the scene in place of the drawing they reproduce the
#    same pose (assemble again: every coordinate within 1e-9 m) and the warning is gone; the same at
#    --crank-angle 90 and with --flip D (the output dyad on its other branch: D mirrored across
#    C-O3, so both links keep their lengths);
#  - a linkage that cannot assemble (tests/bad_inputs/100): info exits 0 and describes it (four-bar
#    loop, crank range, start, run refused); assemble exits 2 naming the loop and its links; one
#    that assembles but is refused for another reason (a finite-element restriction) is exit 2.
#   tests/cli/check_assembly.sh build/flexlink input tests/bad_inputs
set -uo pipefail
bin=$(realpath "$1") input=$(realpath "$2") bad=$(realpath "$3")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0 failed=0
check() {  # description, command...
  local what=$1; shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL: $what"; fi
}
watt=$input/watt_sixbar.yaml
long=(--set mechanism.links.coupler1.length=0.40)

# The scene with its points: block replaced by assemble's output (file OUT from SCENE and YAML).
paste_points() {  # scene, assembled, out
  python3 - "$1" "$2" "$3" <<'EOF'
import sys
scene, assembled, out = sys.argv[1:4]
lines = open(scene).read().splitlines()
new = [l for l in open(assembled).read().splitlines() if not l.lstrip().startswith("#")]
i = lines.index("  points:")
j = i + 1
while j < len(lines) and lines[j].startswith("    "):
    j += 1
open(out, "w").write("\n".join(lines[:i] + new + lines[j:]) + "\n")
EOF
}
# Every point of two assemble outputs within 1e-9 m.
same_points() {  # a, b
  python3 - "$1" "$2" <<'EOF'
import re, sys
def read(p):
    return {m.group(1): (float(m.group(2)), float(m.group(3)))
            for m in re.finditer(r"^    (\S+): \[([^,]+), ([^\]]+)\]$", open(p).read(), re.M)}
a, b = read(sys.argv[1]), read(sys.argv[2])
worst = max(max(abs(a[k][0] - b[k][0]), abs(a[k][1] - b[k][1])) for k in a)
sys.exit(0 if a.keys() == b.keys() and len(a) >= 7 and worst <= 1e-9 else 1)
EOF
}

"$bin" validate "$watt" --set time.steps=50 >"$work/stdout" 2>"$work/stderr"
check "shipped drawing: validate ok" test $? -eq 0
check "shipped drawing: no drawing warning" bash -c "! grep -q 'from the drawing' '$work/stderr'"

"$bin" validate "$watt" "${long[@]}" --set time.steps=50 >"$work/stdout" 2>"$work/stderr"
check "lengthened coupler: validate exits 0" test $? -eq 0
check "lengthened coupler: warning names point B with its file position" \
  grep -Eq "warning: .*watt_sixbar.yaml:[0-9]+:[0-9]+: the linkage assembles at its drawing's crank angle \(0 deg\) with points? moved more than 5 % of its longest member \(0.4 m\) from the drawing: [A-Z]+ 0\.[0-9]+ m" "$work/stderr"
# B's distance: where the circles |B - A| = 0.40 (A = [0.1, 0]) and |B - O2| = 0.25 (O2 = [0.3, 0])
# meet, above the ground line as drawn.
expect=$(python3 -c "
import math
ax, ox, l1, l2 = 0.1, 0.3, 0.40, 0.25
d = ox - ax
x = (d*d + l1*l1 - l2*l2) / (2*d)
y = math.sqrt(l1*l1 - x*x)
print(f'{math.hypot(ax + x - 0.35, y - 0.244948974278):.4g}')")
check "lengthened coupler: B moved $expect m" grep -q "B $expect m" "$work/stderr"

"$bin" assemble "$watt" "${long[@]}" >"$work/a1.yaml" 2>"$work/stderr"
check "assemble: exit 0" test $? -eq 0
check "assemble: stderr empty" test ! -s "$work/stderr"
check "assemble: names the angle and the moved points" grep -q "^# moved from the drawing (at its own crank angle): B " "$work/a1.yaml"
paste_points "$watt" "$work/a1.yaml" "$work/pasted.yaml"
"$bin" assemble "$work/pasted.yaml" "${long[@]}" >"$work/a2.yaml" 2>&1
check "pasted: the same pose" same_points "$work/a1.yaml" "$work/a2.yaml"
check "pasted: nothing moved" bash -c "! grep -q '^# moved' '$work/a2.yaml'"
"$bin" validate "$work/pasted.yaml" "${long[@]}" --set time.steps=50 >"$work/stdout" 2>"$work/stderr"
check "pasted: validate exits 0" test $? -eq 0
check "pasted: validate without the drawing warning" bash -c "! grep -q 'from the drawing' '$work/stderr'"

"$bin" assemble "$watt" --crank-angle 90 >"$work/b1.yaml" 2>&1
check "crank angle 90: A at [0, 0.1]" grep -Eq "^    A: \[[-0-9.e]+, 0\.1\]$" "$work/b1.yaml"
paste_points "$watt" "$work/b1.yaml" "$work/pasted90.yaml"
"$bin" assemble "$work/pasted90.yaml" --crank-angle 90 >"$work/b2.yaml" 2>&1
check "crank angle 90: pasted, the same pose" same_points "$work/b1.yaml" "$work/b2.yaml"
"$bin" validate "$work/pasted90.yaml" --set time.steps=50 >"$work/stdout" 2>"$work/stderr"
check "crank angle 90: the pasted drawing runs from 0 deg" test $? -eq 0

"$bin" assemble "$watt" --flip D >"$work/f1.yaml" 2>&1
check "flip D: exit 0" test $? -eq 0
check "flip D: D mirrored across C-O3, C and O3 kept" python3 - "$work/f1.yaml" <<'EOF'
import re, sys, math
p = {m.group(1): (float(m.group(2)), float(m.group(3)))
     for m in re.finditer(r"^    (\S+): \[([^,]+), ([^\]]+)\]$", open(sys.argv[1]).read(), re.M)}
c, o3, d = p["C"], p["O3"], p["D"]
drawn_d = (0.775703396907, 0.142491969488)
ux, uy = o3[0] - c[0], o3[1] - c[1]
n = math.hypot(ux, uy); ux, uy = ux / n, uy / n
vx, vy = drawn_d[0] - c[0], drawn_d[1] - c[1]
s = vx * ux + vy * uy
mirror = (c[0] + 2 * s * ux - vx, c[1] + 2 * s * uy - vy)
ok = (abs(c[0] - 0.497822200612) < 1e-9 and abs(d[0] - mirror[0]) < 1e-9 and abs(d[1] - mirror[1]) < 1e-9
      and abs(math.hypot(d[0] - c[0], d[1] - c[1]) - 0.3) < 1e-9 and abs(math.hypot(d[0] - o3[0], d[1] - o3[1]) - 0.25) < 1e-9)
sys.exit(0 if ok else 1)
EOF
paste_points "$watt" "$work/f1.yaml" "$work/flipped.yaml"
"$bin" assemble "$work/flipped.yaml" >"$work/f2.yaml" 2>&1
check "flip D: pasted, the same pose" same_points "$work/f1.yaml" "$work/f2.yaml"
"$bin" assemble "$watt" --flip B --set 'mechanism.links.rocker={points: [O2, B, C], mass: 0.15}' >"$work/stdout" 2>"$work/stderr"
check "flip B (on the rigid rocker): exit 2" test $? -eq 2
check "flip B: one line naming the rule" grep -q "^flexlink: --flip B: the point is on the rigid body 'rocker': only a point that joins exactly two links" "$work/stderr"

"$bin" assemble "$watt" --crank-angle inf >"$work/stdout" 2>"$work/stderr"
check "crank angle inf: exit 2, one line naming the option" \
  test $? -eq 2 -a "$(cat "$work/stderr")" = "flexlink: --crank-angle: inf is not an angle in degrees within +-1e6"

"$bin" info "$bad/100_linkage_cannot_assemble.yaml" >"$work/stdout" 2>"$work/stderr"
check "cannot assemble: info exits 0" test $? -eq 0
check "cannot assemble: four-bar line" grep -q "^four-bar     ground-crank-coupler-rocker" "$work/stdout"
check "cannot assemble: crank range" grep -q "^crank range  " "$work/stdout"
check "cannot assemble: start line names the loop" grep -q "^start        .*the loop through joints O1, A, B, O2 does not close" "$work/stdout"
check "cannot assemble: run refused" grep -q "^run          refused: the linkage cannot assemble at t = 0" "$work/stdout"
check "cannot assemble: stderr empty" test ! -s "$work/stderr"
"$bin" assemble "$bad/100_linkage_cannot_assemble.yaml" >"$work/stdout" 2>"$work/stderr"
check "cannot assemble: assemble exits 2" test $? -eq 2
check "cannot assemble: assemble names the links" grep -q "rocker B-O2 0.1 m" "$work/stderr"

# A linkage that assembles but that finite-element links cannot represent (the drive at the
# coupler's start, on a rigid crank) stays bad input for info: only an assembly failure is described.
"$bin" info "$input/linkage_vesal_fourbar_fe.yaml" --set 'mechanism.links.crank={points: [O1, A], length: 0.3, rigid: true, mass: 0.118}' \
  --set mechanism.driven_joint=A >"$work/stdout" 2>"$work/stderr"
check "finite-element restriction: info exits 2" test $? -eq 2
check "finite-element restriction: one line, nothing on stdout" test "$(wc -l <"$work/stderr")" -eq 1 -a ! -s "$work/stdout"

echo "assembly: $passed passed, $failed failed"
test "$failed" -eq 0
