#!/usr/bin/env bash
# Twenty-sixth session, call 7: Wendland's gradient factor back to q = r (1/h) rounded first
# (final2), as its CPU twin: with the fused form (final, call 4) the pair-term check had
# wendland_fac at 8.8e-6 relative, close to its bar of 1e-5. Builds in $D (bench-out/s26g).
set -uo pipefail
D=${1:-bench-out/s26g}
source benchmarks/call-lib.sh
step "gpu-check final2"; check final2
grep -E "wendland_fac|boundary_pressure_force|Spheric2 CPU vs GPU|DamBreak2D CPU vs GPU" $O/check_final2.txt | cut -c1-160
step "A/B: both bars: final, final2"
AB_OUT=/tmp/ab AB_ROUNDS=2 AB_PROFILE=0 timeout 150 scripts/bench-gpu-ab.sh $D/final $D/final2
step done
