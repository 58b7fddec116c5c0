#!/usr/bin/env bash
# Thirtieth session, call 2 (H100): the committed kernels of this session (new: the SPHERIC-2
# fluid kernel walks the neighbours' velocity and pressure-term pointers with the candidate's,
# at 8 blocks an SM; its SASS is that of call 1's head_g1_8) against head (b898e9f) and main
# (f3af2a4). Builds in bench-out/s30a, carried as s30a.tar.xz. The bar first, the developed
# flow (the longest step) last.
set -uo pipefail
D=${1:-bench-out/s30a}
[[ -f $D.tar.xz ]] && tar -C "$(dirname "$D")" -xJf "$D.tar.xz"
source benchmarks/call-lib.sh
step "A/B: SPHERIC-2 4 M: head, new (three rounds)"
AB_OUT=/tmp/ab AB_CASES='Spheric2' AB_ROUNDS=3 AB_PROFILE=0 timeout 80 scripts/bench-gpu-ab.sh $D/head $D/new
step "gpu-check new"; check new
grep -E "wendland_fac|Spheric2 CPU vs GPU|DamBreak2D CPU vs GPU|twice" $O/check_new.txt | cut -c1-170
step "bench-gpu.sh new (the issue's table)"
OUT=/tmp/bg timeout 150 scripts/bench-gpu.sh $D/new; cp /tmp/bg/gpu.csv $O/gpu.csv
step "bitwise: head against new (six cases)"
timeout 60 scripts/gpu-bitwise-ab.sh $D/head $D/new /tmp/bw1
step "A/B: 2-D dam break 4 M: head, new"
AB_OUT=/tmp/ab2 AB_CASES='DamBreak2D' AB_ROUNDS=2 AB_PROFILE=0 timeout 60 scripts/bench-gpu-ab.sh $D/head $D/new
step "A/B: SPHERIC-2 4 M: main, new"
AB_OUT=/tmp/ab4 AB_CASES='Spheric2' AB_ROUNDS=2 AB_PROFILE=0 timeout 60 scripts/bench-gpu-ab.sh $D/main $D/new
step "A/B: developed flow: SPHERIC-2 4.19 M to t 0.15 s: head, new"
AB_OUT=/tmp/ab3 AB_CASES='Spheric2:0.006:0.15' AB_ROUNDS=1 AB_PROFILE=0 timeout 120 scripts/bench-gpu-ab.sh $D/head $D/new
step done
