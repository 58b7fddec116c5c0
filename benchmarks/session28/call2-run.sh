#!/usr/bin/env bash
# Twenty-eighth session, call 2. Builds (bench-out/s28b, carried as s28b.tar.xz): main (f3af2a4),
# new (call 1's: the padded position buffers and the predictor's mend), new2 (041ec77: new, and
# on the 3-D grid finer along x the candidates walked by a pointer, unrolled by 4, at 9 blocks
# an SM), and kernel variants of new2's source loaded by new2:
#   p2_9: unrolled by 2 (-DPAIR_UNROLL_3D=2); p4_8: 8 blocks an SM (-DFORCES_MIN_BLOCKS_3D_AX=8).
# (p3_9 and p4_10 are in the folder too, but were left out to fit the session's device time.)
set -uo pipefail
D=${1:-bench-out/s28b}
[[ -f $D.tar.xz ]] && tar -C "$(dirname "$D")" -xJf "$D.tar.xz"
source benchmarks/call-lib.sh
for v in p2_9 p4_8; do w new2 new2_$v SPHYRNA_GPU_MODULE=$D/$v.fatbin; done
step "gpu-check new2"; check new2
grep -E "wendland_fac|Spheric2 CPU vs GPU|DamBreak2D CPU vs GPU|twice" $O/check_new2.txt | cut -c1-170
step "bitwise: main against new2 (six cases)"
timeout 60 scripts/gpu-bitwise-ab.sh $D/main $D/new2 /tmp/bw1
step "A/B: SPHERIC-2 4 M: main, new, new2, new2_p2_9, new2_p4_8"
AB_OUT=/tmp/ab AB_CASES='Spheric2' AB_ROUNDS=2 AB_PROFILE=0 timeout 100 scripts/bench-gpu-ab.sh $D/main $D/new $D/new2 $D/new2_p2_9 $D/new2_p4_8
step "bench-gpu.sh new2 (the issue's table)"
OUT=/tmp/bg timeout 150 scripts/bench-gpu.sh $D/new2; cp /tmp/bg/gpu.csv $O/gpu.csv
step "A/B: 2-D dam break 4 M: main, new2"
AB_OUT=/tmp/ab2 AB_CASES='DamBreak2D' AB_ROUNDS=2 AB_PROFILE=0 timeout 60 scripts/bench-gpu-ab.sh $D/main $D/new2
step "A/B: developed flow: SPHERIC-2 4.19 M to t 0.15 s: main, new2"
AB_OUT=/tmp/ab3 AB_CASES='Spheric2:0.006:0.15' AB_ROUNDS=1 AB_PROFILE=0 timeout 120 scripts/bench-gpu-ab.sh $D/main $D/new2
step done
