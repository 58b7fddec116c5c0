#!/usr/bin/env bash
# GPU cost of the two-phase model (issue 4 bars): time per particle-step of the air-water dam
# break (with and without surface tension) against the single-phase dam break at about the
# same particle count, and the single-phase speed of this binary against a baseline binary
# (the build before the two-phase model). One CSV row per run on stdout and in
# bench-out/gpu-twophase.csv: label, case, dp, particles, steps, wall s, particle-steps/s,
# s per step, ns per particle-step, card.
# Usage: scripts/bench-gpu-twophase.sh [path/to/sphyrna] [path/to/baseline-sphyrna]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-target/release/sphyrna}
base=${2:-}
out=${OUT:-bench-out}/gpu-twophase
mkdir -p "$out"
card=$(nvidia-smi --query-gpu=name --format=csv,noheader | head -1 || echo unknown)
csv=${OUT:-bench-out}/gpu-twophase.csv
echo "label;case;dp;particles;steps;wall_s;particle_steps_per_s;s_per_step;ns_per_particle_step;card" | tee "$csv"
# A copy of the air-water dam break without surface tension (no colour passes).
sed 's|<surfcoef value="0.0728" />|<surfcoef value="0" />|' cases/DamBreakAir2D_Def.xml > "$out/DamBreakAirNoST2D_Def.xml"
run() { # label binary casefile dp tmax [extra run options]
  local d="$out/$1"
  "$2" run "$3" "$d" --gpu --dp "$4" --tmax "$5" --tout "$5" -q "${@:6}"
  local line; line=$(tail -1 "$d/Run.csv")
  python3 - "$1" "$3" "$4" "$line" "$card" <<'PY' | tee -a "$csv"
import sys, os
label, case, dp, line, card = sys.argv[1:]
f = line.split(';')
np_ = int(f[3].replace(',', '')); steps = int(f[10].replace(',', '')); wall = float(f[4])
name = os.path.basename(case).replace('_Def.xml', '')
print(f"{label};{name};{dp};{np_};{steps};{wall:.3f};{np_*steps/wall:.4e};{wall/steps:.3e};{1e9*wall/(np_*steps):.3f};{card}")
PY
}
for rep in 1 2; do
  run "single_new_$rep" "$bin" cases/DamBreak2D_Def.xml 0.0014 0.01
  if [[ -n $base ]]; then run "single_base_$rep" "$base" cases/DamBreak2D_Def.xml 0.0014 0.01; fi
done
# Like integrators: the single-phase DamBreak2D is Verlet; the air-water case ships Symplectic
# (two force passes per step), so it runs here once with --verlet against the Verlet
# single-phase rows, and once as shipped against the single-phase case run --symplectic.
run twophase_csf "$bin" cases/DamBreakAir2D_Def.xml 0.00346 0.002 --verlet
run twophase_nocsf "$bin" "$out/DamBreakAirNoST2D_Def.xml" 0.00346 0.002 --verlet
run single_symplectic "$bin" cases/DamBreak2D_Def.xml 0.0014 0.01 --symplectic
run twophase_csf_symplectic "$bin" cases/DamBreakAir2D_Def.xml 0.00346 0.002 --symplectic
run droplet_R40 "$bin" cases/Droplet2D_Def.xml 0.00025 0.01
# Kernels each run loaded (a single-phase run must load no two-phase kernel).
grep -h "Kernels:" "$out"/*/Run.out | sort | uniq -c || true
