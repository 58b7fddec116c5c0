#!/usr/bin/env bash
# Twentieth session's last device call (call 6): the session's final code against the
# nineteenth session's kernels and the ninth session's build, on the bars' cases.
#   new           the final build (near-boundary flags, 2-D force kernels at 10 blocks an SM)
#   base          prev (call 5) with base.fatbin: the kernels of 002518f
#   b275          the build of 275cc1c (the ninth session's main)
#   new_3d10      new with n3d10.fatbin: the 3-D force kernels at 10 blocks an SM
set -uo pipefail
D=${1:-bench-out/b21}
O=${OUT:-$D/out}; mkdir -p "$O"
exec > >(tee -a "$O/log.txt") 2>&1
export CUDA_CACHE_PATH=/tmp/sphyrna-cuda-cache CUDA_CACHE_MAXSIZE=4294967296  # b275 carries PTX only
t0=$(date +%s); step() { echo "=== $1 at $(($(date +%s) - t0)) s"; }
nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.sm --format=csv,noheader
cat "$D/builds.txt"
printf '#!/usr/bin/env bash\nSPHYRNA_GPU_MODULE="$(dirname "$0")/base.fatbin" exec "$(dirname "$0")/prev" "$@"\n' >"$D/base"
printf '#!/usr/bin/env bash\nSPHYRNA_GPU_NEAR_BOUNDARY=0 exec "$(dirname "$0")/new" "$@"\n' >"$D/new_nonear"
printf '#!/usr/bin/env bash\nSPHYRNA_GPU_MODULE="$(dirname "$0")/n3d10.fatbin" exec "$(dirname "$0")/new" "$@"\n' >"$D/new_3d10"
chmod +x "$D/base" "$D/new_nonear" "$D/new_3d10"
step "gpu-check new"
timeout 120 $D/new gpu-check --cases-dir cases >"$O/check.txt" 2>&1
echo "PASS $(grep -c PASS "$O/check.txt"), FAIL $(grep -c FAIL "$O/check.txt")"; grep -E 'FAIL|rror' "$O/check.txt" | head -5
step "bitwise: the near-boundary skip against every cell flagged"
BITWISE_CASES="DamBreak2D|Spheric2|WaveFlume2D" timeout 40 scripts/gpu-bitwise-ab.sh $D/new_nonear $D/new /tmp/bw >"$O/bitwise.txt" 2>&1; cat "$O/bitwise.txt"
step "A/B round 1: b275 base new_3d10 new"
AB_ROUNDS=1 AB_OUT=/tmp/ab1 timeout 170 scripts/bench-gpu-ab.sh $D/b275 $D/base $D/new_3d10 $D/new >"$O/ab1.txt" 2>&1; cat "$O/ab1.txt"
step "A/B round 2: new new_3d10 base b275"
AB_ROUNDS=1 AB_OUT=/tmp/ab2 timeout 170 scripts/bench-gpu-ab.sh $D/new $D/new_3d10 $D/base $D/b275 >"$O/ab2.txt" 2>&1; cat "$O/ab2.txt"
step done
