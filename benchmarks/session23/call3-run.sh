#!/usr/bin/env bash
# Twenty-third session, call 3: the Symplectic predictor and corrector key the fluid too.
#   head      main before this session (07cb2e9)
#   new       call 2's build (boxes; the Verlet update keys the fluid)
#   sym       the working tree: the Symplectic updates key the fluid as well
#   sym_nok   sym with SPHYRNA_GPU_KEYS_IN_UPDATE=0 (no update keys the fluid)
# Inputs: release builds (NVCC set, a CARGO_TARGET_DIR each), stripped.
set -uo pipefail
D=${1:-bench-out/s23b}
source benchmarks/call-lib.sh
w sym sym_nok SPHYRNA_GPU_KEYS_IN_UPDATE=0
step "gpu-check sym"; check sym
step "bitwise: new against sym, sym_nok against sym, head against sym (all six cases)"
timeout 100 scripts/gpu-bitwise-ab.sh $D/new $D/sym /tmp/bw1 >"$O/bitwise_new_sym.txt" 2>&1; cat "$O/bitwise_new_sym.txt"
timeout 100 scripts/gpu-bitwise-ab.sh $D/sym_nok $D/sym /tmp/bw2 >"$O/bitwise_nok_sym.txt" 2>&1; cat "$O/bitwise_nok_sym.txt"
timeout 100 scripts/gpu-bitwise-ab.sh $D/head $D/sym /tmp/bw3 >"$O/bitwise_head_sym.txt" 2>&1; cat "$O/bitwise_head_sym.txt"
step "3-D A/B: head new sym, two rounds"
AB_CASES=Spheric2 AB_ROUNDS=2 AB_OUT=/tmp/ab3 timeout 120 scripts/bench-gpu-ab.sh $D/head $D/new $D/sym >"$O/ab3d.txt" 2>&1; cat "$O/ab3d.txt"
step "2-D Symplectic cases: head new sym"
AB_CASES="DamBreakAir2D:0.00346:0.002 Droplet2D:0.00025:0.01" AB_ROUNDS=2 AB_PROFILE=0 AB_OUT=/tmp/absym \
  timeout 150 scripts/bench-gpu-ab.sh $D/head $D/new $D/sym >"$O/ab2d_sym.txt" 2>&1; cat "$O/ab2d_sym.txt"
step "2-D dam break: new sym"
AB_CASES=DamBreak2D AB_ROUNDS=2 AB_OUT=/tmp/ab2 timeout 90 scripts/bench-gpu-ab.sh $D/new $D/sym >"$O/ab2d.txt" 2>&1; cat "$O/ab2d.txt"
step done
