#!/usr/bin/env bash
# Twentieth session's third device call that ran (call 5): the near-boundary flags and the
# occupancy of the force kernels. DIR holds two binaries and fat binaries for
# SPHYRNA_GPU_MODULE:
#   prev          2-D lock-step force kernels at 10 blocks an SM (48 registers), the sort's
#                 begin array zeroed over its keys only
#   new           prev + mark_near_boundary: fluid particles of cells without boundary
#                 candidates skip the boundary walk
#   base.fatbin   (with prev) cuda/sph.cu of 002518f: every force kernel at 8 blocks an SM
#   v3d9, v3d10   (with prev) the 3-D force kernels at 9 (56 registers) and 10 (48) blocks
#   n3d9          (with new) the 3-D force kernels at 9 blocks
set -uo pipefail
D=${1:-bench-out/b20}
O=${OUT:-$D/out}; mkdir -p "$O"
exec > >(tee -a "$O/log.txt") 2>&1
t0=$(date +%s); step() { echo "=== $1 at $(($(date +%s) - t0)) s"; }
nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.sm --format=csv,noheader
cat "$D/builds.txt"
wrap() { # name binary fatbin
  printf '#!/usr/bin/env bash\nSPHYRNA_GPU_MODULE="$(dirname "$0")/%s.fatbin" exec "$(dirname "$0")/%s" "$@"\n' "$3" "$2" >"$D/$1"
  chmod +x "$D/$1"
}
wrap base prev base; wrap prev_3d9 prev v3d9; wrap prev_3d10 prev v3d10; wrap new_3d9 new n3d9
check() { # bin file
  timeout 120 "$1" gpu-check --cases-dir cases >"$2" 2>&1
  echo "$1: PASS $(grep -c PASS "$2"), FAIL $(grep -c FAIL "$2")"; grep -E 'FAIL|rror' "$2" | head -5
}
step "gpu-check new"
check $D/new "$O/check.txt"
step "bitwise: new against prev, prev against base"
for ab in "prev new" "base prev"; do set -- $ab
  BITWISE_CASES="DamBreak2D|Spheric2|WaveFlume2D|DamBreakAir2D" timeout 40 scripts/gpu-bitwise-ab.sh $D/$1 $D/$2 /tmp/bw_$1 >"$O/bitwise_$1_$2.txt" 2>&1
  echo "$1 against $2:"; cat "$O/bitwise_$1_$2.txt"
done
step "A/B round 1: base prev prev_3d9 prev_3d10 new new_3d9"
AB_ROUNDS=1 AB_OUT=/tmp/ab1 timeout 240 scripts/bench-gpu-ab.sh $D/base $D/prev $D/prev_3d9 $D/prev_3d10 $D/new $D/new_3d9 >"$O/ab1.txt" 2>&1; cat "$O/ab1.txt"
step "A/B round 2, reverse order"
AB_ROUNDS=1 AB_OUT=/tmp/ab2 timeout 240 scripts/bench-gpu-ab.sh $D/new_3d9 $D/new $D/prev_3d10 $D/prev_3d9 $D/prev $D/base >"$O/ab2.txt" 2>&1; cat "$O/ab2.txt"
step done
