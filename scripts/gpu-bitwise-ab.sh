#!/usr/bin/env bash
# Whether two builds give bit for bit the same GPU results: short runs of the shipped cases
# (single-phase Verlet and Symplectic, two-phase with and without surface tension, moving
# boundaries with damping) by both builds, Part files compared with cmp and, where the bytes
# differ, particle by particle matched by id (`sphyrna partdiff` of build A). Prints one
# SAME/DIFFER line per case. Use it for changes that should not change a single bit (a
# traversal that skips only non-neighbours, a sort that moves the same data).
# Usage: scripts/gpu-bitwise-ab.sh BIN_A BIN_B [OUTDIR]
# BITWISE_CASES=REGEX runs only the cases whose name matches (e.g. 'DamBreak2D|WaveFlume2D').
# BITWISE_SED=EXPR gives build B each definition as the sed expression EXPR edits it (a copy
# beside it, cases/NAME_ab_Def.xml), e.g. to switch off in B a term that build A does not have.
set -uo pipefail
a=${1:?binary A}
b=${2:?binary B}
out=${3:-bench-out/bitwise}
mkdir -p "$out"
status=0
for c in "DamBreak2D 0.01 0.02" "Spheric2 0.04 0.05" "Droplet2D 0.0005 0.002" "DamBreakAir2D 0.02 0.002" \
         "WaveFlume2D 0.02 0.1" "DeckImpact2D_Air 0.02 0.002"; do
  set -- $c
  [[ -z ${BITWISE_CASES:-} || $1 =~ ^(${BITWISE_CASES})$ ]] || continue
  def_b=cases/$1_Def.xml
  if [[ -n ${BITWISE_SED:-} ]]; then
    def_b=cases/$1_ab_Def.xml
    sed -e "$BITWISE_SED" "cases/$1_Def.xml" >"$def_b"
  fi
  for k in a b; do
    bin=$a def=cases/$1_Def.xml
    [[ $k == b ]] && bin=$b def=$def_b
    rm -rf "$out/$1_$k"
    "$bin" run "$def" "$out/$1_$k" --gpu --dp "$2" --tmax "$3" --tout "$3" -q >/dev/null 2>"$out/$1_$k.err" ||
      echo "run of $1 by $k failed: $(tail -2 "$out/$1_$k.err")"
  done
  same=1
  for f in "$out/$1_a"/data/Part_*.bi4; do
    cmp -s "$f" "$out/$1_b/data/$(basename "$f")" || same=0
  done
  # Files that differ may hold the same particles in another order, or differ only in header
  # items (cpualloc, the device bytes, changes with the arrays): compare by id.
  if ((!same)) && "$a" partdiff "$out/$1_a" "$out/$1_b" >"$out/$1.partdiff" 2>&1; then same=2; fi
  steps_a=$(tail -1 "$out/$1_a/Run.csv" | cut -d';' -f11)
  case $same in
    1) echo "SAME   $1 dp=$2 t=$3 ($steps_a steps)" ;;
    2) echo "SAME   $1 dp=$2 t=$3 ($steps_a steps; same values by id; the bytes differ: particle order or header items such as cpualloc)" ;;
    *) echo "DIFFER $1 dp=$2 t=$3 ($(grep -c DIFFER "$out/$1.partdiff" 2>/dev/null || echo ?) Part files by id)"; status=1 ;;
  esac
done
exit $status
