#!/usr/bin/env bash
# The output directory as a design review finds it: one run's complete set or the previous one,
# never a mixture, never a half-written file, never a second writer.
#   tests/cli/check_output_integrity.sh build/flexlink input/vesal_fourbar.yaml
# Cases (each prints PASS/FAIL):
#   - summary.json lists every file of its run with its bytes and rows, and nothing else is there;
#   - a later run with fewer fields (and no report) leaves no file of the earlier run;
#   - a run into a directory another process has locked is refused (exit 3), the set untouched;
#   - a write that fails (file size limit: "File too large") exits 3 naming the file and the
#     reason, and leaves the previous set as it was, with no hidden file;
#   - an output directory removed during the run: exit 3, one line;
#   - warnings (Wilson-theta, a deflection beyond 1 % of a link, a forced step, lengths in mm) on
#     stderr and in summary.json, none for the seed scene;
#   - a directory given as the scene and an empty --out: exit 2, one line.
set -uo pipefail
bin=$(realpath "$1") scene=$(realpath "$2")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0 failed=0
check() {  # name, condition...
  local name=$1; shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL: $name"; fi
}
one_line() { [ "$(wc -l <"$1")" -eq 1 ]; }
no_hidden() { ! compgen -G "$1/.*[!.]*" >/dev/null; }

# summary.json against the directory.
listed_matches() {  # dir: every listed file exists with its bytes and rows; nothing unlisted
  /usr/bin/python3 - "$1" <<'PY'
import json, os, sys
d = sys.argv[1]
s = json.load(open(os.path.join(d, "summary.json")))
names = sorted(f["name"] for f in s["files"])
present = sorted(n for n in os.listdir(d) if n != "summary.json")
ok = names == present
for f in s["files"]:
    p = os.path.join(d, f["name"])
    ok &= os.path.getsize(p) == f["bytes"]
    if "rows" in f:
        with open(p) as fh:
            ok &= sum(1 for _ in fh) - 1 == f["rows"]
if not ok:
    print("summary lists", names, "directory has", present)
sys.exit(0 if ok else 1)
PY
}

out=$work/out
"$bin" run "$scene" -q --out "$out" --report --set time.steps=60 >/dev/null 2>"$work/err1"
check "first run succeeds" test $? -eq 0
check "first run: summary lists the directory" listed_matches "$out"
check "first run: report.html listed" grep -q '"name": "report.html"' "$out/summary.json"

"$bin" run "$scene" -q --out "$out" --set time.steps=30 --set 'output.fields=[deflection]' >/dev/null 2>&1
check "second run succeeds" test $? -eq 0
check "second run: no file of the first run left" test ! -e "$out/report.html" -a ! -e "$out/moment.csv" \
  -a ! -e "$out/stress.csv" -a ! -e "$out/reactions.csv"
check "second run: summary lists the directory" listed_matches "$out"
check "second run: 31 rows" grep -q '"rows": 31' "$out/summary.json"
check "second run: no hidden file" no_hidden "$out"

# A busy directory: flock(1) holds the same lock a run takes.
cp "$out/summary.json" "$work/summary.before"
flock "$out" sleep 3 &
holder=$!
sleep 0.3
"$bin" run "$scene" -q --out "$out" --set time.steps=30 >/dev/null 2>"$work/err_busy"
code=$?
wait "$holder"
check "busy directory: exit 3" test "$code" -eq 3
check "busy directory: one line" one_line "$work/err_busy"
check "busy directory: says so" grep -q "another flexlink run is writing into this output directory" "$work/err_busy"
check "busy directory: set untouched" cmp -s "$out/summary.json" "$work/summary.before"

# A failing write: at most 8 KiB per file (ulimit -f counts 1024-byte blocks); SIGXFSZ ignored so
# that write() reports EFBIG.
(ulimit -f 8; trap '' XFSZ; exec "$bin" run "$scene" -q --out "$out" --set time.steps=2000) >/dev/null 2>"$work/err_full"
code=$?
check "failed write: exit 3" test "$code" -eq 3
check "failed write: one line" one_line "$work/err_full"
check "failed write: names the file and the reason" grep -Eq "\.csv: write failed: File too large" "$work/err_full"
check "failed write: previous set intact" cmp -s "$out/summary.json" "$work/summary.before"
check "failed write: previous set consistent" listed_matches "$out"
check "failed write: no hidden file" no_hidden "$out"

# The output directory removed during the run.
gone=$work/gone
"$bin" run "$scene" -q --out "$gone" --set time.steps=400000 --set output.every=1000 >/dev/null 2>"$work/err_gone" &
pid=$!
for _ in $(seq 2400); do compgen -G "$gone/.flexlink-run-*/.*.partial" >/dev/null && break; sleep 0.05; done
rm -rf "$gone"
wait "$pid"
code=$?
check "vanished directory: exit 3 (got $code)" test "$code" -eq 3
check "vanished directory: one line" one_line "$work/err_gone"

# Warnings: one line each on stderr and in summary.json "warnings"; the run still succeeds.
"$bin" run "$scene" --out "$work/wilson" --set integrator.type=wilson_theta >/dev/null 2>"$work/err_wilson"
check "wilson: succeeds" test $? -eq 0
check "wilson: overshoot warned on stderr" grep -q "^flexlink: warning: wilson_theta overshoots" "$work/err_wilson"
check "wilson: deflection beyond 1 % warned" grep -q "^flexlink: warning: the crank's deflection .* beyond the 1 %" "$work/err_wilson"
check "wilson: warnings in summary.json" test "$(grep -c -e 'wilson_theta overshoots' -e 'beyond the 1 %' "$work/wilson/summary.json")" -eq 2
"$bin" run "$scene" --out "$work/forced" --force --set integrator.type=rk4 --set time.end=0.01 --set time.steps=42 \
  >/dev/null 2>"$work/err_forced"
check "forced: succeeds" test $? -eq 0
check "forced: warned" grep -q "^flexlink: warning: forced past the stable step" "$work/err_forced"
check "forced: in summary.json" grep -q "forced past the stable step" "$work/forced/summary.json"
"$bin" run "$scene" --out "$work/mm" --set mechanism.links.crank.length=300 --set mechanism.links.coupler.length=800 \
  --set mechanism.links.rocker.length=600 --set mechanism.ground_length=700 >/dev/null 2>"$work/err_mm"
check "millimetres: warned before the error" grep -q "^flexlink: warning: the coupler is 800 m long" "$work/err_mm"
# 6000 steps: 12 steps per period of the crank's lowest frequency (1080 rad/s); its 30 steps warn.
# accuracy 0.05: the undamped seed's peaks at 6000 steps carry estimated errors up to 1.8e-2, which
# the default target (1e-3) warns about (analyses/RunAccuracy); this check is about the list itself.
"$bin" run "$scene" --out "$work/plain" --set time.steps=6000 --set output.every=100 --set accuracy=0.05 >/dev/null 2>"$work/err_plain"
check "no warning for the seed scene" test ! -s "$work/err_plain"
"$bin" run "$scene" --out "$work/coarse" --set time.steps=30 >/dev/null 2>"$work/err_coarse"
# One line for the step: the accuracy target missed, with the steps-per-period reason in it.
check "coarse step: one warning line" test "$(grep -c "^flexlink: warning: dt = 0.1 s (30 steps): .*fewer than 10 steps per period" "$work/err_coarse")" -eq 1
check "coarse step: no second step line" test "$(grep -c "steps per period" "$work/err_coarse")" -eq 1
check "coarse step: in summary.json" grep -q "fewer than 10 steps per period" "$work/coarse/summary.json"
check "forced: warned once" test "$(grep -c "forced past the stable step" "$work/err_forced")" -eq 1
check "summary.json: empty warnings" grep -q '"warnings": \[\]' "$work/plain/summary.json"

# Bad command lines.
"$bin" validate "$work" >/dev/null 2>"$work/err_dir"
check "directory as scene: exit 2" test $? -eq 2
check "directory as scene: message" grep -q "is a directory, not a scene file" "$work/err_dir"
"$bin" run "$scene" --out "" >/dev/null 2>"$work/err_empty"
check "empty --out: exit 2" test $? -eq 2
check "empty --out: message" grep -q -- "--out: the output directory name is empty" "$work/err_empty"
check "empty --out: one line" one_line "$work/err_empty"

echo "output_integrity: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
