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
median() { sort -g | awk '{v[NR]=$1} END {print v[int((NR+1)/2)]}'; }
np=$(sed -nE 's/^Total particles: ([0-9]+).*/\1/p' "gc/$name.out" 2>/dev/null || true)
echo "| boundary | device | particles | steps | particle-steps/s (each run) |"
echo "| --- | --- | --- | --- | --- |"
declare -A med
for bc in dbc mdbc; do
  rates=()
  for r in $(seq "$repeat"); do
    out="out_${bc}_$r"
    "$bin" dsph "$solver" "$flag" "-$bc" "gc/$name" "$out" -tmax:"$tmax" -tout:"$tmax" >/dev/null
    rates+=("$(sed -nE 's/.*the steps alone: ([0-9.e+]+) particle-steps per second.*/\1/p' "$out/Run.out" | tail -1)")
  done
  steps=$(sed -nE 's/^Steps: ([0-9]+) .*/\1/p' "$out/Run.out" | tail -1)
  parts=$(sed -nE 's/^Particles: ([0-9,]+).*/\1/p' "$out/Run.out" | head -1)
  backend=$(sed -nE 's/^Backend: ([^,(]*).*/\1/p' "$out/Run.out" | head -1)
  med[$bc]=$(printf '%s\n' "${rates[@]}" | median)
  echo "| ${bc^^} | ${backend% } | ${parts:-$np} | $steps | ${rates[*]} |"
done
awk -v d="${med[dbc]}" -v m="${med[mdbc]}" 'BEGIN { printf "mDBC step / DBC step (medians): %.3f\n", d / m }'
