"""Runs pytest files for ctest (python/CMakeLists.txt). pytest exits with 5 when it collected no
test: that is a failure here (a file whose tests all vanished must not pass silently).

The guard below matters: study() starts its workers with multiprocessing's forkserver, which
imports the main module (this file) in every worker."""
import sys

import pytest


def main() -> int:
    code = pytest.main(["-q", "-p", "no:cacheprovider", *sys.argv[1:]])
    if code == pytest.ExitCode.NO_TESTS_COLLECTED:
        print(f"run_pytest: no tests collected from {' '.join(sys.argv[1:])}", file=sys.stderr)
        return 1
    return int(code)


if __name__ == "__main__":
    sys.exit(main())
