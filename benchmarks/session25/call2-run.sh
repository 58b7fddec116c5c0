#!/usr/bin/env bash
# Twenty-fifth session, call 2: cells of 2h/4 along x as the 3-D default, and a variant with
# the special-function unit's approximations (no Newton corrections). Builds in $D:
#   ax      main at 631eeb0's code (call 1: cells of h in 3-D by default)
#   def     main with GPU_REACH_X_3D = 4 (cells of 2h/4 along x in 3-D single-phase runs)
#   approx.fatbin  cuda/sph.cu with -DSPHYRNA_APPROX_MATH (scripts/gpu-variant.sh), run by def
set -uo pipefail
D=${1:-bench-out/s25}
source benchmarks/call-lib.sh
w ax ax_rx4 SPHYRNA_GPU_REACH_X=4; w def def_approx SPHYRNA_GPU_MODULE=$D/approx.fatbin
step "gpu-check def, def_approx"; check def; check def_approx
step "bitwise: ax with 2h/4 along x against def, six cases; def_approx twice"
timeout 90 scripts/gpu-bitwise-ab.sh $D/ax_rx4 $D/def /tmp/bw
BITWISE_CASES='Spheric2|DamBreak2D' timeout 40 scripts/gpu-bitwise-ab.sh $D/def_approx $D/def_approx /tmp/bw2
step "A/B: SPHERIC-2 4 M: ax, def, def_approx (clocks and power sampled every 100 ms)"
nvidia-smi --query-gpu=timestamp,clocks.sm,power.draw,temperature.gpu,clocks_event_reasons.active --format=csv -lms 100 >"$O/smi.csv" 2>&1 &
smi=$!
AB_OUT=/tmp/ab AB_CASES=Spheric2 AB_ROUNDS=2 AB_PROFILE=0 timeout 120 scripts/bench-gpu-ab.sh $D/ax $D/def $D/def_approx
kill $smi
for d in /tmp/ab/*_Spheric2_0.006; do echo "$d: $(grep -o 'Memory: [0-9,]* bytes' $d/Run.out | head -1); $(grep -o 'cells of [^;]*' $d/Run.out | head -1)"; done
step "A/B: SPHERIC-2 1 M and 0.1 M: ax, def, def_approx"
AB_OUT=/tmp/ab1 AB_CASES='Spheric2:0.0102:0.02 Spheric2:0.024:0.05' AB_ROUNDS=2 AB_PROFILE=0 timeout 120 scripts/bench-gpu-ab.sh $D/ax $D/def $D/def_approx
step "A/B: 2-D dam break 4 M: def, def_approx"
AB_OUT=/tmp/ab2 AB_CASES=DamBreak2D AB_ROUNDS=2 AB_PROFILE=0 timeout 60 scripts/bench-gpu-ab.sh $D/def $D/def_approx
step "bench-gpu.sh with def (the issue's table)"
OUT=/tmp/bg timeout 200 scripts/bench-gpu.sh $D/def; cp /tmp/bg/gpu.csv "$O/gpu.csv"
step done
