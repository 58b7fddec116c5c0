#!/usr/bin/env bash
# Twenty-fifth session, call 1: main's kernels on a card for the first time since the parameter
# block grew (216 to 232 bytes: a cell edge and a reach per axis, SPHYRNA_GPU_REACH_X).
# Builds in $D:
#   new  f1c6b90's kernels plus the carveout knob (as in the twenty-fourth session's calls)
#   ax   main at 631eeb0's code (release build, NVCC set, stripped)
set -uo pipefail
D=${1:-bench-out/s25}
source benchmarks/call-lib.sh
w ax ax_rx4 SPHYRNA_GPU_REACH_X=4; w ax ax_rx3 SPHYRNA_GPU_REACH_X=3; w new r4 SPHYRNA_GPU_REACH=4
step "gpu-check ax (default cells), ax with 2h/4 along x"; check ax; check ax_rx4
step "bitwise: new against ax (default cells), six cases"
timeout 90 scripts/gpu-bitwise-ab.sh $D/new $D/ax /tmp/bw
step "bitwise: ax_rx4 twice (Spheric2, DamBreak2D)"
BITWISE_CASES='Spheric2|DamBreak2D' timeout 40 scripts/gpu-bitwise-ab.sh $D/ax_rx4 $D/ax_rx4 /tmp/bw2
step "A/B: SPHERIC-2 4 M: new, ax, ax at 2h/4 and 2h/3 along x, new at 2h/4"
AB_OUT=/tmp/ab AB_CASES=Spheric2 AB_ROUNDS=2 AB_PROFILE=0 timeout 150 scripts/bench-gpu-ab.sh $D/new $D/ax $D/ax_rx4 $D/ax_rx3 $D/r4
for d in /tmp/ab/*_Spheric2_0.006; do echo "$d: $(grep -o 'Memory: [0-9,]* bytes' $d/Run.out | head -1); $(grep -o 'cells of [^;]*' $d/Run.out | head -1)"; done
step "A/B: 2-D dam break 4 M: new, ax"
AB_OUT=/tmp/ab2 AB_CASES=DamBreak2D AB_ROUNDS=2 AB_PROFILE=0 timeout 60 scripts/bench-gpu-ab.sh $D/new $D/ax
step "ncu: a late fluid_forces launch of ax (launch 371 of 382), default cells"
timeout 120 scripts/ncu-forces.sh $D/ax Spheric2 0.006 0.01 $O/ncu_late fluid_forces 370
step done
