#!/usr/bin/env bash
# Twenty-sixth session, call 2: the candidate load issued one candidate ahead. Call 1's counters
# had new's fluid kernel at 12 % fewer instructions than base but only 4 % faster: issue busy
# fell from 79 to 72 %, and L1TEX waits are 41 % of a warp's cycles. Builds in $D
# (bench-out/s26b): base, new (as in call 1), and new's kernels with -DPAIR_PREFETCH=1
# (pf.fatbin), the same at 9 blocks an SM (pf9) and with -DSPHYRNA_APPROX_MATH (pfa).
set -uo pipefail
D=${1:-bench-out/s26b}
source benchmarks/call-lib.sh
w new new_pf SPHYRNA_GPU_MODULE=$D/pf.fatbin
w new new_pf9 SPHYRNA_GPU_MODULE=$D/pf9.fatbin
w new new_pfa SPHYRNA_GPU_MODULE=$D/pfa.fatbin
step "gpu-check new_pf"; check new_pf
step "bitwise: new against new_pf, six cases"
timeout 90 scripts/gpu-bitwise-ab.sh $D/new $D/new_pf /tmp/bw
step "A/B: SPHERIC-2 4 M: base, new, new_pf, new_pf9, new_pfa"
AB_OUT=/tmp/ab AB_CASES='Spheric2' AB_ROUNDS=2 AB_PROFILE=0 timeout 200 scripts/bench-gpu-ab.sh $D/base $D/new $D/new_pf $D/new_pf9 $D/new_pfa
step "A/B: 2-D dam break 4 M: new, new_pf"
AB_OUT=/tmp/ab2 AB_CASES='DamBreak2D' AB_ROUNDS=2 AB_PROFILE=0 timeout 80 scripts/bench-gpu-ab.sh $D/new $D/new_pf
step "ncu: new_pf's 3-D fluid kernel (launch 11)"
SPHYRNA_GPU_MODULE=$D/pf.fatbin timeout 100 scripts/ncu-forces.sh $D/new Spheric2 0.006 0.0015 $O/ncu fluid_forces 10
step done
