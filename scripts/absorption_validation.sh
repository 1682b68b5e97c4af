#!/usr/bin/env bash
# Active absorption at the paddle (issue 11, "must show" 3): scenes/wave_channel_absorbing.toml
# (a 3 m channel closed by a wall, no damping zone) at 0.814 and 1.224 Hz, with
# `absorption = true` over END seconds, and over 30 s without it (the rigid paddle) and with a
# damping zone instead of the wall (the reference: the paddle's own wave). The paddle's
# reflection coefficient by tools/paddle_reflection.py. Runs go to validation/absorption/
# (a finished run is kept).
#
#   scripts/absorption_validation.sh [DX [END [THREADS]]]     (defaults 0.01, 60, 1)
set -euo pipefail
cd "$(dirname "$0")/.."
dx=${1:-0.01}
end=${2:-60}
threads=${3:-1}
cargo build --release --quiet
dir=validation/absorption
mkdir -p "$dir"
run() { # NAME END SED...
    local name=$1 t=$2
    shift 2
    sed -e "s/^dx = 0.01/dx = $dx/" -e "s/^end_time = 60.0/end_time = $t/" "$@" \
        scenes/wave_channel_absorbing.toml > "$dir/$name.toml"
    [ -f "$dir/$name/probes.csv" ] &&
        [ "$(tail -1 "$dir/$name/probes.csv" | cut -d, -f1)" = "$t" ] ||
        target/release/houle run "$dir/$name.toml" --out "$dir/$name" --quiet --threads "$threads"
}
for f in 1.224 0.814; do
    fr=(-e "s/^frequency = 1.224/frequency = $f/")
    run "absorbing_$f" "$end" "${fr[@]}"
    run "rigid_$f" 30 "${fr[@]}" -e "s/^absorption = true/absorption = false/"
    run "reference_$f" 30 "${fr[@]}" -e "s/^absorption = true/absorption = false\n\n[damping]\nstrength = 10.0/"
done
# the early window: after the paddle's wave has passed the last gauge, before the wall's
# reflection is back (1.224 Hz: four periods from 3.3 s; 0.814 Hz: two from 3.0 s)
for f in 1.224 0.814; do
    if [ "$f" = 1.224 ]; then opt=(--early 3.3,6.568 --gauges g_0,g_4,g_9); else
        opt=(--early 3.0,5.457 --gauges g_0,g_6,g_16); fi
    for k in absorbing rigid; do
        echo "## $f Hz, $k paddle (dx = $dx)"
        python3 tools/paddle_reflection.py "$f" "$dir/${k}_$f" "$dir/reference_$f" "${opt[@]}"
    done
done | tee "$dir/report.md"
