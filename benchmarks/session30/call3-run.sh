#!/usr/bin/env bash
# Thirtieth session, call 3: call 2 cut to what the last of the session's device time holds
# (call 2 got no machine): the committed build (new) against head on the bar's case, its
# gpu-check and the bitwise check, then the issue's table. Builds as call 2 (bench-out/s30a).
set -uo pipefail
D=${1:-bench-out/s30a}
[[ -f $D.tar.xz ]] && tar -C "$(dirname "$D")" -xJf "$D.tar.xz"
source benchmarks/call-lib.sh
step "A/B: SPHERIC-2 4 M: head, new (two rounds)"
AB_OUT=/tmp/ab AB_CASES='Spheric2' AB_ROUNDS=2 AB_PROFILE=0 timeout 60 scripts/bench-gpu-ab.sh $D/head $D/new
step "gpu-check new"; check new
grep -E "Spheric2 CPU vs GPU|DamBreak2D CPU vs GPU|twice" $O/check_new.txt | cut -c1-170
step "bitwise: head against new (six cases)"
timeout 40 scripts/gpu-bitwise-ab.sh $D/head $D/new /tmp/bw1
step "bench-gpu.sh new (the issue's table)"
OUT=/tmp/bg timeout 90 scripts/bench-gpu.sh $D/new; cp /tmp/bg/gpu.csv $O/gpu.csv
step done
