#!/usr/bin/env bash
# Twenty-seventh session, call 1. Builds (bench-out/s27a, carried as s27a.tar.xz and unpacked
# here: a stripped binary packs from 19.5 to 3.2 MB): cur (main at 50cb892: the twenty-sixth
# session's call 7, never run: Wendland's factor with q = r (1/h) rounded first), and kernel
# variants of its source (scripts/gpu-variant.sh):
#   T: Wendland's factor as c (2h - r)^3 (-DSPHYRNA_WENDLAND_T; 2h - r is exact for r >= h);
#   TP: T, and the pressure terms as p_j alone (4 bytes), 1/rho_j from the reciprocal of rho_j
#       in the pair body (the same function, so the same bits) (-DPTERMS_P);
#   TN: T, no pressure-term load at all: p_j from rho_j in the pair body (gamma 7);
#   T8, TP8, TN8: the same at 8 blocks an SM (64 registers) instead of 10.
set -uo pipefail
D=${1:-bench-out/s27a}
[[ -f $D.tar.xz ]] && tar -C "$(dirname "$D")" -xJf "$D.tar.xz"
source benchmarks/call-lib.sh
for v in T TP TN T8 TP8 TN8; do w cur cur_$v SPHYRNA_GPU_MODULE=$D/$v.fatbin; done
step "gpu-check cur, cur_T"; check cur; check cur_T
grep -E "wendland_fac|boundary_pressure_force|Spheric2 CPU vs GPU|DamBreak2D CPU vs GPU" $O/check_cur.txt $O/check_cur_T.txt | cut -c1-170
step "bitwise: cur_T against cur_TP and cur_TN, six cases"
timeout 60 scripts/gpu-bitwise-ab.sh $D/cur_T $D/cur_TP /tmp/bw1
timeout 60 scripts/gpu-bitwise-ab.sh $D/cur_T $D/cur_TN /tmp/bw2
step "A/B: SPHERIC-2 4 M: cur, T, TP, TN, T8, TP8, TN8"
AB_OUT=/tmp/ab AB_CASES='Spheric2' AB_ROUNDS=2 AB_PROFILE=0 timeout 130 scripts/bench-gpu-ab.sh $D/cur $D/cur_T $D/cur_TP $D/cur_TN $D/cur_T8 $D/cur_TP8 $D/cur_TN8
step "A/B: 2-D dam break 4 M: cur, T, TP, TN"
AB_OUT=/tmp/ab2 AB_CASES='DamBreak2D' AB_ROUNDS=2 AB_PROFILE=0 timeout 80 scripts/bench-gpu-ab.sh $D/cur $D/cur_T $D/cur_TP $D/cur_TN
step "ncu: cur_T's and cur_TN's 3-D fluid kernel (launch 11)"
timeout 40 scripts/ncu-forces.sh $D/cur_T Spheric2 0.006 0.0015 $O/ncu_T fluid_forces 10
timeout 40 scripts/ncu-forces.sh $D/cur_TN Spheric2 0.006 0.0015 $O/ncu_TN fluid_forces 10
step done
