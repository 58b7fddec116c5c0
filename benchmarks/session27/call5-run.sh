#!/usr/bin/env bash
# Twenty-seventh session, call 5: the bar's case into its developed flow. SPHERIC-2 at dp 0.006
# (4.19 M particles) to t 0.3 s, cur (main at 50cb892) against final (call 4's build: kept cell
# lists at a skin of 0.05 edge, Wendland's factor as c (2h - r)^3). Builds in bench-out/s27d.
set -uo pipefail
D=${1:-bench-out/s27d}
[[ -f $D.tar.xz ]] && tar -C "$(dirname "$D")" -xJf "$D.tar.xz"
source benchmarks/call-lib.sh
step "A/B: SPHERIC-2 4.19 M to t 0.3 s: cur, final"
AB_OUT=/tmp/ab AB_CASES='Spheric2:0.006:0.3' AB_ROUNDS=1 AB_PROFILE=0 timeout 200 scripts/bench-gpu-ab.sh $D/cur $D/final
grep -h "kept after\|Particles excluded" /tmp/ab/B_Spheric2_0.006/Run.out | cut -c1-200
step done
