#!/usr/bin/env bash
# The CFL stability limit of each integrator, measured on the seed's dam break
# (scenes/dam_break.toml) at dx = DX (default 0.024, 1250 particles) up to END seconds
# (default 1.0: the surge hits the right wall at about 0.64 s). For each integrator and CFL
# the run either reaches END or stops with an error (HOULE_ERR_UNSTABLE: a density beyond
# numerics.density_drift_limit, a non-finite state, a collapsed time step). The probes are
# written every 0.05 s (the runner lands a step on every row: at the scene's 0.001 s the
# rows, not the CFL, would set dt above CFL 0.6); the surge front at 0.4 s and the mean
# pressure at Buchner's sensor p1 over 0.8 s to END are compared with the same
# integrator's run at CFL 0.05.
# Usage: bash scripts/cfl_limits.sh [DX [END [THREADS]]]; results in target/cfl_limits/,
# table on stdout (docs/VALIDATION.md, "CFL limits").
set -euo pipefail
cd "$(dirname "$0")/.."
DX=${1:-0.024}
END=${2:-1.0}
THREADS=${3:-1}
cargo build --release --quiet --bin houle
OUT=target/cfl_limits
mkdir -p "$OUT"
# a copy, so that a rebuild during the runs does not change the binary under them
cp target/release/houle "$OUT/houle"
scene() { # integrator cfl
    sed -e "s/^dx = .*/dx = $DX/" -e "s/^integrator = .*/integrator = \"$1\"/" \
        -e "s/^cfl = .*/cfl = $2/" -e "s/^probe_interval = .*/probe_interval = 0.05/" \
        scenes/dam_break.toml
}
# the probe "front" at t = 0.4 s, and the mean of p1 over 0.8 s to the end
front() {
    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "front") c = i; next }
             $1 + 0 == 0.4 { print $c }' "$1/probes.csv"
}
p1_late() {
    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "p1") c = i; next }
             $1 + 0 >= 0.8 { s += $c; n++ } END { if (n) printf "%.0f", s / n }' "$1/probes.csv"
}
printf '| integrator | cfl | result | front at 0.4 s (m) | vs cfl 0.05 | p1 mean, 0.8 s to %s s (Pa) | vs cfl 0.05 |\n|---|---|---|---|---|---|---|\n' "$END"
for integ in rk2 rk4 symplectic verlet; do
    ref=""
    pref=""
    for cfl in 0.05 0.2 0.25 0.3 0.35 0.4 0.5 0.6 0.7 0.8 0.9 1.0; do
        d="$OUT/${integ}_$cfl"
        mkdir -p "$d"
        scene "$integ" "$cfl" > "$d/scene.in.toml"
        if [ ! -f "$d/done" ]; then
            if "$OUT/houle" run --quiet --threads "$THREADS" --end-time "$END" \
                --out "$d" "$d/scene.in.toml" > "$d/log" 2>&1; then
                echo ok > "$d/done"
            else
                echo "failed: $(grep -o 'unstable:.*' "$d/log" | head -1 | cut -c1-90)" > "$d/done"
            fi
        fi
        r=$(cat "$d/done")
        if [ "$r" = ok ]; then
            f=$(front "$d")
            p=$(p1_late "$d")
            [ -z "$ref" ] && ref=$f && pref=$p
            rel=$(awk -v a="$f" -v b="$ref" 'BEGIN{printf "%+.2f %%", 100*(a-b)/b}')
            prel=$(awk -v a="$p" -v b="$pref" 'BEGIN{printf "%+.1f %%", 100*(a-b)/b}')
            echo "| $integ | $cfl | reached $END s | $(printf %.4f "$f") | $rel | $p | $prel |"
        else
            echo "| $integ | $cfl | $r | | | | |"
        fi
    done
done
