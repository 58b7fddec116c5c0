#!/usr/bin/env bash
# Twenty-seventh session, call 2: the fluid's cell lists kept across passes within a skin
# (src/backend/cuda/device/kept.rs), with Wendland's factor as c (2h - r)^3 on both sides.
# Builds (bench-out/s27b, carried as s27b.tar.xz): cur (main at 50cb892), new (the working
# tree) and cur_T (cur with call 1's T.fatbin: new's kernels but for the kept lists).
# SPHYRNA_GPU_SKIN is the skin as a fraction of the smaller cell edge; 0 sorts after every
# update as before.
set -uo pipefail
D=${1:-bench-out/s27b}
[[ -f $D.tar.xz ]] && tar -C "$(dirname "$D")" -xJf "$D.tar.xz"
source benchmarks/call-lib.sh
w cur cur_T SPHYRNA_GPU_MODULE=$D/T.fatbin
for s in 0 0.1 0.2 0.4; do w new new_s$s SPHYRNA_GPU_SKIN=$s; done
step "gpu-check new (skin 0.2, the default), new_s0"; check new; check new_s0
grep -E "wendland_fac|boundary_pressure_force|CPU vs GPU" $O/check_new.txt | cut -c1-190
step "bitwise: cur_T against new_s0 (no list kept), six cases"
timeout 60 scripts/gpu-bitwise-ab.sh $D/cur_T $D/new_s0 /tmp/bw1
step "partdiff: new against new_s0, six cases (kept lists against a sort every update)"
timeout 60 scripts/gpu-bitwise-ab.sh $D/new_s0 $D/new /tmp/bw2
step "A/B: SPHERIC-2 4 M, t 0.01: cur, new_s0, new_s0.1, new (0.2), new_s0.4"
AB_OUT=/tmp/ab AB_CASES='Spheric2' AB_ROUNDS=2 timeout 110 scripts/bench-gpu-ab.sh $D/cur $D/new_s0 $D/new_s0.1 $D/new $D/new_s0.4
step "A/B: 2-D dam break 4 M, t 0.005: cur, new_s0, new (0.2), new_s0.4"
AB_OUT=/tmp/ab2 AB_CASES='DamBreak2D' AB_ROUNDS=2 timeout 90 scripts/bench-gpu-ab.sh $D/cur $D/new_s0 $D/new $D/new_s0.4
step "A/B: developed flow: SPHERIC-2 1.0 M to t 0.4 s: cur, new"
AB_OUT=/tmp/ab3 AB_CASES='Spheric2:0.0102:0.4' AB_ROUNDS=1 timeout 100 scripts/bench-gpu-ab.sh $D/cur $D/new
step "A/B: developed flow: 2-D dam break 1.0 M to t 0.15 s: cur, new"
AB_OUT=/tmp/ab4 AB_CASES='DamBreak2D:0.0014:0.15' AB_ROUNDS=1 timeout 120 scripts/bench-gpu-ab.sh $D/cur $D/new
step "run time against error: new bench (dam break, still tank)"
timeout 90 $D/new bench --dp 0.01,0.005 --cases DamBreak2D,StillTank2D --work /tmp/acc --csv $O/accuracy.csv 2>&1 | tail -6
step done
