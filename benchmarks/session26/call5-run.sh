#!/usr/bin/env bash
# Twenty-sixth session, call 5: the counters of the new default's fluid kernel, and cells of
# 2h/4 on every axis (SPHYRNA_GPU_REACH=4, 144.5 B a particle) with it. Build in $D
# (bench-out/s26e): final (call 4's).
set -uo pipefail
D=${1:-bench-out/s26e}
source benchmarks/call-lib.sh
w final final_r4 SPHYRNA_GPU_REACH=4
step "ncu: final's 3-D fluid kernel (launch 11)"
timeout 100 scripts/ncu-forces.sh $D/final Spheric2 0.006 0.0015 $O/ncu fluid_forces 10
step "A/B: SPHERIC-2 4 M: final, final_r4"
AB_OUT=/tmp/ab AB_CASES='Spheric2' AB_ROUNDS=2 AB_PROFILE=0 timeout 100 scripts/bench-gpu-ab.sh $D/final $D/final_r4
step done
