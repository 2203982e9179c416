#!/usr/bin/env bash
# Installs flexlink's dependencies from Debian packages (only those missing), configures and
# builds it in build/, puts the Python package build/python on Debian's Python path (a .pth file
# in /usr/local/lib/python3.X/dist-packages, docs/python.md), then runs the seed scene into
# out/vesal_fourbar/.
#   scripts/setup.sh            # everything
#   scripts/setup.sh --no-run   # install and build only
#   scripts/setup.sh --no-run --test-tools   # also the test-only tools (used by scripts/test.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
run=true test_tools=false
for arg in "$@"; do
  case "$arg" in
    --no-run) run=false ;;
    --test-tools) test_tools=true ;;
    *) echo "setup: unknown option $arg"; exit 2 ;;
  esac
done

PACKAGES=(g++ cmake ninja-build pkg-config libeigen3-dev libsuitesparse-dev libyaml-cpp-dev
          libgtest-dev libcli11-dev libfmt-dev libbenchmark-dev libsundials-dev libspectra-dev
          python3-numpy python3-scipy
          python3-dev pybind11-dev python3-pybind11 python3-pandas python3-distributed python3-psutil
          python3-matplotlib python3-yaml python3-pytest)
# Test-only: clang with libFuzzer and the sanitizer runtimes (fuzzer, ASan/UBSan), Chromium for
# rendering report.html headless, valgrind (memcheck over the shipped scenes).
TEST_PACKAGES=(clang libclang-rt-14-dev chromium valgrind)
$test_tools && PACKAGES+=("${TEST_PACKAGES[@]}")
SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --parallel

# `import flexlink` in Debian's /usr/bin/python3 from now on: a .pth file naming build/python.
if [ -f build/python/flexlink/__init__.py ]; then
  site=$(/usr/bin/python3 -c 'import sysconfig; print(sysconfig.get_path("purelib"))')
  $SUDO mkdir -p "$site"
  echo "$PWD/build/python" | $SUDO tee "$site/flexlink.pth" >/dev/null
fi

if $run; then
  build/flexlink run input/vesal_fourbar.yaml
fi
