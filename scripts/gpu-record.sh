#!/usr/bin/env bash
# The GPU figures of BENCHMARKS.md in one go, on a machine with an NVIDIA GPU: gpu-check of
# BIN; with BASE, the bitwise A/B of BASE against BIN on the six cases of gpu-bitwise-ab.sh and
# the throughput A/B on the two bar cases (bench-gpu-ab.sh); then the throughput table of
# bench-gpu.sh; on request the two-phase costs (bench-gpu-twophase.sh) and run time against
# error (`sphyrna bench` at dp 0.01 to 0.0025), and mDBC (`mdbc`: the still wedge's wall pressure
# by bench-mdbc.sh, and the mDBC step against the DBC step by bench-mdbc-speed.sh on the 2-D
# dam break at 1 M and 4 M particles and on the 3-D dam break of the mDBC examples, whose
# definitions it takes from $EXAMPLES, default ../shared/dsph-examples), and periodic
# boundaries (`periodic`: the periodic step against the same particles without periodicity by
# bench-periodic-speed.sh on PeriodicChannel2D at 0.25 M and 1 M particles, the Poiseuille
# start-up of Poiseuille2D against the series, and the periodic examples 02_Periodicity and
# 06_Wavemaker to their TimeMax by examples-timemax.sh), and laminar+SPS (`sps`: its step
# against the laminar step of the 2-D dam break at 1 M particles by bench-variant-speed.sh,
# and the Poiseuille example 15 to its TimeMax, its profile against the series), and shifting
# (`shifting`: its step against the same dam break without it, and the moving-square example
# 03 to its TimeMax), and mDBC2's walls (`slip`: the start-ups of Poiseuille2D_mDBC, Couette2D_mDBC and Poiseuille2D against the series,
# DualSPHysics's mDBC Poiseuille mdbc/02 HR to its TimeMax with -mdbc_noslip and its profile,
# and the no-slip step against the SlipMode 1 step of the 2-D mDBC dam break at 1 M
# particles). Each step's
# output goes to OUT (default
# bench-out/record) as it runs, so a stopped run keeps what it did; the steps listed in STEPS
# (default "check bitwise ab table"; also twophase, accuracy) run in that order.
# Usage: scripts/gpu-record.sh BIN [BASE]
set -uo pipefail
cd "$(dirname "$0")/.."
bin=${1:?binary}
base=${2:-}
out=${OUT:-bench-out/record}
mkdir -p "$out"
nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.sm --format=csv,noheader | tee "$out/card.txt"
for step in ${STEPS:-check bitwise ab table}; do
  echo "== $step $(date -u +%H:%M:%S)"
  case $step in
    check) "$bin" gpu-check --cases-dir cases 2>&1 | tee "$out/gpu-check.txt" | grep -c PASS ;;
    bitwise) [[ -n $base ]] && scripts/gpu-bitwise-ab.sh "$base" "$bin" /tmp/sphyrna-bitwise 2>&1 | tee "$out/bitwise.txt" ;;
    ab) [[ -n $base ]] && AB_OUT=/tmp/sphyrna-ab AB_PROFILE=0 scripts/bench-gpu-ab.sh "$base" "$bin" 2>&1 | tee "$out/ab.csv" ;;
    table) OUT=/tmp/sphyrna-table scripts/bench-gpu.sh "$bin" 2>&1 | tee "$out/table.txt" ;;
    twophase) OUT=/tmp/sphyrna-twophase scripts/bench-gpu-twophase.sh "$bin" 2>&1 | tee "$out/twophase.txt" ;;
    accuracy) rm -f "$out/accuracy.csv"
      "$bin" bench --dp 0.01,0.005,0.0025 --work /tmp/sphyrna-accuracy --csv "$out/accuracy.csv" 2>&1 | tail -8 ;;
    mdbc) ex=${EXAMPLES:-../shared/dsph-examples}
      EXAMPLES=$ex OUT=/tmp/sphyrna-mdbc scripts/bench-mdbc.sh "$bin" HR 2 --gpu 2>&1 | tee "$out/mdbc-wedge.txt"
      : >"$out/mdbc-speed.txt"
      for dp in 0.0014 0.0007; do
        DP=$dp OUT=/tmp/sphyrna-mdbc scripts/bench-mdbc-speed.sh "$bin" cases/DamBreak2D_mDBC_Def.xml 0.005 --gpu 3 2>&1 | tee -a "$out/mdbc-speed.txt"
      done
      OUT=/tmp/sphyrna-mdbc scripts/bench-mdbc-speed.sh "$bin" "$ex/v5.2/mdbc/04_Dambreak/CaseDamBreak3D_Def.xml" 0.02 --gpu 3 2>&1 | tee -a "$out/mdbc-speed.txt" ;;
    periodic) ex=${EXAMPLES:-../shared/dsph-examples}
      : >"$out/periodic-speed.txt"
      for dp in 0.0004 0.0002; do
        OUT=/tmp/sphyrna-periodic scripts/bench-variant-speed.sh "$bin" cases/PeriodicChannel2D_Def.xml $dp 0.003 --gpu 3 \
          periodic: 'open:/Periodic/d' 2>&1 | tee -a "$out/periodic-speed.txt"
      done
      rm -rf /tmp/sphyrna-poiseuille
      "$bin" run cases/Poiseuille2D_Def.xml /tmp/sphyrna-poiseuille --gpu -q
      { grep -E '^(Backend|Steps|Total runtime)' /tmp/sphyrna-poiseuille/Run.out
        "$bin" poiseuille cases/Poiseuille2D_Def.xml /tmp/sphyrna-poiseuille --z0 0 --gap 1e-3; } 2>&1 | tee "$out/poiseuille.txt"
      EXAMPLES=$ex SOLVER_FLAGS= OUT=/tmp/sphyrna-periodic scripts/examples-timemax.sh "$bin" --gpu \
        "${PERIODIC_EXAMPLES:-main/02_Periodicity/CasePeriodicity main/06_Wavemaker/CaseWavemaker}" 2>&1 | tee "$out/periodic-examples.txt" ;;
    sps) ex=${EXAMPLES:-../shared/dsph-examples}
      lam='s/"ViscoTreatment" value="1"/"ViscoTreatment" value="3"/;s/"Visco" value="[^"]*"/"Visco" value="1e-6"/'
      OUT=/tmp/sphyrna-sps scripts/bench-variant-speed.sh "$bin" cases/DamBreak2D_Def.xml 0.0014 0.005 --gpu 3 \
        "sps:${lam/value=\"3\"/value=\"2\"}" "laminar:$lam" 2>&1 | tee "$out/sps-speed.txt"
      EXAMPLES=$ex SOLVER_FLAGS= TOUT=0.01 OUT=/tmp/sphyrna-sps scripts/examples-timemax.sh "$bin" --gpu \
        "main/15_Poiseuille/CasePoiseuille" 2>&1 | tee "$out/sps-examples.txt"
      "$bin" poiseuille "$ex/v5.2/main/15_Poiseuille/CasePoiseuille_Def.xml" /tmp/sphyrna-sps/examples-timemax/out_CasePoiseuille \
        --z0 -0.0005 --gap 1e-3 2>&1 | tee "$out/sps-poiseuille.txt" ;;
    shifting) ex=${EXAMPLES:-../shared/dsph-examples}
      OUT=/tmp/sphyrna-shifting scripts/bench-variant-speed.sh "$bin" cases/DamBreak2D_Def.xml 0.0014 0.005 --gpu 3 \
        'shifting:s/<parameter key="Shifting" value="0"/<parameter key="ShiftTFS" value="1.5" \/><parameter key="Shifting" value="3"/' \
        none: 2>&1 | tee "$out/shifting-speed.txt"
      EXAMPLES=$ex SOLVER_FLAGS= OUT=/tmp/sphyrna-shifting scripts/examples-timemax.sh "$bin" --gpu \
        "main/03_MovingSquare/CaseMovingSquare" 2>&1 | tee "$out/shifting-examples.txt" ;;
    slip) ex=${EXAMPLES:-../shared/dsph-examples}
      rm -rf /tmp/sphyrna-slip && mkdir -p /tmp/sphyrna-slip
      for c in Poiseuille2D_mDBC Couette2D_mDBC Poiseuille2D; do
        lid=(); [[ $c == Couette2D_mDBC ]] && lid=(--lid 2.5e-5)
        "$bin" run "cases/${c}_Def.xml" "/tmp/sphyrna-slip/$c" --gpu -q
        { echo "== $c"; grep -E '^(Backend|Steps|Total runtime)' "/tmp/sphyrna-slip/$c/Run.out"
          "$bin" poiseuille "cases/${c}_Def.xml" "/tmp/sphyrna-slip/$c" --z0 0 --gap 1e-3 "${lid[@]}"; }
      done 2>&1 | tee "$out/slip-poiseuille.txt"
      EXAMPLES=$ex SOLVER_FLAGS=-mdbc_noslip OUT=/tmp/sphyrna-slip scripts/examples-timemax.sh "$bin" --gpu \
        "mdbc/02_Poiseuille/CasePoiseuilleHR" 2>&1 | tee "$out/slip-mdbc02.txt"
      "$bin" poiseuille "$ex/v5.2/mdbc/02_Poiseuille/CasePoiseuilleHR_Def.xml" \
        /tmp/sphyrna-slip/examples-timemax/out_CasePoiseuilleHR --z0 -0.5 --gap 1 2>&1 | tee -a "$out/slip-mdbc02.txt"
      OUT=/tmp/sphyrna-slip scripts/bench-variant-speed.sh "$bin" cases/DamBreak2D_mDBC_Def.xml 0.0014 0.005 --gpu 3 \
        'noslip:s/<parameter key="Boundary" value="2"/<parameter key="SlipMode" value="2" \/><parameter key="Boundary" value="2"/' \
        slipmode1: 2>&1 | tee "$out/slip-speed.txt" ;;
    *) echo "unknown step $step (check, bitwise, ab, table, twophase, accuracy, mdbc, periodic, sps, shifting, slip)" ;;
  esac
done
echo "== done $(date -u +%H:%M:%S)"
grep -h FAIL "$out/gpu-check.txt" 2>/dev/null
grep -h DIFFER "$out/bitwise.txt" 2>/dev/null
exit 0
