#!/usr/bin/env bash
# Runs every test of the project: formatting and lint checks, the Rust tests (unit tests,
# validation tests, determinism, C ABI, header) in release mode, the study's quick grid
# (scripts/study.sh --quick), then the embedding tests
# through CMake/ctest (C and Fortran examples, valgrind, header checks, find_package
# consumer), then the MPI decomposition tests (tests/mpi.rs, under mpirun); HOULE_TEST_MPI=0
# leaves out every MPI part. Installs the Debian packages it needs when a tool is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR=never
. scripts/ensure_tools.sh
# `houle plot` (tests/plot_cli.rs) labels its axes with DejaVu Sans unless HOULE_FONT is set
[ -n "${HOULE_FONT:-}" ] || ensure_files test /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf=fonts-dejavu-core
cargo fmt --check
cargo clippy --release --all-targets -- -D warnings
# The library compiles in one codegen unit (Cargo.toml): alone, as in CMake's MPI build,
# it keeps one core busy for 5-6 minutes and the other idle. So the MPI build of it
# (CMake's, in target/mpi: test_embedding.sh's MPI half and tests/mpi.rs use it) compiles
# here, beside cargo test's build. HOULE_TEST_MPI=0: no MPI.
mpi_prebuild=
if [ "${HOULE_TEST_MPI:-1}" != 0 ]; then
    ensure_tools test mpicc=libopenmpi-dev,openmpi-bin,libclang-dev mpiexec=openmpi-bin
    mkdir -p target/mpi
    CARGO_TARGET_DIR=target/mpi MPICC=$(command -v mpicc) \
        cargo build --release --lib --bin houle --features mpi >target/mpi/prebuild.log 2>&1 &
    mpi_prebuild=$!
    trap '[ -z "$mpi_prebuild" ] || kill "$mpi_prebuild" 2>/dev/null || true' EXIT
fi
cargo test --release --no-run
if [ -n "$mpi_prebuild" ]; then
    if ! wait "$mpi_prebuild"; then
        cat target/mpi/prebuild.log >&2
        echo "test.sh: the MPI build of the library failed (above)" >&2
        exit 1
    fi
    mpi_prebuild=
fi
cargo test --release
# the study's quick grid: the presets and the coarse shipped runs, each preset's error
# against the bound docs/SCENE.md promises (docs/STUDY.md; about 3 minutes)
bash scripts/study.sh --quick
bash scripts/test_embedding.sh   # also installs OpenMPI and libclang when missing
[ "${HOULE_TEST_MPI:-1}" != 0 ] || exit 0
# the MPI decomposition: lint with the feature on, then bitwise equality with serial runs,
# the latter in the target directory of CMake's MPI build (CMakeLists.txt: target/mpi),
# where the library was built with the feature above: built once, not twice
cargo clippy --release --all-targets --features mpi -- -D warnings
CARGO_TARGET_DIR=target/mpi cargo test --release --features mpi --test mpi
