#!/usr/bin/env bash
# Twenty-fourth session, call 4: the 3-D force kernel at cells of 2h/4 (SPHYRNA_GPU_REACH=4)
# under Nsight Compute (source counters, as call 2 at cells of h), and its blocks an SM at
# 2h/4 (8 and 12 against the shipped 10: kernel variants by scripts/gpu-variant.sh with
# -DFORCES_MIN_BLOCKS_3D_FAST=8 or 12, loaded with SPHYRNA_GPU_MODULE). Builds in $D as in
# call 1 (new, line.fatbin), plus mb8.fatbin and mb12.fatbin.
set -uo pipefail
D=${1:-bench-out/s24}
source benchmarks/call-lib.sh
NCU=$(command -v ncu || ls /opt/nvidia/nsight-compute/*/ncu 2>/dev/null | head -1)
step "ncu s3d at 2h/4, source counters"
SPHYRNA_GPU_REACH=4 SPHYRNA_GPU_MODULE=$D/line.fatbin timeout 200 "$NCU" --clock-control none --section SourceCounters \
  --section WarpStateStats --section InstructionStats --section SpeedOfLight --section MemoryWorkloadAnalysis --import-source no \
  --kernel-name "regex:fluid_forces" --launch-skip 10 --launch-count 1 -f -o /tmp/s3d4 \
  "$D/new" run cases/Spheric2_Def.xml /tmp/s3d4_run --gpu --dp 0.006 --tmax 0.0015 --tout 0.0015 -q >/tmp/s3d4_run.txt 2>&1
echo "rc $?"; tail -2 /tmp/s3d4_run.txt
"$NCU" --import /tmp/s3d4.ncu-rep --page source --print-source sass --csv | gzip >"$O/s3d4_sass.csv.gz"
"$NCU" --import /tmp/s3d4.ncu-rep --page details >"$O/s3d4_details.txt" 2>&1
grep -E "Duration|Issue Slots Busy|L1/TEX Hit|Avg. Active Threads|Executed Instructions  |Warp Cycles Per Issued" "$O/s3d4_details.txt"
step "A/B at 2h/4: 10 (shipped), 8 and 12 blocks an SM"
w new r4 SPHYRNA_GPU_REACH=4; w new r4mb8 SPHYRNA_GPU_REACH=4 SPHYRNA_GPU_MODULE=$D/mb8.fatbin
w new r4mb12 SPHYRNA_GPU_REACH=4 SPHYRNA_GPU_MODULE=$D/mb12.fatbin
AB_OUT=/tmp/ab AB_CASES=Spheric2 AB_ROUNDS=2 AB_PROFILE=0 timeout 120 scripts/bench-gpu-ab.sh $D/new $D/r4 $D/r4mb8 $D/r4mb12
step done
