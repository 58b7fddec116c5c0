#!/usr/bin/env bash
# Twentieth session's last call (call 7): the final build (c4d7c9c: SPHERIC-2's 3-D kernels
# at 10 blocks an SM) checked on a card: gpu-check, bit for bit against call 6's new, one
# A/B round against 275cc1c.
set -uo pipefail
D=${1:-bench-out/b22}
O=${OUT:-$D/out}; mkdir -p "$O"
exec > >(tee -a "$O/log.txt") 2>&1
export CUDA_CACHE_PATH=/tmp/sphyrna-cuda-cache CUDA_CACHE_MAXSIZE=4294967296  # b275 carries PTX only
t0=$(date +%s); step() { echo "=== $1 at $(($(date +%s) - t0)) s"; }
nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.sm --format=csv,noheader
cat "$D/builds.txt"
step "gpu-check final"
timeout 120 $D/final gpu-check --cases-dir cases >"$O/check.txt" 2>&1
echo "PASS $(grep -c PASS "$O/check.txt"), FAIL $(grep -c FAIL "$O/check.txt")"; grep -E 'FAIL|rror' "$O/check.txt" | head -5
step "bitwise: final against call 6's new"
BITWISE_CASES="DamBreak2D|Spheric2|WaveFlume2D" timeout 40 scripts/gpu-bitwise-ab.sh $D/new $D/final /tmp/bw >"$O/bitwise.txt" 2>&1; cat "$O/bitwise.txt"
step "A/B: b275 final"
AB_ROUNDS=1 AB_OUT=/tmp/ab1 timeout 120 scripts/bench-gpu-ab.sh $D/b275 $D/final >"$O/ab1.txt" 2>&1; cat "$O/ab1.txt"
step done
