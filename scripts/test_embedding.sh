#!/usr/bin/env bash
# Builds libhoule through CMake (cargo, release) and runs the embedding tests with ctest:
# the C API tests, the header checks (C99, C++), the C and Fortran examples against the
# Rust runner, valgrind runs of the C programs, the Fortran module tests, and a downstream
# find_package(houle) consumer. Then a second build with the MPI layer (-DHOULE_WITH_MPI=ON,
# the Cargo feature `mpi`): the C MPI example on 3 ranks and the Fortran one on 2 against the
# runner, bit for bit, the MPI fault tests (ctest label `mpi`), and the C and Fortran API
# tests and the find_package consumer once more against the MPI-enabled library (labels
# `api`, `consumer`). Installs the Debian packages it needs when a tool is missing (as
# root, or through sudo).
#
#   scripts/test_embedding.sh    # build dirs: build/ and build-mpi/ (or $HOULE_BUILD_DIR
#                                # and $HOULE_MPI_BUILD_DIR); HOULE_TEST_MPI=0 skips MPI
set -euo pipefail
cd "$(dirname "$0")/.."

. scripts/ensure_tools.sh
tools=(cmake gcc g++ make gfortran pkg-config valgrind)
if [ "${HOULE_TEST_MPI:-1}" != 0 ]; then
    # rsmpi (the Rust mpi crate) builds its bindings with libclang
    tools+=(mpicc=libopenmpi-dev,openmpi-bin,libclang-dev mpiexec=openmpi-bin)
fi
ensure_tools test_embedding "${tools[@]}"

build=${HOULE_BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$(nproc)"
ctest --test-dir "$build" --output-on-failure

if [ "${HOULE_TEST_MPI:-1}" != 0 ]; then
    # As root, Open MPI's mpiexec needs OMPI_ALLOW_RUN_AS_ROOT*: the tests set it themselves.
    mpi_build=${HOULE_MPI_BUILD_DIR:-build-mpi}
    cmake -S . -B "$mpi_build" -DCMAKE_BUILD_TYPE=Release -DHOULE_WITH_MPI=ON
    cmake --build "$mpi_build" -j "$(nproc)"
    ctest --test-dir "$mpi_build" --output-on-failure -L 'mpi|api|consumer'
fi
