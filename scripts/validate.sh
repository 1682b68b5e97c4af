#!/usr/bin/env bash
# Long validation runs (not part of the test suite): the seed's dam break to 2 s and the
# Martin & Moyce column, then plots and tables for docs/VALIDATION.md (needs matplotlib:
# `pip install matplotlib` when missing).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --bin houle
./target/release/houle run scenes/dam_break.toml --out out/dam_break
./target/release/houle run scenes/martin_moyce.toml --out out/martin_moyce
python3 -c "import matplotlib" 2>/dev/null || pip install matplotlib
python3 tools/validation_report.py
