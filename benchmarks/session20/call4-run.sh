#!/usr/bin/env bash
# Twentieth session's second device call: warp-aggregated sort counts and three kernel
# variants (occupancy, candidate prefetch), A/B on the 4 M cases, bit for bit against base.
# DIR holds one binary (new: HEAD, whose kernels count the sort's keys with warp-aggregated
# atomics) and fat binaries that replace its kernels through SPHYRNA_GPU_MODULE:
#   base.fatbin   cuda/sph.cu of 002518f (the kernels of the first call, one atomic a key)
#   mb10.fatbin   HEAD with -DFORCES_MIN_BLOCKS=10 (48 registers, 40 warps an SM)
#   mb12.fatbin   HEAD with -DFORCES_MIN_BLOCKS=12 (40 registers, 48 warps; spills in 3-D)
#   pf.fatbin     HEAD with -DPAIR_PREFETCH (the next candidate loaded ahead)
#   pf10.fatbin   both -DPAIR_PREFETCH and -DFORCES_MIN_BLOCKS=10
set -uo pipefail
D=${1:-bench-out/b20}
O=${OUT:-$D/out}; mkdir -p "$O"
exec > >(tee -a "$O/log.txt") 2>&1
t0=$(date +%s); step() { echo "=== $1 at $(($(date +%s) - t0)) s"; }
nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.sm --format=csv,noheader
cat "$D/builds.txt"
for v in base mb10 mb12 pf pf10; do
  printf '#!/usr/bin/env bash\nSPHYRNA_GPU_MODULE="$(dirname "$0")/%s.fatbin" exec "$(dirname "$0")/new" "$@"\n' "$v" >"$D/new_$v"
  chmod +x "$D/new_$v"
done
check() { # bin file
  timeout 120 "$1" gpu-check --cases-dir cases >"$2" 2>&1
  echo "$1: PASS $(grep -c PASS "$2"), FAIL $(grep -c FAIL "$2")"; grep -E 'FAIL|rror' "$2" | head -5
}
step "gpu-check new, new_pf"
check $D/new "$O/check.txt"
check $D/new_pf "$O/check_pf.txt"
step "A/B round 1: base new mb10 mb12 pf pf10"
AB_ROUNDS=1 AB_OUT=/tmp/ab1 timeout 240 scripts/bench-gpu-ab.sh $D/new_base $D/new $D/new_mb10 $D/new_mb12 $D/new_pf $D/new_pf10 >"$O/ab1.txt" 2>&1; cat "$O/ab1.txt"
step "bitwise: base against new, new against pf, mb10, mb12"
for v in base pf mb10 mb12; do
  BITWISE_CASES="DamBreak2D|Spheric2|WaveFlume2D|DamBreakAir2D" timeout 40 scripts/gpu-bitwise-ab.sh $D/new $D/new_$v /tmp/bw_$v >"$O/bitwise_$v.txt" 2>&1
  echo "new against $v:"; cat "$O/bitwise_$v.txt"
done
step "A/B round 2, reverse order"
AB_ROUNDS=1 AB_OUT=/tmp/ab2 timeout 240 scripts/bench-gpu-ab.sh $D/new_pf10 $D/new_pf $D/new_mb12 $D/new_mb10 $D/new $D/new_base >"$O/ab2.txt" 2>&1; cat "$O/ab2.txt"
step done
