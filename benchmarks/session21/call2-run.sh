#!/usr/bin/env bash
# Twenty-first session, call 2: cells of 2h/3 as the GPU's 2-D default (fin), on the bar case
# and on the other 2-D cases, and the 2-D force kernels' occupancy at those cells.
#   fin        this session's build: 2-D at cells of 2h/3 (GPU_REACH_2D = 3), 3-D unchanged;
#              the sort's two copies to the host (first excluded particle, fluid extent) as one
#   new, new_r3  main's build (6d2b0e0), and with SPHYRNA_GPU_REACH=3: fin without the one copy
#   fin_r2     fin with SPHYRNA_GPU_REACH=2 (cells of h in 2-D, as main before)
#   fin_mb8, fin_mb12  fin with mb8.fatbin / mb12.fatbin (-DFORCES_MIN_BLOCKS_2D=8 / 12)
# Never ran (no machine came). To prepare it: fin = this session's release build; new = the
# build of 6d2b0e0 and new_r3 its wrapper with SPHYRNA_GPU_REACH=3; mb8.fatbin and mb12.fatbin
# from scripts/gpu-variant.sh bench-out/s21/mbN.fatbin -DFORCES_MIN_BLOCKS_2D=N.
set -uo pipefail
D=${1:-bench-out/s21}
O=${OUT:-$D/out}; mkdir -p "$O"
exec > >(tee -a "$O/log.txt") 2>&1
t0=$(date +%s); step() { echo "=== $1 at $(($(date +%s) - t0)) s"; }
nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.sm --format=csv,noheader
w() { local n=$1; shift; printf '#!/usr/bin/env bash\n%s exec "$(dirname "$0")/fin" "$@"\n' "$*" >"$D/$n"; chmod +x "$D/$n"; }
w fin_r2 SPHYRNA_GPU_REACH=2
w fin_mb8 'SPHYRNA_GPU_MODULE="$(dirname "$0")/mb8.fatbin"'
w fin_mb12 'SPHYRNA_GPU_MODULE="$(dirname "$0")/mb12.fatbin"'
check() { timeout 120 "$D/$1" gpu-check --cases-dir cases >"$O/check_$1.txt" 2>&1
  echo "$1: PASS $(grep -c PASS "$O/check_$1.txt"), FAIL $(grep -c FAIL "$O/check_$1.txt")"; grep -E 'FAIL|rror' "$O/check_$1.txt" | head -5; }
step "gpu-check fin"; check fin
step "bitwise: one copy a sort (fin) against two (new_r3)"
BITWISE_CASES="DamBreak2D|Spheric2|DamBreakAir2D|WaveFlume2D" timeout 60 scripts/gpu-bitwise-ab.sh $D/new_r3 $D/fin /tmp/bw >"$O/bitwise.txt" 2>&1; cat "$O/bitwise.txt"
step "2-D A/B round 1"
AB_CASES=DamBreak2D AB_ROUNDS=1 AB_OUT=/tmp/ab1 timeout 120 scripts/bench-gpu-ab.sh $D/fin_r2 $D/new_r3 $D/fin_mb8 $D/fin_mb12 $D/fin >"$O/ab2d_1.txt" 2>&1; cat "$O/ab2d_1.txt"
step "2-D A/B round 2 (reversed)"
AB_CASES=DamBreak2D AB_ROUNDS=1 AB_OUT=/tmp/ab2 timeout 120 scripts/bench-gpu-ab.sh $D/fin $D/fin_mb12 $D/fin_mb8 $D/new_r3 $D/fin_r2 >"$O/ab2d_2.txt" 2>&1; cat "$O/ab2d_2.txt"
step "other 2-D cases: cells of h (fin_r2) against 2h/3 (fin)"
echo "build;case;dp;particles;steps;wall_s;particle_steps_per_s"
for c in "WaveFlume2D 0.01 2" "DeckImpact2D_Air 0.01 0.3" "DamBreakAir2D 0.00346 0.002" "Droplet2D 0.00025 0.01"; do
  set -- $c
  for k in 1; do for b in fin_r2 fin; do
    d=/tmp/oc/${b}_$1_$k; timeout 60 $D/$b run cases/$1_Def.xml $d --gpu --dp $2 --tmax $3 --tout $3 -q >/dev/null 2>&1
    IFS=';' read -ra f <<<"$(tail -1 $d/Run.csv)"; np=${f[3]//,/}; st=${f[10]//,/}
    echo "$b;$1;$2;$np;$st;${f[4]};$(python3 -c "print(f'{$np*$st/${f[4]}:.4e}')")"
  done; done
done | tee "$O/other2d.txt"
step done
