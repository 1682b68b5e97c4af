#!/usr/bin/env bash
# The seed's Figure 7 (issue 12, "must show" 1 and 2): the plate channel
# (scenes/plate_channel.toml) at each frequency given, |R| upstream by the envelope and by
# Mansard & Funke on the same run, |T| downstream, next to linear theory
# (`houle plate-theory`), the vertical force against the theory's; a table on stdout and
# docs/img/plate_reflection.png (with matplotlib; `pip install --user matplotlib`).
#
#   scripts/plate_validation.sh [DX] [AMPLITUDE] [FREQUENCIES...]
#
# Defaults: dx = 0.01 (depth/dx = 20), the seed's paddle amplitude 0.005 m, the seed's six
# frequencies. Gauges and window per frequency: tools/plate_scene.py (ROUND_TRIPS=n sets
# how many plate-paddle round trips the window waits for, default 2). Runs go to
# validation/plate/dx<DX>_a<AMPLITUDE>_f<f>/ (a finished run is kept: rerunning analyses
# again); the table covers every finished run there. Threads: RAYON_NUM_THREADS.
set -euo pipefail
cd "$(dirname "$0")/.."
dx=${1:-0.01}
amp=${2:-0.005}
shift $(( $# < 2 ? $# : 2 ))
freqs=("$@")
[ ${#freqs[@]} -gt 0 ] || freqs=(0.814 1.02 1.224 1.428 1.633 1.839)
cargo build --release --quiet
for f in "${freqs[@]}"; do
    out=validation/plate/dx${dx}_a${amp}_f${f}
    if [ ! -f "$out/wall_seconds" ]; then
        mkdir -p "$out"
        python3 tools/plate_scene.py scenes/plate_channel.toml "$f" "$dx" "$amp" \
            "${ROUND_TRIPS:-2}" > "$out/input.toml"
        start_s=$(date +%s.%N)
        target/release/houle run "$out/input.toml" --out "$out" --quiet
        python3 -c "print(round($(date +%s.%N) - $start_s, 1))" > "$out/wall_seconds"
    fi
done
mkdir -p docs/img
python3 tools/plate_reflection.py target/release/houle validation/plate/*/ \
    --png docs/img/plate_reflection.png --json validation/plate/summary.json
