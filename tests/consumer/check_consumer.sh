#!/usr/bin/env bash
# Installs flexlink from BUILD into a staging prefix, builds tests/consumer against it with
# find_package(flexlink), runs the seed scene through it and compares with the CLI's summary.
#   tests/consumer/check_consumer.sh BUILD SOURCE WORK
set -euo pipefail
build=$(realpath "$1") source=$(realpath "$2") work=$3
rm -rf "$work"; mkdir -p "$work"; work=$(realpath "$work")
cmake --install "$build" --prefix "$work/stage" >"$work/install.log"
test -x "$work/stage/bin/flexlink"
test -f "$work/stage/include/flexlink/analyses/Simulation.hpp"
test -f "$work/stage/include/flexlink/mechanisms/FourBar.hpp"
cmake -S "$source/tests/consumer" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/stage" >"$work/configure.log"
cmake --build "$work/build" >"$work/build.log"
"$work/build/consumer" "$source/input/vesal_fourbar.yaml" "$work/out" | tee "$work/consumer.txt"
test -f "$work/out/summary.json"
# The installed CLI gives the same extremes as the consumer.
"$work/stage/bin/flexlink" run "$source/input/vesal_fourbar.yaml" --out "$work/out_cli" --quiet
cmp <(grep -o '"max_abs_deflection": [^,]*' "$work/out/summary.json") \
    <(grep -o '"max_abs_deflection": [^,]*' "$work/out_cli/summary.json")
echo "consumer: 1 passed, 0 failed"
