#!/usr/bin/env bash
# The cost of a feature: one case definition in two variants, each made by a sed script
# applied to it (empty: the definition as it is), run with the same particles REPEAT times;
# prints the particle-steps per second of the steps alone (Run.out) of every run and the
# ratio of the median step rate of B to that of A (the step of A in steps of B).
# Usage: scripts/bench-variant-speed.sh BIN DEF DP TMAX [--cpu|--gpu] [REPEAT (3)] A:SED_A B:SED_B
# e.g. periodic boundaries against the same particles without them:
#   scripts/bench-variant-speed.sh target/release/sphyrna cases/PeriodicChannel2D_Def.xml \
#     0.0002 0.003 --gpu 3 periodic: 'open:/Periodic/d'
# and laminar+SPS against laminar viscosity:
#   scripts/bench-variant-speed.sh target/release/sphyrna cases/DamBreak2D_Def.xml 0.0014 \
#     0.005 --gpu 3 'sps:s/"ViscoTreatment" value="1"/"ViscoTreatment" value="2"/;s/"Visco" value="[^"]*"/"Visco" value="1e-6"/' \
#     'laminar:s/"ViscoTreatment" value="1"/"ViscoTreatment" value="3"/;s/"Visco" value="[^"]*"/"Visco" value="1e-6"/'
# Work folder: $OUT/variant-speed (default bench-out/variant-speed).
set -euo pipefail
# shellcheck source=scripts/runout.sh
source "$(dirname "$0")/runout.sh"
bin=$(realpath "${1:?binary}")
def=$(realpath "${2:?case definition}")
dp=${3:?DP}
tmax=${4:?TMAX}
dev=${5:---gpu}
repeat=${6:-3}
va=${7:?A:SED_A}
vb=${8:?B:SED_B}
work=$(realpath -m "${OUT:-bench-out}/variant-speed")
name=$(basename "$def" _Def.xml)
rm -rf "$work"
mkdir -p "$work"
cd "$work"
echo "| variant | device | particles | steps | particle-steps/s (each run) |"
echo "| --- | --- | --- | --- | --- |"
declare -A med
labels=()
for v in "$va" "$vb"; do
  label=${v%%:*}
  expr=${v#*:}
  labels+=("$label")
  d="${name}_${label}_Def.xml"
  sed -e "${expr:-p;d}" "$def" >"$d"
  cmp -s "$d" "$def" && [[ -n $expr ]] && { echo "variant $label: the sed script changed nothing" >&2; exit 1; }
  rates=()
  for r in $(seq "$repeat"); do
    out="out_${label}_$r"
    "$bin" run "$d" "$out" "$dev" --dp "$dp" --tmax "$tmax" --tout "$tmax" -q
    rates+=("$(runout_rate "$out")")
  done
  med[$label]=$(printf '%s\n' "${rates[@]}" | median)
  runout_row "$label" "$out" "${rates[*]}"
done
awk -v a="${med[${labels[0]}]}" -v b="${med[${labels[1]}]}" -v la="${labels[0]}" -v lb="${labels[1]}" \
  'BEGIN { printf "%s step / %s step (medians): %.3f\n", la, lb, b / a }'
