#!/usr/bin/env bash
# Twenty-sixth session, call 3: rows clipped to the particle's cell instead of the particle
# (-DSPHYRNA_BOX_CLIP): the particles of a cell, neighbours in a warp, then walk the same rows
# and ranges in step and load the same candidates, at 17 % more candidates on the lattice.
# Builds in $D (bench-out/s26c): new (call 1's binary) with its kernels from fat binaries: pf
# (-DPAIR_PREFETCH=1, call 2), pfbox (pf with the box clip), pfbox9 (the same at 9 blocks an
# SM), pfa and pfboxa (pf and pfbox with -DSPHYRNA_APPROX_MATH).
set -uo pipefail
D=${1:-bench-out/s26c}
source benchmarks/call-lib.sh
for v in pf pfbox pfbox9 pfa pfboxa; do w new new_$v SPHYRNA_GPU_MODULE=$D/$v.fatbin; done
step "gpu-check new_pfbox"; check new_pfbox
step "bitwise: new_pf against new_pfbox, six cases"
timeout 90 scripts/gpu-bitwise-ab.sh $D/new_pf $D/new_pfbox /tmp/bw
step "A/B: SPHERIC-2 4 M and 1 M: pf, pfbox, pfbox9, pfa, pfboxa"
AB_OUT=/tmp/ab AB_CASES='Spheric2 Spheric2:0.0102:0.02' AB_ROUNDS=2 AB_PROFILE=0 timeout 300 scripts/bench-gpu-ab.sh $D/new_pf $D/new_pfbox $D/new_pfbox9 $D/new_pfa $D/new_pfboxa
step "ncu: pfbox's 3-D fluid kernel (launch 11)"
SPHYRNA_GPU_MODULE=$D/pfbox.fatbin timeout 100 scripts/ncu-forces.sh $D/new Spheric2 0.006 0.0015 $O/ncu fluid_forces 10
step done
