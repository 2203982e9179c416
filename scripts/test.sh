#!/usr/bin/env bash
# Sets up (scripts/setup.sh --no-run) and runs the test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --no-run
ctest --test-dir build --output-on-failure --parallel 2
