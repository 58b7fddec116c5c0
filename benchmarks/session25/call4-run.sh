#!/usr/bin/env bash
# Twenty-fifth session, call 4: where the 3-D step's time goes beyond its kernels. Call 3's
# Nsight durations of every kernel add up to 5.9 ms a pass against 7.5 ms of wall time a pass.
# Each run: def2 (call 3) on SPHERIC-2 at 4.19 M particles, 191 steps:
#   plain; SPHYRNA_PROFILE=1 (events); SPHYRNA_PROFILE=sync (the stream waited for at each
#   phase's end: each phase's own device time plus one launch latency); CUDA_LAUNCH_BLOCKING=1.
# Ran as `call4-run.sh bench-out/s25c` (def2 alone there, to keep the carry under 64 MiB).
set -uo pipefail
D=${1:-bench-out/s25}
source benchmarks/call-lib.sh
r() { local n=$1; shift; env "$@" $D/def2 run cases/Spheric2_Def.xml /tmp/$n --gpu --dp 0.006 --tmax 0.01 --tout 0.01 -q
  echo "$n: $(tail -1 /tmp/$n/Run.csv | cut -d';' -f5,11) (wall s; steps)"; grep 'GPU phases' /tmp/$n/Run.out; }
step "plain, twice"; r plain1 X=1; r plain2 X=1
step "events"; r ev SPHYRNA_PROFILE=1
step "sync"; r sync SPHYRNA_PROFILE=sync
step "launch blocking"; r lb CUDA_LAUNCH_BLOCKING=1
step "plain with clocks sampled every 20 ms"
nvidia-smi --query-gpu=timestamp,clocks.sm,power.draw,clocks_event_reasons.active --format=csv -lms 20 >/tmp/smi.csv 2>&1 &
smi=$!; r plain3 X=1; kill $smi
awk -F', ' 'NR>1 && $3+0 > 300 {print $2, $4}' /tmp/smi.csv | sort | uniq -c | sort -rn | head -8
step done
