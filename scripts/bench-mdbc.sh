#!/usr/bin/env bash
# mDBC against DBC on the still wedge of the DualSPHysics mDBC examples (mdbc/01_StillWedge):
# GenCase of the definition, then the solver with -mdbc and with -dbc to TMAX (default 2 s),
# both as the example's script runs them; prints, per boundary condition, the run's
# particle-steps per second and the wall pressure of the last PART (sphyrna wallpressure: the
# first boundary layer of the two slopes, at least 0.1 m deep, against rho0 |g| (H - z)).
# Usage: scripts/bench-mdbc.sh [path/to/sphyrna] [HR|LR] [TMAX] [--cpu|--gpu]
# Work folder: $OUT/mdbc (default bench-out/mdbc).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=$(realpath "${1:-target/release/sphyrna}")
res=${2:-HR}
tmax=${3:-2}
dev=${4:---cpu}
examples=$(realpath "${EXAMPLES:-../shared/dsph-examples}")
work=$(realpath -m "${OUT:-bench-out}/mdbc")
name=CaseStillWedge$res
rm -rf "$work"
mkdir -p "$work"
cp "$examples/v5.2/mdbc/01_StillWedge/${name}_Def.xml" "$work/"
cd "$work"
"$bin" dsph GenCase "${name}_Def" "gc/$name" -save:-all >/dev/null
# The solver's device flag, as in DualSPHysics (whose default is the CPU).
solver=DualSPHysics5.4CPU_linux64
flag=-cpu
[[ $dev == --gpu ]] && solver=DualSPHysics5.4_linux64 && flag=-gpu
echo "| boundary | device | particle-steps/s | run time [s] | t [s] | level H [m] | wall particles | mean error | RMS error | max error |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
for bc in mdbc dbc; do
  out="out_$bc"
  "$bin" dsph "$solver" "$flag" "-$bc" "gc/$name" "$out" -tmax:"$tmax" -svres >/dev/null
  rate=$(sed -nE 's/.*Particle-steps per second: ([0-9.e+]+).*/\1/p' "$out/Run.out" | tail -1)
  secs=$(sed -nE 's/^Total runtime: *([0-9.]+) s.*/\1/p' "$out/Run.out" | tail -1)
  last=$("$bin" wallpressure "gc/$name" "$out" --x 0.86 1.34 --z 0.02 1 --depth 0.1 | tail -1)
  IFS=';' read -r t level n mean rms max <<<"$last"
  backend=$(sed -nE 's/^Backend: ([^,(]*).*/\1/p' "$out/Run.out" | head -1)
  echo "| ${bc^^} | ${backend% } | $rate | ${secs:-?} | $t | $level | $n | $mean | $rms | $max |"
done
