#!/usr/bin/env bash
# The long viscous validation runs of docs/VALIDATION.md ("Viscous flow"): the Taylor-Green
# vortex at Re = 100 on 50², 100², 200² particles with the Gaussian and the Wendland kernel,
# and the lid-driven cavity at Re = 100 on 50² and 100². Logs and series in
# validation/viscous/ (the summary lines are the last line of each .log).
#   bash scripts/viscous_validation.sh [tg] [cavity]     (default: both)
set -euo pipefail
cd "$(dirname "$0")/.."
out=validation/viscous
mkdir -p "$out"
cargo build --release --example taylor_green --example cavity
what=("$@")
[ ${#what[@]} -eq 0 ] && what=(tg cavity)
for w in "${what[@]}"; do
  case $w in
    tg)
      for k in "gaussian 1.33" "wendland 2.0"; do
        set -- $k
        for n in 50 100 200; do
          target/release/examples/taylor_green --n "$n" --kernel "$1" --h-over-dx "$2" \
            --out "$out/tg_${1}_$n.csv" 2>&1 | tee "$out/tg_${1}_$n.log"
        done
      done
      ;;
    cavity)
      for n in 50 100; do
        target/release/examples/cavity --n "$n" --end 30 --every 5 \
          --out "$out/cavity_$n.csv" 2>&1 | tee "$out/cavity_$n.log"
      done
      ;;
    *) echo "unknown case $w (tg, cavity)" >&2; exit 2 ;;
  esac
done
