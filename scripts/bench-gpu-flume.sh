#!/usr/bin/env bash
# Wave-flume runs on a GPU (issue 5): WaveFlume2D for the wave at the gauges (resolution
# study), and the two deck cases for throughput, dt and the deck pressures.
# Usage: scripts/bench-gpu-flume.sh BIN OUTDIR [quick|short|full|all|wave|flume|fine|variants|deck|deckair] [SECONDS]
#   wave:    WaveFlume2D (shipped) at dp 0.01 to 20 s
#   flume:   WaveFlume2D at dp 0.01 to 20 s, shipped and with the earlier coefh 1.2 + DensityDT 2
#   deck, deckair: that deck case alone at dp 0.01 to 20 s
#   fine:    WaveFlume2D (shipped) at dp 0.005 to 20 s (is the wave's loss resolution?)
#   variants: WaveFlume2D at dp 0.01 to 20 s with one setting changed each: coefh 2.0,
#            Symplectic, DensityDTvalue 0.05 (what the wave height at the deck depends on)
#   quick: WaveFlume2D dp 0.02 / 0.01 to 10 s, decks 0.5 s (throughput and dt)
#   short: WaveFlume2D dp 0.01 to 20 s, then DeckImpact2D_Air until SECONDS
#   full:  both decks 20 s at dp 0.01 (the paper's resolution)
#   all:   WaveFlume2D dp 0.01 to 20 s, DeckImpact2D 20 s, then DeckImpact2D_Air
#          20 s stopped at SECONDS (default 570) of the script's time (its Run.out and gauges
#          up to there still come back)
# Writes OUTDIR/<run>/{Run.out,Run.csv,Gauges*.csv,WavePaddle_*.csv}; Part files go to
# $PARTS_DIR (default /tmp/sphyrna-flume-parts; large, not needed for the figures).
set -euo pipefail
bin=${1:?binary}
out=${2:?outdir}
mode=${3:-quick}
mkdir -p "$out"
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader || true
limit=${4:-570}
run() { # name case dp tmax tout [time limit s]
  local name=$1 case=$2 dp=$3 tmax=$4 tout=$5 lim=${6:-100000}
  if (( lim < 5 )); then echo "$name skipped: no time left"; return; fi
  local dir=${PARTS_DIR:-/tmp/sphyrna-flume-parts}/$name
  mkdir -p "$out/$name"
  # Copy the log and gauges every 20 s too, so that a run stopped from outside leaves them.
  (while sleep 20; do cp "$dir"/Run.out "$dir"/Gauges*.csv "$out/$name/" 2>/dev/null; done) &
  local copier=$!
  timeout "$lim" "$bin" run "cases/$case" "$dir" --dp "$dp" --tmax "$tmax" --tout "$tout" --quiet || echo "$name FAILED or stopped (rc $?)"
  kill "$copier" 2>/dev/null || true
  cp "$dir"/Run.out "$dir"/Run.csv "$dir"/Gauges*.csv "$dir"/WavePaddle_*.csv "$out/$name/" 2>/dev/null || true
  grep -E "Backend|Steps:|excluded|Total runtime" "$dir/Run.out" || true
}
case $mode in
  quick)
    run flume_dp0.02 WaveFlume2D_Def.xml 0.02 10 1
    run flume_dp0.01 WaveFlume2D_Def.xml 0.01 10 1
    run deck_dp0.01_short DeckImpact2D_Def.xml 0.01 0.5 0.5
    run deckair_dp0.01_short DeckImpact2D_Air_Def.xml 0.01 0.5 0.5
    ;;
  all)
    run flume_dp0.01 WaveFlume2D_Def.xml 0.01 20 2 $((limit - SECONDS))
    run deck_dp0.01 DeckImpact2D_Def.xml 0.01 20 2 $((limit - SECONDS))
    run deckair_dp0.01 DeckImpact2D_Air_Def.xml 0.01 20 2 $((limit - SECONDS))
    ;;
  flume)
    # The wave at the deck's position: the shipped flume (coefh 1.5, DensityDT 3), and the
    # settings shipped before (coefh 1.2, DensityDT 2) for comparison.
    sed -e 's|<coefh value="1.5"|<coefh value="1.2"|' \
        -e 's|key="DensityDT" value="3"|key="DensityDT" value="2"|' \
        cases/WaveFlume2D_Def.xml > cases/WaveFlume2D_h12ddt2_Def.xml
    run flume_dp0.01 WaveFlume2D_Def.xml 0.01 20 2 $((limit - SECONDS))
    run flume_h12ddt2_dp0.01 WaveFlume2D_h12ddt2_Def.xml 0.01 20 2 $((limit - SECONDS))
    ;;
  wave)
    run flume_dp0.01 WaveFlume2D_Def.xml 0.01 20 2 $((limit - SECONDS))
    ;;
  fine)
    run flume_dp0.005 WaveFlume2D_Def.xml 0.005 20 2 $((limit - SECONDS))
    ;;
  variants)
    variant() { # name sed-expression
      sed -e "$2" cases/WaveFlume2D_Def.xml > "cases/WaveFlume2D_$1_Def.xml"
      run "flume_$1_dp0.01" "WaveFlume2D_$1_Def.xml" 0.01 20 2 $((limit - SECONDS))
      rm -f "cases/WaveFlume2D_$1_Def.xml"
    }
    variant h20 's|<coefh value="1.5"|<coefh value="2.0"|'
    variant symplectic 's|key="StepAlgorithm" value="1"|key="StepAlgorithm" value="2"|'
    variant ddt005 's|key="DensityDTvalue" value="0.1"|key="DensityDTvalue" value="0.05"|'
    ;;
  deck)
    run deck_dp0.01 DeckImpact2D_Def.xml 0.01 20 2 $((limit - SECONDS))
    ;;
  deckair)
    run deckair_dp0.01 DeckImpact2D_Air_Def.xml 0.01 20 2 $((limit - SECONDS))
    ;;
  short)
    # The budget-limited order: the wave at the deck's position, then the two-phase deck
    # until the time runs out, then the single-phase deck.
    run flume_dp0.01 WaveFlume2D_Def.xml 0.01 20 2 $((limit - SECONDS))
    run deckair_dp0.01 DeckImpact2D_Air_Def.xml 0.01 20 2 $((limit - SECONDS))
    ;;
  full)
    run deck_dp0.01 DeckImpact2D_Def.xml 0.01 20 1
    run deckair_dp0.01 DeckImpact2D_Air_Def.xml 0.01 20 1
    ;;
esac
