#!/usr/bin/env bash
# The DualSPHysics mDBC examples that need nothing but mDBC (and geometry), each run to its
# own TimeMax with -mdbc as its script runs it: the still wedge at both resolutions (mdbc/01)
# and the 3-D dam break (mdbc/04). GenCase, then the solver (PARTs every TOUT, default 0.1 s,
# instead of the examples' 0.01 s, to keep the 1 M-particle Part files few). Prints per case
# the particles, TimeMax, steps, run time, particle-steps per second, the excluded particles
# and the solver's exit status (0: it reached TimeMax; a non-finite state stops it with 5).
# Usage: scripts/mdbc-examples.sh BIN [--cpu|--gpu] [CASES (default: all three)]
# $EXAMPLES: the example folders (default ../shared/dsph-examples). Work folder:
# $OUT/mdbc-examples (default bench-out/mdbc-examples).
set -uo pipefail
bin=$(realpath "${1:?binary}")
dev=${2:---gpu}
cases=${3:-"01_StillWedge/CaseStillWedgeLR 01_StillWedge/CaseStillWedgeHR 04_Dambreak/CaseDamBreak3D"}
tout=${TOUT:-0.1}
examples=$(realpath "${EXAMPLES:-../shared/dsph-examples}")
work=$(realpath -m "${OUT:-bench-out}/mdbc-examples")
rm -rf "$work"
mkdir -p "$work"
cd "$work"
solver=DualSPHysics5.4CPU_linux64
flag=-cpu
[[ $dev == --gpu ]] && solver=DualSPHysics5.4_linux64 && flag=-gpu
echo "| example | backend | particles | TimeMax [s] | steps | run time [s] | particle-steps/s | excluded | exit status |"
echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"
for c in $cases; do
  name=$(basename "$c")
  def="$examples/v5.2/mdbc/$c"_Def.xml
  "$bin" dsph GenCase "${def%.xml}" "gc/$name" -save:-all >/dev/null || { echo "| $c | GenCase failed |"; continue; }
  "$bin" dsph "$solver" "$flag" -mdbc "gc/$name" "out_$name" -tout:"$tout" >"out_$name.log" 2>&1
  rc=$?
  log="out_$name/Run.out"
  tmax=$(sed -nE 's/.* TimeMax=([^ ]+) .*/\1/p' "$log" | head -1)
  steps=$(sed -nE 's/^Steps: ([0-9]+) .*/\1/p' "$log" | tail -1)
  rate=$(sed -nE 's/.*Particle-steps per second: ([0-9.e+]+).*/\1/p' "$log" | tail -1)
  secs=$(sed -nE 's/^Total runtime: *([0-9.]+) s.*/\1/p' "$log" | tail -1)
  parts=$(sed -nE 's/^Particles: ([0-9,]+).*/\1/p' "$log" | head -1)
  out=$(sed -nE 's/^Particles excluded: ([0-9]+).*/\1/p' "$log" | tail -1)
  backend=$(sed -nE 's/^Backend: ([^,(]*).*/\1/p' "$log" | head -1)
  echo "| $c | ${backend% } | $parts | $tmax | $steps | $secs | $rate | $out | $rc |"
done
