#!/usr/bin/env bash
# MPI benchmark (docs/BENCHMARKS.md): the dam break with 100,000 particles
# (dx = 0.012/sqrt(20): 447 x 223 = 99,681), STEPS steps (default 300), run as
# 1 rank x 1 thread, 1 rank x 2 threads, and 2 ranks x 1 thread; rebalancing every 100
# steps. Prints wall times, the parallel efficiency T(1x1) / (cores x T), and each
# rank's bytes sent per step, time in exchange and in rebalancing.
#
#   scripts/bench_mpi.sh [STEPS]
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-300}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cargo build --release --features mpi --example mpi_check 2>&1 | tail -1
exe=target/release/examples/mpi_check
dir=$(mktemp -d)
sed 's/^dx = 0.012$/dx = 0.0026833/' scenes/dam_break.toml > "$dir/big.toml"
run() { # label, then the command; prints the label, the stepping loop's wall time
    # (creation and MPI start-up excluded) and the per-rank lines
    local label=$1
    shift
    "$@" "$dir/big.toml" --out "$dir/out.txt" --timing --steps "$steps" 2> "$dir/err.txt"
    local wall
    wall=$(sed -n 's/^ranks .* wall \([0-9.]*\) s.*/\1/p' "$dir/err.txt")
    printf '%-6s stepping wall %8.2f s\n' "$label" "$wall"
    grep -E '^rank|^ranks' "$dir/err.txt" | sed 's/^/    /'
    echo "$wall" > "$dir/wall_$label"
}
run 1x1 env RAYON_NUM_THREADS=1 "$exe" --serial
run 1x2 env RAYON_NUM_THREADS=2 "$exe" --serial
run 2x1 mpirun -np 2 --bind-to core -x RAYON_NUM_THREADS=1 "$exe"
t11=$(cat "$dir/wall_1x1"); t12=$(cat "$dir/wall_1x2"); t21=$(cat "$dir/wall_2x1")
printf 'parallel efficiency on 2 cores: 1x2 %.3f, 2x1 %.3f; 2x1 / 1x2 = %.3f\n' \
    "$(echo "$t11 / (2 * $t12)" | bc -l)" "$(echo "$t11 / (2 * $t21)" | bc -l)" \
    "$(echo "$t21 / $t12" | bc -l)"
rm -rf "$dir"
