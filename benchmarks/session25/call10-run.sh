#!/usr/bin/env bash
# Twenty-fifth session, call 10: run time against error on the GPU. `sphyrna bench` (the CPU
# table at the top of BENCHMARKS.md, same metrics) runs on the card by itself: the dam break
# (front against Koshizuka & Oka, t <= 0.7 s) and the still tank (hydrostatic L2) to t = 2 s
# over a dp series. Build in $D (bench-out/s25c): def6 (3437512).
set -uo pipefail
D=${1:-bench-out/s25c}
source benchmarks/call-lib.sh
step "sphyrna bench on the GPU, dp 0.01, 0.005, 0.0025"
timeout 500 $D/def6 bench --dp 0.01,0.005,0.0025 --cases DamBreak2D,StillTank2D --data-dir cases/data \
  --work /tmp/acc --csv "$O/accuracy-gpu.csv"
echo "rc $?"; cat "$O/accuracy-gpu.csv"
grep -h "Backend:" /tmp/acc/*/Run.out 2>/dev/null | head -2 | cut -c1-160
step done
