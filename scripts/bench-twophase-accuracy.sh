#!/usr/bin/env bash
# Two-phase validation series (issue 4): run time against error for the static droplet
# (Laplace jump, density ratio 1 and 1000), the oscillating droplet (Lamb's period), the
# Rayleigh-Taylor instability (early growth rate) and the air-water dam break (front against
# the single-phase run, interpenetration), plus 1e5-step stability runs. Rows go to
# bench-out/twophase-accuracy.csv: case;dp;device;wall_s;steps;particles;metric;value;reference.
# Usage: scripts/bench-twophase-accuracy.sh [path/to/sphyrna] [--gpu|--cpu] [quick]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-target/release/sphyrna}
dev=${2:---gpu}
mode=${3:-full}
out=${OUT:-bench-out}/twophase
mkdir -p "$out"
csv=${OUT:-bench-out}/twophase-accuracy.csv
[[ -f $csv ]] || echo "case;dp;device;wall_s;steps;particles;metric;value;reference" > "$csv"
card=$([[ $dev == --gpu ]] && nvidia-smi --query-gpu=name --format=csv,noheader | head -1 || echo "CPU $(nproc) cores")
core=${OUT:-bench-out}/accuracy.csv
[[ -f $core ]] || echo "case;dp;particles;steps;wall_s;particle_steps_per_s;error;metric" > "$core"
# One row here, and (when there is a reference) one row of relative error in the run-time
# against error CSV of `sphyrna bench` (bench-out/accuracy.csv).
row() {
  echo "$1;$2;$card;$3;$4;$5;$6;$7;$8" | tee -a "$csv"
  python3 - "$@" >> "$core" <<'PY'
import sys
name, dp, wall, steps, np_, metric, value, ref = sys.argv[1:9]
ref = float(ref)
if ref != 0.0:
    v = float(value) if value not in ("", "nan") else float("nan")
    w = float(wall); n = int(np_) * int(steps)
    print(f"{name};{dp};{np_};{steps};{w:.3f};{n / w:.4e};{abs(v - ref) / ref:.5f};{metric}_relerr")
PY
}
run() { # name casefile dp [extra run args...]; sets wall steps np
  local name=$1 case=$2 dp=$3; shift 3
  "$bin" run "$case" "$out/$name" $dev --dp "$dp" -q "$@"
  local f; IFS=';' read -ra f <<< "$(tail -1 "$out/$name/Run.csv")"
  wall=${f[4]}; steps=${f[10]//,/}; np=${f[3]//,/}
}
droplet() { # name casefile dp
  run "$1" "$2" "$3"
  local m; m=$("$bin" droplet "$2" "$out/$1" --dp "$3")
  echo "$1: $m"
  local jump exact vmax
  jump=$(grep -o 'jump=[^ ]*' <<< "$m" | cut -d= -f2); exact=$(grep -o 'sigma/R=[^ ]*' <<< "$m" | cut -d= -f2)
  vmax=$(grep -o 'vmax=[^ ]*' <<< "$m" | cut -d= -f2)
  row "$1" "$3" "$wall" "$steps" "$np" laplace_jump_Pa "$jump" "$exact"
  row "$1" "$3" "$wall" "$steps" "$np" spurious_vmax_m_s "$vmax" 0
}
if [[ $mode == quick ]]; then
  droplet Droplet2D_R20 cases/Droplet2D_Def.xml 0.0005
  exit 0
fi
for dp in 0.001 0.0005 0.00025; do droplet "Droplet2D_dp$dp" cases/Droplet2D_Def.xml $dp; done
for dp in 0.0005 0.00025; do droplet "Droplet2D_Ratio1000_dp$dp" cases/Droplet2D_Ratio1000_Def.xml $dp; done
for v in ${VARIANTS:-}; do droplet "$(basename "$v" _Def.xml)_dp0.00025" "$v" 0.00025; done
droplet SquareDroplet2D cases/SquareDroplet2D_Def.xml 0.0125
for dp in 0.01 0.005; do
  run "Oscillating_dp$dp" cases/OscillatingDroplet2D_Def.xml $dp
  T=$("$bin" droplet cases/OscillatingDroplet2D_Def.xml "$out/Oscillating_dp$dp" --dp $dp --series | grep -o 'period of ax - az: [0-9.]*' | awk '{print $NF}')
  row "OscillatingDroplet2D" $dp "$wall" "$steps" "$np" period_s "${T:-nan}" 0.3245
done
for dp in 0.04 0.02; do
  run "RT_dp$dp" cases/RayleighTaylor2D_Def.xml $dp
  n=$("$bin" rtgrowth cases/RayleighTaylor2D_Def.xml "$out/RT_dp$dp" --dp $dp --tfit 1.0 | grep -o 'growth rate.*: [0-9.]*' | awk '{print $NF}')
  row "RayleighTaylor2D" $dp "$wall" "$steps" "$np" growth_rate_1_s "$n" 1.2491
done
run DamBreak2D_dp0.02 cases/DamBreak2D_Def.xml 0.02 --tmax 1.6 --tout 0.02
"$bin" front "$out/DamBreak2D_dp0.02" > "$out/front_single.csv"
run DamBreakAir2D_dp0.02 cases/DamBreakAir2D_Def.xml 0.02 --tmax 1.6 --tout 0.02
"$bin" twophase cases/DamBreakAir2D_Def.xml "$out/DamBreakAir2D_dp0.02" --dp 0.02 > "$out/front_air.csv"
iso=$(awk -F';' 'NR>1{if($3>m)m=$3} END{print m+0}' "$out/front_air.csv")
row DamBreakAir2D 0.02 "$wall" "$steps" "$np" max_isolated_particles "$iso" 0
paste -d';' "$out/front_single.csv" "$out/front_air.csv" | awk -F';' 'NR==1 || NR%10==2' | head -12
# 1e5-step stability of the droplet (R/dp = 20).
run Droplet2D_1e5 cases/Droplet2D_Def.xml 0.0005 --tmax 5 --tout 0.5
row Droplet2D_1e5 0.0005 "$wall" "$steps" "$np" particles_kept "$np" "$(grep -o 'np="[0-9]*"' "$out/Droplet2D_1e5/Droplet2D.xml" | head -1 | tr -dc 0-9)"
