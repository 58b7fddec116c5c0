# The preamble that the device-call scripts (benchmarks/sessionNN/callK-run.sh) share since the
# twenty-second session; the earlier ones carry their own copy, as they ran. Source it with D
# set to the carried folder of builds: the log goes to $OUT (the device tool's folder, which
# comes back even when the call times out), else to $D/out.
O=${OUT:-$D/out}; mkdir -p "$O"
exec > >(tee -a "$O/log.txt") 2>&1
t0=$(date +%s)
# step TITLE: a heading with the seconds since the call began.
step() { echo "=== $1 at $(($(date +%s) - t0)) s"; }
nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.sm --format=csv,noheader
# w BUILD NAME [VAR=VALUE ...]: $D/NAME runs $D/BUILD with those variables set.
w() { local b=$1 n=$2; shift 2; printf '#!/usr/bin/env bash\n%s exec "$(dirname "$0")/%s" "$@"\n' "$*" "$b" >"$D/$n"; chmod +x "$D/$n"; }
# check NAME: gpu-check of $D/NAME into $O/check_NAME.txt; its PASS and FAIL counts, and the
# first failures or errors.
check() { timeout 120 "$D/$1" gpu-check --cases-dir cases >"$O/check_$1.txt" 2>&1
  echo "$1: PASS $(grep -c PASS "$O/check_$1.txt"), FAIL $(grep -c FAIL "$O/check_$1.txt")"; grep -E 'FAIL|rror' "$O/check_$1.txt" | head -5; }
