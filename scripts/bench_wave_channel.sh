#!/usr/bin/env bash
# The wave channel's cost (issue 11, "must show" 10): wall time per simulated second of the
# seed's channel (scenes/wave_channel.toml at dx = 0.0044721 m: 1118 x 44 = 49,192
# particles, the seed's 50,000) on THREADS threads, and what the wavemaker, the damping
# zone and 40 gauges cost against the same channel without each; then the dam break
# (scenes/dam_break.toml) with this build against a BASE runner built before the wave
# channel existed, to show that a scene without them runs as fast as before.
#
#   scripts/bench_wave_channel.sh [SIM_SECONDS [THREADS [ROUNDS]]]   # 0.1 2 2
#   BASE=/path/to/old/houle scripts/bench_wave_channel.sh ...        # + the dam break
#
# Each variant runs `houle run --end-time SIM_SECONDS --quiet`; the variants alternate,
# ROUNDS times (this machine is noisy: compare medians measured in one sitting).
set -euo pipefail
cd "$(dirname "$0")/.."
sim=${1:-0.1}
threads=${2:-2}
rounds=${3:-2}
cargo build --release --quiet
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
base=scenes/wave_channel.toml
# the variants: scenes/wave_channel.toml at the seed's resolution with 40 gauges, and each
# block (a table up to the next blank line) left out
python3 - "$base" "$dir" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
text = re.sub(r"(?m)^dx = .*$", "dx = 0.0044721", text)
text = re.sub(r"(?m)^x = \{ start = .*$", "x = { start = 0.5, spacing = 0.0375, count = 40 }", text)
# the zone of the default (one wavelength, 0.9161 m), given: the channel without paddle has it too
text = text.replace("[damping]\n", "[damping]\nx_start = 4.0839\n")
blocks = text.split("\n\n")
paddle, gauges, damping = "[wavemaker]", 'kind = "elevation"', "[damping]"
def without(*heads):
    keep = [b for b in blocks if not any(h in b for h in heads)]
    t = "\n\n".join(keep)
    if paddle in heads:
        # no piston: the left wall at the fluid's end, as the piston's rest was
        t = t.replace("min = [-0.02, 0.0]", "min = [0.0, 0.0]")
    return t
variants = {
    "full": text,
    "no_wavemaker": without(paddle, 'kind = "wavemaker"'),
    "no_damping": without(damping),
    "no_gauges": without(gauges),
    "none": without(paddle, 'kind = "wavemaker"', damping, gauges),
}
for name, t in variants.items():
    open(f"{sys.argv[2]}/{name}.toml", "w").write(t)
PY
variants=(full no_wavemaker no_damping no_gauges none)
declare -A times
run() { # binary, scene, end -> wall seconds
    local s e
    s=$(date +%s.%N)
    RAYON_NUM_THREADS=$threads "$1" run "$2" --out "$dir/out" --end-time "$3" --quiet --threads "$threads" > /dev/null 2> "$dir/err" || { cat "$dir/err"; exit 1; }
    e=$(date +%s.%N)
    python3 -c "print(f'{$e - $s:.3f}')"
}
for r in $(seq "$rounds"); do
    for v in "${variants[@]}"; do
        times[$v]="${times[$v]:-} $(run target/release/houle "$dir/$v.toml" "$sim")"
    done
done
echo "wave channel, 49,192 particles, $threads threads, $sim s simulated per run:"
for v in "${variants[@]}"; do
    python3 - "$v" "$sim" ${times[$v]} <<'PY'
import statistics, sys
v, sim, ts = sys.argv[1], float(sys.argv[2]), sorted(map(float, sys.argv[3:]))
m = statistics.median(ts)
print(f"| {v} | {' '.join(f'{t:.2f}' for t in ts)} | {m:.2f} | {m / sim:.0f} |")
PY
done
if [ -n "${BASE:-}" ]; then
    echo "dam break to 0.2 s, $threads threads, ABBA x $rounds (A: $BASE, B: this build):"
    a="" b=""
    for r in $(seq "$rounds"); do
        a="$a $(run "$BASE" scenes/dam_break.toml 0.2)"
        b="$b $(run target/release/houle scenes/dam_break.toml 0.2)"
        b="$b $(run target/release/houle scenes/dam_break.toml 0.2)"
        a="$a $(run "$BASE" scenes/dam_break.toml 0.2)"
    done
    python3 - $a -- $b <<'PY'
import statistics, sys
args = sys.argv[1:]
i = args.index("--")
a, b = sorted(map(float, args[:i])), sorted(map(float, args[i + 1:]))
ma, mb = statistics.median(a), statistics.median(b)
print(f"| before | {' '.join(f'{t:.2f}' for t in a)} | {ma:.2f} |")
print(f"| after | {' '.join(f'{t:.2f}' for t in b)} | {mb:.2f} ({100 * (mb / ma - 1):+.1f} %) |")
PY
fi
