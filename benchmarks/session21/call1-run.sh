#!/usr/bin/env bash
# Twenty-first session, call 1: the main of the twentieth session (6d2b0e0) on the bars' card,
# and the 2-D dam break at smaller cells and with the 3-D row clip in 2-D.
#   new        main's build (cells of h, 2-D rows unclipped)
#   r3, r4     SPHYRNA_GPU_REACH=3 / 4: cells of 2h/3, 2h/4 (a 7 x 7, 9 x 9 search in 2-D)
#   r2c,r3c,r4c  the same with clip2d.fatbin (cuda/sph.cu -DROW_CLIP_2D=1: 2-D rows clipped
#              to the support as in 3-D)
#   buf_r3     the buffered pair loop at cells of 2h/3
#   b275       the ninth session's build (275cc1c), for the ratio in the same call
set -uo pipefail
D=${1:-bench-out/s21}
O=${OUT:-$D/out}; mkdir -p "$O"
exec > >(tee -a "$O/log.txt") 2>&1
export CUDA_CACHE_PATH=/tmp/sphyrna-cuda-cache CUDA_CACHE_MAXSIZE=4294967296  # b275 carries PTX only
t0=$(date +%s); step() { echo "=== $1 at $(($(date +%s) - t0)) s"; }
nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.sm --format=csv,noheader
w() { local n=$1; shift; printf '#!/usr/bin/env bash\n%s exec "$(dirname "$0")/new" "$@"\n' "$*" >"$D/$n"; chmod +x "$D/$n"; }
C='SPHYRNA_GPU_MODULE="$(dirname "$0")/clip2d.fatbin"'
w r3 SPHYRNA_GPU_REACH=3; w r4 SPHYRNA_GPU_REACH=4
w r2c "$C"; w r3c "$C" SPHYRNA_GPU_REACH=3; w r4c "$C" SPHYRNA_GPU_REACH=4
w buf_r3 SPHYRNA_GPU_PAIRS=buffered SPHYRNA_GPU_REACH=3
check() { timeout 120 "$D/$1" gpu-check --cases-dir cases >"$O/check_$1.txt" 2>&1
  echo "$1: PASS $(grep -c PASS "$O/check_$1.txt"), FAIL $(grep -c FAIL "$O/check_$1.txt")"; grep -E 'FAIL|rror' "$O/check_$1.txt" | head -5; }
step "gpu-check new"; check new
step "bitwise: the 2-D clip against full rows (cells of h; cells of 2h/3)"
BITWISE_CASES="DamBreak2D|DamBreakAir2D|WaveFlume2D" timeout 60 scripts/gpu-bitwise-ab.sh $D/new $D/r2c /tmp/bw2 >"$O/bitwise_r2c.txt" 2>&1; cat "$O/bitwise_r2c.txt"
BITWISE_CASES="DamBreak2D|WaveFlume2D" timeout 40 scripts/gpu-bitwise-ab.sh $D/r3 $D/r3c /tmp/bw3 >"$O/bitwise_r3c.txt" 2>&1; cat "$O/bitwise_r3c.txt"
step "2-D A/B round 1"
AB_CASES=DamBreak2D AB_ROUNDS=1 AB_OUT=/tmp/ab1 timeout 150 scripts/bench-gpu-ab.sh $D/b275 $D/r4c $D/r3c $D/r2c $D/buf_r3 $D/r4 $D/r3 $D/new >"$O/ab2d_1.txt" 2>&1; cat "$O/ab2d_1.txt"
step "3-D A/B: b275 new new r3"
AB_CASES=Spheric2 AB_ROUNDS=1 AB_OUT=/tmp/ab3 timeout 120 scripts/bench-gpu-ab.sh $D/b275 $D/new $D/r3 $D/new >"$O/ab3d.txt" 2>&1; cat "$O/ab3d.txt"
step "2-D A/B round 2 (reversed)"
AB_CASES=DamBreak2D AB_ROUNDS=1 AB_OUT=/tmp/ab2 timeout 150 scripts/bench-gpu-ab.sh $D/new $D/r3 $D/r4 $D/buf_r3 $D/r2c $D/r3c $D/r4c $D/b275 >"$O/ab2d_2.txt" 2>&1; cat "$O/ab2d_2.txt"
step "gpu-check r3c, r4c"; check r3c; check r4c
step "profile r3c 2-D"
SPHYRNA_PROFILE=1 $D/r3c run cases/DamBreak2D_Def.xml /tmp/prof_r3c --gpu --dp 0.0007 --tmax 0.005 --tout 0.005 -q >/dev/null 2>&1; grep -E 'GPU phases|Memory' /tmp/prof_r3c/Run.out
step "bench-gpu.sh full sweep, new"
OUT=/tmp/bg timeout 150 scripts/bench-gpu.sh $D/new >"$O/bench-gpu.txt" 2>&1; tail -12 "$O/bench-gpu.txt"
step done
