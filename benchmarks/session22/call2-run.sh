#!/usr/bin/env bash
# Twenty-second session, call 2: call 1 cut to what fits the device time left (call 1 never
# got a machine): gpu-check and bit-for-bit of the shipped change (fin_nb = 7aa2cf1's kernels:
# reduce_partials with 8 loads in flight a thread, the DDT's near-boundary test out of the
# fluid pair body) against fin (6102cf0), and the two bars' cases, A/B. Same inputs as call 1.
set -uo pipefail
D=${1:-bench-out/s22}
source benchmarks/call-lib.sh
w fin fin_r2 SPHYRNA_GPU_REACH=2
w fin fin_nb 'SPHYRNA_GPU_MODULE="$(dirname "$0")/nb.fatbin"'
step "gpu-check fin_nb"
check fin_nb
step "bitwise fin against fin_nb"
BITWISE_CASES="DamBreak2D|Spheric2" timeout 40 scripts/gpu-bitwise-ab.sh $D/fin $D/fin_nb /tmp/bwnb >"$O/bitwise_nb.txt" 2>&1; cat "$O/bitwise_nb.txt"
step "2-D A/B"
AB_CASES=DamBreak2D AB_ROUNDS=1 AB_OUT=/tmp/ab1 timeout 70 scripts/bench-gpu-ab.sh $D/fin $D/fin_nb $D/fin_r2 $D/fin $D/fin_nb >"$O/ab2d.txt" 2>&1; cat "$O/ab2d.txt"
step "3-D A/B"
AB_CASES=Spheric2 AB_ROUNDS=1 AB_OUT=/tmp/ab3 timeout 50 scripts/bench-gpu-ab.sh $D/fin $D/fin_nb >"$O/ab3d.txt" 2>&1; cat "$O/ab3d.txt"
step done
