#!/usr/bin/env bash
# Twentieth session's call 8: the review mend (mark_near_boundary and for_rows share one row
# walk, for_row_ranges) checked on a card: gpu-check, bit for bit against c4d7c9c's build.
set -uo pipefail
D=${1:-bench-out/b23}
O=${OUT:-$D/out}; mkdir -p "$O"
nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.sm --format=csv,noheader | tee "$O/log.txt"
timeout 120 $D/mend gpu-check --cases-dir cases >"$O/check.txt" 2>&1
echo "gpu-check mend: PASS $(grep -c PASS "$O/check.txt"), FAIL $(grep -c FAIL "$O/check.txt")" | tee -a "$O/log.txt"
grep -E 'FAIL|rror' "$O/check.txt" | head -5
BITWISE_CASES="DamBreak2D|Spheric2|WaveFlume2D|DamBreakAir2D" timeout 50 scripts/gpu-bitwise-ab.sh $D/final $D/mend /tmp/bw >"$O/bitwise.txt" 2>&1
cat "$O/bitwise.txt" | tee -a "$O/log.txt"
