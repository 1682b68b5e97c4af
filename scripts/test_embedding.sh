#!/usr/bin/env bash
# Builds libhoule through CMake (cargo, release) and runs the embedding tests with ctest:
# the C API tests, the header checks (C99, C++), the C and Fortran examples against the
# Rust runner, valgrind runs of the C programs, the Fortran module tests, and a downstream
# find_package(houle) consumer. Installs the Debian packages it needs when a tool is
# missing (as root, or through sudo).
#
#   scripts/test_embedding.sh            # build dir: build/ (or $HOULE_BUILD_DIR)
set -euo pipefail
cd "$(dirname "$0")/.."

. scripts/ensure_tools.sh
ensure_tools test_embedding cmake gcc g++ make gfortran pkg-config valgrind

build=${HOULE_BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$(nproc)"
ctest --test-dir "$build" --output-on-failure
