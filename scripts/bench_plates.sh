#!/usr/bin/env bash
# The plate's cost (issue 12, "must show" 7): the seed's plate channel
# (scenes/plate_channel.toml at DX, default 0.01: 10,000 particles) with its plate and
# without it (the [[plate]] and its force probe left out; the analyses left out of both),
# on THREADS threads; then, with BASE=/path/to/old/houle, the dam break
# (scenes/dam_break.toml, 0.25 s) with this build against BASE, to show that a scene
# without plates runs as fast as before.
#
#   scripts/bench_plates.sh [SIM_SECONDS [THREADS [ROUNDS [DX]]]]   # 0.3 2 5 0.01
#
# Each variant runs `houle run --end-time SIM_SECONDS --quiet`; the variants alternate,
# ROUNDS times (this machine is noisy: compare medians measured in one sitting).
set -euo pipefail
cd "$(dirname "$0")/.."
sim=${1:-0.3}
threads=${2:-2}
rounds=${3:-5}
dx=${4:-0.01}
cargo build --release --quiet
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
python3 - scenes/plate_channel.toml "$dir" "$dx" <<'PY'
import re, sys
text = re.sub(r"(?m)^dx = .*$", f"dx = {sys.argv[3]}", open(sys.argv[1]).read())
blocks = text.split("\n\n")
keep = [b for b in blocks if "[[analysis]]" not in b]
open(f"{sys.argv[2]}/plate.toml", "w").write("\n\n".join(keep))
keep = [b for b in keep if "[[plate]]" not in b and 'kind = "force"' not in b]
open(f"{sys.argv[2]}/no_plate.toml", "w").write("\n\n".join(keep))
PY
time_of() { # runner scene -> wall seconds
    local s e
    s=$(date +%s.%N)
    RAYON_NUM_THREADS=$threads "$1" run "$2" --out "$dir/out" --end-time "$3" --quiet 2>/dev/null
    e=$(date +%s.%N)
    python3 -c "print(round($e - $s, 3))"
}
median() { tr ' ' '\n' | grep . | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
declare -A t
for _ in $(seq "$rounds"); do
    t[plate]+=" $(time_of target/release/houle "$dir/plate.toml" "$sim")"
    t[no_plate]+=" $(time_of target/release/houle "$dir/no_plate.toml" "$sim")"
    if [ -n "${BASE:-}" ]; then
        t[dam_base]+=" $(time_of "$BASE" scenes/dam_break.toml 0.25)"
        t[dam_this]+=" $(time_of target/release/houle scenes/dam_break.toml 0.25)"
    fi
done
for k in plate no_plate dam_base dam_this; do
    [ -n "${t[$k]:-}" ] || continue
    echo "$k: runs ${t[$k]# }, median $(echo "${t[$k]}" | median) s"
done
mp=$(echo "${t[plate]}" | median); mn=$(echo "${t[no_plate]}" | median)
echo "plate channel (dx = $dx, $sim s, $threads threads): x$(python3 -c "print(round($mp / $mn, 3))") with the plate"
if [ -n "${BASE:-}" ]; then
    mb=$(echo "${t[dam_base]}" | median); mt=$(echo "${t[dam_this]}" | median)
    echo "dam break: this build x$(python3 -c "print(round($mt / $mb, 3))") against BASE"
fi
