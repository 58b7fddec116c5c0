#!/usr/bin/env bash
# Nineteenth session's second device call: startup (JIT) cost, the sort fixes, A/B.
set -uo pipefail
D=bench-out/b2
O=${OUT:-$D/out}; mkdir -p "$O"
exec > >(tee -a "$O/log.txt") 2>&1
export CUDA_CACHE_PATH=/tmp/cudacache CUDA_CACHE_MAXSIZE=4294967296
t0=$(date +%s); step() { echo "=== $1 at $(($(date +%s) - t0)) s"; }
nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.sm --format=csv,noheader
step "startup: a short run (DamBreak2D dp 0.01, 0.01 s), old twice (JIT, then its cache), fix"
for b in old old fix; do
  s=$(date +%s.%N); $D/$b run cases/DamBreak2D_Def.xml /tmp/s_$b --gpu --dp 0.01 --tmax 0.01 --tout 0.01 -q >/dev/null
  echo "$b: $(python3 -c "print(f'{$(date +%s.%N)-$s:.1f}')") s wall, $(grep -o 'Total runtime.*' /tmp/s_$b/Run.out)"
done | tee "$O/startup.txt"
step "gpu-check fix"
timeout 120 $D/fix gpu-check --cases-dir cases >"$O/check.txt" 2>&1; echo "PASS $(grep -c PASS "$O/check.txt") FAIL $(grep -c FAIL "$O/check.txt")"; grep FAIL "$O/check.txt"
step "A/B 2-D base old old_whole fix fix_whole"
AB_ROUNDS=1 AB_CASES=DamBreak2D AB_OUT=/tmp/ab2 timeout 200 scripts/bench-gpu-ab.sh $D/base $D/old $D/old_whole $D/fix_whole $D/fix >"$O/ab2d.txt" 2>&1; cat "$O/ab2d.txt"
step "A/B 3-D base old fix"
AB_ROUNDS=1 AB_CASES=Spheric2 AB_OUT=/tmp/ab3 timeout 150 scripts/bench-gpu-ab.sh $D/base $D/old $D/fix >"$O/ab3d.txt" 2>&1; cat "$O/ab3d.txt"
step "sync profiles of fix and old"
for b in fix old; do for c in "DamBreak2D 0.0007 0.005" "Spheric2 0.006 0.01"; do set -- $c
  SPHYRNA_PROFILE=sync timeout 60 $D/$b run cases/$1_Def.xml /tmp/p_${b}_$1 --gpu --dp $2 --tmax $3 --tout $3 -q >/dev/null
  echo "$b $1 sync: $(grep 'GPU phases' /tmp/p_${b}_$1/Run.out)"; done; done | tee "$O/profiles.txt"
step "bitwise old fix"
BITWISE_CASES="DamBreak2D|Spheric2|WaveFlume2D|DamBreakAir2D" timeout 100 scripts/gpu-bitwise-ab.sh $D/old $D/fix /tmp/bw >"$O/bitwise.txt" 2>&1; cat "$O/bitwise.txt"
step "A/B 2-D round 2 old fix"
AB_ROUNDS=1 AB_CASES=DamBreak2D AB_OUT=/tmp/ab2b timeout 100 scripts/bench-gpu-ab.sh $D/old $D/fix >"$O/ab2d_2.txt" 2>&1; cat "$O/ab2d_2.txt"
step done
