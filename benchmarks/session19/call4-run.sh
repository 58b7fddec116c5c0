#!/usr/bin/env bash
# Nineteenth session's third device call: why 3-D at 4 M runs slow; the cell order's cost.
set -uo pipefail
D=bench-out/b3
O=${OUT:-$D/out}; mkdir -p "$O"
exec > >(tee -a "$O/log.txt") 2>&1
t0=$(date +%s); step() { echo "=== $1 at $(($(date +%s) - t0)) s"; }
nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.sm --format=csv,noheader
r3() { # label env... : Spheric2 at 4.19 M, 0.002 s
  local l=$1; shift
  step "3-D $l"
  env "$@" SPHYRNA_PROFILE=1 timeout 80 $D/fix2 run cases/Spheric2_Def.xml /tmp/r3_$l --gpu --dp 0.006 --tmax 0.002 --tout 0.002 >"$O/r3_$l.txt" 2>&1
  echo "rc $?"; grep -v '^\s*$' "$O/r3_$l.txt" | tail -6; grep 'GPU phases' /tmp/r3_$l/Run.out
}
r3 win SPHYRNA_GPU_WINDOW=1
r3 whole SPHYRNA_GPU_WINDOW=0
step "3-D dp 0.012"
SPHYRNA_PROFILE=1 timeout 60 $D/fix2 run cases/Spheric2_Def.xml /tmp/r3s --gpu --dp 0.012 --tmax 0.01 --tout 0.01 >"$O/r3_small.txt" 2>&1; echo "rc $?"; tail -4 "$O/r3_small.txt"; grep 'GPU phases' /tmp/r3s/Run.out
step "2-D with and without the order in cells"
printf '#!/usr/bin/env bash\nSPHYRNA_GPU_CELL_ORDER=0 exec "$(dirname "$0")/fix2" "$@"\n' >$D/noorder; chmod +x $D/noorder
AB_ROUNDS=2 AB_CASES=DamBreak2D AB_OUT=/tmp/ab timeout 120 scripts/bench-gpu-ab.sh $D/noorder $D/fix2 >"$O/ab2d.txt" 2>&1; cat "$O/ab2d.txt"
step done
