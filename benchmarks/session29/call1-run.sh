#!/usr/bin/env bash
# Twenty-ninth session, call 1 (meant for an H100): the bar first, the rest by importance (the
# log comes back if the call runs out of time). Builds (bench-out/s29a, carried
# as s29a.tar.xz): main (f3af2a4, the twenty-seventh session's), head (b898e9f: the padded
# buffers, the predictor's mend, the unclamped load, and on the 3-D grid finer along x the
# pointer walk unrolled by 4 at 9 blocks an SM), and kernel variants of 041ec77's source loaded
# by head: p2_9 (-DPAIR_UNROLL_3D=2), p4_8 (-DFORCES_MIN_BLOCKS_3D_AX=8); and g1_9, g1_8: the
# SPHERIC-2 fluid kernel's walk advancing the velocity and pressure-term pointers with the
# candidate's (benchmarks/session29/g1.patch on b898e9f), at 9 and 8 blocks an SM.
set -uo pipefail
D=${1:-bench-out/s29a}
[[ -f $D.tar.xz ]] && tar -C "$(dirname "$D")" -xJf "$D.tar.xz"
source benchmarks/call-lib.sh
for v in p2_9 p4_8 g1_9 g1_8; do w head head_$v SPHYRNA_GPU_MODULE=$D/$v.fatbin; done
step "A/B: SPHERIC-2 4 M: main, head"
AB_OUT=/tmp/ab AB_CASES='Spheric2' AB_ROUNDS=2 AB_PROFILE=0 timeout 60 scripts/bench-gpu-ab.sh $D/main $D/head
step "gpu-check head"; check head
grep -E "wendland_fac|Spheric2 CPU vs GPU|DamBreak2D CPU vs GPU|twice" $O/check_head.txt | cut -c1-170
step "bench-gpu.sh head (the issue's table)"
OUT=/tmp/bg timeout 150 scripts/bench-gpu.sh $D/head; cp /tmp/bg/gpu.csv $O/gpu.csv
step "A/B: SPHERIC-2 4 M: head, head_g1_8, head_g1_9, head_p4_8, head_p2_9"
AB_OUT=/tmp/ab4 AB_CASES='Spheric2' AB_ROUNDS=2 AB_PROFILE=0 timeout 150 scripts/bench-gpu-ab.sh $D/head $D/head_g1_8 $D/head_g1_9 $D/head_p4_8 $D/head_p2_9
step "bitwise: main against head (six cases)"
timeout 60 scripts/gpu-bitwise-ab.sh $D/main $D/head /tmp/bw1
step "bitwise: head against head_g1_8 (six cases)"
timeout 60 scripts/gpu-bitwise-ab.sh $D/head $D/head_g1_8 /tmp/bw2
step "A/B: developed flow: SPHERIC-2 4.19 M to t 0.15 s: main, head"
AB_OUT=/tmp/ab3 AB_CASES='Spheric2:0.006:0.15' AB_ROUNDS=1 AB_PROFILE=0 timeout 120 scripts/bench-gpu-ab.sh $D/main $D/head
step "A/B: 2-D dam break 4 M: main, head"
AB_OUT=/tmp/ab2 AB_CASES='DamBreak2D' AB_ROUNDS=2 AB_PROFILE=0 timeout 60 scripts/bench-gpu-ab.sh $D/main $D/head
step done
