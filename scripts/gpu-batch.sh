#!/usr/bin/env bash
# One batched GPU session: build here (no GPU needed), run there (one call of a GPU machine).
#
#   scripts/gpu-batch.sh build DIR [BASE [PREV]]
#                                           builds this checkout's release binary (DIR/new),
#                                           that of commit BASE (DIR/base; default: the last
#                                           commit whose GPU figures BENCHMARKS.md records)
#                                           and, if given, that of commit PREV (DIR/prev: the
#                                           change under test against the commit before it),
#                                           with nvcc from .cuda/, plus wrappers DIR/new_win
#                                           (SPHYRNA_GPU_WINDOW=1), DIR/new_whole (=0),
#                                           DIR/new_win_r3 (cells of 2h/3), DIR/new_buf
#                                           (SPHYRNA_GPU_PAIRS=buffered) and DIR/new_buf_r3
#                                           (both), and DIR/mid_* of the GPU commits in between
#                                           ($BATCH_MIDS) to bisect a failing gpu-check;
#                                           then gpu-check of DIR/new on the kernel emulator
#                                           (scripts/emu-gpu.sh; BATCH_NO_EMU=1 skips it)
#   scripts/gpu-batch.sh run DIR            on the GPU machine, most valuable first, so that a
#                                           cut-off still returns something: gpu-check of new
#                                           with the window (and without, if that fails;
#                                           if both fail, gpu-check of the mid_* builds in
#                                           order until one fails, and stop), one
#                                           A/B round base / new / new_whole (base / new /
#                                           prev when DIR/prev exists), the window against
#                                           the whole grid bit for bit, a second A/B round,
#                                           the buffered loop's gpu-check (new_buf), and 3-D
#                                           with the window at cells of h against cells of
#                                           2h/3 (new_win_r3) and the buffered loop at cells
#                                           of 2h/3 (new_buf_r3), and a 2-D profile without
#                                           the order in cells.
#                                           Logs go to $OUT (or DIR/out).
#                                           BATCH_SHORT=1: gpu-check, one A/B round (base,
#                                           new_whole or prev, new), then the bitwise check.
#
# DIR must lie inside the checkout and be git-ignored (bench-out/...), so that the device tool
# can carry it. Build targets go to /tmp/sphyrna-batch-target-{new,base}.
set -euo pipefail
cd "$(dirname "$0")/.."
cmd=${1:-}
dir=${2:-}
[[ -n $cmd && -n $dir ]] || { sed -n '2,/^# can carry/p' "$0" >&2; exit 2; }

wrapper() { # name binary env...
  local name=$1 bin=$2
  shift 2
  printf '#!/usr/bin/env bash\n%s exec "$(dirname "$0")/%s" "$@"\n' "$*" "$bin" >"$dir/$name"
  chmod +x "$dir/$name"
}

# Builds commit $1 in a temporary worktree (target dir /tmp/sphyrna-batch-target-$2) into
# $dir/$3.
build_commit() { # commit target name
  local wt
  wt=$(mktemp -d)
  git worktree add --detach "$wt" "$1" >/dev/null
  (cd "$wt" && CARGO_TARGET_DIR=/tmp/sphyrna-batch-target-$2 cargo build --release)
  git worktree remove --force "$wt"
  cp "/tmp/sphyrna-batch-target-$2/release/sphyrna" "$dir/$3"
}

case $cmd in
  build)
    base=${3:-275cc1c}
    scripts/install-cuda.sh
    export NVCC=$PWD/.cuda/nvidia/cu13/bin/nvcc
    mkdir -p "$dir"
    CARGO_TARGET_DIR=/tmp/sphyrna-batch-target-new cargo build --release
    cp /tmp/sphyrna-batch-target-new/release/sphyrna "$dir/new"
    build_commit "$base" base base
    rm -f "$dir/prev"
    [[ -z ${4:-} ]] || build_commit "$4" prev prev
    # GPU commits between BASE and this checkout, to bisect a failing gpu-check on the
    # device in the same call (BATCH_MIDS, in order). None by default: the nineteenth
    # session's card passed gpu-check with 6bcff03, and a build with the fat binary (3143a02
    # on) is about 16 MB of the device tool's 64 MiB a call.
    mids=${BATCH_MIDS-}
    : >"$dir/mids.txt"
    for m in $mids; do
      build_commit "$m" mid "mid_$m"
      echo "$m" >>"$dir/mids.txt"
    done
    wrapper new_win new SPHYRNA_GPU_WINDOW=1
    wrapper new_whole new SPHYRNA_GPU_WINDOW=0
    wrapper new_win_r3 new SPHYRNA_GPU_WINDOW=1 SPHYRNA_GPU_REACH=3
    wrapper new_buf new SPHYRNA_GPU_WINDOW=1 SPHYRNA_GPU_PAIRS=buffered
    wrapper new_buf_r3 new SPHYRNA_GPU_WINDOW=1 SPHYRNA_GPU_PAIRS=buffered SPHYRNA_GPU_REACH=3
    echo "$(git describe --always --dirty) against $base${4:+ (prev: $4)}" >"$dir/builds.txt"
    du -sh "$dir"
    mib=$(($(du -sk "$dir" | cut -f1) / 1024 + $(git ls-files -z | xargs -0 du -ck 2>/dev/null | tail -1 | cut -f1) / 1024))
    ((mib < 60)) || echo "warning: $dir and the tracked files come to $mib MiB; the device tool carries 64 MiB a call" >&2
    # Pre-flight on the kernel emulator (this checkout's kernels, as DIR/new carries them):
    # a build that fails gpu-check here would only waste device time. BATCH_NO_EMU=1 skips it.
    if [[ -z ${BATCH_NO_EMU:-} ]]; then
      scripts/emu-gpu.sh "$dir/new" gpu-check --cases-dir cases >"$dir/emu-check.txt" 2>&1 ||
        { grep -E 'FAIL|rror' "$dir/emu-check.txt" | head -5; echo "gpu-check fails on the emulator: $dir/emu-check.txt" >&2; exit 1; }
      echo "emulated gpu-check: $(grep -c PASS "$dir/emu-check.txt") PASS"
    fi
    ;;
  run)
    out=${OUT:-$dir/out}
    mkdir -p "$out"
    # Builds before 3143a02 carry PTX only, which the driver compiles at every start (16.6 s
    # on the H100) unless its cache holds the result: give it room for several builds.
    export CUDA_CACHE_PATH=${CUDA_CACHE_PATH:-/tmp/sphyrna-cuda-cache} CUDA_CACHE_MAXSIZE=${CUDA_CACHE_MAXSIZE:-4294967296}
    exec > >(tee -a "$out/log.txt") 2>&1
    cat "$dir/builds.txt" 2>/dev/null || true
    nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.sm --format=csv,noheader || true
    t0=$(date +%s)
    step() { echo "=== $1 at $(($(date +%s) - t0)) s"; }
    # gpu-check of BIN into FILE; fails on any FAIL line, or when no PASS line came (a crash,
    # a refused launch).
    check() { # bin file
      timeout 150 "$1" gpu-check --cases-dir cases >"$2" 2>&1 || true
      echo "PASS $(grep -c PASS "$2"), FAIL $(grep -c FAIL "$2")"
      grep -q PASS "$2" && ! grep -q FAIL "$2" || { grep -E 'FAIL|rror' "$2" | head -5; return 1; }
    }
    bitwise() { # seconds
      step "window against the whole grid"
      timeout "$1" scripts/gpu-bitwise-ab.sh "$dir/new_whole" "$dir/new_win" /tmp/bw >"$out/bitwise.txt" 2>&1 || true
      cat "$out/bitwise.txt"
    }
    ab() { # round seconds builds...
      local r=$1 secs=$2
      shift 2
      step "A/B $*, round $r"
      local bins=()
      for b in "$@"; do bins+=("$dir/$b"); done
      AB_ROUNDS=1 AB_OUT=/tmp/ab$r timeout "$secs" scripts/bench-gpu-ab.sh "${bins[@]}" >"$out/ab$r.txt" 2>&1 || true
      cat "$out/ab$r.txt"
    }
    step "gpu-check, window on"
    if ! check "$dir/new_win" "$out/check.txt"; then
      step "gpu-check, window off (which of the two fails)"
      if ! check "$dir/new_whole" "$out/check_whole.txt"; then
        # Throughput means nothing while the check fails: find the first failing commit.
        for m in $(cat "$dir/mids.txt" 2>/dev/null); do
          step "gpu-check of $m (bisecting)"
          check "$dir/mid_$m" "$out/check_$m.txt" || { echo "first failing build: $m"; break; }
        done
        step done
        exit 1
      fi
    fi
    # The buffered pair loop (SPHYRNA_GPU_PAIRS=buffered): its own gpu-check, then (3-D,
    # where it is meant to run at cells of 2h/3) an A/B against the lock step. Its 2-D A/B
    # was measured in the nineteenth session (+2.6 %, inside the noise).
    buf_check() {
      step "gpu-check, buffered pair loop"
      check "$dir/new_buf" "$out/check_buf.txt"
    }
    # The second leg: the commit before the change under test, else new on the whole grid
    # (the window's cost or gain; a 3-D fault of the window in the tenth to eighteenth
    # sessions' code kept its runs from finishing).
    second=new_whole
    [[ -x $dir/prev ]] && second=prev
    if [[ -n ${BATCH_SHORT:-} ]]; then # a short device budget: one A/B round, then the checks
      ab 1 200 base "$second" new
      bitwise 100
      step done
      exit 0
    fi
    ab 1 240 base new "$second"
    bitwise 120
    ab 2 240 base new "$second"
    # 3-D: cells of h against cells of 2h/3, in the lock step and in the buffered loop with
    # the warp's flushes (scripts/warp-model.py with the counts of the sixteenth session:
    # 1,465, 1,481 and 1,324 warp-instructions a particle and fluid list).
    buf_check || exit 1
    AB_CASES=Spheric2 ab 3 220 new_win new_win_r3 new_buf_r3
    # The event profile books about 0.8 ms a 2-D step to the order in cells, which a run
    # without that kernel does not save (nineteenth session): without it, does the time move
    # to the next phase (the profile's attribution) or go (the kernel, slow only profiled)?
    step "2-D profile without the order in cells"
    SPHYRNA_GPU_CELL_ORDER=0 SPHYRNA_PROFILE=1 timeout 60 "$dir/new" run cases/DamBreak2D_Def.xml /tmp/prof_noorder \
      --gpu --dp 0.0007 --tmax 0.005 --tout 0.005 -q >/dev/null 2>&1
    grep 'GPU phases' /tmp/prof_noorder/Run.out | tee "$out/profile_noorder.txt"
    step done
    ;;
  *)
    sed -n '2,/^# can carry/p' "$0" >&2
    exit 2
    ;;
esac
