#!/usr/bin/env bash
# The test command (README; .ci/run calls exactly this). Runs everything CI checks, timing each part:
#   1. scripts/setup.sh --no-run --test-tools: build dependencies plus the test-only tools
#      (clang and its libFuzzer/sanitizer runtimes, chromium), each installed only when missing;
#      configures and builds build/
#   2. ctest in build/: unit tests, bad inputs, SIGINT, report.html in headless Chromium,
#      cmake --install + a consumer project
#   3. one clang build in build-asan/ with AddressSanitizer + UndefinedBehaviorSanitizer and the
#      fuzzers' coverage instrumentation (one compile serves both): its ctest, then every scene of
#      input/ through run --report, validate and info (scripts/sanitize_scenes.sh); then the same
#      scenes with build/flexlink under valgrind memcheck
#   4. two fuzzers (libFuzzer) from build-asan/, side by side, FLEXLINK_FUZZ_SECONDS (>= 60) each,
#      with a seed corpus from input/ and tests/bad_inputs/: the scene loader, and the whole run
#      path with the report on (small step counts and mass points)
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
    # clang's AddressSanitizer: gcc's misses a write one element before an Eigen vector (Eigen's
    # aligned allocator leaves that byte addressable), clang's reports it. clang's UBSan also
    # checks float-to-integer conversions that overflow. The fuzzers' coverage instrumentation
    # (-fsanitize=fuzzer-no-link) is in the same compile: the tests and the CLI run with it, the
    # fuzz targets link libFuzzer; line tables are all a sanitizer report needs.
    CC=clang CXX=clang++ cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFLEXLINK_SANITIZE=ON \
      -DFLEXLINK_BUILD_FUZZER=ON -DFLEXLINK_BUILD_BENCH=OFF \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" >/dev/null
    cmake --build build-asan --parallel "$jobs"
    export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    # The browser and packaging tests exercise Chromium and CMake, not flexlink's code paths. Three
    # convergence studies repeat the seed run at up to 120 000 steps (or stiffness ratios across
    # every integrator): the same code paths as the tests around them, 260 s under the sanitizers;
    # they run in build/ only.
    ctest --test-dir build-asan --output-on-failure --parallel "$jobs" -LE 'browser|package' \
      -E '^(SeedStatements\.DivisionsAgreeAndConverge|SeedStatements\.StifferLinksDeflectLess|StressTest\.StiffAndSoftMaterialAgreeAcrossIntegrators)$'
    # Every shipped scene through run (with the report), validate and info at a small step count.
    scripts/sanitize_scenes.sh build-asan/flexlink
    unset ASAN_OPTIONS UBSAN_OPTIONS
  }
  part "asan+ubsan (clang) build, ctest, scenes" asan
  # The Release build under valgrind memcheck: the same scenes, with the optimised code.
  part "valgrind memcheck, scenes" scripts/sanitize_scenes.sh --valgrind build/flexlink

  fuzz() {  # target, max_len
    local target=$1 max_len=$2 dir=build-asan/fuzz-$1
    rm -rf "$dir"; mkdir -p "$dir/corpus" "$dir/crashes"
    # New inputs go to $dir/corpus; input/ and tests/bad_inputs/ are only read.
    build-asan/"$target" -max_total_time="$fuzz_seconds" -max_len="$max_len" -rss_limit_mb=2048 -timeout=20 \
      -artifact_prefix="$dir/crashes/" -print_final_stats=1 "$dir/corpus" input tests/bad_inputs \
      2>"$dir/fuzz.log" || { tail -40 "$dir/fuzz.log"; echo "fuzz: a crash, see $dir/crashes/"; return 1; }
    grep -E "^(Done|stat::number_of_executed_units)" "$dir/fuzz.log" || true
    if compgen -G "$dir/crashes/*" >/dev/null; then echo "fuzz: crash files in $dir/crashes/"; return 1; fi
    echo "fuzz $target: passed"
  }
  fuzz_both() {  # one core each
    local a=0 b=0
    fuzz fuzz_scene_loader 4096 >build-asan/fuzz-loader.out 2>&1 &
    local pa=$!
    fuzz fuzz_run 4096 >build-asan/fuzz-run.out 2>&1 &
    local pb=$!
    wait "$pa" || a=$?
    wait "$pb" || b=$?
    cat build-asan/fuzz-loader.out build-asan/fuzz-run.out
    [ "$a" -eq 0 ] && [ "$b" -eq 0 ]
  }
  part "fuzz loader + run, at once" fuzz_both
fi

echo "=== timing"
printf '%s\n' "${timing[@]}"
