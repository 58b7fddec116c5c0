#!/usr/bin/env bash
# Twenty-fifth session, call 6: how the host waits for the card. Call 5's probe found the fluid
# kernel as fast in a run as under Nsight (5.11 ms), so about 1.1 ms a pass of SPHERIC-2 at
# 4.19 M particles is neither kernel: our guess, the host's wake-up after its wait on the
# long interaction (the dt copy). Build in $D (bench-out/s25c): def3 = def2 plus
# SPHYRNA_GPU_SCHED (cuCtxSetFlags: spin, yield or blocking; unset: the driver's choice).
set -uo pipefail
D=${1:-bench-out/s25c}
source benchmarks/call-lib.sh
for m in spin yield blocking; do w def3 $m SPHYRNA_GPU_SCHED=$m; done
step "gpu-check with spin"; check spin
step "A/B: SPHERIC-2 4 M: auto (def3), spin, yield, blocking"
AB_OUT=/tmp/ab AB_CASES=Spheric2 AB_ROUNDS=2 AB_PROFILE=0 timeout 150 scripts/bench-gpu-ab.sh $D/def3 $D/spin $D/yield $D/blocking
step "A/B: 2-D dam break 4 M and SPHERIC-2 1 M: auto, spin"
AB_OUT=/tmp/ab2 AB_CASES='DamBreak2D Spheric2:0.0102:0.02' AB_ROUNDS=2 AB_PROFILE=0 timeout 100 scripts/bench-gpu-ab.sh $D/def3 $D/spin
step "event profiles of SPHERIC-2 4 M: auto and spin, both modes"
for m in def3 spin; do for pm in 1 sync; do
  SPHYRNA_PROFILE=$pm $D/$m run cases/Spheric2_Def.xml /tmp/pr_$m$pm --gpu --dp 0.006 --tmax 0.01 --tout 0.01 -q
  echo "$m PROFILE=$pm: $(grep -o 'interaction [0-9.]* %, reduction[^;]*of [0-9.]* s' /tmp/pr_$m$pm/Run.out)"; done; done
step done
