#!/usr/bin/env bash
# Builds libhoule through CMake and runs the C host examples_c/dam_break on
# scenes/dam_break.toml end to end (to the scene's end_time), writing
# out/dam_break_c.csv (time, wall pressure p1, surge front). Installs the Debian packages
# it needs when a tool is missing (as root, or through sudo).
#
#   scripts/run_dam_break.sh [INTERVAL [END_TIME]]     # defaults: 0.01 s, the scene's 2 s
set -euo pipefail
cd "$(dirname "$0")/.."

. scripts/ensure_tools.sh
ensure_tools run_dam_break cmake gcc g++ make

build=${HOULE_BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$(nproc)" --target dam_break
mkdir -p out
"$build/dam_break" scenes/dam_break.toml out/dam_break_c.csv "$@"
