#!/usr/bin/env bash
# Twenty-fifth session, call 3: the x edge as a float parameter (edge_x: the 3-D _ax loop no
# longer converts a double each candidate), counters of the new 3-D default, and the kernels'
# own durations in a run. Builds in $D:
#   def     main with cells of 2h/4 along x in 3-D (call 2)
#   def2    def plus SphParams.edge_x
#   approx.fatbin  def2's cuda/sph.cu with -DSPHYRNA_APPROX_MATH
set -uo pipefail
D=${1:-bench-out/s25}
source benchmarks/call-lib.sh
NCU=$(command -v ncu || ls /usr/local/cuda/bin/ncu /opt/nvidia/nsight-compute/*/ncu 2>/dev/null | head -1)
echo "nsys: $(command -v nsys || ls /usr/local/cuda/bin/nsys 2>/dev/null || echo none)"
w def2 def2_approx SPHYRNA_GPU_MODULE=$D/approx.fatbin
step "gpu-check def2"; check def2
step "bitwise: def against def2, six cases"
timeout 90 scripts/gpu-bitwise-ab.sh $D/def $D/def2 /tmp/bw
step "A/B: SPHERIC-2 4 M: def, def2, def2_approx"
AB_OUT=/tmp/ab AB_CASES=Spheric2 AB_ROUNDS=3 AB_PROFILE=0 timeout 150 scripts/bench-gpu-ab.sh $D/def $D/def2 $D/def2_approx
step "ncu: def2's 3-D fluid kernel (launch 11)"
timeout 120 scripts/ncu-forces.sh $D/def2 Spheric2 0.006 0.0015 $O/ncu fluid_forces 10
# (As run; the label is wrong: 1,200 launches skipped is about step 38, as each step has 32.)
step "ncu: every kernel's duration over steps 101 to 103 of def2 (no cache flush, clocks as they are)"
timeout 120 "$NCU" --clock-control none --cache-control none --metrics gpu__time_duration.sum --launch-skip 1200 --launch-count 80 --csv \
  $D/def2 run cases/Spheric2_Def.xml /tmp/dur --gpu --dp 0.006 --tmax 0.01 --tout 0.01 -q >/tmp/dur.csv 2>/tmp/dur.err
echo "rc $?"; grep -c gpu__time_duration /tmp/dur.csv; gzip -c /tmp/dur.csv >"$O/durations.csv.gz"; tail -3 /tmp/dur.err
python3 - /tmp/dur.csv <<'PY'
import csv, sys, collections
rows = [r for r in csv.reader(open(sys.argv[1])) if len(r) > 10]
h = rows[0]; k = h.index("Kernel Name"); v = h.index("Metric Value"); u = h.index("Metric Unit")
t = collections.defaultdict(float); n = collections.Counter()
for r in rows[1:]:
    f = float(r[v].replace(',', '')); f *= {'nsecond': 1e-3, 'usecond': 1, 'msecond': 1e3}.get(r[u], 1)
    t[r[k]] += f; n[r[k]] += 1
for name, us in sorted(t.items(), key=lambda x: -x[1]): print(f"{us:10.1f} us {n[name]:3d} launches  {name}")
print(f"{sum(t.values()):10.1f} us in all, {sum(n.values())} launches")
PY
SPHYRNA_PROFILE=1 $D/def2 run cases/Spheric2_Def.xml /tmp/prof --gpu --dp 0.006 --tmax 0.01 --tout 0.01 -q; grep 'GPU phases' /tmp/prof/Run.out; tail -1 /tmp/prof/Run.csv
step done
# (The durations parser's unit map expected 'nsecond'; ncu writes 'ns', so its figures, printed as us, are ns.)
