#!/usr/bin/env bash
# The wave channel against wavemaker theory (issue 11, "must show" 1 and 2): the seed's
# channel (scenes/wave_channel.toml) at each frequency given, a gauge array over one to
# two wavelengths from the paddle, the height against Biesel's transfer function and the
# wavelength against the dispersion relation (tools/wave_heights.py).
#
#   scripts/wave_validation.sh [DX] [KERNEL] [H_OVER_DX] [FREQUENCIES...]
#
# Defaults: dx = 0.01 (depth/dx = 20), gaussian, 1.33, the seed's six frequencies. Runs go
# to validation/wave/<kernel>_dx<dx>_f<f>/ (a finished run is kept: rerunning resumes and
# analyses again);
# each prints its line of the table, and the JSON sits beside probes.csv.
#
# With REFLECTION=1 each run goes on until the wave reflected by the wall behind the
# damping zone has come back over the gauges and four more periods have passed (about
# twice as long), and the damping zone's reflection coefficient is measured there by Mansard &
# Funke (`houle reflect`, gauges 0, 1 and 3: spacings L/10 and 3L/10, far from their
# singularities). NO_DAMPING=1 removes the damping zone (the channel ends at a wall).
# ZONE=N makes the damping zone N wavelengths long (damping.x_start = 5 - N L; the
# default, one wavelength, is the scene's) and STRENGTH=B sets its β (damping.strength, the
# scene's 10 /s by default); ALPHA=A sets the artificial viscosity (0: none; the scene's
# 0.01 by default); each adds _zoneN, _betaB, _alphaA to the run's directory.
set -euo pipefail
cd "$(dirname "$0")/.."
dx=${1:-0.01}
kernel=${2:-gaussian}
hdx=${3:-1.33}
shift $(( $# < 3 ? $# : 3 ))
freqs=("$@")
[ ${#freqs[@]} -gt 0 ] || freqs=(0.814 1.02 1.224 1.428 1.633 1.839)
cargo build --release --quiet
for f in "${freqs[@]}"; do
    out=validation/wave/${kernel}_dx${dx}_f${f}${REFLECTION:+_long}${NO_DAMPING:+_nodamping}
    out=$out${ZONE:+_zone$ZONE}${STRENGTH:+_beta$STRENGTH}${ALPHA:+_alpha$ALPHA}
    # L, cg and T of linear theory; gauges at L, L + L/10, ..., 2L; the window: the ramp
    # (2T), the front's travel to 2L at cg, two periods more, then four periods
    read -r start spacing t0 t1 t2 t3 xs < <(python3 - "$f" <<'PY'
import math, os, sys
f = float(sys.argv[1]); h, g = 0.2, 9.81
w = 2 * math.pi * f
k = w * w / g / math.sqrt(math.tanh(w * w / g * h))
for _ in range(60):
    t = math.tanh(k * h); k -= (g * k * t - w * w) / (g * t + g * k * h * (1 - t * t))
L = 2 * math.pi / k; T = 1 / f
cg = 0.5 * w / k * (1 + 2 * k * h / math.sinh(2 * k * h))
t0 = 2 * T + 2 * L / cg + 2 * T
# the zone's start (x_start; the wall without a zone); the window: the wave reflected by
# the wall at 5 m, behind the zone, back over the first gauge (at L), two periods, four
# more, so that the whole zone's reflection is in it (until 2026-12-24 it started from
# the zone's entrance: at 1.839 Hz 2 s before the wall's reflection came back)
xs = 5 if os.environ.get("NO_DAMPING") else 5 - float(os.environ.get("ZONE") or 1) * L
t2 = 2 * T + (5 + (5 - L)) / cg + 2 * T
print(f"{L:.6f} {L / 10:.6f} {t0:.4f} {t0 + 4 * T:.4f} {t2:.4f} {t2 + 4 * T:.4f} {xs:.6f}")
PY
)
    end=$t1
    [ -z "${REFLECTION:-}" ] || end=$t3
    if [ ! -f "$out/wall_seconds" ]; then
        mkdir -p "$out"
        sed -e "s/^frequency = .*/frequency = $f/" \
            -e "s/^dx = .*/dx = $dx/" \
            -e "s/^kernel = .*/kernel = \"$kernel\"/" \
            -e "s/^h_over_dx = .*/h_over_dx = $hdx/" \
            -e "s/^end_time = .*/end_time = $(python3 -c "print(round($end + 0.05, 3))")/" \
            -e "s/^x = { start = .*/x = { start = $start, spacing = $spacing, count = 11 }/" \
            scenes/wave_channel.toml > "$out/input.toml"
        if [ -n "${NO_DAMPING:-}" ]; then
            sed -i -e '/^\[damping\]/,/^strength/d' "$out/input.toml"
        fi
        if [ -n "${ZONE:-}" ]; then
            sed -i -e "s/^\[damping\]/[damping]\nx_start = $xs/" "$out/input.toml"
        fi
        if [ -n "${ALPHA:-}" ]; then
            if [ "$ALPHA" = 0 ]; then v='"none"'; else v="{ artificial = $ALPHA }"; fi
            sed -i -e "s/^viscosity = .*/viscosity = $v/" "$out/input.toml"
        fi
        if [ -n "${STRENGTH:-}" ]; then
            sed -i -e "s/^strength = .*/strength = $STRENGTH/" "$out/input.toml"
        fi
        start_s=$(date +%s.%N)
        target/release/houle run "$out/input.toml" --out "$out" --quiet
        echo "$(python3 -c "print(round($(date +%s.%N) - $start_s, 1))")" > "$out/wall_seconds"
    fi
    # the analysis of a finished run (always redone: cheap)
    if true; then
        python3 tools/wave_heights.py "$out" --frequency "$f" --window "$t0,$t1" \
            --json "$out/result.json" > "$out/heights.txt"
        if [ -n "${REFLECTION:-}" ]; then
            target/release/houle reflect "$out/probes.csv" --method mansard-funke \
                --gauges g_0,g_1,g_3 --frequency "$f" --window "$t2,$t3" --json \
                > "$out/reflection.json"
            cat "$out/reflection.json"
        fi
    fi
    python3 - "$out" <<'PY'
import json, sys
r = json.load(open(sys.argv[1] + "/result.json"))
wall = open(sys.argv[1] + "/wall_seconds").read().strip()
print(f"| {r['frequency']} | {r['kernel']} | {r['depth'] / r['dx']:.0f} | {r['theory_wavelength']:.4f} | "
      f"{r['biesel_height'] * 1000:.3f} | {r['mean_height'] * 1000:.3f} | "
      f"{100 * (r['mean_height'] / r['biesel_height'] - 1):+.2f} % | {r['wavelength']:.4f} | "
      f"{100 * (r['wavelength'] / r['theory_wavelength'] - 1):+.2f} % | {wall} s |")
PY
done
