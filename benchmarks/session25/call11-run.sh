#!/usr/bin/env bash
# Twenty-fifth session, call 11: the fluid kernel's launch order (cuda/sph.cu launch_order,
# SPHYRNA_GPU_LAUNCH_ORDER=1): the warp model (scripts/warp-model.py --launch sub) has the 3-D
# pair body's lanes 99 % busy instead of 70 %, and 24 % fewer instructions. Builds in $D
# (bench-out/s25c): def6 (call 9) and lo (def6 plus the launch order, off unless the variable
# is set).
set -uo pipefail
D=${1:-bench-out/s25c}
source benchmarks/call-lib.sh
w lo lo_on SPHYRNA_GPU_LAUNCH_ORDER=1
step "gpu-check lo_on"; check lo_on
step "bitwise: def6 against lo_on, six cases"
timeout 90 scripts/gpu-bitwise-ab.sh $D/def6 $D/lo_on /tmp/bw
step "A/B: SPHERIC-2 4 M and 1 M: def6, lo (order off), lo_on"
AB_OUT=/tmp/ab AB_CASES='Spheric2 Spheric2:0.0102:0.02' AB_ROUNDS=2 AB_PROFILE=0 timeout 150 scripts/bench-gpu-ab.sh $D/def6 $D/lo $D/lo_on
step "ncu: lo_on's 3-D fluid kernel (launch 11)"
SPHYRNA_GPU_LAUNCH_ORDER=1 timeout 100 scripts/ncu-forces.sh $D/lo Spheric2 0.006 0.0015 $O/ncu fluid_forces 10
step "profile of lo_on, SPHERIC-2 4 M"
SPHYRNA_PROFILE=1 $D/lo_on run cases/Spheric2_Def.xml /tmp/prof --gpu --dp 0.006 --tmax 0.01 --tout 0.01 -q; grep 'GPU phases' /tmp/prof/Run.out
step done
