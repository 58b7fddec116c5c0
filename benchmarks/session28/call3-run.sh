#!/usr/bin/env bash
# Twenty-eighth session, call 3: what call 2 could not run for want of device time, cut to the
# bar: gpu-check of new2 (041ec77), the A/B of main (f3af2a4) against new2 on SPHERIC-2 at 4 M
# particles, and the issue's table (bench-gpu.sh). Builds of call 2, carried alone (bench-out/s28c).
set -uo pipefail
D=${1:-bench-out/s28c}
[[ -f $D.tar.xz ]] && tar -C "$(dirname "$D")" -xJf "$D.tar.xz"
source benchmarks/call-lib.sh
step "gpu-check new2"; check new2
grep -E "Spheric2 CPU vs GPU|DamBreak2D CPU vs GPU" $O/check_new2.txt | cut -c1-170
step "A/B: SPHERIC-2 4 M: main, new2"
AB_OUT=/tmp/ab AB_CASES='Spheric2' AB_ROUNDS=2 AB_PROFILE=0 timeout 60 scripts/bench-gpu-ab.sh $D/main $D/new2
step "bench-gpu.sh new2 (the issue's table)"
OUT=/tmp/bg timeout 100 scripts/bench-gpu.sh $D/new2; cp /tmp/bg/gpu.csv $O/gpu.csv
step done
