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
# again); the table covers the finished runs of this DX, AMPLITUDE and channel. Threads: RAYON_NUM_THREADS.
# SHORT=1: the plate as near the piston and the channel as short as the gauges allow
# (tools/plate_scene.py --lead auto --length auto: 2.2-4.3 m instead of 5, the plate-paddle
# round trip half as long), in validation/plate/short_dx<DX>_a<AMPLITUDE>_f<f>/.
# EMPTY=1: each channel also without its plate (empty_<run>/ beside the run): the table's
# |T| / tau, the transmission calibrated by the empty channel's own decay between the arrays.
set -euo pipefail
cd "$(dirname "$0")/.."
dx=${1:-0.01}
amp=${2:-0.005}
shift $(( $# < 2 ? $# : 2 ))
freqs=("$@")
[ ${#freqs[@]} -gt 0 ] || freqs=(0.814 1.02 1.224 1.428 1.633 1.839)
# HOULE=path: that binary (e.g. a copy, so that rebuilding during the runs changes nothing)
houle=${HOULE:-target/release/houle}
[ -n "${HOULE:-}" ] || cargo build --release --quiet
where=()
prefix=
if [ "${SHORT:-0}" = 1 ]; then
    where=(--lead auto --length auto)
    prefix=short_
fi
kinds=(plate)
[ "${EMPTY:-0}" = 1 ] && kinds+=(empty)
for f in "${freqs[@]}"; do
    for kind in "${kinds[@]}"; do
        out=validation/plate/${prefix}dx${dx}_a${amp}_f${f}
        extra=()
        if [ "$kind" = empty ]; then
            out=validation/plate/empty_${prefix}dx${dx}_a${amp}_f${f}
            extra=(--no-plate)
        fi
        if [ ! -f "$out/wall_seconds" ]; then
            mkdir -p "$out"
            python3 tools/plate_scene.py scenes/plate_channel.toml "$f" "$dx" "$amp" \
                "${ROUND_TRIPS:-2}" "${where[@]}" "${extra[@]}" > "$out/input.toml"
            start_s=$(date +%s.%N)
            "$houle" run "$out/input.toml" --out "$out" --quiet
            python3 -c "print(round($(date +%s.%N) - $start_s, 1))" > "$out/wall_seconds"
        fi
    done
done
mkdir -p docs/img
python3 tools/plate_reflection.py "$houle" validation/plate/${prefix}dx${dx}_a${amp}_f*/ \
    --png docs/img/plate_reflection.png --json validation/plate/summary.json
