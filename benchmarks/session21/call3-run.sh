#!/usr/bin/env bash
# Twenty-first session, call 3 (what 284 s of device time left could hold; call 2 never got a
# machine): the session's build (fin: 2-D at cells of 2h/3, one copy a sort) checked on a card,
# and the other 2-D cases at cells of h (fin_r2) against 2h/3 (fin).
# Refused: too little device time was left to start a machine.
set -uo pipefail
D=${1:-bench-out/s21}
O=${OUT:-$D/out}; mkdir -p "$O"
exec > >(tee -a "$O/log.txt") 2>&1
t0=$(date +%s); step() { echo "=== $1 at $(($(date +%s) - t0)) s"; }
nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.sm --format=csv,noheader
printf '#!/usr/bin/env bash\nSPHYRNA_GPU_REACH=2 exec "$(dirname "$0")/fin" "$@"\n' >"$D/fin_r2"; chmod +x "$D/fin_r2"
step "gpu-check fin"
timeout 60 "$D/fin" gpu-check --cases-dir cases >"$O/check_fin.txt" 2>&1
echo "fin: PASS $(grep -c PASS "$O/check_fin.txt"), FAIL $(grep -c FAIL "$O/check_fin.txt")"; grep -E 'FAIL|rror' "$O/check_fin.txt" | head -5
step "bitwise: one copy a sort (fin) against two (new_r3)"
BITWISE_CASES="DamBreak2D|Spheric2|WaveFlume2D" timeout 40 scripts/gpu-bitwise-ab.sh $D/new_r3 $D/fin /tmp/bw >"$O/bitwise.txt" 2>&1; cat "$O/bitwise.txt"
step "2-D cases: cells of h (fin_r2) against 2h/3 (fin)"
echo "build;case;dp;particles;steps;wall_s;particle_steps_per_s"
for c in "DamBreak2D 0.0007 0.005" "WaveFlume2D 0.01 1" "DamBreakAir2D 0.00346 0.002" "DeckImpact2D_Air 0.01 0.1"; do
  set -- $c
  for b in fin_r2 fin; do
    d=/tmp/oc/${b}_$1; timeout 30 $D/$b run cases/$1_Def.xml $d --gpu --dp $2 --tmax $3 --tout $3 -q >/dev/null 2>&1
    IFS=';' read -ra f <<<"$(tail -1 $d/Run.csv)"; np=${f[3]//,/}; st=${f[10]//,/}
    echo "$b;$1;$2;$np;$st;${f[4]};$(python3 -c "print(f'{$np*$st/${f[4]}:.4e}')")"
  done
done | tee "$O/other2d.txt"
step done
