#!/usr/bin/env bash
# Twenty-fourth session, call 2: the 3-D force kernel's per-instruction counts (Nsight Compute
# source counters; call 1's 3-D table did not come back: too many files), and SPHERIC-2 at
# cells of h, 2h/3 and 2h/4 (SPHYRNA_GPU_REACH; 3-D runs cells of h by default). Builds in $D
# as in call 1 (new, line.fatbin). Few files under $OUT: the tool brings back only so many.
set -uo pipefail
D=${1:-bench-out/s24}
source benchmarks/call-lib.sh
NCU=$(command -v ncu || ls /opt/nvidia/nsight-compute/*/ncu 2>/dev/null | head -1)
step "ncu s3d, source counters"
SPHYRNA_GPU_MODULE=$D/line.fatbin timeout 200 "$NCU" --clock-control none --section SourceCounters \
  --section WarpStateStats --section InstructionStats --section LaunchStats --import-source no \
  --kernel-name "regex:fluid_forces" --launch-skip 10 --launch-count 1 -f -o /tmp/s3d \
  "$D/new" run cases/Spheric2_Def.xml /tmp/s3d_run --gpu --dp 0.006 --tmax 0.0015 --tout 0.0015 -q >/tmp/s3d_run.txt 2>&1
echo "rc $?"; tail -2 /tmp/s3d_run.txt
"$NCU" --import /tmp/s3d.ncu-rep --page source --print-source sass --csv >"$O/s3d_sass.csv" 2>&1
ls -la "$O"
step "A/B: SPHERIC-2 at cells of 2h/2 (default), 2h/3, 2h/4"
w new r3 SPHYRNA_GPU_REACH=3; w new r4 SPHYRNA_GPU_REACH=4
AB_OUT=/tmp/ab AB_CASES=Spheric2 AB_ROUNDS=2 AB_PROFILE=0 timeout 150 scripts/bench-gpu-ab.sh $D/new $D/r3 $D/r4
for d in /tmp/ab/*_Spheric2_0.006; do echo "$d: $(grep -o 'Memory: [0-9,]* bytes' $d/Run.out | head -1); $(grep -o 'cells of [^;]*' $d/Run.out | head -1)"; done
step done
