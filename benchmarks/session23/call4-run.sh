#!/usr/bin/env bash
# Twenty-third session, call 4: the final build (1e6bccf, the code of main at the session's
# end) on a card: gpu-check, bit for bit against the twenty-second session's main, and the
# two bars' cases against it.
#   head    main before this session (07cb2e9)
#   final   1e6bccf: release build (NVCC set), stripped
set -uo pipefail
D=${1:-bench-out/s23c}
source benchmarks/call-lib.sh
step "gpu-check final"; check final
step "bitwise: head against final (all six cases)"
timeout 100 scripts/gpu-bitwise-ab.sh $D/head $D/final /tmp/bw >"$O/bitwise_head_final.txt" 2>&1; cat "$O/bitwise_head_final.txt"
step "A/B: head final, two rounds, both bars' cases"
AB_ROUNDS=2 AB_OUT=/tmp/ab timeout 200 scripts/bench-gpu-ab.sh $D/head $D/final >"$O/ab.txt" 2>&1; cat "$O/ab.txt"
step done
