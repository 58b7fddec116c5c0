#!/usr/bin/env bash
# Twenty-seventh session, call 3: the skin of the kept cell lists. Call 2 had 3-D faster at a
# skin of 0.1 cell edge than at 0.2 and 0.4 (the clip radius 2h + D costs each warp the
# longest of its lanes' rows), and 2-D fastest at 0.2. Build: new of call 2 (bench-out/s27b).
set -uo pipefail
D=${1:-bench-out/s27b}
[[ -f $D.tar.xz ]] && tar -C "$(dirname "$D")" -xJf "$D.tar.xz"
source benchmarks/call-lib.sh
for s in 0 0.02 0.05 0.1 0.3; do w new new_s$s SPHYRNA_GPU_SKIN=$s; done
step "A/B: SPHERIC-2 4 M, t 0.01: new_s0, new_s0.02, new_s0.05, new_s0.1"
AB_OUT=/tmp/ab AB_CASES='Spheric2' AB_ROUNDS=2 timeout 80 scripts/bench-gpu-ab.sh $D/new_s0 $D/new_s0.02 $D/new_s0.05 $D/new_s0.1
step "A/B: developed flow: SPHERIC-2 1.0 M to t 0.4 s: new_s0, new_s0.02, new_s0.05, new_s0.1"
AB_OUT=/tmp/ab3 AB_CASES='Spheric2:0.0102:0.4' AB_ROUNDS=1 timeout 100 scripts/bench-gpu-ab.sh $D/new_s0 $D/new_s0.02 $D/new_s0.05 $D/new_s0.1
step "A/B: developed flow: 2-D dam break 1.0 M to t 0.15 s: new_s0.1, new (0.2), new_s0.3"
AB_OUT=/tmp/ab4 AB_CASES='DamBreak2D:0.0014:0.15' AB_ROUNDS=1 timeout 80 scripts/bench-gpu-ab.sh $D/new_s0.1 $D/new $D/new_s0.3
step "A/B: 2-D dam break 4 M, t 0.005: new_s0.1, new (0.2), new_s0.3"
AB_OUT=/tmp/ab2 AB_CASES='DamBreak2D' AB_ROUNDS=2 AB_PROFILE=0 timeout 60 scripts/bench-gpu-ab.sh $D/new_s0.1 $D/new $D/new_s0.3
step done
