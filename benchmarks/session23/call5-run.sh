#!/usr/bin/env bash
# Twenty-third session, call 5: the review mend (the box count derived in the sort, one parser
# for the numeric environment settings) against the final build of call 4, bit for bit.
#   final   1e6bccf, as in call 4
#   mend    the working tree after the review: release build (NVCC set), stripped
set -uo pipefail
D=${1:-bench-out/s23d}
source benchmarks/call-lib.sh
step "gpu-check mend"; check mend
step "bitwise: final against mend (all six cases)"
timeout 100 scripts/gpu-bitwise-ab.sh $D/final $D/mend /tmp/bw >"$O/bitwise_final_mend.txt" 2>&1; cat "$O/bitwise_final_mend.txt"
step "bitwise: mend with and without keys in the update"
printf '#!/usr/bin/env bash\nSPHYRNA_GPU_KEYS_IN_UPDATE=0 exec "$(dirname "$0")/mend" "$@"\n' >"$D/mend_nok"; chmod +x "$D/mend_nok"
timeout 100 scripts/gpu-bitwise-ab.sh $D/mend_nok $D/mend /tmp/bw2 >"$O/bitwise_nok_mend.txt" 2>&1; cat "$O/bitwise_nok_mend.txt"
step done
