#!/usr/bin/env bash
# Twenty-third session, call 2: the fluid extent as block boxes (no atomics) and the Verlet
# update keying the fluid, against main, on a card:
#   head      main (07cb2e9), as in call 1
#   new       the working tree: cell_keys writes one box a block, reduce_boxes takes the
#             extent (and the first excluded particle); the Verlet update writes the fluid's
#             sort keys and counts where no boundary sort comes first
#   new_nok   new with SPHYRNA_GPU_KEYS_IN_UPDATE=0: the boxes alone
# Inputs: head and new, release builds (NVCC set, a CARGO_TARGET_DIR each), stripped.
set -uo pipefail
D=${1:-bench-out/s23}
source benchmarks/call-lib.sh
w new new_nok SPHYRNA_GPU_KEYS_IN_UPDATE=0
step "gpu-check new"; check new
step "gpu-check new_nok"; check new_nok
step "bitwise: head against new, new_nok against new (all six cases)"
timeout 120 scripts/gpu-bitwise-ab.sh $D/head $D/new /tmp/bw1 >"$O/bitwise_head_new.txt" 2>&1; cat "$O/bitwise_head_new.txt"
timeout 120 scripts/gpu-bitwise-ab.sh $D/new_nok $D/new /tmp/bw2 >"$O/bitwise_nok_new.txt" 2>&1; cat "$O/bitwise_nok_new.txt"
step "2-D A/B: head new_nok new, two rounds"
AB_CASES=DamBreak2D AB_ROUNDS=2 AB_OUT=/tmp/ab1 timeout 120 scripts/bench-gpu-ab.sh $D/head $D/new_nok $D/new >"$O/ab2d.txt" 2>&1; cat "$O/ab2d.txt"
step "3-D A/B: head new, two rounds"
AB_CASES=Spheric2 AB_ROUNDS=2 AB_OUT=/tmp/ab3 timeout 90 scripts/bench-gpu-ab.sh $D/head $D/new >"$O/ab3d.txt" 2>&1; cat "$O/ab3d.txt"
step "2-D A/B reversed: new new_nok head"
AB_CASES=DamBreak2D AB_ROUNDS=1 AB_PROFILE=0 AB_OUT=/tmp/ab2 timeout 60 scripts/bench-gpu-ab.sh $D/new $D/new_nok $D/head >"$O/ab2d_rev.txt" 2>&1; cat "$O/ab2d_rev.txt"
step "bench-gpu.sh new (all sizes)"
OUT=$O timeout 200 scripts/bench-gpu.sh $D/new >"$O/bench_gpu.txt" 2>&1; cat "$O/bench_gpu.txt"
rm -rf "$O/gpu-runs"
step done
