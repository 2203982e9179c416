#!/usr/bin/env bash
# Every scene of input/ through the CLI: run with the report (at FLEXLINK_SCENE_STEPS steps, default
# 60), validate and info. With the sanitizer-built CLI a finding aborts it (abort_on_error=1); with
# --valgrind each command runs under valgrind memcheck, and any error it reports fails here.
# Scenes run FLEXLINK_SCENE_JOBS at a time (default 2). Part of scripts/test.sh part 3.
#   scripts/sanitize_scenes.sh build-asan/flexlink
#   scripts/sanitize_scenes.sh --valgrind build/flexlink
set -uo pipefail
wrap=""
if [ "${1:-}" = "--valgrind" ]; then
  wrap="valgrind --tool=memcheck --error-exitcode=99 --quiet"
  shift
fi
bin=$(realpath "$1")
cd "$(dirname "$0")/.."
steps=${FLEXLINK_SCENE_STEPS:-60}
jobs=${FLEXLINK_SCENE_JOBS:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export wrap bin steps work

# One scene's three commands: a PASS or FAIL line each, and a failing command's log after its line.
scene_checks() {
  local scene=$1 name cmd
  name=$(basename "$scene" .yaml)
  for cmd in "run --report --out $work/$name" validate info; do
    # shellcheck disable=SC2086
    if $wrap "$bin" $cmd "$scene" --set time.steps="$steps" -q >"$work/$name.log" 2>&1; then
      echo "PASS ${cmd%% *} $scene"
    else
      echo "FAIL ${cmd%% *} $scene:"; tail -30 "$work/$name.log"
    fi
  done > "$work/$name.result"
}
export -f scene_checks
printf '%s\n' input/*.yaml | xargs -P "$jobs" -I{} bash -c 'scene_checks "$1"' _ {}
cat "$work"/*.result | grep -v '^PASS' || true
passed=$(cat "$work"/*.result | grep -c '^PASS')
failed=$(cat "$work"/*.result | grep -c '^FAIL')
echo "sanitize_scenes: $passed passed, $failed failed"
[ "$failed" -eq 0 ] && [ "$passed" -gt 0 ]
