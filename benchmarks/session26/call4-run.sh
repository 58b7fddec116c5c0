#!/usr/bin/env bash
# Twenty-sixth session, call 4: the new default. Builds in $D (bench-out/s26d): base (main at
# ac8f773), final (the working tree: the shorter pair body, the candidate prefetch, and the
# approximate square root and reciprocals by default, as DualSPHysics's -use_fast_math), with
# pfa.fatbin (call 3's pf + approx kernels: final's kernels should be these, bit for bit) and
# ieee.fatbin (final's source with -DSPHYRNA_IEEE_MATH: correctly rounded, call 2's pf).
set -uo pipefail
D=${1:-bench-out/s26d}
source benchmarks/call-lib.sh
w final final_pfa SPHYRNA_GPU_MODULE=$D/pfa.fatbin
w final final_ieee SPHYRNA_GPU_MODULE=$D/ieee.fatbin
step "gpu-check final, final_ieee"; check final; check final_ieee
step "bitwise: final against final_pfa, six cases"
timeout 90 scripts/gpu-bitwise-ab.sh $D/final $D/final_pfa /tmp/bw
step "bench-gpu.sh final (the issue's table)"
timeout 150 scripts/bench-gpu.sh $D/final
step "A/B: both bars: base, final_ieee, final (then final's profile)"
AB_OUT=/tmp/ab AB_ROUNDS=2 timeout 220 scripts/bench-gpu-ab.sh $D/base $D/final_ieee $D/final
step "run time against error: final bench (dam break, still tank)"
timeout 120 $D/final bench --dp 0.01,0.005 --cases DamBreak2D,StillTank2D --work /tmp/acc --csv $O/accuracy.csv 2>&1 | tail -12
step done
