#!/usr/bin/env bash
# The cost of crossing the C boundary: steps scenes/dam_break.toml STEPS times from C
# (examples_c/bench_step.c, through houle_step) and from Rust (examples/bench_step.rs,
# through Simulation::step), alternating, REPEAT times each, and prints the median wall
# times and their ratio. Run it on a quiet machine.
#
#   scripts/bench_c_boundary.sh [STEPS [REPEAT]]      # defaults: 2000 steps, 3 repeats
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-2000}
repeat=${2:-3}
build=${HOULE_BUILD_DIR:-build}
scene=scenes/dam_break.toml

cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target bench_step >/dev/null
cargo build --release --example bench_step --quiet
rust_bin=${CARGO_TARGET_DIR:-target}/release/examples/bench_step

c_times=()
rust_times=()
for ((i = 1; i <= repeat; i++)); do
    c=$("$build/bench_step" "$scene" "$steps")
    r=$("$rust_bin" "$scene" "$steps")
    sed "s/^/run $i: /" <<<"$c"
    sed "s/^/run $i: /" <<<"$r"
    c_times+=("$(grep ' steps to ' <<<"$c" | sed -E 's/.*: ([0-9.]+) s wall.*/\1/')")
    rust_times+=("$(grep ' steps to ' <<<"$r" | sed -E 's/.*: ([0-9.]+) s wall.*/\1/')")
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
minimum() { printf '%s\n' "$@" | sort -g | head -1; }
mc=$(median "${c_times[@]}")
mr=$(median "${rust_times[@]}")
nc=$(minimum "${c_times[@]}")
nr=$(minimum "${rust_times[@]}")
awk -v c="$mc" -v r="$mr" -v n="$steps" -v k="$repeat" 'BEGIN {
    printf "median of %d runs, %d steps: C %.3f s, Rust %.3f s, C/Rust = %.3f\n", k, n, c, r, c / r }'
awk -v c="$nc" -v r="$nr" -v n="$steps" -v k="$repeat" 'BEGIN {
    printf "fastest of %d runs, %d steps: C %.3f s, Rust %.3f s, C/Rust = %.3f\n", k, n, c, r, c / r }'
