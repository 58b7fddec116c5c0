#!/usr/bin/env bash
# Builds every case definition of the DualSPHysics 5.2 and 5.4 examples with sphyrna's GenCase
# and compares its particle count per mk with GenCase 5.0's own output for that definition
# (gencase-5.0.229-output/<v52|v54>/<family>/<example>/<Case>/<Case>.out), and the particle
# limits (the X, Y and Z ranges both print, %g), and the shape files' counts ("FileShapes>
# _Dp.vtk  shapes:9  points:14"), and the boundary normals' counts (particles evaluated, faces,
# candidate faces), and the floating bodies' mass, centre and inertia. Prints a Markdown table: each definition,
# GenCase's total, sphyrna's total, the mk blocks whose counts differ and the ranges that
# differ (or the error that stopped sphyrna's GenCase).
# Usage: scripts/gencase-parity.sh [path/to/sphyrna] [EXAMPLES_DIR (../shared/dsph-examples)]
# Work folder: $OUT/gencase-parity (default bench-out/gencase-parity).
set -uo pipefail
cd "$(dirname "$0")/.."
bin=$(realpath "${1:-target/release/sphyrna}")
examples=$(realpath "${2:-../shared/dsph-examples}")
work=$(realpath -m "${OUT:-bench-out}/gencase-parity")
rm -rf "$work"
mkdir -p "$work"
# "mk count" lines of a GenCase .out ("  block[  0] (mk: 10):    800  -->     800": the
# particles, after "-->"; a lattice of two particles a node doubles the nodes before it).
gencase_counts() { sed -nE 's/^ *block\[ *[0-9]+\] \(mk: *([0-9]+)\): *[0-9]+ +--> +([0-9]+).*/\1 \2/p' "$1" | sort -n; }
# The same of sphyrna's GenCase log ("  block (mk: 10): Fixed 800 particles, ...").
sphyrna_counts() { sed -nE 's/^ *block \(mk: *([0-9]+)\): [A-Za-z]+ ([0-9]+) particles.*/\1 \2/p' "$1" | sort -n; }
# "  X range: 0.001 to 1.599 [m]" lines of either log.
ranges() { sed -nE 's/^ *([XYZ]) range: ([^ ]+) to ([^ ]+) \[m\].*/\1 \2 \3/p' "$1"; }
# "FileShapes> NAME  shapes:S  points:P" lines as "NAME S/P", NAME without the case's name.
shapes() { sed -nE "s/^FileShapes> (${2}_)?([^ ]+) +shapes:([0-9]+) +points:([0-9]+).*/\2 \3\/\4/p" "$1" | sort; }
# "Evaluating 580 particles with 6 shapes ..." and "Time for computing 638 normals" as
# "580:6:638" (the boundary normals of mDBC: particles evaluated, faces, candidate faces).
normals() {
  sed -nE 's/^ *Evaluating ([0-9]+) particles with ([0-9]+) shapes.*/\1:\2/p; s/^ *Time for computing ([0-9]+) normals.*/\1/p' "$1" |
    paste -sd: -
}
# The floating bodies of a Name.xml's <particles>: mass, centre and the inertia's diagonal
# (its other terms are round-off), as "m=10000 c=11,3,4 I=7333.33,7333.33,7333.33 ...".
floatings() {
  sed -n '/<particles /,/<\/particles>/p' "$1" |
    sed -nE 's/.*<massbody value="([^"]+)".*/m=\1/p; s/.*<center x="([^"]+)" y="([^"]+)" z="([^"]+)".*/c=\1,\2,\3/p;
      s/.*v11="([^"]+)".*/I=\1/p; s/.*v22="([^"]+)".*/,\1/p; s/.*v33="([^"]+)".*/,\1/p' |
    tr '\n' ' ' | sed -E 's/ ,/,/g'
}
echo "| definition | GenCase | sphyrna | differing mk and ranges (GenCase/sphyrna) |"
echo "| --- | --- | --- | --- |"
for def in "$examples"/v5.*/*/*/*_Def.xml; do
  folder=$(dirname "$def")
  rel=${folder#"$examples"/}
  ver=${rel%%/*}
  ver=v${ver//[v.]/}
  name=$(basename "$def" _Def.xml)
  ref="$examples/gencase-5.0.229-output/$ver/${rel#*/}/$name/$name.out"
  copy="$work/$rel"
  mkdir -p "$copy"
  cp -r "$folder"/. "$copy"/
  log="$copy/$name.gencase.log"
  (cd "$copy" && "$bin" dsph GenCase "${name}_Def" "out/$name" >"$log" 2>&1)
  if [[ ! -f $ref ]]; then
    gc="(no output)"
  else
    gc=$(sed -nE 's/^Total particles: ([0-9]+).*/\1/p' "$ref")
    [[ -z $gc ]] && gc="(rejected)"
  fi
  sp=$(sed -nE 's/^Total particles: ([0-9]+).*/\1/p' "$log")
  if [[ -z $sp ]]; then
    err=$(grep -m1 -E '\*\*\* Exception: ' "$log" | sed -E 's/^.*\*\*\* Exception: //; s/^[^:]*_Def.xml: //')
    echo "| $rel/$name | $gc | - | ${err:0:150} |"
    continue
  fi
  diff=""
  if [[ -f $ref ]]; then
    diff=$(join -a1 -a2 -e0 -o 0,1.2,2.2 <(gencase_counts "$ref") <(sphyrna_counts "$log") |
      awk '$2 != $3 { printf "%s%s: %s/%s", sep, $1, $2, $3; sep = ", " }')
    rdiff=$(join <(ranges "$ref") <(ranges "$log") |
      awk '$2 != $4 || $3 != $5 { printf "%s%s %s..%s/%s..%s", sep, $1, $2, $3, $4, $5; sep = ", " }')
    [[ -n $rdiff ]] && diff="${diff:+$diff, }$rdiff"
    sdiff=$(join -a1 -a2 -e- -o 0,1.2,2.2 <(shapes "$ref" "$name") <(shapes "$log" "$name") |
      awk '$2 != $3 { printf "%s%s shapes:points %s/%s", sep, $1, $2, $3; sep = ", " }')
    [[ -n $sdiff ]] && diff="${diff:+$diff, }$sdiff"
    fref=$(floatings "${ref%.out}.xml")
    fsp=$(floatings "$copy/out/$name.xml")
    [[ $fref != "$fsp" ]] && diff="${diff:+$diff, }floating bodies $fref/$fsp"
    ndiff=$(normals "$ref")/$(normals "$log")
    [[ $ndiff != "/" && ${ndiff%/*} != "${ndiff#*/}" ]] &&
      diff="${diff:+$diff, }normals particles:faces:candidates $ndiff"
  fi
  echo "| $rel/$name | $gc | $sp | ${diff:-equal} |"
done
