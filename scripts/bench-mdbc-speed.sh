#!/usr/bin/env bash
# The cost of mDBC: one case definition with mDBC's normals, built once by GenCase and run by
# the solver with -dbc and with -mdbc (the same particles), each REPEAT times; prints the
# particle-steps per second of the steps alone (Run.out) of every run and the ratio of the
# median DBC step rate to the median mDBC one (the mDBC step's cost in DBC steps).
# Usage: scripts/bench-mdbc-speed.sh BIN DEF TMAX [--cpu|--gpu] [REPEAT (3)]
# e.g. scripts/bench-mdbc-speed.sh target/release/sphyrna cases/DamBreak2D_mDBC_Def.xml 0.05 --gpu
# $DP (a definition's dp) overrides the definition's spacing. Work folder: $OUT/mdbc-speed
# (default bench-out/mdbc-speed).
set -euo pipefail
# shellcheck source=scripts/runout.sh
source "$(dirname "$0")/runout.sh"
bin=$(realpath "${1:?binary}")
def=$(realpath "${2:?case definition}")
tmax=${3:?TMAX}
dev=${4:---gpu}
repeat=${5:-3}
work=$(realpath -m "${OUT:-bench-out}/mdbc-speed")
name=$(basename "$def" _Def.xml)
rm -rf "$work"
mkdir -p "$work"
cd "$work"
dp_opt=()
[[ -n ${DP:-} ]] && dp_opt=(-dp:"$DP")
"$bin" dsph GenCase "${def%.xml}" "gc/$name" -save:-all "${dp_opt[@]}" >/dev/null
# The solver's device flag, as in DualSPHysics (whose default is the CPU).
solver=DualSPHysics5.4CPU_linux64
flag=-cpu
[[ $dev == --gpu ]] && solver=DualSPHysics5.4_linux64 && flag=-gpu
echo "| boundary | device | particles | steps | particle-steps/s (each run) |"
echo "| --- | --- | --- | --- | --- |"
declare -A med
for bc in dbc mdbc; do
  rates=()
  for r in $(seq "$repeat"); do
    out="out_${bc}_$r"
    "$bin" dsph "$solver" "$flag" "-$bc" "gc/$name" "$out" -tmax:"$tmax" -tout:"$tmax" >/dev/null
    rates+=("$(runout_rate "$out")")
  done
  med[$bc]=$(printf '%s\n' "${rates[@]}" | median)
  runout_row "${bc^^}" "$out" "${rates[*]}"
done
awk -v d="${med[dbc]}" -v m="${med[mdbc]}" 'BEGIN { printf "mDBC step / DBC step (medians): %.3f\n", d / m }'
