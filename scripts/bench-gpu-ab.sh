#!/usr/bin/env bash
# A/B throughput of two or more builds on the GPU bars' cases of the CUDA issue (about 4 M
# particles: 2-D dam break dp 0.0007, Verlet; SPHERIC-2 dp 0.006, Symplectic), run alternately
# on the same card (A B C ... A B C ...), then the share of each phase of a step for the last
# build (SPHYRNA_PROFILE=1). The builds are labelled A, B, C, ... in the order given.
# One CSV row per run: build;case;dp;particles;steps;wall_s;particle_steps_per_s;card;output_s;
# steps_only_per_s (the seconds of the wall spent writing the Part file at the end, from Run.out,
# and particle-steps over the wall less them).
# Usage: scripts/bench-gpu-ab.sh BIN_A BIN_B [BIN_C ...]   (run directories: $AB_OUT, default
# bench-out/ab; rounds of alternation: $AB_ROUNDS, default 2; cases: $AB_CASES, default
# "DamBreak2D Spheric2", either alone for one bar, or any shipped case as NAME:DP:TMAX, e.g.
# WaveFlume2D:0.01:2; $AB_PROFILE=0 skips the closing profile runs)
set -euo pipefail
(($# >= 2 && $# <= 8)) || { echo "usage: $0 BIN_A BIN_B [BIN_C ...] (2 to 8 builds)" >&2; exit 2; }
bins=("$@")
labels=(A B C D E F G H)
out=${AB_OUT:-bench-out/ab}
rounds=${AB_ROUNDS:-2}
declare -A spec=([DamBreak2D]="DamBreak2D 0.0007 0.005" [Spheric2]="Spheric2 0.006 0.01")
cases=()
for c in ${AB_CASES:-DamBreak2D Spheric2}; do
  if [[ $c == *:*:* ]]; then
    cases+=("${c//:/ }")
  elif [[ -n ${spec[$c]:-} ]]; then
    cases+=("${spec[$c]}")
  else
    echo "AB_CASES: unknown case $c (DamBreak2D, Spheric2, or NAME:DP:TMAX)" >&2; exit 2
  fi
done
mkdir -p "$out"
card=$(nvidia-smi --query-gpu=name --format=csv,noheader | head -1 || echo unknown)
echo "build;case;dp;particles;steps;wall_s;particle_steps_per_s;card;output_s;steps_only_per_s"
run() { # label bin case dp tmax
  local d="$out/$1_$3_$4"
  "$2" run "cases/$3_Def.xml" "$d" --gpu --dp "$4" --tmax "$5" --tout "$5" -q >/dev/null
  local f; IFS=';' read -ra f <<<"$(tail -1 "$d/Run.csv")"
  local np=${f[3]//,/} steps=${f[10]//,/} wall=${f[4]}
  # The Part files written in the time loop (one, at the end) and the rate of the steps alone.
  local o; o=$(grep -o 'Part output in the time loop: [0-9]* files in [0-9.]* s' "$d/Run.out" | awk '{print $(NF-1)}')
  echo "$1;$3;$4;$np;$steps;$wall;$(python3 -c "print(f'{$np*$steps/$wall:.4e}')");$card;${o:-nan};$(python3 -c "o='${o:-nan}'; print(f'{$np*$steps/($wall-float(o)):.4e}')")"
}
for c in "${cases[@]}"; do
  set -- $c
  for ((k = 0; k < rounds; k++)); do
    for i in "${!bins[@]}"; do run "${labels[$i]}" "${bins[$i]}" "$1" "$2" "$3"; done
  done
done
[[ ${AB_PROFILE:-1} == 0 ]] && exit 0
last=${bins[-1]} lab=${labels[$((${#bins[@]} - 1))]}
for c in "${cases[@]}"; do
  set -- $c
  SPHYRNA_PROFILE=1 "$last" run "cases/$1_Def.xml" "$out/prof_$1" --gpu --dp "$2" --tmax "$3" --tout "$3" -q >/dev/null
  echo "$lab $1 dp=$2: $(grep 'GPU phases' "$out/prof_$1/Run.out")"
done
