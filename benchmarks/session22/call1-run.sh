#!/usr/bin/env bash
# Twenty-second session, call 1: the twenty-first session's final build on a card, and the bars.
#   fin        main (6102cf0): 2-D at cells of 2h/3 (GPU_REACH_2D = 3), 3-D at cells of h; the
#              sort's two copies to the host as one
#   fin_r2     fin with SPHYRNA_GPU_REACH=2 (cells of h in 2-D, as before 85e8f37)
#   new_r3     the build of 6d2b0e0 with SPHYRNA_GPU_REACH=3: fin without the one copy a sort
#   fin_mb12   fin with mb12.fatbin (cuda/sph.cu -DFORCES_MIN_BLOCKS_2D=12)
#   fin_rp     fin with rp.fatbin: reduce_partials with 8 loads in flight a thread (dev change)
#   fin_nb     fin with nb.fatbin: rp, and the DDT's near-boundary test out of the fluid pair body
#   fin_nobbox fin with nobbox.fatbin (nb, and cell_keys without the fluid-extent reduction,
#              -DKEYS_NO_BBOX): a timing probe of that reduction, profiled only
#   b275       the ninth session's build (275cc1c), for the ratio to earlier cards
# Inputs: fin = release build of 6102cf0, new = of 6d2b0e0, b275 = of 275cc1c (each via a git
# worktree and cargo build --release with NVCC set); mb12.fatbin = scripts/gpu-variant.sh
# bench-out/s22/mb12.fatbin -DFORCES_MIN_BLOCKS_2D=12; nb.fatbin = gpu-variant.sh at 7aa2cf1 (main's
# kernels since); rp.fatbin = at 6102cf0 with 7aa2cf1's reduce_partials hunk only; nobbox.fatbin =
# at 7aa2cf1 with "#ifdef KEYS_NO_BBOX return; #endif" after cell_keys' "if (bbox == nullptr)
# return;", built with -DKEYS_NO_BBOX. Never ran: no machine came (BENCHMARKS.md).
set -uo pipefail
D=${1:-bench-out/s22}
source benchmarks/call-lib.sh
export CUDA_CACHE_PATH=/tmp/sphyrna-cuda-cache CUDA_CACHE_MAXSIZE=4294967296  # b275 carries PTX only
w fin fin_r2 SPHYRNA_GPU_REACH=2
w new new_r3 SPHYRNA_GPU_REACH=3
w fin fin_mb12 'SPHYRNA_GPU_MODULE="$(dirname "$0")/mb12.fatbin"'
w fin fin_rp 'SPHYRNA_GPU_MODULE="$(dirname "$0")/rp.fatbin"'
w fin fin_nb 'SPHYRNA_GPU_MODULE="$(dirname "$0")/nb.fatbin"'
w fin fin_nobbox 'SPHYRNA_GPU_MODULE="$(dirname "$0")/nobbox.fatbin"'
step "gpu-check fin_nb"; check fin_nb
step "bitwise: one copy a sort (fin) against two (new_r3); nb (rp + near-boundary test) against fin"
BITWISE_CASES="DamBreak2D|Spheric2" timeout 40 scripts/gpu-bitwise-ab.sh $D/new_r3 $D/fin /tmp/bw >"$O/bitwise.txt" 2>&1; cat "$O/bitwise.txt"
BITWISE_CASES="DamBreak2D|Spheric2" timeout 40 scripts/gpu-bitwise-ab.sh $D/fin $D/fin_nb /tmp/bwnb >"$O/bitwise_nb.txt" 2>&1; cat "$O/bitwise_nb.txt"
step "2-D A/B round 1"
AB_CASES=DamBreak2D AB_ROUNDS=1 AB_OUT=/tmp/ab1 timeout 90 scripts/bench-gpu-ab.sh $D/fin_r2 $D/new_r3 $D/fin_mb12 $D/fin_rp $D/fin $D/fin_nb >"$O/ab2d_1.txt" 2>&1; cat "$O/ab2d_1.txt"
step "3-D A/B: b275 fin fin_nb"
AB_CASES=Spheric2 AB_ROUNDS=1 AB_OUT=/tmp/ab3 timeout 90 scripts/bench-gpu-ab.sh $D/b275 $D/fin $D/fin_nb >"$O/ab3d.txt" 2>&1; cat "$O/ab3d.txt"
step "probe: the phases of fin_nobbox (2-D, event profile; fin_nb profiled in round 1)"
SPHYRNA_PROFILE=1 timeout 40 $D/fin_nobbox run cases/DamBreak2D_Def.xml /tmp/pr_nobbox --gpu --dp 0.0007 --tmax 0.005 --tout 0.005 -q >/dev/null 2>&1
{ echo "fin_nobbox: $(grep -E 'GPU phases' /tmp/pr_nobbox/Run.out)"; tail -1 /tmp/pr_nobbox/Run.csv; } | tee "$O/probe.txt"
step "2-D A/B round 2 (reversed)"
AB_CASES=DamBreak2D AB_ROUNDS=1 AB_OUT=/tmp/ab2 timeout 90 scripts/bench-gpu-ab.sh $D/fin_nb $D/fin $D/fin_rp $D/fin_mb12 $D/new_r3 $D/fin_r2 >"$O/ab2d_2.txt" 2>&1; cat "$O/ab2d_2.txt"
step "other 2-D cases: cells of h (fin_r2) against 2h/3 (fin)"
AB_CASES="WaveFlume2D:0.01:2 DeckImpact2D_Air:0.01:0.3 DamBreakAir2D:0.00346:0.002 Droplet2D:0.00025:0.01" \
  AB_ROUNDS=1 AB_PROFILE=0 AB_OUT=/tmp/oc timeout 200 scripts/bench-gpu-ab.sh $D/fin_r2 $D/fin >"$O/other2d.txt" 2>&1; cat "$O/other2d.txt"
step done
