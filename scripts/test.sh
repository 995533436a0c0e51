#!/usr/bin/env bash
# Set up, build, and run every test (C++ unit tests and MPI deck tests) with ctest.
# Extra arguments go to ctest (e.g. -L unit, -R deck.test_stock, -j1).
# The Python tests run with the virtual environment setup.sh makes (.venv).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
MELTABLE_TESTS=1 bash scripts/setup.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Tests run side by side on every core unless -j is given (or CTEST_PARALLEL_LEVEL
# set); deck tests that start 2 ranks take 2 cores each (tests/CMakeLists.txt).
jobs=(-j "$(nproc 2>/dev/null || echo 1)")
for a in "$@"; do case "$a" in -j*|--parallel*) jobs=() ;; esac; done
[ -n "${CTEST_PARALLEL_LEVEL:-}" ] && jobs=()
exec ctest --test-dir "${MELTABLE_BUILD_DIR:-build}" --output-on-failure "${jobs[@]}" "$@"
