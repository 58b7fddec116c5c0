#!/usr/bin/env bash
# Twenty-fourth session, call 1: hardware counters of the force kernels (Nsight Compute, which
# no earlier session used). The builds, in $D (bench-out/s24):
#   new         main at f1c6b90 plus SPHYRNA_GPU_CARVEOUT (the force kernels' L1/shared split),
#               release build (NVCC set), stripped
#   line.fatbin cuda/sph.cu of f1c6b90 with -lineinfo (scripts/gpu-variant.sh), for the
#               per-instruction stall samples; loaded with SPHYRNA_GPU_MODULE
# Each profiled run: ncu --set full on a few launches of the force kernels, after 10 of them.
set -uo pipefail
D=${1:-bench-out/s24}
source benchmarks/call-lib.sh
NCU=$(command -v ncu || ls /opt/nvidia/nsight-compute/*/ncu 2>/dev/null | head -1)
echo "ncu: $NCU"; "$NCU" --version | tail -1
prof() { # NAME CASE DP TMAX REGEX COUNT
  step "ncu $1"
  SPHYRNA_GPU_MODULE=$D/line.fatbin timeout 240 "$NCU" --clock-control none --set full --import-source no \
    --kernel-name "regex:$5" --launch-skip 10 --launch-count "$6" -f -o "$O/$1" \
    "$D/new" run "cases/$2_Def.xml" "/tmp/$1" --gpu --dp "$3" --tmax "$4" --tout "$4" -q >"$O/$1_run.txt" 2>&1
  echo "rc $?"; tail -3 "$O/$1_run.txt"
  "$NCU" --import "$O/$1.ncu-rep" --page details >"$O/$1_details.txt" 2>&1
  "$NCU" --import "$O/$1.ncu-rep" --page raw --csv >"$O/$1_raw.csv" 2>&1
  "$NCU" --import "$O/$1.ncu-rep" --page source --print-source sass --csv >"$O/$1_sass.csv" 2>&1
  ls -la "$O/$1"*; grep -E "Duration|Compute \(SM\) Throughput|Memory Throughput|L1/TEX Hit|L2 Hit|Achieved Occupancy|Issued Ipc|No Eligible|One or More" "$O/$1_details.txt" | head -40
}
prof s3d Spheric2 0.006 0.0015 "fluid_forces|bound_continuity" 4
step "A/B: the force kernels' L1/shared-memory split (SPHYRNA_GPU_CARVEOUT), SPHERIC-2"
w new co0 SPHYRNA_GPU_CARVEOUT=0; w new co100 SPHYRNA_GPU_CARVEOUT=100
AB_CASES=Spheric2 AB_ROUNDS=2 AB_PROFILE=0 timeout 200 scripts/bench-gpu-ab.sh $D/new $D/co0 $D/co100 | tee "$O/ab_carveout.txt"
grep -h "kernels\|carveout" /tmp/ab_*/Run.out bench-out/ab/*/Run.out 2>/dev/null | sort | uniq -c | head -5
prof d2d DamBreak2D 0.0007 0.0001 "fluid_forces" 2
step done
