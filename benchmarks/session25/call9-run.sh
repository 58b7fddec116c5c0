#!/usr/bin/env bash
# Twenty-fifth session, call 9: Part files written on a thread of their own. Builds in $D
# (bench-out/s25c): def5 (call 8: each file written by the loop itself) and def6 (3437512, with
# output::queue: the loop hands each file over and steps on).
set -uo pipefail
D=${1:-bench-out/s25c}
source benchmarks/call-lib.sh
step "gpu-check def6"; check def6
step "bitwise: def5 against def6, six cases (their Part files)"
timeout 90 scripts/gpu-bitwise-ab.sh $D/def5 $D/def6 /tmp/bw
step "five Part files: SPHERIC-2 4 M to t = 0.01 every 0.002 s, the 2-D dam break 4 M to 0.005 every 0.001 s"
for k in 1 2; do for b in def5 def6; do
  $D/$b run cases/Spheric2_Def.xml /tmp/s_$b --gpu --dp 0.006 --tmax 0.01 --tout 0.002 -q
  echo "$k $b Spheric2: wall $(tail -1 /tmp/s_$b/Run.csv | cut -d';' -f5) s; $(grep 'Part output' /tmp/s_$b/Run.out)"
  $D/$b run cases/DamBreak2D_Def.xml /tmp/d_$b --gpu --dp 0.0007 --tmax 0.005 --tout 0.001 -q
  echo "$k $b DamBreak2D: wall $(tail -1 /tmp/d_$b/Run.csv | cut -d';' -f5) s; $(grep 'Part output' /tmp/d_$b/Run.out)"
done; done
for f in /tmp/s_def5/data/Part_000{3,5}.bi4; do cmp "$f" /tmp/s_def6/data/$(basename "$f") && echo "same $(basename "$f")"; done
step "A/B, one Part file at the end: SPHERIC-2 4 M"
AB_OUT=/tmp/ab AB_CASES=Spheric2 AB_ROUNDS=2 AB_PROFILE=0 timeout 100 scripts/bench-gpu-ab.sh $D/def5 $D/def6
step done
