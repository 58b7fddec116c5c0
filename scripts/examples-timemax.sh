#!/usr/bin/env bash
# DualSPHysics examples, each run to its own TimeMax: GenCase, then the solver with the
# flags $SOLVER_FLAGS (e.g. -mdbc, as the mDBC examples' scripts run it) and PARTs every TOUT
# (default 0.1 s, instead of the examples' 0.01 s, to keep the Part files of 1 M particles
# few). Prints per case the particles, TimeMax, steps, run time, particle-steps per second,
# the excluded particles and the solver's exit status (0: it reached TimeMax; a non-finite
# state stops it with 5). CASES: paths under v5.2/ without _Def.xml (default: the mDBC
# examples that need nothing but mDBC and geometry, the still wedge at both resolutions and
# the 3-D dam break, with SOLVER_FLAGS=-mdbc).
# Usage: scripts/examples-timemax.sh BIN [--cpu|--gpu] [CASES]
# e.g. scripts/examples-timemax.sh target/release/sphyrna --gpu "main/02_Periodicity/CasePeriodicity"
# $EXAMPLES: the example folders (default ../shared/dsph-examples). Work folder:
# $OUT/examples-timemax (default bench-out/examples-timemax).
set -uo pipefail
bin=$(realpath "${1:?binary}")
dev=${2:---gpu}
default="mdbc/01_StillWedge/CaseStillWedgeLR mdbc/01_StillWedge/CaseStillWedgeHR mdbc/04_Dambreak/CaseDamBreak3D"
cases=${3:-$default}
flags=${SOLVER_FLAGS-}
[[ -z ${3:-} && -z ${SOLVER_FLAGS+x} ]] && flags=-mdbc
tout=${TOUT:-0.1}
examples=$(realpath "${EXAMPLES:-../shared/dsph-examples}")
work=$(realpath -m "${OUT:-bench-out}/examples-timemax")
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
  def="$examples/v5.2/$c"_Def.xml
  "$bin" dsph GenCase "${def%.xml}" "gc/$name" -save:-all >/dev/null || { echo "| $c | GenCase failed |"; continue; }
  # shellcheck disable=SC2086
  "$bin" dsph "$solver" "$flag" $flags "gc/$name" "out_$name" -tout:"$tout" >"out_$name.log" 2>&1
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
