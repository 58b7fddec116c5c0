#!/usr/bin/env bash
# CPU against GPU on any machine with an NVIDIA GPU: pair terms on random pairs (single-phase
# and two-phase twins), 100 steps of the 2-D dam break (Verlet), the 3-D SPHERIC-2 case
# (Symplectic), the static droplet and the air-water dam break (two-phase), and two GPU runs
# compared bit for bit. Prints PASS/FAIL lines; exits non-zero on any FAIL.
# Usage: scripts/gpu-check.sh [path/to/sphyrna]  (default: build it, with nvcc from .cuda/)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-}
if [[ -z $bin ]]; then
  scripts/install-cuda.sh
  cargo build --release
  bin=target/release/sphyrna
fi
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader || true
"$bin" gpu-check --cases-dir cases
