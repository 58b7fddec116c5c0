#!/usr/bin/env bash
# Twenty-fourth session, call 5: cells finer along x only (SPHYRNA_GPU_REACH_X, new this
# session: a cell edge and a reach per axis). Builds in $D:
#   new  as in calls 1 to 4 (f1c6b90's kernels plus the carveout knob)
#   ax   main with SPHYRNA_GPU_REACH_X (the commit after 7361fa9), release build, stripped
#        (default: the same cells and the same SASS as new)
# NOT RUN: the device tool refused it (too little device time left to start a machine).
set -uo pipefail
D=${1:-bench-out/s24}
source benchmarks/call-lib.sh
w ax ax_rx4 SPHYRNA_GPU_REACH_X=4; w new r4 SPHYRNA_GPU_REACH=4
step "gpu-check ax (default cells), ax with 2h/4 along x"; check ax; check ax_rx4
step "bitwise: new against ax (default cells), six cases"
timeout 90 scripts/gpu-bitwise-ab.sh $D/new $D/ax /tmp/bw
step "bitwise: ax_rx4 twice (Spheric2, DamBreak2D)"
BITWISE_CASES='Spheric2|DamBreak2D' timeout 40 scripts/gpu-bitwise-ab.sh $D/ax_rx4 $D/ax_rx4 /tmp/bw2
step "A/B: SPHERIC-2 4 M: new, ax, ax with 2h/4 along x, new at 2h/4"
AB_OUT=/tmp/ab AB_CASES=Spheric2 AB_ROUNDS=2 AB_PROFILE=0 timeout 100 scripts/bench-gpu-ab.sh $D/new $D/ax $D/ax_rx4 $D/r4
for d in /tmp/ab/*_Spheric2_0.006; do echo "$d: $(grep -o 'Memory: [0-9,]* bytes' $d/Run.out | head -1); $(grep -o 'cells of [^;]*' $d/Run.out | head -1)"; done
step done
