#!/usr/bin/env bash
# The test command (README; .ci/run calls exactly this). Runs everything CI checks, timing each part:
#   1. scripts/setup.sh --no-run --test-tools: build dependencies plus the test-only tools
#      (clang and its libFuzzer/sanitizer runtimes, chromium), each installed only when missing;
#      configures and builds build/
#   2. ctest in build/: unit tests, bad inputs, SIGINT, report.html in headless Chromium,
#      cmake --install + a consumer project
#   3. the suite built with AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/, and its ctest
#   4. the scene-loader fuzzer (clang, libFuzzer) in build-fuzz/ for FLEXLINK_FUZZ_SECONDS (>= 60)
#      with a seed corpus from input/ and tests/bad_inputs/
#   scripts/test.sh           # everything
#   scripts/test.sh --quick   # parts 1 and 2 only
set -euo pipefail
cd "$(dirname "$0")/.."
quick=false
[ "${1:-}" = "--quick" ] && quick=true
jobs=2
fuzz_seconds=${FLEXLINK_FUZZ_SECONDS:-60}
[ "$fuzz_seconds" -ge 60 ] || { echo "test: FLEXLINK_FUZZ_SECONDS must be >= 60"; exit 2; }
timing=()
part() {  # name, command...
  local name=$1 start=$SECONDS; shift
  echo "=== $name"
  "$@"
  timing+=("$(printf '%-28s %5d s' "$name" $((SECONDS - start)))")
}

part "setup and build" scripts/setup.sh --no-run --test-tools
command -v chromium >/dev/null || { echo "test: chromium missing after setup"; exit 1; }
part "ctest (build/)" ctest --test-dir build --output-on-failure --parallel "$jobs"

if ! $quick; then
  asan() {
    CC=gcc CXX=g++ cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFLEXLINK_SANITIZE=ON \
      -DFLEXLINK_BUILD_BENCH=OFF >/dev/null
    cmake --build build-asan --parallel "$jobs"
    # The browser and packaging tests exercise Chromium and CMake, not flexlink's code paths.
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      ctest --test-dir build-asan --output-on-failure --parallel "$jobs" -LE 'browser|package'
  }
  part "asan+ubsan build and ctest" asan

  fuzz() {
    CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DFLEXLINK_BUILD_FUZZER=ON -DFLEXLINK_BUILD_TESTS=OFF -DFLEXLINK_BUILD_BENCH=OFF >/dev/null
    cmake --build build-fuzz --parallel "$jobs" --target fuzz_scene_loader
    rm -rf build-fuzz/corpus build-fuzz/crashes; mkdir -p build-fuzz/corpus build-fuzz/crashes
    # New inputs go to build-fuzz/corpus; input/ and tests/bad_inputs/ are only read.
    build-fuzz/fuzz_scene_loader -max_total_time="$fuzz_seconds" -max_len=4096 -rss_limit_mb=2048 -timeout=10 \
      -artifact_prefix=build-fuzz/crashes/ -print_final_stats=1 build-fuzz/corpus input tests/bad_inputs \
      2>build-fuzz/fuzz.log || { tail -40 build-fuzz/fuzz.log; echo "fuzz: a crash, see build-fuzz/crashes/"; return 1; }
    grep -E "^(Done|stat::number_of_executed_units)" build-fuzz/fuzz.log || true
    if compgen -G "build-fuzz/crashes/*" >/dev/null; then echo "fuzz: crash files in build-fuzz/crashes/"; return 1; fi
    echo "fuzz: 1 passed, 0 failed"
  }
  part "fuzz scene loader" fuzz
fi

echo "=== timing"
printf '%s\n' "${timing[@]}"
