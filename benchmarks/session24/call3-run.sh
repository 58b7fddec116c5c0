#!/usr/bin/env bash
# Twenty-fourth session, call 3: cells of 2h/4 in 3-D (SPHYRNA_GPU_REACH=4), checked and timed:
# gpu-check, two runs bit for bit, SPHERIC-2 at 1 M and 4 M particles against cells of h, and
# the buffered pair loop at 2h/4. Builds in $D as in call 1 (new).
set -uo pipefail
D=${1:-bench-out/s24}
source benchmarks/call-lib.sh
w new r4 SPHYRNA_GPU_REACH=4; w new r4b SPHYRNA_GPU_REACH=4 SPHYRNA_GPU_PAIRS=buffered
step "gpu-check r4"; check r4
step "bitwise: r4 twice, Spheric2 (3-D) and DamBreak2D"
BITWISE_CASES='Spheric2|DamBreak2D' timeout 60 scripts/gpu-bitwise-ab.sh $D/r4 $D/r4 /tmp/bw
step "A/B: SPHERIC-2 dp 0.0102 (1 M) and 0.006 (4 M): cells of h, 2h/4, 2h/4 buffered"
AB_OUT=/tmp/ab AB_CASES="Spheric2:0.0102:0.01 Spheric2" AB_ROUNDS=2 AB_PROFILE=0 timeout 170 scripts/bench-gpu-ab.sh $D/new $D/r4 $D/r4b
step "profile r4, 4 M"
SPHYRNA_PROFILE=1 timeout 40 $D/r4 run cases/Spheric2_Def.xml /tmp/p4 --gpu --dp 0.006 --tmax 0.01 --tout 0.01 -q >/dev/null; grep "GPU phases" /tmp/p4/Run.out
step done
