#!/usr/bin/env bash
# Twenty-sixth session, call 6: two fluid particles a thread in the 3-D fluid kernel
# (-DSPHYRNA_TWO_TARGETS, an experiment in the working tree): one walk over the union of their
# candidate rows, one load for both tests. The emulator gave SPHERIC-2's Part file bit for bit.
# Builds in $D (bench-out/s26f): final (call 4's), with two10/two8/two6.fatbin (the variant at
# 10, 8 and 6 blocks an SM: 48, 64 and 80 registers). The host launches one thread a particle
# as before; the threads past half the fluid return at once.
set -uo pipefail
D=${1:-bench-out/s26f}
source benchmarks/call-lib.sh
for v in two10 two8 two6; do w final final_$v SPHYRNA_GPU_MODULE=$D/$v.fatbin; done
step "gpu-check final_two8"; check final_two8
step "bitwise: final against final_two8, six cases"
timeout 90 scripts/gpu-bitwise-ab.sh $D/final $D/final_two8 /tmp/bw
step "A/B: SPHERIC-2 4 M and 1 M: final, two10, two8, two6"
AB_OUT=/tmp/ab AB_CASES='Spheric2 Spheric2:0.0102:0.02' AB_ROUNDS=2 AB_PROFILE=0 timeout 200 scripts/bench-gpu-ab.sh $D/final $D/final_two10 $D/final_two8 $D/final_two6
step done
