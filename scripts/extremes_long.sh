#!/usr/bin/env bash
# The long variant of tests/extremes.rs: still water for 100 s (scenes/hydrostatic.toml,
# 0.5 m deep, dx = 0.02, as shipped, and with Fourtakas density diffusion), rows every
# 0.1 s. Prints, per run, the bottom pressure p_bottom against rho g H = 4905 Pa and the
# surface eta against 0.5 m: at 1 s, at 100 s, and their extremes over 10-100 s.
# Usage: bash scripts/extremes_long.sh [END [THREADS]]; runs in target/extremes_long/
# (docs/VALIDATION.md, "Extremes").
set -euo pipefail
cd "$(dirname "$0")/.."
END=${1:-100}
THREADS=${2:-1}
cargo build --release --quiet --bin houle
OUT=target/extremes_long
mkdir -p "$OUT"
cp target/release/houle "$OUT/houle"
run() { # name, sed expression
    local d="$OUT/$1"
    mkdir -p "$d"
    sed -e "s/^end_time = .*/end_time = $END/" -e "s/^probe_interval = .*/probe_interval = 0.1/" \
        -e "$2" scenes/hydrostatic.toml > "$d/scene.in.toml"
    "$OUT/houle" run --quiet --threads "$THREADS" --out "$d" "$d/scene.in.toml" 2>&1 | tail -3
    awk -F, -v name="$1" 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "p_bottom") p = i; if ($i == "eta") e = i }; next }
        { t = $1 + 0 }
        t > 0.95 && t < 1.05 { p1 = $p; e1 = $e }
        t >= 10 { if (n++ == 0 || $p < pmin) pmin = $p; if ($p > pmax || n == 1) pmax = $p;
                  if (n == 1 || $e < emin) emin = $e; if (n == 1 || $e > emax) emax = $e }
        { pl = $p; el = $e; tl = t }
        END { printf "| %s | %.1f (%+.2f %%) | %.1f (%+.2f %%) | %.1f … %.1f | %.6f | %.6f | %.6f … %.6f |\n",
              name, p1, 100 * (p1 / 4905 - 1), pl, 100 * (pl / 4905 - 1), pmin, pmax, e1, el, emin, emax }' \
        "$d/probes.csv" >> "$OUT/table.md"
}
: > "$OUT/table.md"
run shipped 's/^density_diffusion = .*/density_diffusion = "none"/'
run fourtakas 's/^density_diffusion = .*/density_diffusion = { delta = 0.1, form = "fourtakas" }/'
printf '| scene | p_bottom at 1 s (Pa) | at %s s | over 10–%s s | eta at 1 s (m) | at %s s | over 10–%s s |\n|---|---|---|---|---|---|---|\n' "$END" "$END" "$END" "$END"
cat "$OUT/table.md"
