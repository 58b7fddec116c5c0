#!/usr/bin/env bash
# Twenty-fifth session, call 8: the Part file written without copies. Builds in $D
# (bench-out/s25c): def4 (call 7) and def5 (main at the GPU snapshot commit after 6804aaa:
# the snapshot's arrays move into the file, one allocation for it, the positions copied
# straight into the snapshot).
set -uo pipefail
D=${1:-bench-out/s25c}
source benchmarks/call-lib.sh
step "gpu-check def5"; check def5
step "bitwise: def4 against def5, six cases (the Part files)"
timeout 90 scripts/gpu-bitwise-ab.sh $D/def4 $D/def5 /tmp/bw
step "A/B: SPHERIC-2 and the 2-D dam break at 4 M: def4, def5"
AB_OUT=/tmp/ab AB_CASES='Spheric2 DamBreak2D' AB_ROUNDS=3 AB_PROFILE=0 timeout 150 scripts/bench-gpu-ab.sh $D/def4 $D/def5
step "SPHERIC-2 4 M with a Part file every 0.002 s (5 files), def4 and def5"
for b in def4 def5; do $D/$b run cases/Spheric2_Def.xml /tmp/t_$b --gpu --dp 0.006 --tmax 0.01 --tout 0.002 -q
  echo "$b: $(grep -E 'Part output' /tmp/t_$b/Run.out)"; done
step done
