#!/usr/bin/env bash
# Every scene of input/ through the CLI: run with the report (at FLEXLINK_SCENE_STEPS steps, default
# 60), validate and info. With the sanitizer-built CLI a finding aborts it (abort_on_error=1); with
# --valgrind each command runs under valgrind memcheck, and any error it reports fails here.
# Part of scripts/test.sh part 3.
#   scripts/sanitize_scenes.sh build-asan/flexlink
#   scripts/sanitize_scenes.sh --valgrind build/flexlink
set -uo pipefail
wrap=()
if [ "${1:-}" = "--valgrind" ]; then
  wrap=(valgrind --tool=memcheck --error-exitcode=99 --quiet)
  shift
fi
bin=$(realpath "$1")
cd "$(dirname "$0")/.."
steps=${FLEXLINK_SCENE_STEPS:-60}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0 failed=0
for scene in input/*.yaml; do
  name=$(basename "$scene" .yaml)
  for cmd in "run --report --out $work/$name" validate info; do
    # shellcheck disable=SC2086
    if "${wrap[@]}" "$bin" $cmd "$scene" --set time.steps="$steps" -q >"$work/log" 2>&1; then
      passed=$((passed + 1))
    else
      failed=$((failed + 1))
      echo "FAIL ${cmd%% *} $scene:"; tail -30 "$work/log"
    fi
  done
done
echo "sanitize_scenes: $passed passed, $failed failed"
[ "$failed" -eq 0 ] && [ "$passed" -gt 0 ]
