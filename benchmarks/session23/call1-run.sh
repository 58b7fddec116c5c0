#!/usr/bin/env bash
# Twenty-third session, call 1: the twenty-second session's plan (benchmarks/session22/, which
# never got a machine), with the builds of today:
#   head       main (07cb2e9, kernels of 7aa2cf1): the shipped binary; gpu-check runs on it
#   fin        the twenty-first session's final build (6102cf0)
#   fin_r2     fin with SPHYRNA_GPU_REACH=2 (cells of h in 2-D, as before 85e8f37)
#   new_r3     the build of 6d2b0e0 with SPHYRNA_GPU_REACH=3: fin without the one copy a sort
#   fin_rp     fin with rp.fatbin: 6102cf0's kernels with 7aa2cf1's reduce_partials hunk alone
#   fin_nb     fin with nb.fatbin: 7aa2cf1's kernels (rp, and the DDT's near-boundary test out
#              of the fluid pair body); the same kernels as head
#   fin_mb12   fin with mb12.fatbin: nb built with -DFORCES_MIN_BLOCKS_2D=12 (compare with fin_nb)
#   fin_nobbox fin with nobbox.fatbin: nb, and cell_keys without the fluid-extent reduction
#              (-DKEYS_NO_BBOX): a timing probe of that reduction, profiled only (its results
#              are wrong: the window is never grown)
#   b275       the ninth session's build (275cc1c), for the ratio to earlier cards
# Inputs: fin, new, b275, head = release builds of those commits (a git worktree each, cargo
# build --release with NVCC set and a CARGO_TARGET_DIR of its own, stripped); the fatbins from
# scripts/gpu-variant.sh: nb at 07cb2e9, mb12 at 07cb2e9 with -DFORCES_MIN_BLOCKS_2D=12, rp in a
# worktree of 6102cf0 with 7aa2cf1's reduce_partials hunk applied, nobbox at 07cb2e9 with
# "#ifdef KEYS_NO_BBOX / return; / #endif" after cell_keys' "if (bbox == nullptr) return;" and
# -DKEYS_NO_BBOX.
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
step "gpu-check head"; check head
step "bitwise: one copy a sort (fin) against two (new_r3); head against fin"
BITWISE_CASES="DamBreak2D|Spheric2" timeout 40 scripts/gpu-bitwise-ab.sh $D/new_r3 $D/fin /tmp/bw >"$O/bitwise.txt" 2>&1; cat "$O/bitwise.txt"
BITWISE_CASES="DamBreak2D|Spheric2" timeout 40 scripts/gpu-bitwise-ab.sh $D/fin $D/head /tmp/bwnb >"$O/bitwise_head.txt" 2>&1; cat "$O/bitwise_head.txt"
step "2-D A/B round 1"
AB_CASES=DamBreak2D AB_ROUNDS=1 AB_OUT=/tmp/ab1 timeout 100 scripts/bench-gpu-ab.sh $D/fin_r2 $D/new_r3 $D/fin_mb12 $D/fin_rp $D/fin $D/fin_nb $D/head >"$O/ab2d_1.txt" 2>&1; cat "$O/ab2d_1.txt"
step "3-D A/B: b275 fin head"
AB_CASES=Spheric2 AB_ROUNDS=1 AB_OUT=/tmp/ab3 timeout 90 scripts/bench-gpu-ab.sh $D/b275 $D/fin $D/head >"$O/ab3d.txt" 2>&1; cat "$O/ab3d.txt"
step "probe: the phases of fin_nobbox (2-D, event profile; head profiled in round 1)"
SPHYRNA_PROFILE=1 timeout 40 $D/fin_nobbox run cases/DamBreak2D_Def.xml /tmp/pr_nobbox --gpu --dp 0.0007 --tmax 0.005 --tout 0.005 -q >/dev/null 2>&1
{ echo "fin_nobbox: $(grep -E 'GPU phases' /tmp/pr_nobbox/Run.out)"; tail -1 /tmp/pr_nobbox/Run.csv; } | tee "$O/probe.txt"
step "2-D A/B round 2 (reversed)"
AB_CASES=DamBreak2D AB_ROUNDS=1 AB_OUT=/tmp/ab2 timeout 100 scripts/bench-gpu-ab.sh $D/head $D/fin_nb $D/fin $D/fin_rp $D/fin_mb12 $D/new_r3 $D/fin_r2 >"$O/ab2d_2.txt" 2>&1; cat "$O/ab2d_2.txt"
step "3-D A/B round 2: head fin"
AB_CASES=Spheric2 AB_ROUNDS=1 AB_PROFILE=0 AB_OUT=/tmp/ab3b timeout 60 scripts/bench-gpu-ab.sh $D/head $D/fin >"$O/ab3d_2.txt" 2>&1; cat "$O/ab3d_2.txt"
step "other 2-D cases: cells of h (fin_r2) against 2h/3 (fin)"
AB_CASES="WaveFlume2D:0.01:2 DeckImpact2D_Air:0.01:0.3 DamBreakAir2D:0.00346:0.002 Droplet2D:0.00025:0.01" \
  AB_ROUNDS=1 AB_PROFILE=0 AB_OUT=/tmp/oc timeout 150 scripts/bench-gpu-ab.sh $D/fin_r2 $D/fin >"$O/other2d.txt" 2>&1; cat "$O/other2d.txt"
step done
