#!/usr/bin/env bash
# Twenty-fifth session, call 7: the benchmark table with the Part file's time apart. Call 5's
# probe put the card's busy time at 5.87 ms a pass of SPHERIC-2 at 4.19 M particles, all of it
# in kernels, against 7.0 ms of wall: the rest is the Part file that the time loop writes at
# its end (Run.out's new "Part output" line). Builds in $D (bench-out/s25c):
#   def4   main at c83d325 plus the profile's "between steps (host)" phase
#   approx.fatbin  cuda/sph.cu with -DSPHYRNA_APPROX_MATH
set -uo pipefail
D=${1:-bench-out/s25c}
source benchmarks/call-lib.sh
w def4 approx SPHYRNA_GPU_MODULE=$D/approx.fatbin; w def4 r4 SPHYRNA_GPU_REACH=4
step "gpu-check def4"; check def4
step "bench-gpu.sh def4"
OUT=/tmp/bg timeout 240 scripts/bench-gpu.sh $D/def4; cp /tmp/bg/gpu.csv "$O/gpu.csv"
step "A/B: SPHERIC-2 4 M: def4, approx, 2h/4 on every axis"
AB_OUT=/tmp/ab AB_CASES=Spheric2 AB_ROUNDS=2 AB_PROFILE=0 timeout 120 scripts/bench-gpu-ab.sh $D/def4 $D/approx $D/r4
grep -h 'Part output' /tmp/ab/*/Run.out | head -3
step done
