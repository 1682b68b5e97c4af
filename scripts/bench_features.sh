#!/usr/bin/env bash
# What each optional block costs (issue 15, "feature cost"): the seed's dam break
# (scenes/dam_break.toml, 5000 particles) to SIM seconds on THREADS threads, stripped to a
# bare scene (inviscid, no density diffusion, slip walls, no probes), then with one block
# added at a time, then as shipped. With BASE (a houle binary built before a change), the
# bare and shipped scenes also run with it: what the change costs scenes that do not use
# it. The variants alternate, ROUNDS times; the table gives the fastest ms per step of each
# (this machine is shared: compare ratios from one sitting).
#
# With COUNT=1 the cost is counted in instructions instead (valgrind's cachegrind, one
# thread, two runs at a time): each variant runs to SIM/2 and to SIM seconds, and
# (I(SIM) − I(SIM/2)) / (steps(SIM) − steps(SIM/2)) is its count per step, start-up
# excluded. Wall-clock ratios on this shared machine spread by ±10 % between sittings;
# instruction counts repeat to a few in 10⁵ (SIM = 0.02: about 8 minutes).
#
# With CASE=wave the blocks of the wave channel instead: scenes/wave_channel.toml at
# dx = 0.01 in a 3 m channel (6000 particles) stripped to a bare channel (inviscid, no
# density diffusion, the left wall at the water's end, no paddle, zone or gauges), then with
# the paddle (first and second order, with active absorption, with a wavemaker probe),
# the damping zone, the 31 gauges, and as shipped at that dx and length. The dam break's
# variants include a plate, and the plate with a force probe; a slip and a no-slip plate
# with the laminar viscosity; snapshots every 0.001 s without and with the vorticity field.
#
#   scripts/bench_features.sh [SIM [THREADS [ROUNDS]]]        # 0.2 1 3
#   BASE=/path/to/old/houle [BASE_VARIANTS=bare] scripts/bench_features.sh ...
#   COUNT=1 [BASE=...] [CASE=wave] scripts/bench_features.sh 0.02
#   VARIANTS="plate probe_force" ...   # a subset (bare always runs)
set -euo pipefail
cd "$(dirname "$0")/.."
sim=${1:-0.2}
threads=${2:-1}
rounds=${3:-3}
cargo build --release --quiet --bin houle
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cp target/release/houle "$dir/houle"
case=${CASE:-dam}
if [ "$case" = wave ]; then
python3 - scenes/wave_channel.toml "$dir" <<'PY'
import re, sys
shipped = open(sys.argv[1]).read()
shipped = shipped.replace("dx = 0.005", "dx = 0.01").replace("max = [5.0, 0.4]", "max = [3.0, 0.4]")
shipped = shipped.replace("max = [5.0, 0.2]", "max = [3.0, 0.2]")
head = shipped.split("[wavemaker]")[0].rstrip() + "\n"
bare = re.sub(r"(?m)^viscosity = .*$", 'viscosity = "none"', head)
bare = re.sub(r"(?m)^density_diffusion = .*$", 'density_diffusion = "none"', bare)
bare = bare.replace("min = [-0.02, 0.0]", "min = [0.0, 0.0]")
out = "\n[output]\nprobe_interval = 0.01\n"
paddle = '\n[wavemaker]\nmotion = "regular"\namplitude = 0.005\nfrequency = 1.224\n'
piston = bare.replace("min = [0.0, 0.0]\nmax = [3.0, 0.4]", "min = [-0.02, 0.0]\nmax = [3.0, 0.4]")
variants = {
    "bare": bare + out,
    "wavemaker": piston + paddle + "order = 1\n" + out,
    "wavemaker_order2": piston + paddle + "order = 2\n" + out,
    "absorption": piston + paddle + "absorption = true\n" + out,
    "probe_wavemaker": piston + paddle + "order = 1\n"
        + '\n[[probe]]\nname = "paddle"\nkind = "wavemaker"\n' + out,
    "damping": bare + "\n[damping]\nx_start = 2.08\nstrength = 10.0\n" + out,
    "gauges": bare + '\n[[probe]]\nname = "g"\nkind = "elevation"\nx = { start = 0.5, spacing = 0.05, count = 31 }\n' + out,
    "shipped": shipped,
}
for name, t in variants.items():
    open(f"{sys.argv[2]}/{name}.toml", "w").write(t)
PY
names=(bare wavemaker wavemaker_order2 absorption probe_wavemaker damping gauges shipped)
else
python3 - scenes/dam_break.toml "$dir" <<'PY'
import re, sys
shipped = open(sys.argv[1]).read()
head = shipped.split("[[probe]]")[0].rstrip() + "\n"
bare = re.sub(r"(?m)^viscosity = .*$", 'viscosity = "none"', head)
bare = re.sub(r"(?m)^density_diffusion = .*$", 'density_diffusion = "none"', bare)
bare = re.sub(r"(?m)^wall_condition = .*\n", "", bare)
out = "\n[output]\nprobe_interval = 0.001\n"
def with_numerics(key):
    return re.sub(r"(?m)^%s = .*$" % key.split(" = ")[0], key, bare) + out
variants = {
    "bare": bare + out,
    "artificial_viscosity": with_numerics("viscosity = { artificial = 0.02 }"),
    "laminar_viscosity": with_numerics("viscosity = { laminar = 1.0e-4 }"),
    "delta_molteni": with_numerics("density_diffusion = { delta = 0.1 }"),
    "delta_fourtakas": with_numerics('density_diffusion = { delta = 0.1, form = "fourtakas" }'),
    "no_slip_bed": bare.replace('walls = ["left", "right", "bottom"]',
        'walls = ["left", "right", "bottom"]\nwall_condition = { bottom = "no_slip" }') + out,
    "probe_pressure": bare + '\n[[probe]]\nname = "p"\nkind = "pressure"\nposition = [3.2196, 0.16]\n' + out,
    "probe_velocity": bare + '\n[[probe]]\nname = "u"\nkind = "velocity"\nposition = [2.0, 0.05]\n' + out,
    "probe_elevation": bare + '\n[[probe]]\nname = "eta"\nkind = "elevation"\nx = 0.6\n' + out,
    "probe_front": bare + '\n[[probe]]\nname = "front"\nkind = "front"\n' + out,
    "plate": bare + '\n[[plate]]\nname = "plate"\nmin = [2.4, 0.3]\nmax = [2.448, 0.324]\n' + out,
    "probe_force": bare + '\n[[plate]]\nname = "plate"\nmin = [2.4, 0.3]\nmax = [2.448, 0.324]\n'
        + '\n[[probe]]\nname = "f"\nkind = "force"\nplate = "plate"\n' + out,
    "shipped": shipped,
}
# issue 14: a no-slip plate against a slip one (both with the laminar viscosity it needs),
# and snapshots every 0.001 s (about one per 11 steps) without and with the vorticity field
plate = '\n[[plate]]\nname = "plate"\nmin = [2.4, 0.3]\nmax = [2.448, 0.324]\n'
laminar = with_numerics("viscosity = { laminar = 1.0e-4 }")
variants["plate_laminar"] = laminar + plate
variants["plate_no_slip"] = laminar + plate + 'wall = "no_slip"\n'
snap = out + "vtk_interval = 0.001\n"
variants["snapshots"] = bare + snap
variants["snapshots_vorticity"] = bare + snap + 'fields = ["velocity", "density", "pressure", "id", "vorticity"]\n'
for name, t in variants.items():
    open(f"{sys.argv[2]}/{name}.toml", "w").write(t)
PY
names=(bare artificial_viscosity laminar_viscosity delta_molteni delta_fourtakas no_slip_bed
       probe_pressure probe_velocity probe_elevation probe_front plate probe_force shipped
       plate_laminar plate_no_slip snapshots snapshots_vorticity)
fi
# VARIANTS="bare plate probe_force": only these (bare is always run: the ratios need it)
if [ -n "${VARIANTS:-}" ]; then
    names=(bare $(tr ' ' '\n' <<<"$VARIANTS" | grep -vx bare || true))
fi
runs=()
for n in "${names[@]}"; do runs+=("$n:$dir/houle"); done
if [ -n "${BASE:-}" ]; then
    # a build older than the shipped scene's keys runs the bare scene only: BASE_VARIANTS=bare
    for v in ${BASE_VARIANTS:-bare shipped}; do runs+=("$v (BASE):$BASE"); done
fi
if [ "${COUNT:-0}" = 1 ]; then
    half=$(awk -v t="$sim" 'BEGIN { print t / 2 }')
    count() { # name bin scene t
        local o="$dir/${1// /_}_$4"
        valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file="$o.cg" \
            "$2" run --threads 1 --end-time "$4" --out "$o" "$dir/$3.toml" > "$o.log" 2>&1
        local i n
        i=$(grep -E 'I +refs' "$o.log" | sed -E 's/.*refs: *//; s/,//g')
        n=$(grep -E '^houle: [0-9]+ particles' "$o.log" | sed -E 's/.* ([0-9]+) steps.*/\1/')
        echo "$i $n" > "$o.count"
    }
    todo=()
    for run in "${runs[@]}"; do
        for t in "$half" "$sim"; do todo+=("$run|$t"); done
    done
    for ((k = 0; k < ${#todo[@]}; k += 2)); do
        for j in "${todo[@]:k:2}"; do
            run=${j%|*}; t=${j##*|}; name=${run%%:*}; bin=${run#*:}
            count "$name" "$bin" "${name% (BASE)}" "$t" &
        done
        wait
    done
    declare -A per
    printf '| variant | steps %s → %s s | instructions per step | against bare |\n|---|---|---|---|\n' "$half" "$sim"
    for run in "${runs[@]}"; do
        name=${run%%:*}; f="$dir/${name// /_}"
        read -r i1 s1 < "${f}_$half.count"
        read -r i2 s2 < "${f}_$sim.count"
        per[$name]=$(awk -v a="$i1" -v b="$i2" -v m="$s1" -v n="$s2" 'BEGIN { printf "%.0f", (b - a) / (n - m) }')
        ratio=$(awk -v a="${per[$name]}" -v b="${per[bare]}" 'BEGIN { printf "%.4f", a / b }')
        echo "| $name | $s1 → $s2 | ${per[$name]} | ×$ratio |"
    done
    exit 0
fi
declare -A best steps
for ((r = 0; r < rounds; r++)); do
    for run in "${runs[@]}"; do
        name=${run%%:*}; bin=${run#*:}; scene=${name% (BASE)}
        t0=$(date +%s.%N)
        line=$("$bin" run --threads "$threads" --end-time "$sim" --out "$dir/out" \
            "$dir/$scene.toml" 2>&1 | grep -E '^houle: [0-9]+ particles' | tail -1)
        t1=$(date +%s.%N)
        n=$(sed -E 's/.* ([0-9]+) steps.*/\1/' <<<"$line")
        # the process's wall time (the summary's is rounded to 0.1 s)
        ms=$(awk -v a="$t0" -v b="$t1" -v n="$n" 'BEGIN { printf "%.4f", 1000 * (b - a) / n }')
        steps[$name]=$n
        if [ -z "${best[$name]:-}" ] || awk -v a="$ms" -v b="${best[$name]}" 'BEGIN { exit !(a < b) }'; then
            best[$name]=$ms
        fi
    done
done
printf '| variant | steps | ms per step (fastest of %s) | against bare |\n|---|---|---|---|\n' "$rounds"
for run in "${runs[@]}"; do
    name=${run%%:*}
    ratio=$(awk -v a="${best[$name]}" -v b="${best[bare]}" 'BEGIN { printf "%.3f", a / b }')
    echo "| $name | ${steps[$name]} | ${best[$name]} | ×$ratio |"
done
