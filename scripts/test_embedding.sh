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

need=()
command -v cmake >/dev/null 2>&1 || need+=(cmake)
command -v gcc >/dev/null 2>&1 || need+=(gcc)
command -v g++ >/dev/null 2>&1 || need+=(g++)
command -v make >/dev/null 2>&1 || need+=(make)
command -v gfortran >/dev/null 2>&1 || need+=(gfortran)
command -v pkg-config >/dev/null 2>&1 || need+=(pkg-config)
command -v valgrind >/dev/null 2>&1 || need+=(valgrind)
if ((${#need[@]})); then
    echo "test_embedding: installing ${need[*]}" >&2
    sudo=()
    [ "$(id -u)" -eq 0 ] || sudo=(sudo)
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}"
fi

build=${HOULE_BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$(nproc)"
ctest --test-dir "$build" --output-on-failure
