#!/usr/bin/env bash
# Twenty-seventh session, call 4: the session's final build (bench-out/s27c/final, carried as
# s27c.tar.xz): the kept cell lists with the skin defaults of call 3 (0.05 edge in 3-D, 0.2 in
# 2-D) and Wendland's factor as c (2h - r)^3. gpu-check, then the issue's table.
set -uo pipefail
D=${1:-bench-out/s27c}
[[ -f $D.tar.xz ]] && tar -C "$(dirname "$D")" -xJf "$D.tar.xz"
source benchmarks/call-lib.sh
step "gpu-check final"; check final
grep -E "CPU vs GPU|twice" $O/check_final.txt | cut -c1-150
step "bench-gpu.sh final (the issue's table)"
timeout 200 scripts/bench-gpu.sh $D/final
step done
