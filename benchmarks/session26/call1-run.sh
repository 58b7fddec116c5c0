#!/usr/bin/env bash
# Twenty-sixth session, call 1: a shorter pair loop. Builds in $D (bench-out/s26a): base (main
# at ac8f773) and new (the working tree: candidate loop unrolled by 2 with one LOP3 for the
# cell bits; Wendland's w, the artificial viscosity and Fourtakas's hydrostatic series in
# fewer instructions; launch orders 1 and 2 as one warp a row), with variants of new's
# kernels: approx.fatbin (-DSPHYRNA_APPROX_MATH), mb9.fatbin (9 blocks an SM in 3-D).
set -uo pipefail
D=${1:-bench-out/s26a}
source benchmarks/call-lib.sh
w new new_lo2 SPHYRNA_GPU_LAUNCH_ORDER=2
w new new_lo1 SPHYRNA_GPU_LAUNCH_ORDER=1
w new new_approx SPHYRNA_GPU_MODULE=$D/approx.fatbin
w new new_mb9 SPHYRNA_GPU_MODULE=$D/mb9.fatbin
step "gpu-check new, new_lo2"; check new; check new_lo2
step "bitwise: new against new_lo2, six cases"
timeout 90 scripts/gpu-bitwise-ab.sh $D/new $D/new_lo2 /tmp/bw
step "A/B: SPHERIC-2 4 M: base, new, new_lo2, new_lo1, new_approx, new_mb9"
AB_OUT=/tmp/ab AB_CASES='Spheric2' AB_ROUNDS=2 AB_PROFILE=0 timeout 200 scripts/bench-gpu-ab.sh $D/base $D/new $D/new_lo2 $D/new_lo1 $D/new_approx $D/new_mb9
step "A/B: 2-D dam break 4 M: base, new"
AB_OUT=/tmp/ab2 AB_CASES='DamBreak2D' AB_ROUNDS=2 AB_PROFILE=0 timeout 80 scripts/bench-gpu-ab.sh $D/base $D/new
step "ncu: new's 3-D fluid kernel (launch 11)"
timeout 100 scripts/ncu-forces.sh $D/new Spheric2 0.006 0.0015 $O/ncu fluid_forces 10
step done
