#!/usr/bin/env bash
# Run time against error: runs the dam break and the still tank over a dp series and writes one
# CSV row per run (case, dp, particles, steps, wall s, particle-steps/s, error, metric) to
# bench-out/accuracy.csv, then plots error against run time (bench-out/accuracy.png) when
# matplotlib is available (pip install matplotlib).
# Usage: scripts/bench-accuracy.sh [DP_LIST]    (default 0.04,0.02,0.01)
set -euo pipefail
cd "$(dirname "$0")/.."
dps=${1:-0.04,0.02,0.01}
cargo build --release
mkdir -p bench-out
./target/release/sphyrna bench --dp "$dps" --cases DamBreak2D,StillTank2D \
  --data-dir cases/data --work bench-out --csv bench-out/accuracy.csv
if python3 -c "import matplotlib" 2>/dev/null; then
  python3 scripts/plot-accuracy.py bench-out/accuracy.csv bench-out/accuracy.png
else
  echo "matplotlib not found: pip install matplotlib, then python3 scripts/plot-accuracy.py bench-out/accuracy.csv bench-out/accuracy.png"
fi
