#!/usr/bin/env bash
# The seed's Figure 8 (issue 14, "must show" 2): the plate of B = 0.125 m, 0.025 m thick,
# its top 0.05 m below the still surface, under the seed's 1.224 Hz waves (paddle amplitude
# 0.005 m), inviscid (slip plate, α = 0.01) and viscous (the same plus the laminar viscosity
# of water, ν = 1e-6 m²/s, and a no-slip plate), in the short channel of the plate's
# convergence study (tools/plate_scene.py --lead 1.0 --length 3.0: the plate's leading edge
# 1 m from the piston, 3 m of channel). Writes, under OUT (default validation/figure8):
#   inviscid/, viscous/            the runs (probes.csv, analysis.json, a snapshot every
#                                  T/8 with the velocity, pressure and vorticity)
#   vorticity_<run>_<k>.png        the vorticity round the plate at four phases of the
#                                  last full period before the end (snapshots k = 112, 114,
#                                  116, 118: t = 14 T, 14.25 T, 14.5 T, 14.75 T)
#   force_<run>.png                the force probe's time series (total), and
#   force_viscous_part.png         the viscous run's viscous part
# and prints |R| (envelope, Mansard & Funke), |T| and 1 − R² − T² of each run.
#
#   scripts/plate_figure8.sh [DX [OUT]]      # DX = 0.2/24 (3 dx over the thickness)
#
# At DX = 0.2/24 each run takes about 30 minutes of one core (two at once on 2 cores).
set -euo pipefail
cd "$(dirname "$0")/.."
dx=${1:-0.008333333333333333}
out=${2:-validation/figure8}
cargo build --release --quiet --bin houle
houle=$PWD/target/release/houle
mkdir -p "$out"
python3 tools/plate_scene.py scenes/plate_channel.toml 1.224 0.01 0.005 1 --lead 1.0 \
    --length 3.0 > "$out/base.toml" 2> "$out/window.txt"
python3 - "$out" "$dx" <<'PY'
import re, sys
out, dx = sys.argv[1], sys.argv[2]
s = open(f"{out}/base.toml").read()
plate = "min = [1.00000, 0.14]\nmax = [1.25000, 0.15]"
assert plate in s, "tools/plate_scene.py's plate moved"
s = s.replace(plate, "min = [1.0, 0.125]\nmax = [1.125, 0.15]")
s = re.sub(r"(?m)^dx = .*$", f"dx = {dx}", s)
period = 1 / 1.224
s = s.replace("[output]\n", f"[output]\nvtk_interval = {period / 8!r}\n"
              'fields = ["velocity", "pressure", "vorticity"]\n')
s = "# The seed's Figure 8 plate (scripts/plate_figure8.sh).\n" + s
open(f"{out}/inviscid.toml", "w").write(s)
v = s.replace("viscosity = { artificial = 0.01 }", "viscosity = { artificial = 0.01, laminar = 1e-6 }")
v = v.replace('wall = "slip"', 'wall = "no_slip"')
assert v.count("laminar") == 1 and v.count('"no_slip"') == 1
open(f"{out}/viscous.toml", "w").write(v)
PY
for run in inviscid viscous; do
    "$houle" run "$out/$run.toml" --out "$out/$run" --threads 1 --quiet &
done
wait
for run in inviscid viscous; do
    for k in 112 114 116 118; do
        "$houle" plot-field "$out/$run/particles_000$k.vtp" --field vorticity --range -6,6 \
            --window 0.85,1.3,0.05,0.25 --width 900 --out "$out/vorticity_${run}_$k.png"
    done
done
"$houle" plot "$out/inviscid/probes.csv" --columns F_x,F_y --out "$out/force_inviscid.png"
"$houle" plot "$out/viscous/probes.csv" --columns F_x,F_y --out "$out/force_viscous.png" \
    --width 1000 --height 400
"$houle" plot "$out/viscous/probes.csv" --columns F_viscous_x,F_viscous_y \
    --out "$out/force_viscous_part.png" --width 1000 --height 400
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
for run in ("inviscid", "viscous"):
    a = json.load(open(f"{out}/{run}/analysis.json"))
    r, rmf = a["R"]["reflection_coefficient"], a["R_mf"]["reflection_coefficient"]
    t = a["T"]["incident_height"] / a["R"]["incident_height"]
    print(f"{run}: H_i {1e3 * a['R']['incident_height']:.2f} mm, R envelope {r:.4f}, "
          f"Mansard-Funke {rmf:.4f}, T {t:.4f}, 1 - R^2 - T^2 {1 - r * r - t * t:.4f}")
PY
