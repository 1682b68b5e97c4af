#!/usr/bin/env bash
# The speed-against-accuracy study (issue 15; docs/STUDY.md): a grid of numerical settings
# on the reference cases (tools/study_cases.py: Martin & Moyce, Buchner's dam break, the
# hydrostatic tank, a standing wave, the Taylor–Green vortex), every run cached under
# out/study/CASE/RUN/ so that an interrupted study continues where it stopped.
#
#   bash scripts/study.sh            # the full grid: docs/STUDY.md and docs/img/study_*.png
#                                    # (hours on 2 cores; needs matplotlib, installed if missing)
#   bash scripts/study.sh --quick    # the CI grid (scripts/test.sh): the presets and the shipped
#                                    # settings at the two coarsest dx, on 2 threads, into
#                                    # out/study/STUDY_quick.md; fails when a preset's error
#                                    # is above what docs/SCENE.md promises
# Further arguments go to tools/study.py (--cases mm,db,hs,sw,tg,wc, --threads 1,2, --cached, ...).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --bin houle --example study_host
if [ "${1:-}" = "--quick" ]; then
    shift
    exec python3 tools/study.py --quick --check --no-plots --threads 2 \
        --report out/study/STUDY_quick.md "$@"
fi
python3 -c "import matplotlib" 2>/dev/null || pip install matplotlib
exec python3 tools/study.py --check "$@"
