#!/usr/bin/env bash
# Twenty-eighth session, call 1. Builds (bench-out/s28a, carried as s28a.tar.xz): main (f3af2a4)
# and new (the working tree: the position buffers padded by one float4, so the pair loops'
# candidate load one ahead is not clamped to the row; the Symplectic predictor, which cannot
# exclude, no longer zeroes and copies back the exclusion count when the lists are kept), and
# kernel variants (scripts/gpu-variant.sh) loaded by new:
#   old: main's cuda/sph.cu (the clamped load), so new_old is new's host with main's kernels;
#   ptr: the candidate walked by a pointer (-DPAIR_PTR);
#   u4: the candidate loop unrolled by 4 instead of 2 (-DPAIR_UNROLL=4);
#   ptru4: both; ptru4_9: both at 9 blocks an SM in the 3-D kernel (56 registers).
set -uo pipefail
D=${1:-bench-out/s28a}
[[ -f $D.tar.xz ]] && tar -C "$(dirname "$D")" -xJf "$D.tar.xz"
source benchmarks/call-lib.sh
for v in old ptr u4 ptru4 ptru4_9; do w new new_$v SPHYRNA_GPU_MODULE=$D/$v.fatbin; done
w main main_s0 SPHYRNA_GPU_SKIN=0
step "gpu-check new, new_ptru4"; check new; check new_ptru4
grep -E "wendland_fac|Spheric2 CPU vs GPU|DamBreak2D CPU vs GPU|twice" $O/check_new.txt | cut -c1-170
step "bitwise: main against new, new against new_ptr, new_ptru4 (six cases)"
timeout 60 scripts/gpu-bitwise-ab.sh $D/main $D/new /tmp/bw1
timeout 60 scripts/gpu-bitwise-ab.sh $D/new $D/new_ptr /tmp/bw2
timeout 60 scripts/gpu-bitwise-ab.sh $D/new $D/new_ptru4 /tmp/bw3
step "A/B: SPHERIC-2 4 M: main, new_old, new, new_ptr, new_u4, new_ptru4, new_ptru4_9"
AB_OUT=/tmp/ab AB_CASES='Spheric2' AB_ROUNDS=2 AB_PROFILE=0 timeout 130 scripts/bench-gpu-ab.sh $D/main $D/new_old $D/new $D/new_ptr $D/new_u4 $D/new_ptru4 $D/new_ptru4_9
step "A/B: 2-D dam break 4 M: main, new, new_ptr, new_u4, new_ptru4"
AB_OUT=/tmp/ab2 AB_CASES='DamBreak2D' AB_ROUNDS=2 AB_PROFILE=0 timeout 90 scripts/bench-gpu-ab.sh $D/main $D/new $D/new_ptr $D/new_u4 $D/new_ptru4
step "A/B: developed flow: SPHERIC-2 4.19 M to t 0.15 s: main_s0 (no list kept), main, new, new_ptru4"
AB_OUT=/tmp/ab3 AB_CASES='Spheric2:0.006:0.15' AB_ROUNDS=1 AB_PROFILE=0 timeout 200 scripts/bench-gpu-ab.sh $D/main_s0 $D/main $D/new $D/new_ptru4
grep -H -o "the cell lists kept after.*\|.*excluded.*" /tmp/ab3/*/Run.out 2>/dev/null | cut -c1-220
step "ncu: new's and new_ptru4's 3-D fluid kernel (launch 11)"
timeout 40 scripts/ncu-forces.sh $D/new Spheric2 0.006 0.0015 $O/ncu_new fluid_forces 10
timeout 40 scripts/ncu-forces.sh $D/new_ptru4 Spheric2 0.006 0.0015 $O/ncu_ptru4 fluid_forces 10
step done
