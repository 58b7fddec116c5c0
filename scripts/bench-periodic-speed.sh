#!/usr/bin/env bash
# The cost of periodic boundaries: one case definition run as it is (periodic) and with its
# periodic keys removed (the same particles; the faces then free ends), each REPEAT times;
# prints the particle-steps per second of the steps alone (Run.out) of every run and the
# ratio of the median periodic step rate to the median non-periodic one.
# Usage: scripts/bench-periodic-speed.sh BIN DEF DP TMAX [--cpu|--gpu] [REPEAT (3)]
# e.g. scripts/bench-periodic-speed.sh target/release/sphyrna cases/PeriodicChannel2D_Def.xml 0.0002 0.0005 --gpu
# Work folder: $OUT/periodic-speed (default bench-out/periodic-speed).
set -euo pipefail
# shellcheck source=scripts/runout.sh
source "$(dirname "$0")/runout.sh"
bin=$(realpath "${1:?binary}")
def=$(realpath "${2:?case definition}")
dp=${3:?DP}
tmax=${4:?TMAX}
dev=${5:---gpu}
repeat=${6:-3}
work=$(realpath -m "${OUT:-bench-out}/periodic-speed")
name=$(basename "$def" _Def.xml)
rm -rf "$work"
mkdir -p "$work"
cd "$work"
cp "$def" "${name}_Def.xml"
grep -v -E 'key="(X|Y|Z)(Periodic|YPeriodic|ZPeriodic)' "$def" >"${name}Open_Def.xml"
grep -q -E 'key="[XYZ]+Periodic' "${name}Open_Def.xml" && { echo "periodic keys left in the copy" >&2; exit 1; }
echo "| case | device | particles | steps | particle-steps/s (each run) |"
echo "| --- | --- | --- | --- | --- |"
declare -A med
for kind in periodic open; do
  d="${name}_Def.xml"
  [[ $kind == open ]] && d="${name}Open_Def.xml"
  rates=()
  for r in $(seq "$repeat"); do
    out="out_${kind}_$r"
    "$bin" run "$d" "$out" "$dev" --dp "$dp" --tmax "$tmax" --tout "$tmax" -q
    rates+=("$(runout_rate "$out")")
  done
  med[$kind]=$(printf '%s\n' "${rates[@]}" | median)
  runout_row "$kind" "$out" "${rates[*]}"
done
awk -v p="${med[periodic]}" -v o="${med[open]}" 'BEGIN { printf "periodic step / open step (medians): %.3f\n", o / p }'
