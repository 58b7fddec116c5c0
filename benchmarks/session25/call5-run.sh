#!/usr/bin/env bash
# Twenty-fifth session, call 5: do the fluid kernels run slower in a run than under Nsight
# Compute, and at what SM clock? Builds in $D (bench-out/s25c): def2 (call 3) and
# probe.fatbin (def2's cuda/sph.cu with -DSPHYRNA_CLOCK_PROBE: the fluid kernels' first and
# last blocks print their %globaltimer and clock64; scripts/probe-summary.py).
set -uo pipefail
D=${1:-bench-out/s25c}
source benchmarks/call-lib.sh
NCU=$(command -v ncu || ls /usr/local/cuda/bin/ncu /opt/nvidia/nsight-compute/*/ncu 2>/dev/null | head -1)
run() { $D/def2 run cases/Spheric2_Def.xml /tmp/$1 --gpu --dp 0.006 --tmax 0.01 --tout 0.01 -q; }
step "plain def2, then def2 with the probe kernels, twice each"
for k in 1 2; do
  run p$k >/dev/null; echo "plain $k: $(tail -1 /tmp/p$k/Run.csv | cut -d';' -f5) s"
  SPHYRNA_GPU_MODULE=$D/probe.fatbin run q$k >/tmp/q$k.txt; echo "probe $k: $(tail -1 /tmp/q$k/Run.csv | cut -d';' -f5) s"
  scripts/probe-summary.py /tmp/q$k.txt "probe run $k"
done
gzip -c /tmp/q1.txt >"$O/probe_run.txt.gz"
step "the probe kernels under ncu: fluid launches 101 to 110, duration and SM clock"
SPHYRNA_GPU_MODULE=$D/probe.fatbin timeout 200 "$NCU" --clock-control none --cache-control none \
  --metrics gpu__time_duration.sum,sm__cycles_elapsed.avg.per_second,sm__cycles_elapsed.max --kernel-name regex:fluid_forces \
  --launch-skip 100 --launch-count 10 --csv $D/def2 run cases/Spheric2_Def.xml /tmp/n --gpu --dp 0.006 --tmax 0.01 --tout 0.01 -q >/tmp/n.txt 2>/tmp/n.err
echo "rc $?"; gzip -c /tmp/n.txt >"$O/probe_ncu.txt.gz"
grep -E 'gpu__time_duration|sm__cycles_elapsed' /tmp/n.txt | awk -F'","' '{print $13, $14, $15}' | sort | uniq -c | head -12
grep -c '^probe' /tmp/n.txt; scripts/probe-summary.py /tmp/n.txt "probe under ncu" 95:115
step done
