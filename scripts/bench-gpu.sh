#!/usr/bin/env bash
# GPU throughput: the 2-D dam break (Verlet, h = 1.41 dp) and the 3-D SPHERIC-2 dam break
# (Symplectic, h = 2 dp) over particle counts. One CSV row per run on stdout and in
# bench-out/gpu.csv: case, dp, particles, steps, wall s, particle-steps/s, s per step,
# device bytes per particle, card, and the seconds of the wall spent writing the Part file at
# the end (Run.out) with the rate of the steps alone (particle-steps over the wall less it).
# Usage: scripts/bench-gpu.sh [path/to/sphyrna] [quick]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-target/release/sphyrna}
mode=${2:-full}
out=${OUT:-bench-out}/gpu-runs
mkdir -p "$out"
card=$(nvidia-smi --query-gpu=name --format=csv,noheader | head -1 || echo unknown)
csv=${OUT:-bench-out}/gpu.csv
echo "case;dp;particles;steps;wall_s;particle_steps_per_s;s_per_step;device_bytes_per_particle;card;output_s;steps_only_per_s" | tee "$csv"
run() { # case dp tmax
  local d="$out/$1_$2"
  "$bin" run "cases/$1_Def.xml" "$d" --gpu --dp "$2" --tmax "$3" --tout "$3" -q
  local line; line=$(tail -1 "$d/Run.csv")
  python3 - "$1" "$2" "$line" "$card" "$d/Run.out" <<'PY' | tee -a "$csv"
import sys, re
case, dp, line, card, log = sys.argv[1:]
f = line.split(';')
np_ = int(f[3].replace(',', '')); steps = int(f[10].replace(',', '')); wall = float(f[4])
text = open(log).read()
mem = re.search(r'Memory: ([0-9,]+) bytes', text)
mb = int(mem.group(1).replace(',', '')) / np_ if mem else float('nan')
# The Part files written in the time loop (one, at the end) and the rate of the steps alone.
out = re.search(r'Part output in the time loop: [0-9]+ files in ([0-9.]+) s', text)
o = float(out.group(1)) if out else float('nan')
print(f"{case};{dp};{np_};{steps};{wall:.3f};{np_*steps/wall:.4e};{wall/steps:.3e};{mb:.1f};{card};{o:.3f};{np_*steps/(wall-o):.4e}")
PY
}
if [[ $mode == quick ]]; then
  run DamBreak2D 0.0045 0.02
  run Spheric2 0.02 0.02
  exit 0
fi
run DamBreak2D 0.0045 0.05      # ~0.1 M
run DamBreak2D 0.0014 0.01      # ~1 M
run DamBreak2D 0.0007 0.005     # ~4 M
run DamBreak2D 0.00035 0.002    # ~16 M
run Spheric2 0.024 0.05         # ~0.1 M
run Spheric2 0.0102 0.02        # ~1 M
run Spheric2 0.006 0.01         # ~4 M
# Share of each phase in a step (device time between CUDA events recorded after each phase).
for c in "DamBreak2D 0.0007 0.005" "Spheric2 0.006 0.01"; do
  set -- $c
  SPHYRNA_PROFILE=1 "$bin" run "cases/$1_Def.xml" "$out/prof_$1" --gpu --dp "$2" --tmax "$3" --tout "$3" -q
  echo "$1 dp=$2: $(grep 'GPU phases' "$out/prof_$1/Run.out")"
done
